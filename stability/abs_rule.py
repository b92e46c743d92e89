"""Rule-based ABS: the phase logic of valve modulators (build / hold / dump), per wheel.

Each sample, for a wheel whose request exceeds the braking threshold above the ABS speed window,
with slip s (negative braking), circumferential wheel acceleration a and the slip threshold
lambda_1 = slip_threshold_factor * kappa_peak(mu_i) (the peak slip for the wheel's estimated
friction, stability.peak_slip: valve ABS likewise adapts its thresholds to the road):

    1. s < -lambda_1 and a < +a  -> DUMP  (beyond the slip threshold and not yet recovering)
    2. a < -a                    -> HOLD  (running toward the peak: stop building)
    3. a > +a                    -> HOLD  (spinning back up: let it)
    4. otherwise                 -> BUILD (fast up to build_fast_fraction of the pressure at the
                                           last dump, then slowly: the stepped build)

ABS becomes active on a wheel at its first HOLD or DUMP and ends when the request stays at or
below the ABS pressure for ``exit_time``, the request falls below the braking threshold, or the
reference speed falls below ``min_speed``. The command is min(request, ABS pressure).
"""

from __future__ import annotations

import numpy as np

from stability.ecu_params import AbsRuleParams, AntilockParams
from stability.peak_slip import PeakSlipTable

#: Phase codes in :attr:`RuleAbs.phase`.
INACTIVE, BUILD, HOLD, DUMP = 0, 1, 2, 3


class RuleAbs:
    """Rule-based ABS over four wheels."""

    def __init__(self, params: AbsRuleParams, antilock: AntilockParams, *, dt: float,
                 braking_threshold: float) -> None:
        self.params = params
        self.antilock = antilock
        self._dt = dt
        self._threshold = braking_threshold
        self._peak_slip = PeakSlipTable(antilock.peak_friction_points, antilock.peak_slip_points)
        self.active = np.zeros(4, dtype=bool)
        self.slip_threshold = np.zeros(4)  # lambda_1 of each wheel, this sample
        self.phase = np.zeros(4)
        self.pressure_pa = np.zeros(4)  # the ABS pressure of each active wheel
        self.lock_pressure_pa = np.zeros(4)  # pressure when the last dump began
        self.command_pa = np.zeros(4)
        self._satisfied_s = np.zeros(4)  # how long the request has been at or below the ABS level

    def update(self, request_pa: np.ndarray, *, measured_pa: np.ndarray, slip: np.ndarray,
               wheel_accel_mps2: np.ndarray, friction: np.ndarray, speed_mps: float) -> np.ndarray:
        """Commands (4,) in Pa; a view. friction (4,): the wheels' friction estimates."""
        p = self.params
        dt = self._dt
        enabled = speed_mps >= self.antilock.min_speed
        for i in range(4):
            threshold = p.slip_threshold_factor * self._peak_slip(float(friction[i]))
            self.slip_threshold[i] = threshold
            request = float(request_pa[i])
            if not enabled or request < self._threshold:
                if self.active[i]:
                    self._deactivate(i)
                self.command_pa[i] = request
                continue
            s, a = float(slip[i]), float(wheel_accel_mps2[i])
            if s < -threshold and a < p.accel_threshold:
                phase = DUMP
            elif a < -p.decel_threshold or a > p.accel_threshold:
                phase = HOLD
            else:
                phase = BUILD
            if not self.active[i]:
                if phase == BUILD:
                    self.command_pa[i] = request
                    continue
                self.active[i] = True
                self.pressure_pa[i] = min(float(measured_pa[i]), request)
                self.lock_pressure_pa[i] = self.pressure_pa[i]
            pressure = float(self.pressure_pa[i])
            if phase == DUMP:
                if self.phase[i] != DUMP:
                    self.lock_pressure_pa[i] = pressure
                pressure = max(pressure - p.dump_rate * dt, 0.0)
            elif phase == BUILD:
                fast = pressure < p.build_fast_fraction * float(self.lock_pressure_pa[i])
                pressure += (p.build_fast_rate if fast else p.build_slow_rate) * dt
            if pressure >= request:
                pressure = request
                self._satisfied_s[i] += dt
            else:
                self._satisfied_s[i] = 0.0
            self.phase[i] = phase
            self.pressure_pa[i] = pressure
            self.command_pa[i] = pressure
            if self._satisfied_s[i] >= self.antilock.exit_time:
                self._deactivate(i)
        return self.command_pa

    def _deactivate(self, corner: int) -> None:
        self.active[corner] = False
        self.phase[corner] = INACTIVE
        self.pressure_pa[corner] = 0.0
        self._satisfied_s[corner] = 0.0

    def reset(self) -> None:
        """Back to the state after construction."""
        for array in (self.active, self.slip_threshold, self.phase, self.pressure_pa,
                      self.lock_pressure_pa, self.command_pa, self._satisfied_s):
            array[:] = 0
