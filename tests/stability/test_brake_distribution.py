"""Base brake: pass-through with a fixed split, EBD against the ideal distribution."""

import numpy as np
import pytest

from stability.measurements import DriverDemand, Measurements
from stability.supervisor import Supervisor


def test_pass_through_keeps_the_fixed_split(make_params, vehicle_data):
    params = make_params(abs="off", esc="off", ebd=False,
                         distribution={"rear_pressure_ratio": 0.7})
    ecu = Supervisor(params, vehicle_data)
    out = ecu.step(Measurements(), DriverDemand(brake_pressure_pa=50e5))
    np.testing.assert_allclose(out, [50e5, 50e5, 35e5, 35e5])
    assert ecu.step(Measurements(), DriverDemand(brake_pressure_pa=500e5)).max() == params.max_pressure
    assert ecu.step(Measurements(), DriverDemand(brake_pressure_pa=0.0)).max() == 0.0


def test_ebd_rear_share_matches_the_ideal_distribution(make_params, vehicle_data):
    params = make_params(abs="off", esc="off", ebd=True)
    ecu = Supervisor(params, vehicle_data)
    m, h, L, g = vehicle_data.mass, vehicle_data.cg_height, vehicle_data.wheelbase, params.gravity
    gain = np.array(vehicle_data.brake_torque_per_pa)
    load = np.array(vehicle_data.static_load)
    pedal = 80e5
    meas = Measurements(accel_long_mps2=-0.9 * g)  # measured deceleration dominates
    out = ecu.step(meas, DriverDemand(brake_pressure_pa=pedal))
    a = max(0.9 * g, ecu.distribution.expected_decel_mps2[0])
    front_dyn = load[:2].sum() + m * a * h / L
    rear_dyn = load[2:].sum() - m * a * h / L
    # Closed form: rear / front brake force = margin * rear_dyn / front_dyn.
    force_ratio = (gain[2:] * out[2:]).sum() / (gain[:2] * out[:2]).sum()
    assert force_ratio == pytest.approx(params.distribution.ebd_margin * rear_dyn / front_dyn, rel=1e-12)
    assert out[0] == pedal and out[2] < pedal and ecu.signals()["ebd_limiting"][0]


def test_ebd_expected_deceleration_solves_the_ideal_front_share(make_params, vehicle_data):
    params = make_params(ebd=True)
    ecu = Supervisor(params, vehicle_data)
    dist = ecu.distribution
    p_front = 60e5
    a = dist.ideal_decel(p_front)
    m, h, L, g = vehicle_data.mass, vehicle_data.cg_height, vehicle_data.wheelbase, params.gravity
    front_force = sum(vehicle_data.brake_torque_per_pa[:2]) * p_front / vehicle_data.rolling_radius
    front_dyn = sum(vehicle_data.static_load[:2]) + m * a * h / L
    assert front_force == pytest.approx(front_dyn * a / g, rel=1e-12)


def test_rear_never_brakes_above_its_ideal_share_at_any_pedal(make_params, vehicle_data):
    params = make_params(abs="off", esc="off", ebd=True)
    ecu = Supervisor(params, vehicle_data)
    gain = np.array(vehicle_data.brake_torque_per_pa)
    for pedal in np.linspace(5e5, 150e5, 30):
        out = ecu.step(Measurements(), DriverDemand(brake_pressure_pa=pedal))
        a = ecu.distribution.expected_decel_mps2[0]
        ideal = ecu.distribution.ideal_rear_ratio(a) * out[0]
        assert out[2] <= ideal * (1 + 1e-12)
        assert (gain * out).sum() > 0
