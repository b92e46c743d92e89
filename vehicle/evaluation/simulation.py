"""A scenario run end to end: the loop's parts built from the scenario, the closed loop stepped
(vehicle.loop.closed_loop), the series scored (metrics, the supply figures of electric actuators,
FMVSS 126, verdicts, events) into a Result.

Set-up: the rate checks, the car (its vehicle file and road) reset to the initial state, the ECU
calibrated from the car (vehicle.model.calibration), the sensors seeded from the scenario, the
actuator bank of the scenario's kind with its faults, the driveline, and the driver's inputs bound
as functions of time. Measured in benchmarks/loop.py's maneuver on the project's 2-core machine: the
whole run 3.8x a bare mj_step loop of the same model.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Callable

import numpy as np

from stability.compiled.supervisor import CompiledSupervisor
from stability.supervisor import Supervisor
from vehicle.evaluation.fmvss126 import process_sine_dwell, slowly_increasing_steer_angle
from vehicle.evaluation.handling import step_response, understeer_gradient
from vehicle.evaluation.metrics import Bound, compute_metrics, verdicts
from vehicle.evaluation.result import Result
from vehicle.evaluation.scenario import Scenario
from vehicle.evaluation.supply import supply_metrics
from vehicle.loop import driver as drv
from vehicle.loop.closed_loop import LoopParts, run_loop
from vehicle.loop.compiled_sensors import CompiledSensors
from vehicle.loop.held_steps import StretchPath
from vehicle.loop.sensors import Sensors
from vehicle.model.calibration import ecu_vehicle_data
from vehicle.model.driveline import Driveline
from vehicle.model.energy_account import energy_balance
from vehicle.model.geometry import drawing_geometry
from vehicle.model.physics import VehiclePhysics
from vehicle.model.tire import Tire
from vehicle.model.vehicle_params import VehicleParams, load_vehicle
from wheelbrake.actuator.factory import build_actuator, per_corner
from wheelbrake.actuator.kinds import ELECTRIC_KINDS
from wheelbrake.actuator.plant.params import load_actuator_params
from wheelbrake.foundation.corners import CORNERS
from wheelbrake.foundation.datafiles import files_read
from wheelbrake.foundation.rates import check_read_at_ticks, step_count, steps_per_period


def run(scenario: Scenario, *, progress: bool = False, compiled_loop: bool = True,
        compiled_ecu: bool = True) -> Result:
    """Run ``scenario`` to its end; ``progress`` shows a tqdm bar on stderr. ``compiled_loop``: run the
    steps between Python events in one compiled call (vehicle.loop.held_steps) where the run allows it;
    False keeps every step in Python (the reference path; the numbers are the same bit for bit).
    ``compiled_ecu``: the compiled ECU and sensors (:func:`build_parts`); False: their Python reference.
    (vehicle.recording.alongside.run_recorded: the same run, its recording written as it goes.)"""
    parts, files = prepare(scenario, compiled_ecu=compiled_ecu)
    series = run_loop(parts, progress=progress, compiled=compiled_loop)
    return score(scenario, series, parts, files)


def prepare(scenario: Scenario, *, compiled_ecu: bool = True) -> tuple[LoopParts, list[Path]]:
    """The loop's parts for ``scenario`` (:func:`build_parts`) and the data files read to build them."""
    with files_read() as files:
        parts = build_parts(scenario, compiled_ecu=compiled_ecu)
    return parts, files


def score(scenario: Scenario, series: dict[str, np.ndarray], parts: LoopParts, files: list[Path]) -> Result:
    """The Result of ``scenario``'s run: its ``series`` (vehicle.loop.closed_loop.run_loop of
    ``parts``) scored, with the files it read (the scenario's, then ``files``)."""
    result = _finish(scenario, series, parts.physics)
    result.files = [*scenario.files, *(f for f in files if f not in scenario.files)]
    return result


