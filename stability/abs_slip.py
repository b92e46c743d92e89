"""Continuous slip-control ABS: each wheel tracks a target slip near its friction peak.

Target: kappa* = -target_fraction * kappa_peak(mu_i) (rear: times rear_target_fraction), with
kappa_peak from the friction -> peak-slip table (stability.peak_slip) and mu_i the wheel's
friction estimate.

Control law (brake torque, converted to pressure through the corner's brake gain G_i):

    T = ff * mu_i F_z,i R  +  (J v / R) (w_c e + w_i integral(e) dt + k_d de/dt),
    e = kappa - kappa*,   de/dt = kappa' = (a_w - (1 + kappa) a_x) / v

Near the peak the wheel's slip obeys kappa' ~ (R / (J v)) (R F_x - T), an integrator, so the
J v / R scaling gives a speed-independent proportional bandwidth w_c (rad/s) and w_i =
integral_ratio * w_c^2 (0.25: critically damped). The slip-rate term k_d (derivative_gain)
brakes a wheel's run-away past the peak before the slip error grows, which the actuator's lag
otherwise lets through. The integral is clamped (conditional
integration) while the command sits at 0 or at the request, or a later stage (GMA, select-low)
holds it lower. Control starts when the slip exceeds
activation_fraction * |kappa*| (bumpless: the integral starts at the measured pressure) and ends
as in the rule-based design (request at or below the command for exit_time, braking released,
speed below min_speed). The command is min(request, control pressure). While the slip is deeper
than deep_slip_fraction * |kappa*| (a wheel running into lock, e.g. at a friction drop, where the
J v / R scaled gain is weak at low speed) the command decays at least with time constant
``dump_time``, the integral following it; once the slip is back under the target the integral
restarts from no lower than zero, so the command returns at once to the feed-forward level
instead of winding back up from the dump (the stepped re-apply of valve ABS, done in one step).
The command never falls below ``min_pressure`` while the wheel is controlled: the pads stay in
contact, and an electro-hydraulic corner stays under its pressure controller (below its release
level it would switch to the return-to-rest law, whose dump from 100 bar takes ~130 ms instead
of ~40 ms: the difference between a 0.14 s and a 0.04 s lock at a dry -> ice jump).

"""

from __future__ import annotations

import numpy as np

from stability.ecu_params import AbsSlipParams, AntilockParams
from stability.measurements import CORNER_FRONT, EcuVehicleData
from stability.peak_slip import PeakSlipTable


