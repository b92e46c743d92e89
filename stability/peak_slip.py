"""Road friction -> slip at the tire's friction peak, the knowledge both ABS designs share.

A piecewise-linear table (friction levels increasing), constant beyond its ends, evaluated on
plain floats because it runs for every wheel at every ECU sample.
"""

from __future__ import annotations

from typing import Sequence


class PeakSlipTable:
    """``table(friction) -> peak slip magnitude`` (both dimensionless)."""

    def __init__(self, friction_points: Sequence[float], slip_points: Sequence[float]) -> None:
        if len(friction_points) < 1 or len(friction_points) != len(slip_points):
            raise ValueError("peak-slip table: friction and slip points must be equal, non-empty "
                             f"arrays (got {len(friction_points)} and {len(slip_points)})")
        if any(b <= a for a, b in zip(friction_points, friction_points[1:])):
            raise ValueError(f"peak-slip table: friction points {tuple(friction_points)!r} must "
                             "increase")
        points = [(float(f), float(s)) for f, s in zip(friction_points, slip_points)]
        self._first = points[0]
        # each segment: (upper friction, lower friction, lower slip, slip rise, friction width)
        self._segments = tuple((high[0], low[0], low[1], high[1] - low[1], high[0] - low[0])
                               for low, high in zip(points, points[1:]))
        self._last_slip = points[-1][1]

    def __call__(self, friction: float) -> float:
        mu_low, slip_low = self._first
        if friction <= mu_low:
            return slip_low
        for mu_high, mu_low, slip_low, rise, width in self._segments:
            if friction <= mu_high:
                return slip_low + rise * (friction - mu_low) / width
        return self._last_slip
