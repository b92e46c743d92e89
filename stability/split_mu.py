"""Split-friction handling shared by both ABS designs.

Yaw-moment build-up delay (GMA) on the front axle: from the moment the first front wheel enters
ABS, the pressure of each front wheel may exceed the other's by at most

    D(t) = gma_initial_difference + gma_rate (t - t_onset)

so the high-friction wheel's brake force, and with it the yaw moment, grows slowly enough for the
driver to counter-steer. Rear axle select-low: while either rear wheel is in ABS both get the
lower command, keeping the rear's lateral grip and adding no rear yaw moment.

Both act only on the driver's braking: they apply to an axle only when both its wheels are asked
to brake (request above the braking threshold), and ESC's added pressure passes on top of the
front limit (ESC's single-wheel pressure is meant to make a yaw moment); select-low is suspended
while ESC adds pressure to a rear wheel.
"""

from __future__ import annotations

import numpy as np

from stability.ecu_params import AntilockParams


class SplitMuHandling:
    """GMA on the front axle, select-low on the rear (arrays (4,), FL FR RL RR)."""

    def __init__(self, params: AntilockParams, *, dt: float, braking_threshold: float) -> None:
        self.params = params
        self._dt = dt
        self._threshold = braking_threshold
        self.gma_active = np.zeros(1, dtype=bool)
        self.allowed_difference_pa = np.zeros(1)  # meaningful while gma_active
        self.gma_limiting = np.zeros(2, dtype=bool)  # FL, FR held by the yaw-moment delay
        self.select_low = np.zeros(1, dtype=bool)

    def update(self, command_pa: np.ndarray, *, request_pa: np.ndarray, active: np.ndarray,
               esc_pa: np.ndarray) -> np.ndarray:
        """Limit ``command_pa`` (4,) in place given the requests (4,), the ABS ``active`` (4,)
        flags and ESC's pressure (4,); returns it."""
        p = self.params
        threshold = self._threshold
        front_braked = request_pa[0] >= threshold and request_pa[1] >= threshold
        rear_braked = (request_pa[2] >= threshold and request_pa[3] >= threshold
                       and esc_pa[2] <= 0.0 and esc_pa[3] <= 0.0)
        if front_braked and (active[0] or active[1]):
            if self.gma_active[0]:
                self.allowed_difference_pa[0] += p.gma_rate * self._dt
            else:
                self.gma_active[0] = True
                self.allowed_difference_pa[0] = p.gma_initial_difference
            allowed = float(self.allowed_difference_pa[0])
            left, right = float(command_pa[0]), float(command_pa[1])
            left_cap = right + allowed + max(float(esc_pa[0]), 0.0)
            right_cap = left + allowed + max(float(esc_pa[1]), 0.0)
            self.gma_limiting[0] = left > left_cap
            self.gma_limiting[1] = right > right_cap
            if self.gma_limiting[0]:
                command_pa[0] = left_cap
            if self.gma_limiting[1]:
                command_pa[1] = right_cap
        else:
            self.gma_active[0] = False
            self.allowed_difference_pa[0] = 0.0
            self.gma_limiting[:] = False
        self.select_low[0] = bool(p.rear_select_low and rear_braked and (active[2] or active[3]))
        if self.select_low[0]:
            low = min(float(command_pa[2]), float(command_pa[3]))
            command_pa[2] = low
            command_pa[3] = low
        return command_pa

    def reset(self) -> None:
        """Back to the state after construction."""
        self.gma_active[:] = False
        self.allowed_difference_pa[:] = 0.0
        self.gma_limiting[:] = False
        self.select_low[:] = False