class SlipAbs:
    """Slip-control ABS over four wheels."""

    def __init__(self, params: AbsSlipParams, antilock: AntilockParams, vehicle: EcuVehicleData,
                 *, dt: float, braking_threshold: float) -> None:
        self.params = params
        self.antilock = antilock
        self._dt = dt
        self._threshold = braking_threshold
        self._gain = np.asarray(vehicle.brake_torque_per_pa, dtype=float)
        self._radius = vehicle.rolling_radius
        self._inertia_over_radius = vehicle.wheel_spin_inertia / vehicle.rolling_radius
        self._axle_fraction = np.where(CORNER_FRONT, 1.0, params.rear_target_fraction)
        self.peak_slip = PeakSlipTable(antilock.peak_friction_points, antilock.peak_slip_points)
        self._integral_gain = params.integral_ratio * params.bandwidth**2
        self._dump_factor = params.dump_time / (params.dump_time + dt)  # per sample
        self.active = np.zeros(4, dtype=bool)
        self.target_slip = np.zeros(4)
        self.integral = np.zeros(4)  # (1/s) * s: integral of the slip error, scaled
        self.command_pa = np.zeros(4)
        self._satisfied_s = np.zeros(4)
        self._dumped = np.zeros(4, dtype=bool)  # a deep-slip dump happened, slip not yet back

    def update(self, request_pa: np.ndarray, *, measured_pa: np.ndarray, slip: np.ndarray,
               friction: np.ndarray, load_n: np.ndarray, speed_mps: float,
               hold: np.ndarray, limited: np.ndarray, wheel_accel_mps2: np.ndarray,
               accel_mps2: float) -> np.ndarray:
        """Commands (4,) in Pa; a view. ``hold`` (4,) bool freezes a wheel's integral (its
        pressure is overridden, e.g. by a speed probe); ``limited`` (4,) bool marks wheels whose
        last command a later stage lowered (GMA, select-low): their integral does not grow.
        wheel_accel_mps2 (4,): circumferential wheel accelerations; accel_mps2: the car's
        measured longitudinal acceleration."""
        p = self.params
        dt = self._dt
        floor = p.min_pressure
        enabled = speed_mps >= self.antilock.min_speed
        speed = max(speed_mps, self.antilock.min_speed)
        torque_per_slip = self._inertia_over_radius * speed
        for i in range(4):
            mu = float(friction[i])
            target = -p.target_fraction * self._axle_fraction[i] * self.peak_slip(mu)
            self.target_slip[i] = target
            request = float(request_pa[i])
            if not enabled or request < self._threshold:
                if self.active[i]:
                    self._deactivate(i)
                self.command_pa[i] = request
                continue
            error = float(slip[i]) - target
            # slip rate: d/dt (v_w / v - 1) = (a_w - (1 + kappa) a) / v
            slip_rate = (float(wheel_accel_mps2[i]) - (1.0 + float(slip[i])) * accel_mps2) / speed
            proportional = p.bandwidth * error + p.derivative_gain * slip_rate  # 1/s
            gain = float(self._gain[i])
            feedforward = p.feedforward_fraction * mu * float(load_n[i]) * self._radius
            if not self.active[i]:
                if float(slip[i]) > p.activation_fraction * target:
                    self.command_pa[i] = request
                    continue
                self.active[i] = True
                start = min(float(measured_pa[i]), request)
                self.command_pa[i] = start
                self.integral[i] = self._integral_for(start * gain, feedforward, proportional,
                                                      torque_per_slip)
            integral = float(self.integral[i])
            torque = feedforward + torque_per_slip * (proportional + self._integral_gain * integral)
            pressure = torque / gain
            if float(slip[i]) < p.deep_slip_fraction * target:
                dumped = float(self.command_pa[i]) * self._dump_factor
                if pressure > dumped:
                    pressure = max(dumped, floor)
                    integral = self._integral_for(pressure * gain, feedforward, proportional,
                                                  torque_per_slip) - error * dt
                    self._dumped[i] = True
            elif self._dumped[i] and error > 0.0:
                self._dumped[i] = False
                if integral < 0.0:
                    integral = 0.0
                    pressure = (feedforward + torque_per_slip * proportional) / gain
            if pressure >= request:
                pressure = request
                self._satisfied_s[i] += dt
                if error < 0.0:
                    integral += error * dt
            elif pressure <= floor:
                pressure = floor
                self._satisfied_s[i] = 0.0
                if error > 0.0:
                    integral += error * dt
            else:
                self._satisfied_s[i] = 0.0
                if error < 0.0 or not limited[i]:
                    integral += error * dt
            if not hold[i]:
                self.integral[i] = integral
            self.command_pa[i] = pressure
            if self._satisfied_s[i] >= self.antilock.exit_time:
                self._deactivate(i)
        return self.command_pa

    def _integral_for(self, torque: float, feedforward: float, proportional: float,
                      torque_per_slip: float) -> float:
        """The integral state at which the control law gives ``torque`` (N m) now."""
        return ((torque - feedforward) / torque_per_slip - proportional) / self._integral_gain

    def _deactivate(self, corner: int) -> None:
        self.active[corner] = False
        self._dumped[corner] = False
        self.integral[corner] = 0.0
        self._satisfied_s[corner] = 0.0

    def reset(self) -> None:
        """Back to the state after construction."""
        for array in (self.active, self.target_slip, self.integral, self.command_pa,
                      self._satisfied_s, self._dumped):
            array[:] = 0
