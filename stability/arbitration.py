"""Arbitration of driver, EBD, degraded mode, ESC and ABS into one setpoint per wheel.

    request  = clip(base + esc, 0, max_pressure)   base: pedal after EBD and degraded mode;
                                                   esc may be negative (a release)
    setpoint = clip(abs_command, 0, max_pressure)

and, per wheel, which function decided the setpoint (:data:`SOURCES`, index in ``source``):
the driver's pedal as distributed, EBD's rear limit, the degraded mode's change, ESC's added
pressure, the ABS limit, the split-mu handling (GMA, select-low) on top of ABS, or a
reference-speed probe.
"""

from __future__ import annotations

import numpy as np

SOURCES: tuple[str, ...] = ("driver", "ebd", "degraded", "esc", "abs", "split_mu", "probe")
DRIVER, EBD, DEGRADED, ESC, ABS, SPLIT_MU, PROBE = range(len(SOURCES))


class Arbitration:
    """Combines the functions' pressures (4,) in Pa and records who decided each wheel."""

    def __init__(self, *, max_pressure: float) -> None:
        self._max_pressure = max_pressure
        self.request_pa = np.zeros(4)
        self.setpoint_pa = np.zeros(4)
        self.source = np.zeros(4)

    def request(self, base_pa: np.ndarray, esc_pa: np.ndarray) -> np.ndarray:
        """The pressure each wheel is asked for before ABS (4,); a view."""
        np.add(base_pa, esc_pa, out=self.request_pa)
        np.maximum(self.request_pa, 0.0, out=self.request_pa)
        np.minimum(self.request_pa, self._max_pressure, out=self.request_pa)
        return self.request_pa

    def settle(self, command_pa: np.ndarray, *, abs_command_pa: np.ndarray,
               abs_active: np.ndarray, probing: np.ndarray, esc_pa: np.ndarray,
               degraded: np.ndarray,
               ebd_limiting: bool) -> np.ndarray:
        """Final setpoints (4,) from the ABS/split-mu command; records ``source``; a view."""
        np.maximum(command_pa, 0.0, out=self.setpoint_pa)
        np.minimum(self.setpoint_pa, self._max_pressure, out=self.setpoint_pa)
        any_degraded = bool(degraded[0] or degraded[1] or degraded[2] or degraded[3])
        for i in range(4):
            if probing[i]:
                source = PROBE
            elif command_pa[i] < abs_command_pa[i]:
                source = SPLIT_MU
            elif abs_active[i]:
                source = ABS
            elif esc_pa[i] != 0.0:
                source = ESC
            elif any_degraded:
                source = DEGRADED
            elif ebd_limiting and i >= 2:
                source = EBD
            else:
                source = DRIVER
            self.source[i] = source
        return self.setpoint_pa

    def reset(self) -> None:
        """Back to the state after construction."""
        self.request_pa[:] = 0.0
        self.setpoint_pa[:] = 0.0
        self.source[:] = DRIVER
