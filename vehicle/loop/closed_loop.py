"""The closed loop: driver, sensors, ECU, actuator bank and the car, stepped at the physics rate.

One step of ``dt`` (DESIGN.md "One physics step"):

    driver (every driver_every steps) -> steering-wheel angle, pedal demand, drive torque (hold / ramp / throttle)
    ECU tick (every ecu_every steps): sensors -> Measurements -> ECU -> four pressure setpoints
        (each sensor channel samples and holds at its own rate; as every sensor period divides
        the ECU period or is a multiple of it, reading them at ECU ticks is exact); with the
        compiled ECU and sensors (stability.compiled, vehicle.loop.compiled_sensors) one kernel
        call (vehicle.loop.ecu_tick), with their Python reference Sensors.sample and
        Supervisor.step: the same numbers bit for bit (tests/vehicle/loop/test_compiled_ecu_loop.py)
    actuator bank (its controller at its own period, its plant every step) -> pressures
    brake torque (vehicle.model.brakes) -> VehiclePhysics.step

:func:`run_loop` takes the parts ready built (:class:`LoopParts`; vehicle.evaluation.simulation
builds them from a scenario) and returns the buffered series. Every signal is
buffered in arrays preallocated for the whole run (every ``record_every`` steps; the ECU's own
signals, ``ecu_*``, at its ticks, on the time base ``ecu_time_s``), one compiled row copy a sample
(vehicle.loop.signal_buffer), each signal in its own array, which the series are; nothing is
allocated or logged per step, and the loop binds its callees once, so that a step costs little
beyond their calls.

Two paths step the car between the Python events (an ECU tick, a driver tick):
- the reference path, one Python step at a time;
- the compiled path: with any actuator kind's bank, the steps up to the next event that needs
  Python (an ECU tick, a fault onset, a stuck corner, a change of the drive, a check) run in one
  compiled call, the driver's ticks too: an open-loop steering profile and the pedal sampled into
  tables once per run, or the pure-pursuit path follower's kernel (vehicle.loop.pursuit) on the
  car's state, and the speed hold's (or ramp's) step (vehicle.loop.held_steps), the same numbers
  bit for bit as the reference path
  (``compiled=False``; tests/vehicle/loop/test_held_steps.py). With the compiled ECU and sensors
  the stretch takes the ECU ticks too, and only a refill of the sensors' noise numbers ends one
  besides those events.
A run ends after ``n_steps`` or, with ``rest_from`` finite, at the first sample at rest from that
time on. Unphysical values (non-finite, pressures outside [0, max_pressure]) raise SimulationError
naming the time and the signal. Runs are deterministic: the only randomness is the sensors'
generator, seeded by the caller.
"""

from __future__ import annotations

import dataclasses
import functools
from typing import Any, Callable

import numpy as np

from stability.compiled.supervisor import CompiledSupervisor
from stability.measurements import DriverDemand
from stability.supervisor import Supervisor
from vehicle.loop.compiled_sensors import CompiledSensors
from vehicle.loop.ecu_tick import TickArrays, ecu_tick
from vehicle.loop.held_steps import (
    HELD_BANK_FAILED,
    HELD_PHYSICS_FAILED,
    StretchArrays,
    StretchEcu,
    StretchPath,
    held_steps,
)
from vehicle.loop.sensors import Sensors
from vehicle.loop.signal_buffer import SignalBuffer
from vehicle.model.brakes import brake_torques
from vehicle.model.driveline import Driveline
from vehicle.model.physics import STATE_SIZE, VehiclePhysics
from vehicle.model.untimed import untimed
from wheelbrake.actuator.baselines.ideal import IdealBank
from wheelbrake.actuator.baselines.lag import LagBank
from wheelbrake.actuator.baselines.valve_modulator import ValveModulatorBank
from wheelbrake.actuator.control.controlled_bank import ControlledBank
from wheelbrake.foundation.errors import SimulationError

_CHECK_EVERY = 250  # steps between the buffered-signal checks and progress updates
#: The banks whose steps a compiled stretch takes (vehicle.loop.bank_step): every actuator kind.
_COMPILED_BANKS = (ControlledBank, IdealBank, LagBank, ValveModulatorBank)