def build_parts(scenario: Scenario, *, compiled_ecu: bool = True) -> LoopParts:
    """The closed loop's parts for ``scenario``, built and reset (module docstring); ``compiled_ecu``:
    the ECU and its sensors compiled (stability.compiled, vehicle.loop.compiled_sensors: each tick one
    kernel call), else their Python reference classes (the same numbers bit for bit)."""
    rates = scenario.rates
    dt = rates.physics_dt
    driver_every = steps_per_period(rates.driver_dt, dt, name="rates.driver_dt")
    ecu_every = steps_per_period(scenario.ecu.sample_time, dt, name="ecu.sample_time")
    record_every = steps_per_period(rates.record_dt, dt, name="rates.record_dt")
    steps_per_period(rates.controller_dt, dt, name="rates.controller_dt")
    for channel, period in scenario.sensors.sample_times().items():
        check_read_at_ticks(period, scenario.ecu.sample_time, dt, name=f"sensors.{channel}.sample_time",
                            tick_name="the ECU period ecu.sample_time (sensors are read at ECU ticks)")

    params = load_vehicle(scenario.vehicle.name)
    physics = VehiclePhysics(params, scenario.road, dt=dt)
    init = scenario.initial
    physics.reset(speed_mps=init.speed, x=init.x, y=init.y, yaw=init.yaw)
    tire = Tire(params.tire, scenario.road.surfaces.table)
    ecu_class, sensor_class = (CompiledSupervisor, CompiledSensors) if compiled_ecu else (Supervisor, Sensors)
    supervisor = ecu_class(scenario.ecu, ecu_vehicle_data(params, physics, tire))
    sensors = sensor_class(scenario.sensors, seed=scenario.seed)
    bank = _actuator_bank(scenario)
    driveline = Driveline(params.driveline)
    brake_gain = np.array(params.brake_torque_per_pa, dtype=float)

    steering = scenario.driver.steering
    pedal = scenario.driver.brake
    if isinstance(pedal, drv.DecelerationStep):
        pedal = pedal.as_pressure(mass_kg=params.chassis.mass,
                                  rolling_radius_m=supervisor.vehicle.rolling_radius,
                                  torque_per_pa_sum=float(brake_gain.sum()))
    speed_control = scenario.driver.speed
    onset = pedal.onset_s
    return LoopParts(
        physics=physics, bank=bank, supervisor=supervisor, sensors=sensors, driveline=driveline,
        steer_at=_steering_function(steering, physics, params),
        path_follower=(StretchPath(tuple(steering.arrays), float(params.chassis.wheelbase),
                                   float(params.steering.ratio)) if isinstance(steering, drv.PathSteer) else None),
        pedal_at=pedal.value,
        steer_values=None if isinstance(steering, drv.PathSteer) else steering.values, pedal_values=pedal.values,
        dt=dt, n_steps=step_count(scenario.duration, dt), driver_every=driver_every, ecu_every=ecu_every,
        record_every=record_every,
        scene_every=steps_per_period(rates.scene_dt, rates.record_dt, name="rates.scene_dt",
                                     step_name="the recorded sample period record_dt"),
        drive_until=speed_control.active_until_s(onset),
        hold_speed=init.speed if speed_control.mode in ("hold", "ramp") else None,
        hold_rate=speed_control.rate if speed_control.mode == "ramp" else 0.0, throttle=speed_control.throttle,
        rest_from=onset if scenario.stop_at_rest else math.inf, rest_speed=scenario.metrics.rest_speed,
        max_pressure=scenario.checks.max_pressure, brake_torque_per_pa=brake_gain, name=scenario.name,
    )


def _steering_function(profile: Any, physics: VehiclePhysics, params: VehicleParams) -> Callable[[float], float]:
    """The driver's steering-wheel angle (rad) as a function of time (s), bound once for the run."""
    if isinstance(profile, drv.PathSteer):
        position = physics.position_m
        wheelbase, ratio = params.chassis.wheelbase, params.steering.ratio

        def steer(time_s: float) -> float:
            return profile.steer(x=float(position[0]), y=float(position[1]), yaw=physics.yaw_rad,
                                 speed=physics.speed_mps, wheelbase=wheelbase, steering_ratio=ratio)

        return steer
    return profile.value


def _actuator_bank(scenario: Scenario) -> Any:
    """The scenario's four-corner actuator bank (faults scheduled, controller at controller_dt)."""
    act = scenario.actuator
    return build_actuator(
        act.kind, params=act.corner_params, n_corners=4,
        controller=None if act.controller == "none" else act.controller,
        controller_params=None if act.controller_params == "default" else act.controller_params,
        sample_time_s=scenario.rates.controller_dt, faults=[f.spec() for f in scenario.faults],
        limits=act.limits, monitor_params=act.fault_monitor, release_params=act.release,
        stroke_guard_params=act.stroke_guard, reference_filter_params=act.reference_filter,
    )


