"""Reference-speed probes: while ABS holds wheels at slip, under-brake one rear wheel briefly.

When every wheel slips, only the accelerometer tells the reference speed how fast the car goes,
and the reference drifts (estimation.SpeedEstimator). Once per ``period``, while any wheel is in
ABS above the ABS speed window, one rear wheel (RL, RR in turn; the other if that one is not
braked) is held at ``pressure_fraction`` of its command for ``duration``: it spins up to nearly
free rolling and the reference re-syncs to it. The rear axle's small share of the braking makes
the probe cheap. No probes while a corner is faulted (a rear wheel may then carry its side), and
never on a wheel ESC is braking (its pressure makes ESC's yaw moment).
"""

from __future__ import annotations

import numpy as np

from stability.ecu_params import SpeedProbeParams

RL, RR = 2, 3


class SpeedProbe:
    """Schedules probes (:meth:`schedule`, before ABS) and applies them (:meth:`apply`, after)."""

    def __init__(self, params: SpeedProbeParams, *, dt: float, min_speed: float,
                 braking_threshold: float) -> None:
        self.params = params
        self._dt = dt
        self._min_speed = min_speed
        self._threshold = braking_threshold
        self.probing = np.zeros(4, dtype=bool)
        self._probing_out = memoryview(self.probing)  # per-sample access as plain bools
        self._held_pa = 0.0
        self._clock = 0.0  # s since the probe cycle began

    def schedule(self, *, abs_active: np.ndarray, command_pa: np.ndarray, speed_mps: float,
                 fault: np.ndarray, esc_pa: np.ndarray) -> np.ndarray:
        """The wheel probed this sample (4,) bool, from the ABS state, the last commands, the
        corners' fault flags and ESC's last pressure (4,)."""
        p = self.params
        probing = self._probing_out
        was_probing = probing[RL] or probing[RR]
        probing[RL] = probing[RR] = False
        a0, a1, a2, a3 = abs_active.tolist()
        f0, f1, f2, f3 = fault.tolist()
        if not (a0 or a1 or a2 or a3) or speed_mps < self._min_speed or f0 or f1 or f2 or f3:
            self._clock = 0.0
            return self.probing
        cycle, phase = divmod(self._clock, p.period)
        self._clock += self._dt
        if phase >= p.duration:
            return self.probing
        corner = RL + int(cycle) % 2
        if command_pa[corner] < self._threshold or esc_pa[corner] > 0.0:
            corner = RL + RR - corner
            if command_pa[corner] < self._threshold or esc_pa[corner] > 0.0:
                return self.probing
        if not was_probing:
            self._held_pa = p.pressure_fraction * float(command_pa[corner])
        probing[corner] = True
        return self.probing

    def apply(self, command_pa: np.ndarray) -> np.ndarray:
        """Hold the probed wheel's command (in place); returns ``command_pa``."""
        probing = self._probing_out
        for corner in (RL, RR):
            if probing[corner]:
                command_pa[corner] = min(float(command_pa[corner]), self._held_pa)
        return command_pa

    def reset(self) -> None:
        """Back to the state after construction."""
        self.probing[:] = False
        self._held_pa = 0.0
        self._clock = 0.0