#: VehiclePhysics state recorded every sample (VehiclePhysics.state_views).
_PHYSICS_SIGNALS = ("speed_mps", "yaw_rad", "yaw_rate_rad_s", "sideslip_rad", "position_m", "velocity_body_mps",
                    "accel_body_mps2", "body_quat", "wheel_speed_rad_s", "wheel_angle_rad", "road_wheel_angle_rad",
                    "slip_ratio", "slip_angle_rad", "relaxed_slip_ratio", "relaxed_slip_angle_rad", "camber_rad",
                    "normal_load_n", "rolling_radius_m", "tire_force_n", "aligning_moment_nm", "mu",
                    "energy_account_j")
#: VehiclePhysics state the 3D scene draws, recorded at the scene's rows only (LoopParts.scene_every) as
#: ``scene_<name>``, on the time base ``scene_time_s``.
_SCENE_SIGNALS = ("contact_point_m", "wheel_pos_m", "wheel_quat")


@dataclasses.dataclass
class LoopParts:
    """What the loop steps, built and reset: the car, the actuator bank, the ECU and its sensors, the
    driveline, the driver's inputs, and the run's timing and limits.

    ``steer_at``: steering-wheel angle (rad) as a function of time (s); ``path_follower``: where the
    steering follows a path, what the compiled stretches take to run its kernel
    (vehicle.loop.held_steps.StretchPath, the kernel ``steer_at`` runs), else None (``steer_at``
    depends on time only, so it may be tabulated). ``pedal_at``: brake demand (Pa) of time (s).
    ``steer_values``, ``pedal_values``: the same functions of an array of times (s), for the
    compiled stretches' tables (``steer_values`` None with the path follower).
    Steps: ``dt`` (s) each, ``n_steps`` in all; the driver every ``driver_every``, the ECU every
    ``ecu_every``, a recorded row every ``record_every`` steps, the scene's poses every
    ``scene_every`` rows. ``drive_until``: the driver's speed
    hold or throttle acts before this time (s); ``hold_speed``: the speed (m/s) the hold keeps at t = 0,
    rising at ``hold_rate`` (m/s^2), or None for the throttle ``throttle`` (1). ``rest_from``: from this
    time (s) the run stops at the first sample below ``rest_speed`` (m/s). ``max_pressure`` (Pa): a
    pressure or setpoint above it is unphysical. ``brake_torque_per_pa`` (4,): N m per Pa of caliper
    pressure.
    """

    physics: VehiclePhysics
    bank: Any
    supervisor: Supervisor | CompiledSupervisor
    sensors: Sensors | CompiledSensors
    driveline: Driveline
    steer_at: Callable[[float], float]
    path_follower: StretchPath | None
    pedal_at: Callable[[float], float]
    steer_values: Callable[[np.ndarray], np.ndarray] | None
    pedal_values: Callable[[np.ndarray], np.ndarray]
    dt: float
    n_steps: int
    driver_every: int
    ecu_every: int
    record_every: int
    scene_every: int
    drive_until: float
    hold_speed: float | None
    hold_rate: float
    throttle: float
    rest_from: float
    rest_speed: float
    max_pressure: float
    brake_torque_per_pa: np.ndarray
    name: str = "run"


class _LoopState:
    """The loop's own values in one small vector (recorded in one copy); each name is a 0-d view."""

    NAMES = ("time_s", "ecu_time_s", "steer_wheel_angle_rad", "brake_demand_pa")

    def __init__(self) -> None:
        self.values = np.zeros(len(self.NAMES))

    def views(self) -> dict[str, np.ndarray]:
        """Name -> 0-d view of its slot in ``values``."""
        return {name: self.values[i:i + 1].reshape(()) for i, name in enumerate(self.NAMES)}


_TIME, _ECU_TIME, _STEER, _PEDAL = range(len(_LoopState.NAMES))


def buffer_rows(n_steps: int, every: int) -> int:
    """Rows of a signal buffer sampled every ``every`` of ``n_steps`` steps: one a sample, the first
    included, and one spare."""
    return n_steps // every + 2


