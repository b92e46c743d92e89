"""Discrete PID pressure controller (report eq. 6.2) with current saturation and anti-windup.

    u = Kp e + Ki T_s/(z - 1) e + Kd N / (1 + N T_s/(z - 1)) e,    e = P_d - P   (Pa -> A)

Forward Euler for both the integrator and the derivative filter (Simulink's discrete PID):

    I[k+1] = I[k] + Ki T_s e[k]                 integrator state, A
    D[k]   = N (Kd e[k] - F[k]),  F[k+1] = F[k] + T_s D[k]   filtered derivative, A

The output is clipped to [-i_max, i_max]. Anti-windup (the report has none):
``clamping`` stops integrating while the output is saturated and the error pushes further
into saturation; ``back-calculation`` feeds (u_sat - u) / T_t back into the integrator.
Either way the integrator stays bounded while the output saturates. Gains may be changed
between samples (gain scheduling): the integrator stores amperes, so a change of Ki does not
jump the output. Vectorised over N corners; gains are (N,) arrays.
"""

from __future__ import annotations

import numpy as np


class DiscretePID:
    """N discrete PID controllers at sample time ``sample_time_s`` (s).

    ``kp`` (A/Pa), ``ki`` (A/(Pa s)), ``kd`` (A s/Pa): (N,) arrays, writable between samples.
    ``filter_coefficient`` N (1/s), ``current_limit`` i_max (A, (N,) or scalar),
    ``anti_windup`` ``"clamping"`` | ``"back-calculation"`` with ``tracking_time_s`` T_t.
    State: ``integral_a``, ``filter_a``, ``current_a`` (N,).
    """

    def __init__(self, *, n_corners: int, sample_time_s: float, kp: float, ki: float, kd: float,
                 filter_coefficient: float, current_limit: float | np.ndarray,
                 anti_windup: str, tracking_time_s: float) -> None:
        if anti_windup not in ("clamping", "back-calculation"):
            raise ValueError(f"anti_windup must be 'clamping' or 'back-calculation', got {anti_windup!r}")
        if filter_coefficient * sample_time_s >= 2.0:
            raise ValueError(f"filter_coefficient * sample_time_s = {filter_coefficient * sample_time_s:g} "
                             ">= 2: the forward-Euler derivative filter is unstable")
        n = self.n_corners = n_corners
        self.sample_time_s = sample_time_s
        self.kp, self.ki, self.kd = np.full(n, kp, float), np.full(n, ki, float), np.full(n, kd, float)
        self.filter_coefficient = filter_coefficient
        self.current_limit_a = np.broadcast_to(np.asarray(current_limit, float), (n,)).copy()
        self._lower_limit_a = -self.current_limit_a
        self.anti_windup = anti_windup
        self.tracking_time_s = tracking_time_s
        self.integral_a = np.zeros(n)
        self.filter_a = np.zeros(n)
        self.current_a = np.zeros(n)
        self._e = np.zeros(n)
        self._d = np.zeros(n)
        self._u = np.zeros(n)
        self._free = np.zeros(n, dtype=bool)
        self._mask = np.zeros(n, dtype=bool)

    def reset(self) -> None:
        for a in (self.integral_a, self.filter_a, self.current_a):
            a[:] = 0.0

    def preset(self, current_a: np.ndarray, where: np.ndarray) -> None:
        """Bumpless start from ``current_a`` (N,) A on the corners ``where`` (N,) bool: the
        integrator takes the current, the derivative filter is cleared."""
        np.copyto(self.integral_a, current_a, where=where)
        np.copyto(self.filter_a, 0.0, where=where)
        np.copyto(self.current_a, current_a, where=where)

    def update(self, setpoint_pa: np.ndarray, measured_pa: np.ndarray) -> np.ndarray:
        """One sample: error P_d - P (N,) Pa -> motor current command (N,) A."""
        ts, nf = self.sample_time_s, self.filter_coefficient
        e, d, u = self._e, self._d, self._u
        np.subtract(setpoint_pa, measured_pa, out=e)
        # filtered derivative D = N (Kd e - F)
        np.multiply(self.kd, e, out=d)
        d -= self.filter_a
        d *= nf
        # unsaturated and saturated output
        np.multiply(self.kp, e, out=u)
        u += self.integral_a
        u += d
        np.clip(u, self._lower_limit_a, self.current_limit_a, out=self.current_a)
        # state updates (forward Euler)
        d *= ts
        self.filter_a += d
        if self.anti_windup == "clamping":
            # integrate unless saturated with the error pushing further out
            np.equal(u, self.current_a, out=self._free)
            np.multiply(u, e, out=d)  # sign test u * e > 0: same direction (gains >= 0)
            np.less_equal(d, 0.0, out=self._mask)
            self._free |= self._mask
            np.multiply(self.ki, e, out=d)
            d *= ts
            d *= self._free
            self.integral_a += d
        else:
            np.multiply(self.ki, e, out=d)
            np.subtract(self.current_a, u, out=u)
            u *= 1.0 / self.tracking_time_s
            d += u
            d *= ts
            self.integral_a += d
        return self.current_a
