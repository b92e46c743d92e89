"""The closed loop's steps between two Python events, in one compiled call.

Between the events that need Python (an ECU tick, a fault onset, a change of the drive, a
buffered-signal check; the speed hold's or ramp's driver ticks run inside), a step of any actuator
kind's bank is fixed arithmetic on arrays: the driver's open-loop steering and pedal from tables sampled once per run
(or the steering of the pure-pursuit path follower at each driver tick, vehicle.loop.pursuit),
the bank's step (vehicle.loop.bank_step: for an electro-hydraulic bank a controller sample every
``sample_every`` steps, else the held command), brake torque (vehicle.model.brakes),
the car's step (vehicle.model.physics._step) and a buffered row
(vehicle.loop.signal_buffer._gather). :func:`held_steps` runs such steps back to back
and returns at the first step that needs Python again; vehicle.loop.closed_loop keeps the per-step loop as its
reference path, and the two give the same numbers bit for bit (tests/vehicle/loop/test_held_steps.py).

With the compiled ECU and sensors (:class:`StretchEcu`), an ECU tick needs Python no more: the
stretch takes it (vehicle.loop.ecu_tick) and records the ECU's row, and returns only where the
sensors' noise numbers need a refill (every few hundred ticks), so a stretch runs from one
buffered-signal check to the next.

Measured (benchmarks/loop.py's maneuver, 2-core machine; the whole run against a bare mj_step
loop in the same process): eccentric + SMC 2.0x (9.1 us a 1 ms step against 4.6 us; 7.8 us of it in
the stretches, 49 of them in 10 s), ideal 1.7x, lag 1.9x, valve 2.0x, ball screw 1.9x, the path
follower's lane change 1.9x; 3.8x with the Python reference ECU and sensors. Two things gave the
stretches a fifth of their time back: their arrays borrowed for the call
(wheelbrake.foundation.borrowed; numba counted ~460 references a step with atomic increments) and
MuJoCo's profiler off while they step (vehicle.model.untimed). numba's dispatch of the arguments costs
~15-25 us a call, once per stretch, and a compiled ECU tick inside a stretch ~0.4 us.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from vehicle.loop.bank_step import after_ecu_tick, bank_step
from vehicle.loop.ecu_tick import ecu_tick
from vehicle.loop.pursuit import PathArrays, steer_angle
from vehicle.loop.signal_buffer import _gather
from vehicle.model.brakes import brake_torques
from vehicle.model.driveline import hold_kernel
from vehicle.model.physics import _CORNER_SIZE, _OK, _POS, _SPEED, _YAW, CarArrays, step_car
from wheelbrake.actuator.plant.dynamics import OK
from wheelbrake.foundation.borrowed import borrowed

#: Why :func:`held_steps` returned, besides "the next step needs Python": the bank's plant or the
#: car went unphysical (the caller raises their error), or the signal buffer is full.
HELD_OK, HELD_BANK_FAILED, HELD_PHYSICS_FAILED, HELD_BUFFER_FULL = range(4)

# entries of the loop vector (vehicle.loop.closed_loop._LoopState; tests/vehicle/loop/test_held_steps.py checks them)
_TIME, _ECU_TIME, _STEER, _PEDAL = 0, 1, 2, 3


class StretchArrays(NamedTuple):
    """What :func:`held_steps` takes of the loop for the whole run (as a plain tuple): ``events``
    (int64): driver, ECU, record and check periods in steps, 1 for the speed hold or ramp (0: throttle
    or coast); ``limits`` (float64): dt (s), the time the driver leaves the throttle (s), the time from
    which the run stops at rest (s), the rest speed (m/s); ``steer_table``, ``pedal_table``: the
    driver's steering-wheel angle (rad; empty where the path follower steers) and pedal demand (Pa) at
    each driver tick; the loop's values
    (vehicle.loop.closed_loop._LoopState), the setpoints (4,) Pa, the bank's pressures (4,) Pa and
    fault flags (4,) bool, the brake gain (4,) N m/Pa and torque (4,) N m, the signal buffer's copy
    table, and the driveline's speed-hold arrays (vehicle.model.driveline.Driveline.hold_arguments;
    ``limits`` then also holds the speed the hold keeps at t = 0 (m/s), the driver's period (s) and the
    rate the ramp raises that speed at (m/s^2, 0 for the hold))."""

    events: np.ndarray
    limits: np.ndarray
    steer_table: np.ndarray
    pedal_table: np.ndarray
    loop_values: np.ndarray
    setpoint: np.ndarray
    pressure: np.ndarray
    fault: np.ndarray
    brake_gain: np.ndarray
    brake_torque: np.ndarray
    record_table: np.ndarray
    driveline: tuple


class StretchPath(NamedTuple):
    """What a stretch takes to steer by the pure-pursuit path follower (as a plain tuple): the path
    (vehicle.loop.pursuit.PathArrays, a plain tuple), the car's wheelbase (m) and steering ratio (1).
    The follower reads the CG's pose and speed from the car's state vector."""

    path: tuple
    wheelbase: float
    steering_ratio: float


class StretchEcu(NamedTuple):
    """What a stretch takes to run the ECU ticks itself (as a plain tuple): the compiled sensors'
    SensorArrays and ECU's EcuArrays (plain tuples; vehicle.loop.ecu_tick), the ECU signal buffer's
    copy table and the most noise numbers one sensor sample takes. The tick reads the car's state,
    the bank's pressures and fault flags from the stretch's own arrays."""

    sensors: tuple
    ecu: tuple
    record_table: np.ndarray
    draws_per_sample: int


@njit(cache=True, nogil=True)  # a recording written alongside (vehicle.recording.alongside) runs meanwhile
def held_steps(k, n_steps, bank_steps, sample_every, sample_allowed, driving, plant_time, next_onset, drive, j,
               j_ecu, stretch, bank, car, path, ecu):
    """Run loop steps k, k + 1, ... (step k ends at (k + 1) dt) until the next one needs Python.

    ``bank_steps``, ``sample_every``: the bank's step count and controller period in steps (1 without a controller);
    ``sample_allowed``: the stretch may take a controller sample (else it stops before the next;
    a stretch that starts on a held step skips the sample's larger dispatch); ``driving``: ``drive``
    (4,) N m is the driveline's torque (else none); ``plant_time``: the plant's time (s);
    ``next_onset``: the next fault onset (s); ``j``: the next buffer row. A driver tick that switches
    the drive returns to Python; the speed hold's (or ramp's) ticks run here
    (vehicle.model.driveline.hold_kernel) but the first step's, which Python took.
    ``stretch``: :class:`StretchArrays`, ``bank``: the bank's kernel arguments as the NamedTuple of its
    kind (vehicle.loop.bank_step), ``car``: the car's CarArrays (vehicle.model.physics) as a plain
    tuple. The arrays are those the reference loop hands its callees. ``path``: :class:`StretchPath` as a
    plain tuple, the path follower then steering at each driver tick but the first step's (Python's);
    or None, the steering then read from ``steer_table``. ``ecu``: :class:`StretchEcu` as a
    plain tuple, the stretch then taking the ECU ticks (the first one at step k too) and ``j_ecu`` the
    next row of the ECU's buffer; or None, the stretch then returning before each ECU tick.

    Returns (steps done, next buffer row, next ECU buffer row, the plant's time (s), HELD_*, the
    failing kernel's status, its corner (bank), at rest, the sensors' noise needs a refill); the
    steps done include a failing one.
    """
    # borrowed for the call: the arrays' references go uncounted (~460 atomic counts a step saved)
    stretch, bank, car = borrowed(stretch), borrowed(bank), borrowed(car)
    s = StretchArrays(*stretch)
    events, limits, loop_values, setpoint = s.events, s.limits, s.loop_values, s.setpoint
    driver_every, ecu_every, record_every, check_every, hold = events[0], events[1], events[2], events[3], events[4]
    dt, drive_until, rest_from, rest_speed = limits[0], limits[1], limits[2], limits[3]
    target_speed, driver_dt, target_rate = limits[4], limits[5], limits[6]
    hold_settings, hold_integral, hold_torque = s.driveline
    vehicle_state = CarArrays(*car).state
    vehicle_block = 4 * _CORNER_SIZE
    speed_index = vehicle_block + _SPEED
    pressure, fault = s.pressure, s.fault
    first = k
    steer = loop_values[_STEER]
    refill = False
    # built once a stretch: a tuple built in the loop takes a reference to each of its arrays each step
    if path is not None:
        follower = StretchPath(*borrowed(path))
        follower_path = PathArrays(*follower.path)
    if ecu is not None:
        e = StretchEcu(*borrowed(ecu))
        tick_arrays = (e.sensors, e.ecu, vehicle_state, pressure, fault, setpoint, e.draws_per_sample)
    while True:
        if k % driver_every == 0:
            tick = k // driver_every
            if path is None:
                steer = loop_values[_STEER] = s.steer_table[tick]
            elif k != first:  # the first step's tick was Python's
                steer = loop_values[_STEER] = steer_angle(
                    follower_path, vehicle_state[vehicle_block + _POS],
                    vehicle_state[vehicle_block + _POS + 1], vehicle_state[vehicle_block + _YAW],
                    vehicle_state[speed_index], follower.wheelbase, follower.steering_ratio)
            loop_values[_PEDAL] = s.pedal_table[tick]
            if hold == 1 and k != first and k * dt < drive_until:  # the first step's tick was Python's
                hold_kernel(target_speed + target_rate * (k * dt), vehicle_state[speed_index], driver_dt,
                            hold_settings, hold_integral, hold_torque)
        if ecu is not None and k % ecu_every == 0:
            t = k * dt
            refill = ecu_tick(t, steer, loop_values[_PEDAL], tick_arrays)
            after_ecu_tick(bank, loop_values[_PEDAL], setpoint)
            loop_values[_ECU_TIME] = t
            if not _gather(e.record_table, j_ecu):
                return k - first, j, j_ecu, plant_time, HELD_BUFFER_FULL, 0, 0, False, refill
            j_ecu += 1
        status, corner = bank_step(bank, setpoint, sample_allowed and bank_steps % sample_every == 0, dt)
        bank_steps += 1
        plant_time += dt
        if status != OK:
            return k + 1 - first, j, j_ecu, plant_time, HELD_BANK_FAILED, status, corner, False, refill
        brake_torques(pressure, s.brake_gain, s.brake_torque)
        status = step_car(car, s.brake_torque, drive, steer)
        if status != _OK:
            return k + 1 - first, j, j_ecu, plant_time, HELD_PHYSICS_FAILED, status, 0, False, refill
        step = k + 1
        loop_values[_TIME] = step * dt
        at_rest = k * dt >= rest_from and vehicle_state[speed_index] < rest_speed
        if step % record_every == 0 or at_rest:
            if not _gather(s.record_table, j):
                return step - first, j, j_ecu, plant_time, HELD_BUFFER_FULL, 0, 0, at_rest, refill
            j += 1
        k = step
        if (at_rest or step % check_every == 0 or k >= n_steps or refill or (ecu is None and k % ecu_every == 0)
                or bank_steps * dt >= next_onset or (not sample_allowed and bank_steps % sample_every == 0)
                or (k % driver_every == 0 and (k * dt < drive_until) != driving)):
            return k - first, j, j_ecu, plant_time, HELD_OK, 0, 0, at_rest, refill