def least_memory(n_steps: int, record_every: int) -> int:
    """A lower bound on the bytes :func:`run_loop` allocates for ``n_steps`` steps recorded every
    ``record_every``: each row holds at least as many float64 values as the car's state vector and
    the loop's own values (the series are the buffer's own arrays, not a copy)."""
    row = (STATE_SIZE + len(_LoopState.NAMES)) * np.dtype(np.float64).itemsize
    return buffer_rows(n_steps, record_every) * row


def _held_failure(failure: int, status: int, corner: int, bank: Any, physics: VehiclePhysics,
                  brake_torque: np.ndarray, drive: np.ndarray, j: int) -> None:
    """Raise the error behind a compiled stretch's failure code (vehicle.loop.held_steps.HELD_*)."""
    if failure == HELD_BANK_FAILED:
        bank.plant.fail(status, corner)
    if failure == HELD_PHYSICS_FAILED:
        physics.raise_status(status, brake_torque_nm=brake_torque, drive_torque_nm=drive)
    raise IndexError(f"row {j} is outside the signal buffer")


def _check(buffers: SignalBuffer, start: int, stop: int, max_pressure: float) -> None:
    """SimulationError at the first non-finite recorded value or pressure outside [0, max] in
    rows start..stop."""
    if stop <= start:
        return
    times = buffers.signal("time_s", start, stop)
    bad = buffers.first_nonfinite(start, stop)
    if bad is not None:
        raise SimulationError(float(times[bad[0] - start]), bad[1], "not finite")
    for name in ("pressure_pa", "pressure_setpoint_pa"):
        rows = buffers.signal(name, start, stop)
        over = (rows > max_pressure).any(axis=1) | (rows < 0.0).any(axis=1)
        if over.any():
            i = int(np.argmax(over))
            raise SimulationError(float(times[i]), name, f"{rows[i].tolist()} Pa outside [0, {max_pressure:g}] Pa")


def runs_stretches(parts: LoopParts, compiled: bool) -> bool:
    """Whether :func:`run_loop` takes the compiled stretches (module docstring) for ``parts``."""
    return compiled and isinstance(parts.bank, _COMPILED_BANKS)


