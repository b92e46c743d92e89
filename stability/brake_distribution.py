"""Base brake: pedal pressure -> four wheel pressures, with electronic brake-force distribution.

EBD keeps the rear brake force at a share (``ebd_margin``) of the ideal distribution, in which each
axle's brake force is proportional to its dynamic load, so the rear axle never locks first:

    F_f,dyn = F_f,0 + m a h / L,   F_r,dyn = F_r,0 - m a h / L
    p_r,ideal = p_f * (G_f / G_r) * F_r,dyn / F_f,dyn

with G_f, G_r the axle brake gains (N m/Pa) and a the deceleration expected from the pedal: the
larger of the measured deceleration and the ideal-distribution deceleration of the front brake
force, min(a_front, mu g), from (m h / (L g)) a^2 + (F_f,0 / g) a - F_front = 0.
"""

from __future__ import annotations

import math

import numpy as np

from stability.ecu_params import DistributionParams
from stability.measurements import EcuVehicleData


class BrakeDistribution:
    """Pedal pressure -> base wheel pressures (4,), FL FR RL RR."""

    def __init__(self, params: DistributionParams, vehicle: EcuVehicleData, *, ebd: bool,
                 gravity: float) -> None:
        self.params = params
        self.ebd = ebd
        self._gravity = gravity
        gain = np.asarray(vehicle.brake_torque_per_pa, dtype=float)
        load = np.asarray(vehicle.static_load, dtype=float)
        self._front_gain = float(gain[0] + gain[1])  # N m/Pa, front axle
        self._rear_gain = float(gain[2] + gain[3])
        self._front_load = float(load[0] + load[1])  # N, static
        self._rear_load = float(load[2] + load[3])
        self._transfer = vehicle.mass * vehicle.cg_height / vehicle.wheelbase  # N per m/s^2
        self._radius = vehicle.rolling_radius
        self.pressure_pa = np.zeros(4)
        #: rear pressure / front pressure applied (1) and the deceleration it was computed for.
        self.rear_ratio = np.zeros(1)
        self.expected_decel_mps2 = np.zeros(1)
        self.ebd_limiting = np.zeros(1, dtype=bool)
        # per-sample writes as plain floats and bools
        self._pressure_out = memoryview(self.pressure_pa)
        self._ratio_out = memoryview(self.rear_ratio)
        self._limiting_out = memoryview(self.ebd_limiting)

    def ideal_rear_ratio(self, decel_mps2: float) -> float:
        """Rear/front pressure ratio of the ideal distribution at deceleration ``decel_mps2``."""
        shift = self._transfer * decel_mps2
        front = self._front_load + shift
        rear = self._rear_load - shift
        if 0.0 > rear:
            rear = 0.0
        return (self._front_gain / self._rear_gain) * rear / front

    def ideal_decel(self, front_pressure_pa: float) -> float:
        """Deceleration (m/s^2) at which ``front_pressure_pa`` is the ideal front share."""
        force = self._front_gain * front_pressure_pa / self._radius
        quad = self._transfer / self._gravity
        lin = self._front_load / self._gravity
        return 2.0 * force / (lin + math.sqrt(lin * lin + 4.0 * quad * force))

    def update(self, pedal_pa: float, *, measured_decel_mps2: float, friction: float) -> np.ndarray:
        """Base wheel pressures (4,) in Pa for pedal pressure ``pedal_pa``; returns a view.

        measured_decel_mps2: vehicle deceleration (positive when braking); friction: estimated
        road friction (1), bounding the expected deceleration.
        """
        p = self.params
        front = p.front_pressure_ratio * pedal_pa
        rear = p.rear_pressure_ratio * pedal_pa
        limiting = False
        if self.ebd and front > 0.0:
            expected = self.ideal_decel(front)
            friction_decel = friction * self._gravity
            if friction_decel < expected:
                expected = friction_decel
            if measured_decel_mps2 > expected:
                expected = measured_decel_mps2
            self.expected_decel_mps2[0] = expected
            rear_limit = p.ebd_margin * self.ideal_rear_ratio(expected) * front
            if rear > rear_limit:
                rear = rear_limit
                limiting = True
        self._limiting_out[0] = limiting
        self._ratio_out[0] = rear / front if front > 0.0 else 0.0
        pressure = self._pressure_out
        pressure[0] = pressure[1] = front
        pressure[2] = pressure[3] = rear
        return self.pressure_pa

    def reset(self) -> None:
        """Back to the state after construction."""
        self.pressure_pa[:] = 0.0
        self.rear_ratio[:] = 0.0
        self.expected_decel_mps2[:] = 0.0
        self.ebd_limiting[:] = False
