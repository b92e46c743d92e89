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
        # per-sample access as plain floats and bools
        self._gma_active_out = memoryview(self.gma_active)
        self._allowed_out = memoryview(self.allowed_difference_pa)
        self._gma_limiting_out = memoryview(self.gma_limiting)
        self._select_low_out = memoryview(self.select_low)

    def update(self, command_pa: np.ndarray, *, request_pa: np.ndarray, active: np.ndarray,
               esc_pa: np.ndarray) -> np.ndarray:
        """Limit ``command_pa`` (4,) in place given the requests (4,), the ABS ``active`` (4,)
        flags and ESC's pressure (4,); returns it."""
        gma_active, allowed_difference = self._gma_active_out, self._allowed_out
        gma_limiting = self._gma_limiting_out
        a0, a1, a2, a3 = active.tolist()
        if not (a0 or a1 or a2 or a3):  # no wheel in ABS: neither GMA nor select-low
            gma_active[0] = False
            allowed_difference[0] = 0.0
            gma_limiting[0] = gma_limiting[1] = False
            self._select_low_out[0] = False
            return command_pa
        p = self.params
        threshold = self._threshold
        r0, r1, r2, r3 = request_pa.tolist()
        e0, e1, e2, e3 = esc_pa.tolist()
        front_braked = r0 >= threshold and r1 >= threshold
        rear_braked = r2 >= threshold and r3 >= threshold and e2 <= 0.0 and e3 <= 0.0
        if front_braked and (a0 or a1):
            if gma_active[0]:
                allowed_difference[0] += p.gma_rate * self._dt
            else:
                gma_active[0] = True
                allowed_difference[0] = p.gma_initial_difference
            allowed = allowed_difference[0]
            left, right = command_pa.tolist()[:2]
            left_cap = right + allowed + (0.0 if 0.0 > e0 else e0)
            right_cap = left + allowed + (0.0 if 0.0 > e1 else e1)
            gma_limiting[0] = left > left_cap
            gma_limiting[1] = right > right_cap
            if left > left_cap:
                command_pa[0] = left_cap
            if right > right_cap:
                command_pa[1] = right_cap
        else:
            gma_active[0] = False
            allowed_difference[0] = 0.0
            gma_limiting[0] = gma_limiting[1] = False
        select_low = bool(p.rear_select_low and rear_braked and (a2 or a3))
        self._select_low_out[0] = select_low
        if select_low:
            rear_left, rear_right = command_pa.tolist()[2:]
            low = rear_right if rear_right < rear_left else rear_left
            command_pa[2] = low
            command_pa[3] = low
        return command_pa

    def reset(self) -> None:
        """Back to the state after construction."""
        self.gma_active[:] = False
        self.allowed_difference_pa[:] = 0.0
        self.gma_limiting[:] = False
        self.select_low[:] = False