def run_loop(parts: LoopParts, *, progress: bool = False, compiled: bool = True,
             follow: Callable[[Callable[[int, int], dict[str, np.ndarray]], int, int], None] | None = None
             ) -> dict[str, np.ndarray]:
    """Step ``parts`` to the end of the run (module docstring); return the buffered series: name ->
    array over the recorded samples (the ECU's ``ecu_*`` signals over its ticks, ``ecu_time_s``).
    ``progress`` shows a tqdm bar on stderr; ``compiled`` lets the compiled path run where the parts
    allow it (False: the reference path throughout; the numbers are the same bit for bit).
    ``follow(series_of, rows, ecu_rows)`` is called after each check and once at the end with the
    rows recorded and checked so far, which are final (a recording written alongside the run,
    vehicle.recording.alongside): ``series_of(rows, ecu_rows)`` gives the series over those rows
    (views of the buffers, which the loop goes on filling past those rows)."""
    p = parts
    physics, bank, supervisor, sensors, driveline = p.physics, p.bank, p.supervisor, p.sensors, p.driveline
    dt, n_steps = p.dt, p.n_steps
    driver_every, ecu_every, record_every = p.driver_every, p.ecu_every, p.record_every
    brake_gain = p.brake_torque_per_pa
    brake_torque = np.zeros(4)
    setpoint = np.zeros(4)
    demand = DriverDemand()
    state = _LoopState()

    buffers = SignalBuffer(buffer_rows(n_steps, record_every))
    loop_values = state.values
    loop_views = state.views()
    for name in ("time_s", "steer_wheel_angle_rad", "brake_demand_pa"):
        buffers.add_array(name, loop_views[name])
    physics_views = physics.state_views()
    for name in _PHYSICS_SIGNALS:
        buffers.add_array(name, physics_views[name])
    for name in _SCENE_SIGNALS:
        buffers.add_array(f"scene_{name}", physics_views[name], every=p.scene_every)
    buffers.add_array("pressure_setpoint_pa", setpoint)
    buffers.add_array("pressure_pa", bank.pressure_pa)
    buffers.add_array("brake_torque_nm", brake_torque)
    buffers.add_array("drive_torque_nm", driveline.torque_nm)
    buffers.add_array("actuator_fault", bank.fault)
    for name, values in bank.signals().items():
        if name not in ("setpoint_pa", "pressure_pa", "fault"):
            buffers.add_array(name if name == "current_a" else f"actuator_{name}", values)
    ecu_buffers = SignalBuffer(buffer_rows(n_steps, ecu_every))  # the ECU's signals change only at its ticks
    ecu_buffers.add_array("ecu_time_s", loop_views["ecu_time_s"])
    for name, values in supervisor.signals().items():
        ecu_buffers.add_array(f"ecu_{name}", values)
    buffers.allocate()
    ecu_buffers.allocate()
    series_of = functools.partial(_series, buffers, ecu_buffers, p.scene_every)

    j_ecu = 0
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=n_steps, desc=p.name, unit="step", leave=False)
    # names bound once: a step costs its calls and little else (no property calls)
    rest_speed, rest_from, max_pressure = p.rest_speed, p.rest_from, p.max_pressure
    steer_at, brake_at = p.steer_at, p.pedal_at
    drive_until = p.drive_until
    hold = p.hold_speed is not None
    target_speed, target_rate = p.hold_speed, p.hold_rate
    throttle, driver_dt = p.throttle, driver_every * dt
    speed = physics_views["speed_mps"]
    bank_step, physics_step, record = bank.step, physics.step, buffers.record
    # a valve modulator's supply follows the pedal (its master cylinder) and its pump
    supply_from_pedal = bank.supply_from_pedal if isinstance(bank, ValveModulatorBank) else None
    drive = driveline.coast()  # the torque the car receives is the one recorded
    steer = brake_demand = 0.0
    ecu_arguments = None  # what the compiled ECU tick takes (vehicle.loop.ecu_tick), with the compiled ECU and sensors
    if isinstance(supervisor, CompiledSupervisor) and isinstance(sensors, CompiledSensors):
        ecu_arguments = tuple(TickArrays(sensors.kernel_arguments(), supervisor.kernel_arguments(), physics.kernel_arrays().state,
                                         bank.pressure_pa, bank.fault, setpoint, sensors.draws_per_sample))
    held = None  # what the compiled stretches take (vehicle.loop.held_steps), where the run allows them
    bank_arguments = None  # the bank's kernel arguments, taken at its first compiled stretch (once dt is bound)
    path = None if p.path_follower is None else tuple(p.path_follower)  # plain tuples: fast dispatch
    if runs_stretches(p, compiled):
        ticks = np.arange(0, n_steps, driver_every) * dt  # s; the driver's inputs at its ticks, 8 bytes each
        steer_table = np.zeros(0) if path is not None else p.steer_values(ticks)  # a path: steered by the car's state
        pedal_table = p.pedal_values(ticks)
        stretch = tuple(StretchArrays(
            events=np.array([driver_every, ecu_every, record_every, _CHECK_EVERY, hold], dtype=np.int64),
            limits=np.array([dt, drive_until, rest_from, rest_speed, target_speed if hold else 0.0, driver_dt,
                             target_rate]),
            steer_table=steer_table,
            pedal_table=pedal_table, loop_values=loop_values, setpoint=setpoint, pressure=bank.pressure_pa,
            fault=bank.fault, brake_gain=brake_gain, brake_torque=brake_torque, record_table=buffers.copy_table(),
            driveline=driveline.hold_arguments()))
        held = (stretch, tuple(physics.kernel_arrays()))  # plain tuples: fast dispatch
        clock, schedule = bank.clock, bank.schedule
        plant = bank.plant if isinstance(bank, ControlledBank) else None  # the kinds that keep a plant time
    stretch_ecu = None  # with the compiled ECU, the stretches take its ticks (held_steps.StretchEcu)
    if held is not None and ecu_arguments is not None:
        stretch_ecu = tuple(StretchEcu(sensors.kernel_arguments(), supervisor.kernel_arguments(),
                                       ecu_buffers.copy_table(), sensors.draws_per_sample))
    record(0)
    j = 1
    checked = 0
    driving = False  # drive is the driveline's torque
    k = 0
    try:
        with untimed():  # MuJoCo's profiler off while the car steps
            while k < n_steps:
                t = k * dt
                if k % driver_every == 0:
                    if held is None:
                        steer = loop_values[_STEER] = steer_at(t)
                        brake_demand = loop_values[_PEDAL] = brake_at(t)
                    else:
                        steer = loop_values[_STEER] = steer_at(t) if path is not None else float(steer_table[k // driver_every])
                        brake_demand = loop_values[_PEDAL] = float(pedal_table[k // driver_every])
                    if t >= drive_until:
                        drive = driveline.coast()
                        driving = False
                    elif hold:
                        drive = driveline.hold_speed(target_speed + target_rate * t, float(speed), driver_dt)
                        driving = True
                    else:
                        drive = driveline.throttle(throttle)
                        driving = True
                held_now = held is not None and bank.kernel_ready(dt)
                if k % ecu_every == 0 and not (held_now and stretch_ecu is not None):  # else the stretch takes it
                    if ecu_arguments is None:
                        demand.steer_wheel_angle_rad = steer
                        demand.brake_pressure_pa = brake_demand
                        measurements = sensors.sample(physics, t, pressure_pa=bank.pressure_pa,
                                                      actuator_fault=bank.fault, steer_wheel_angle_rad=steer)
                        np.copyto(setpoint, supervisor.step(measurements, demand))
                    elif ecu_tick(t, steer, brake_demand, ecu_arguments):
                        sensors.refill()
                    if supply_from_pedal is not None:
                        supply_from_pedal(brake_demand, setpoint)
                    loop_values[_ECU_TIME] = t
                    ecu_buffers.record(j_ecu)
                    j_ecu += 1
                if held_now:
                    sample_every = bank.steps_per_sample
                    if bank_arguments is None:
                        bank_arguments = bank.kernel_arguments()  # its kind's NamedTuple (vehicle.loop.bank_step)
                    done, j, j_ecu, plant_time, failure, status, corner, at_rest, refill = held_steps(
                        k, n_steps, clock.steps, sample_every, clock.steps % sample_every == 0, driving,
                        0.0 if plant is None else plant.time_s, schedule.next_onset_s, drive, j, j_ecu, held[0],
                        bank_arguments, held[1], path, stretch_ecu)
                    bank.count_held_steps(done, plant_time)
                    if refill:
                        sensors.refill()
                    k += done
                    if failure:
                        _held_failure(failure, status, corner, bank, physics, brake_torque, drive, j)
                    steer = float(loop_values[_STEER])  # the driver's last tick's, in the stretch or before it
                    brake_demand = float(loop_values[_PEDAL])
                    step = k
                else:
                    step = k + 1
                    brake_torques(bank_step(setpoint, dt), brake_gain, brake_torque)
                    physics_step(brake_torque_nm=brake_torque, drive_torque_nm=drive, steer_wheel_angle_rad=steer)
                    loop_values[_TIME] = step * dt
                    at_rest = t >= rest_from and speed < rest_speed
                    if step % record_every == 0 or at_rest:
                        record(j)
                        j += 1
                    k = step
                if step % _CHECK_EVERY == 0 or at_rest:
                    _check(buffers, checked, j, max_pressure)
                    checked = j
                    if follow is not None:
                        follow(series_of, j, j_ecu)
                    if bar is not None:
                        bar.update(_CHECK_EVERY)
                if at_rest:
                    break
    finally:
        if bar is not None:
            bar.close()
    _check(buffers, checked, j, max_pressure)
    if follow is not None:
        follow(series_of, j, j_ecu)
    return series_of(j, j_ecu)


def _series(buffers: SignalBuffer, ecu_buffers: SignalBuffer, scene_every: int, rows: int, ecu_rows: int
            ) -> dict[str, np.ndarray]:
    """The series over the first ``rows`` samples and ``ecu_rows`` ECU ticks (the scene's over the
    samples ``scene_every`` divides, their times ``scene_time_s``), with the position's and
    acceleration's components as series of their own."""
    series = {**buffers.series(rows), **ecu_buffers.series(ecu_rows)}
    series["scene_time_s"] = series["time_s"][::scene_every]
    series["x_m"] = series["position_m"][:, 0]
    series["y_m"] = series["position_m"][:, 1]
    series["accel_long_mps2"] = series["accel_body_mps2"][:, 0]
    series["accel_lat_mps2"] = series["accel_body_mps2"][:, 1]
    return series
