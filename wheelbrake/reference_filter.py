"""Pressure references with their first two derivatives (P_d, dP_d/dt, d2P_d/dt2).

The sliding-mode controller needs P_d and two derivatives; the report supplies them only for
its step tests (the smooth step of App. A.3, :func:`smoothstep`). For arbitrary setpoint
streams (an ECU) this module's choice (the report leaves it open) is :class:`ReferenceFilter`:

1. clip the setpoint to [0, p_max] and rate-limit it: |du/dt| <= v_max (per sample);
2. pass it through a critically damped second-order filter
   r_ddot = w^2 (u - r) - 2 w r_dot, sampled exactly for u held over each sample T_s
   (transition matrix e^{A T} = e^{-wT} [[1 + wT, T], [-w^2 T, 1 - wT]]).

Its impulse response w^2 t e^{-wt} is positive with unit area, so a step never overshoots,
0 <= r <= p_max always, |r_dot| <= v_max and |r_ddot| <= 2 w v_max / e. r, r_dot, r_ddot are the
filter's exact state and derivative at the sample instant; 98 % of a step takes 5.8/w.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np

from wheelbrake.parameters import load, quantity
from wheelbrake.paths import CONTROLLERS_DIR, model_file

DEFAULT_FILE = CONTROLLERS_DIR / "reference_filter.toml"


@dataclasses.dataclass(frozen=True)
class SmoothStepParams:
    """App. A.3: s(t) = 0.5 + 0.5 tanh(rate t - shift), 0 below ``low``, 1 above ``high``."""

    rate: float = quantity("1/s", gt=0.0)
    shift: float = quantity("1", gt=0.0)
    low: float = quantity("1", gt=0.0, lt=0.5)
    high: float = quantity("1", gt=0.5, lt=1.0)


@dataclasses.dataclass(frozen=True)
class FilterParams:
    """The setpoint filter."""

    natural_frequency: float = quantity("rad/s", gt=0.0, doc="w, critically damped")
    max_rate: float = quantity("Pa/s", gt=0.0, doc="input rate limit v_max")
    max_pressure: float = quantity("Pa", gt=0.0, doc="setpoint upper bound p_max")


def load_smoothstep_params(path: str | Path = DEFAULT_FILE) -> SmoothStepParams:
    """The ``[smoothstep]`` table of a reference file (bare names resolve in models/controllers)."""
    return load(SmoothStepParams, model_file(path, CONTROLLERS_DIR), section="smoothstep")


def load_filter_params(path: str | Path = DEFAULT_FILE) -> FilterParams:
    """The ``[filter]`` table of a reference file (bare names resolve in models/controllers)."""
    return load(FilterParams, model_file(path, CONTROLLERS_DIR), section="filter")


def smoothstep(t: np.ndarray, params: SmoothStepParams) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """App. A.3 smooth unit step at times ``t`` (s, any shape): (s, ds/dt [1/s], d2s/dt2 [1/s^2]).
    In the clipped parts the value is 0 or 1 and both derivatives are 0."""
    t = np.asarray(t, dtype=float)
    th = np.tanh(params.rate * t - params.shift)
    value = 0.5 + 0.5 * th
    sech2 = 1.0 - th * th
    rate = 0.5 * params.rate * sech2
    accel = -params.rate**2 * sech2 * th
    low, high = value <= params.low, value >= params.high
    clipped = low | high
    value = np.where(low, 0.0, np.where(high, 1.0, value))
    return value, np.where(clipped, 0.0, rate), np.where(clipped, 0.0, accel)


class ReferenceFilter:
    """The setpoint filter for N corners, advanced once per controller sample.

    ``pressure_pa``, ``rate_pa_s``, ``acceleration_pa_s2``: (N,) arrays, updated in place.
    """

    def __init__(self, params: FilterParams, n_corners: int, sample_time_s: float) -> None:
        if not sample_time_s > 0.0:
            raise ValueError(f"sample_time_s must be > 0, got {sample_time_s!r}")
        self.params = params
        self.sample_time_s = sample_time_s
        w, ts = params.natural_frequency, sample_time_s
        decay = math.exp(-w * ts)
        self._phi = ((1.0 + w * ts) * decay, ts * decay, -w * w * ts * decay, (1.0 - w * ts) * decay)
        self._gamma = (1.0 - (1.0 + w * ts) * decay, w * w * ts * decay)
        self._max_step = params.max_rate * ts
        self.pressure_pa = np.zeros(n_corners)
        self.rate_pa_s = np.zeros(n_corners)
        self.acceleration_pa_s2 = np.zeros(n_corners)
        self.limited_pa = np.zeros(n_corners)
        self._work = np.zeros(n_corners)
        self._old_r = np.zeros(n_corners)

    def reset(self) -> None:
        for a in (self.pressure_pa, self.rate_pa_s, self.acceleration_pa_s2, self.limited_pa):
            a[:] = 0.0

    def update(self, setpoint_pa: np.ndarray) -> None:
        """Advance one sample towards ``setpoint_pa`` (N,) Pa; then ``pressure_pa`` etc. hold
        the reference at the new sample instant."""
        p, w = self.params, self.params.natural_frequency
        r, v, a, u, du = self.pressure_pa, self.rate_pa_s, self.acceleration_pa_s2, self.limited_pa, self._work
        np.clip(setpoint_pa, 0.0, p.max_pressure, out=du)
        du -= u
        np.clip(du, -self._max_step, self._max_step, out=du)
        u += du
        (f11, f12, f21, f22), (g1, g2) = self._phi, self._gamma
        np.copyto(self._old_r, r)
        r *= f11
        r += np.multiply(v, f12, out=du)
        r += np.multiply(u, g1, out=du)
        v *= f22
        v += np.multiply(self._old_r, f21, out=du)
        v += np.multiply(u, g2, out=du)
        # r_ddot at the new instant, with u as it will be held over the next sample
        np.subtract(u, r, out=a)
        a *= w * w
        a -= np.multiply(v, 2.0 * w, out=du)
