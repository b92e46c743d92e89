"""The runner's coupling of actuator kinds to the driver and the ECU."""

import numpy as np

from vehicle.evaluation.scenario import load_scenario
from vehicle.evaluation.simulation import run
from vehicle.model.vehicle_params import load_vehicle


def test_valve_modulator_supply_follows_the_drivers_pedal():
    """The valve modulator's master cylinder is the driver's pedal: nothing before the brake onset,
    the pedal's pressure once braking (straight stop, no ESC braking above the pedal)."""
    scenario = load_scenario("straight_brake_dry_100kmh", ["actuator.kind=valve", "duration=1.0"])
    result = run(scenario)
    t, supply = result.series["time_s"], result.series["actuator_master_pressure_pa"]
    onset = scenario.driver.brake.start
    assert np.all(supply[(t > 0.01) & (t < onset)] == 0.0)
    pedal = result.series["pressure_setpoint_pa"]
    assert supply[t > 0.9].min() > 0.0 and np.all(supply[t > 0.9] >= pedal[t > 0.9].max() - 1.0)


def test_the_recorded_drive_torque_and_rolling_radius_are_what_the_physics_received():
    """abs_dry_100kmh holds 100 km/h with the front wheels until 0.5 s, then coasts into the stop."""
    scenario = load_scenario("abs_dry_100kmh", {"duration": 1.0})
    s = run(scenario).series
    t, drive = s["time_s"], s["drive_torque_nm"]
    holding = t <= scenario.driver.speed.until
    assert (drive[holding & (t > 0.05)][:, :2] > 0.0).all() and (drive[:, 2:] == 0.0).all()
    assert (drive[t > scenario.driver.speed.until + 1e-3] == 0.0).all()
    tire = load_vehicle(scenario.vehicle.name).tire
    lever = s["scene_wheel_pos_m"] - s["scene_contact_point_m"]  # at the scene's rows, every 10th
    deflection = np.maximum(tire.unloaded_radius - np.linalg.norm(lever, axis=2), 0.0)
    radius = s["rolling_radius_m"][np.searchsorted(t, s["scene_time_s"])]
    assert len(radius) == 101 and np.array_equal(s["scene_time_s"], t[::10])
    assert np.allclose(radius, tire.unloaded_radius - tire.rolling_radius_factor * deflection, atol=1e-9)
