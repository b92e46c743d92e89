"""Gain-scheduled PID (report Sec. 6.1.2, Table 6.4): the PID of wheelbrake.pid with Kp, Ki, Kd
interpolated linearly in the setpoint pressure (held at the end values outside the table)."""

from __future__ import annotations

import numpy as np
from numba import njit

from wheelbrake.controller_params import GainScheduleParams
from wheelbrake.pid import DiscretePID


@njit(cache=True)
def _interp_into(x, xp, fp, out):
    """``numpy.interp(x, xp, fp)`` (same arithmetic, ends held) written into ``out``; x, out (N,)."""
    last = len(xp) - 1
    for i in range(len(x)):
        v = x[i]
        if last == 0:
            out[i] = fp[0]
        elif v != v:
            out[i] = v
        elif v < xp[0]:
            out[i] = fp[0]
        elif v >= xp[last]:
            out[i] = fp[last]
        else:
            j = 0
            while xp[j + 1] <= v:
                j += 1
            if xp[j] == v:
                out[i] = fp[j]
            else:
                slope = (fp[j + 1] - fp[j]) / (xp[j + 1] - xp[j])
                out[i] = slope * (v - xp[j]) + fp[j]


class GainScheduledPID:
    """N gain-scheduled PID controllers; ``pid`` is the underlying :class:`DiscretePID`."""

    def __init__(self, params: GainScheduleParams, *, n_corners: int, sample_time_s: float,
                 current_limit: float | np.ndarray) -> None:
        self.params = params
        self._table = tuple(np.asarray(v, float) for v in
                            (params.schedule_pressure, params.kp, params.ki, params.kd))
        self.pid = DiscretePID(n_corners=n_corners, sample_time_s=sample_time_s, kp=params.kp[0],
                               ki=params.ki[0], kd=params.kd[0],
                               filter_coefficient=params.filter_coefficient,
                               current_limit=current_limit, anti_windup=params.anti_windup,
                               tracking_time_s=params.tracking_time)

    def gains_at(self, setpoint_pa: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(Kp, Ki, Kd), each shaped like ``setpoint_pa`` (Pa), by linear interpolation (new arrays)."""
        p, kp, ki, kd = self._table
        return np.interp(setpoint_pa, p, kp), np.interp(setpoint_pa, p, ki), np.interp(setpoint_pa, p, kd)

    def update(self, setpoint_pa: np.ndarray, measured_pa: np.ndarray, *,
               schedule_pa: np.ndarray | None = None) -> np.ndarray:
        """Schedule on ``schedule_pa`` (N,) Pa (default: the setpoint), then one PID sample on
        the error ``setpoint_pa - measured_pa`` -> current (N,) A."""
        on = setpoint_pa if schedule_pa is None else schedule_pa
        p, kp, ki, kd = self._table
        _interp_into(on, p, kp, self.pid.kp)
        _interp_into(on, p, ki, self.pid.ki)
        _interp_into(on, p, kd, self.pid.kd)
        return self.pid.update(setpoint_pa, measured_pa)

    @property
    def current_a(self) -> np.ndarray:
        return self.pid.current_a

    def preset(self, current_a: np.ndarray, where: np.ndarray) -> None:
        self.pid.preset(current_a, where)

    def reset(self) -> None:
        self.pid.reset()