def _events(scenario: Scenario, series: dict[str, np.ndarray]) -> list[tuple[float, str]]:
    """Brake onset, rest, fault onsets and ABS/ESC activity changes, from the buffered series."""
    t = series["time_s"]
    t_ecu = series["ecu_time_s"]
    events: list[tuple[float, str]] = []
    pressed = np.flatnonzero(series["brake_demand_pa"] > 0.0)
    if pressed.size:
        events.append((float(t[pressed[0]]), "brake onset"))
    if scenario.stop_at_rest and pressed.size and series["speed_mps"][-1] < scenario.metrics.rest_speed:
        events.append((float(t[-1]), "at rest"))
    for fault in scenario.faults:
        if fault.onset <= t[-1]:
            events.append((fault.onset, f"fault {fault.kind} at {fault.corner}"))
    for name, buf in series.items():
        if not (name.startswith("ecu_") and name.endswith("active") and buf.dtype == bool):
            continue
        flags = buf.reshape(buf.shape[0], -1)
        for c in range(flags.shape[1]):
            changes = np.flatnonzero(np.diff(flags[:, c].astype(np.int8)))
            label = name[4:] + (f" {CORNERS[c]}" if flags.shape[1] == 4 else "")
            for i in changes:
                events.append((float(t_ecu[i + 1]), f"{label} {'on' if flags[i + 1, c] else 'off'}"))
    return sorted(events)


def _finish(scenario: Scenario, series: dict[str, np.ndarray], physics: VehiclePhysics) -> Result:
    metrics: dict[str, Any] = compute_metrics(series, scenario.metrics)
    if scenario.actuator.kind in ELECTRIC_KINDS:
        metrics.update(supply_metrics(series, per_corner(scenario.actuator.corner_params, 4, load_actuator_params)))
    bounds = dict(scenario.bounds)
    events = _events(scenario, series)
    if isinstance(scenario.driver.steering, drv.SineDwellSteer):
        p = scenario.fmvss126
        try:
            swd = process_sine_dwell(series["time_s"], series["steer_wheel_angle_rad"], series["yaw_rate_rad_s"],
                                     series["accel_lat_mps2"], p)
            metrics.update(swd.as_dict())
        except ValueError as exc:  # an incomplete maneuver (e.g. a shortened run) is not scored
            events.append((float(series["time_s"][-1]), f"FMVSS 126 not scored: {exc}"))
        if scenario.require_fmvss126:
            bounds["fmvss126_first_ratio"] = Bound(max=p.first_ratio_max)
            bounds["fmvss126_second_ratio"] = Bound(max=p.second_ratio_max)
            if p.check_lateral:
                bounds["fmvss126_lateral_displacement_m"] = Bound(min=p.lateral_min)
    elif isinstance(scenario.driver.steering, drv.RampSteer):
        try:
            metrics["fmvss126_sis_angle_rad"] = slowly_increasing_steer_angle(
                series["time_s"], series["steer_wheel_angle_rad"], series["accel_lat_mps2"], scenario.fmvss126)
        except ValueError as exc:
            events.append((float(series["time_s"][-1]), f"FMVSS 126 SIS not scored: {exc}"))
        params = physics.params
        try:
            metrics["understeer_gradient_rad_per_mps2"] = understeer_gradient(
                series, scenario.handling, wheelbase_m=params.chassis.wheelbase, steering_ratio=params.steering.ratio)
        except ValueError as exc:
            events.append((float(series["time_s"][-1]), f"understeer gradient not scored: {exc}"))
    elif isinstance(scenario.driver.steering, drv.StepSteer):
        try:
            metrics["yaw_rate_gain_per_s"], metrics["yaw_rate_response_time_s"] = step_response(
                series, scenario.handling)
        except ValueError as exc:
            events.append((float(series["time_s"][-1]), f"step response not scored: {exc}"))
    checks = verdicts(metrics, bounds)
    end = float(series["time_s"][-1])
    events.extend((end, f"{'PASS' if v['passed'] else 'FAIL'} {name}") for name, v in checks.items())
    return Result(
        scenario=scenario, series=series, metrics=metrics, verdicts=checks, events=events,
        **drawing(scenario, physics),
        energy={**energy_balance(series["energy_account_j"][-1], series["energy_account_j"][0]),
                "initial_wheel_spin_j": physics.initial_wheel_spin_energy_j},
    )


def checked(scenario: Scenario) -> bool:
    """Whether :func:`_finish` checks the run against a bound (then it has events, its verdicts,
    whatever happens): the scenario's bounds, or FMVSS 126's for a sine with dwell that requires it."""
    return bool(scenario.bounds) or (isinstance(scenario.driver.steering, drv.SineDwellSteer)
                                     and scenario.require_fmvss126)


def drawing(scenario: Scenario, physics: VehiclePhysics) -> dict[str, Any]:
    """What a recording draws of the run that its series do not hold: the car's geometry, the
    road's friction patches and the path follower's target path (Result's fields of those names)."""
    return {
        "geometry": drawing_geometry(physics.model),
        "road_patches": [(p[0], p[1], p[2], p[3], p[4]) for p in scenario.road.patches()],
        "target_path": (list(zip(scenario.driver.steering.x, scenario.driver.steering.y))
                        if isinstance(scenario.driver.steering, drv.PathSteer) else []),
    }
