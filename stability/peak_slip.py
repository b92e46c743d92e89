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
        self._points = tuple(zip((float(f) for f in friction_points),
                                 (float(s) for s in slip_points)))

    def __call__(self, friction: float) -> float:
        points = self._points
        mu_low, slip_low = points[0]
        if friction <= mu_low:
            return slip_low
        for mu_high, slip_high in points[1:]:
            if friction <= mu_high:
                return slip_low + (slip_high - slip_low) * (friction - mu_low) / (mu_high - mu_low)
            mu_low, slip_low = mu_high, slip_high
        return slip_low
