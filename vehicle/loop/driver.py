"""The driver: open-loop steering and brake-pedal profiles, speed holding (or ramping), and a
pure-pursuit path follower on open or closed polylines.

Every profile is a frozen parameter dataclass (selected in a scenario by its ``kind``) with a
cheap ``value(time_s) -> float`` of scalar Python math, so one call per step costs well under a
microsecond, and ``values(times) -> array``, the same numbers bit for bit at many times in one
numpy pass (the compiled loop's tables of the driver's ticks); the path follower steers by the
CG's pose and speed instead, through its kernels on the path's arrays (vehicle.loop.pursuit),
which the compiled loop calls too.
Angles are steering-wheel angles in rad, positive to the left (ISO 8855); pressures are the
master-cylinder-equivalent pedal demand in Pa.
"""

from __future__ import annotations

import bisect
import dataclasses
import itertools
import math
from pathlib import Path

import numpy as np

from vehicle.loop import pursuit
from vehicle.loop.pursuit import PathArrays
from wheelbrake.foundation.parameters import NO_VALUE, ParameterError, choice, described, quantity
from wheelbrake.foundation.tables import read_numeric_csv

# --- steering profiles -------------------------------------------------------------------------

@dataclasses.dataclass(frozen=True)
class NoSteer:
    """Hands off: the steering wheel stays at zero."""

    def value(self, time_s: float) -> float:
        return 0.0

    def values(self, times: np.ndarray) -> np.ndarray:
        return np.zeros(times.shape)


@dataclasses.dataclass(frozen=True)
class ConstantSteer:
    """A fixed steering-wheel angle from t = 0."""

    angle: float = quantity("rad", doc="steering-wheel angle")

    def value(self, time_s: float) -> float:
        return self.angle

    def values(self, times: np.ndarray) -> np.ndarray:
        return np.full(times.shape, self.angle)


@dataclasses.dataclass(frozen=True)
class RampSteer:
    """A ramp from ``start`` at ``rate`` until ``|angle|`` reaches ``limit`` (FMVSS 126 SIS)."""

    start: float = quantity("s", min=0.0, doc="ramp start time")
    rate: float = quantity("rad/s", doc="signed steering-wheel rate")
    limit: float = quantity("rad", gt=0.0, doc="largest steering-wheel angle magnitude")

    def value(self, time_s: float) -> float:
        if time_s <= self.start:
            return 0.0
        angle = self.rate * (time_s - self.start)
        return max(-self.limit, min(self.limit, angle))

    def values(self, times: np.ndarray) -> np.ndarray:
        out = np.zeros(times.shape)
        on = times > self.start
        out[on] = np.maximum(-self.limit, np.minimum(self.limit, self.rate * (times[on] - self.start)))
        return out


@dataclasses.dataclass(frozen=True)
class StepSteer:
    """A step to ``angle`` at ``start``, reached linearly over ``rise_time`` (ISO 7401 style)."""

    start: float = quantity("s", min=0.0, doc="step start time")
    angle: float = quantity("rad", doc="final steering-wheel angle")
    rise_time: float = quantity("s", min=0.0, doc="time from 0 to the final angle")

    def value(self, time_s: float) -> float:
        if time_s <= self.start:
            return 0.0
        if time_s >= self.start + self.rise_time:
            return self.angle
        return self.angle * (time_s - self.start) / self.rise_time

    def values(self, times: np.ndarray) -> np.ndarray:
        return _rise(times, self.start, self.angle, self.rise_time, strict=True)


@dataclasses.dataclass(frozen=True)
class SineSteer:
    """``amplitude sin(2 pi f (t - start))`` for ``cycles`` full periods, zero before and after."""

    start: float = quantity("s", min=0.0, doc="sine start time")
    amplitude: float = quantity("rad", doc="signed amplitude (positive: left first)")
    frequency: float = quantity("Hz", gt=0.0, doc="steering frequency")
    cycles: float = quantity("1", gt=0.0, doc="number of periods")

    def value(self, time_s: float) -> float:
        phase = (time_s - self.start) * self.frequency
        if phase <= 0.0 or phase >= self.cycles:
            return 0.0
        return self.amplitude * math.sin(2.0 * math.pi * phase)

    def values(self, times: np.ndarray) -> np.ndarray:
        phase = (times - self.start) * self.frequency
        out = np.zeros(times.shape)
        on = (phase > 0.0) & (phase < self.cycles)
        out[on] = self.amplitude * np.sin(2.0 * math.pi * phase[on])
        return out


@dataclasses.dataclass(frozen=True)
class SineDwellSteer:
    """FMVSS 126 sine with dwell: a sine of ``frequency`` whose second peak is held for ``dwell``.

    The angle follows ``A sin(2 pi f t')`` up to t' = 3/(4f) (the second peak, of opposite sign
    to the first), holds ``-A`` for ``dwell``, then finishes the cycle back to zero at
    t' = 1/f + dwell, where t' = t - start.
    """

    start: float = quantity("s", min=0.0, doc="maneuver start time")
    amplitude: float = quantity("rad", doc="signed amplitude (positive: left first)")
    frequency: float = quantity("Hz", gt=0.0, doc="sine frequency (FMVSS 126: 0.7 Hz)")
    dwell: float = quantity("s", min=0.0, doc="hold at the second peak (FMVSS 126: 0.5 s)")

    def value(self, time_s: float) -> float:
        local = time_s - self.start
        second_peak = 0.75 / self.frequency
        if local <= 0.0 or local >= 1.0 / self.frequency + self.dwell:
            return 0.0
        if local <= second_peak:
            return self.amplitude * math.sin(2.0 * math.pi * self.frequency * local)
        if local <= second_peak + self.dwell:
            return -self.amplitude
        return self.amplitude * math.sin(2.0 * math.pi * self.frequency * (local - self.dwell))

    def values(self, times: np.ndarray) -> np.ndarray:
        local = times - self.start
        second_peak = 0.75 / self.frequency
        out = np.zeros(times.shape)
        on = (local > 0.0) & (local < 1.0 / self.frequency + self.dwell)
        rising = on & (local <= second_peak)
        held = on & ~rising & (local <= second_peak + self.dwell)
        falling = on & ~rising & ~held
        out[rising] = self.amplitude * np.sin(2.0 * math.pi * self.frequency * local[rising])
        out[held] = -self.amplitude
        out[falling] = self.amplitude * np.sin(2.0 * math.pi * self.frequency * (local[falling] - self.dwell))
        return out

    @property
    def end_s(self) -> float:
        """Time the steering wheel returns to zero (s)."""
        return self.start + 1.0 / self.frequency + self.dwell


@dataclasses.dataclass(frozen=True)
class TableSteer:
    """Steering-wheel angle linearly interpolated in a time table, held at the ends.

    ``time`` (s, strictly increasing) and ``angle`` (rad) have the same length (>= 2); a CSV
    file with the columns ``time_s, steer_deg`` loads through :func:`read_steer_table`.
    """

    time: tuple[float, ...] = quantity("s", doc="sample times, strictly increasing")
    angle: tuple[float, ...] = quantity("rad", doc="steering-wheel angle at each time")

    def __post_init__(self) -> None:
        if len(self.time) < 2 or len(self.time) != len(self.angle):
            raise ValueError("a steering table needs >= 2 rows and as many angles as times")
        if any(b <= a for a, b in zip(self.time, self.time[1:])):
            raise ValueError("steering table times must be strictly increasing")

    def value(self, time_s: float) -> float:
        times = self.time
        if time_s <= times[0]:
            return self.angle[0]
        if time_s >= times[-1]:
            return self.angle[-1]
        i = bisect.bisect_right(times, time_s) - 1
        w = (time_s - times[i]) / (times[i + 1] - times[i])
        return self.angle[i] + w * (self.angle[i + 1] - self.angle[i])

    def values(self, times: np.ndarray) -> np.ndarray:
        knots, angle = np.asarray(self.time), np.asarray(self.angle)
        out = np.where(times <= knots[0], angle[0], angle[-1])
        inside = (times > knots[0]) & (times < knots[-1])
        t = times[inside]
        i = np.searchsorted(knots, t, side="right") - 1
        w = (t - knots[i]) / (knots[i + 1] - knots[i])
        out[inside] = angle[i] + w * (angle[i + 1] - angle[i])
        return out


def read_steer_table(path: str | Path) -> TableSteer:
    """Read a CSV steering table (header ``time_s,steer_deg``, times strictly increasing) into a
    :class:`TableSteer`; errors name the file and the line."""
    path = Path(path)
    header, rows = read_numeric_csv(path)
    if header != ["time_s", "steer_deg"]:
        raise ParameterError(path, "header", ",".join(header), "expected 'time_s,steer_deg'")
    if len(rows) < 2:
        raise ParameterError(path, "", NO_VALUE, f"{len(rows)} rows; a steering table needs >= 2")
    for number, (before, row) in enumerate(itertools.pairwise(rows), start=3):
        if not row[0] > before[0]:
            raise ParameterError(path, f"line {number}", f"{row[0]:g},{row[1]:g}",
                                 f"time_s must be greater than the line before's ({before[0]:g} s)")
    return TableSteer(time=tuple(r[0] for r in rows), angle=tuple(math.radians(r[1]) for r in rows))


@dataclasses.dataclass(frozen=True)
class PathSteer:
    """Pure-pursuit path follower on a polyline through the points (x, y) in the world frame, driven in
    their order; ``closed``: the last point joins the first and the path goes round again (a circle).

    The target point lies ``max(min_lookahead, lookahead_time * v)`` along the path beyond the path point
    nearest the CG (an open path runs on straight past its last point). Road-wheel angle
    ``delta = atan(2 L sin(alpha) / l_d)``, steering-wheel angle = ``steering_ratio * delta`` (L wheelbase,
    alpha the bearing of the target from the heading, l_d its distance from the CG).
    """

    x: tuple[float, ...] = quantity("m", doc="path x coordinates, in driving order")
    y: tuple[float, ...] = quantity("m", doc="path y coordinate at each x")
    lookahead_time: float = quantity("s", gt=0.0, doc="look-ahead distance per unit speed")
    min_lookahead: float = quantity("m", gt=0.0, doc="smallest look-ahead distance")
    closed: bool = described("the last point joins the first (a loop)", default=False)
    arrays: PathArrays = dataclasses.field(init=False, repr=False, compare=False)  # what the kernels take

    def __post_init__(self) -> None:
        if len(self.x) < 2 or len(self.x) != len(self.y):
            raise ValueError("a path needs >= 2 points and as many y as x")
        points = np.column_stack([self.x, self.y]).astype(float)
        ends = np.vstack([points[1:], points[:1]]) if self.closed else points[1:]
        step = ends - points[:len(ends)]
        length = np.hypot(step[:, 0], step[:, 1])
        if not np.all(length > 0.0):
            raise ValueError("consecutive path points must differ")
        object.__setattr__(self, "arrays", PathArrays(
            start=np.ascontiguousarray(points[:len(ends)]), step=step, arc=np.concatenate([[0.0], np.cumsum(length)]),
            lookahead_time=float(self.lookahead_time), min_lookahead=float(self.min_lookahead),
            closed=bool(self.closed)))

    def point_at(self, arc: float) -> tuple[float, float]:
        """The path point at arc length ``arc`` (m) from the first point (a loop wraps round; an open path
        runs on straight beyond its ends)."""
        return pursuit.point_at(self.arrays, float(arc))

    def nearest_arc(self, x: float, y: float) -> float:
        """Arc length (m) of the path point nearest (x, y)."""
        return pursuit.nearest_arc(self.arrays, float(x), float(y))

    def steer(
        self, *, x: float, y: float, yaw: float, speed: float, wheelbase: float, steering_ratio: float
    ) -> float:
        """Steering-wheel angle (rad) towards the look-ahead point from CG pose (m, m, rad)."""
        return pursuit.steer_angle(self.arrays, float(x), float(y), float(yaw), float(speed), float(wheelbase),
                                   float(steering_ratio))


STEERING_KINDS: dict[str, type] = {
    "none": NoSteer,
    "constant": ConstantSteer,
    "ramp": RampSteer,
    "step": StepSteer,
    "sine": SineSteer,
    "sine-dwell": SineDwellSteer,
    "table": TableSteer,
    "path": PathSteer,
}


# --- brake pedal -------------------------------------------------------------------------------

@dataclasses.dataclass(frozen=True)
class NoBrake:
    """The pedal is never pressed."""

    def value(self, time_s: float) -> float:
        return 0.0

    def values(self, times: np.ndarray) -> np.ndarray:
        return np.zeros(times.shape)

    @property
    def onset_s(self) -> float:
        return math.inf


@dataclasses.dataclass(frozen=True)
class PressureStep:
    """Pedal demand rising linearly from 0 at ``start`` to ``pressure`` over ``rise_time``."""

    start: float = quantity("s", min=0.0, doc="brake onset")
    pressure: float = quantity("Pa", gt=0.0, doc="demanded master-cylinder pressure")
    rise_time: float = quantity("s", min=0.0, doc="time from 0 to the full demand")

    def value(self, time_s: float) -> float:
        if time_s < self.start:
            return 0.0
        if time_s >= self.start + self.rise_time:
            return self.pressure
        return self.pressure * (time_s - self.start) / self.rise_time

    def values(self, times: np.ndarray) -> np.ndarray:
        return _rise(times, self.start, self.pressure, self.rise_time, strict=False)

    @property
    def onset_s(self) -> float:
        return self.start


@dataclasses.dataclass(frozen=True)
class PressureRamp:
    """Pedal demand rising at ``rate`` from ``start`` until it reaches ``pressure`` (R13 k test)."""

    start: float = quantity("s", min=0.0, doc="brake onset")
    rate: float = quantity("Pa/s", gt=0.0, doc="demand rate")
    pressure: float = quantity("Pa", gt=0.0, doc="largest demand")

    def value(self, time_s: float) -> float:
        if time_s < self.start:
            return 0.0
        return min(self.pressure, self.rate * (time_s - self.start))

    def values(self, times: np.ndarray) -> np.ndarray:
        out = np.zeros(times.shape)
        on = times >= self.start
        out[on] = np.minimum(self.pressure, self.rate * (times[on] - self.start))
        return out

    @property
    def onset_s(self) -> float:
        return self.start


@dataclasses.dataclass(frozen=True)
class DecelerationStep:
    """A demanded deceleration, turned into pedal pressure by the car's static brake gain.

    ``pressure = m a R_e / sum(brake_torque_per_pa)`` (every corner at the same pressure; the ECU's
    brake distribution then splits it); reached linearly over ``rise_time`` from ``start``.
    """

    start: float = quantity("s", min=0.0, doc="brake onset")
    deceleration: float = quantity("m/s^2", gt=0.0, doc="demanded deceleration")
    rise_time: float = quantity("s", min=0.0, doc="time from 0 to the full demand")

    def as_pressure(self, *, mass_kg: float, rolling_radius_m: float, torque_per_pa_sum: float) -> PressureStep:
        """The equivalent :class:`PressureStep` for a car of this mass and brake gain."""
        pressure = mass_kg * self.deceleration * rolling_radius_m / torque_per_pa_sum
        return PressureStep(start=self.start, pressure=pressure, rise_time=self.rise_time)


def _rise(times: np.ndarray, start: float, level: float, rise_time: float, *, strict: bool) -> np.ndarray:
    """A linear rise from 0 at ``start`` to ``level`` over ``rise_time``, held after, at ``times``
    (s); zero up to ``start`` (included where ``strict``), the arithmetic of the profiles' ``value``."""
    out = np.zeros(times.shape)
    on = times > start if strict else times >= start
    full = on & (times >= start + rise_time)
    ramp = on & ~full
    out[full] = level
    out[ramp] = level * (times[ramp] - start) / rise_time
    return out


BRAKE_KINDS: dict[str, type] = {
    "none": NoBrake,
    "pressure-step": PressureStep,
    "pressure-ramp": PressureRamp,
    "deceleration-step": DecelerationStep,
}


# --- longitudinal driver -----------------------------------------------------------------------

@dataclasses.dataclass(frozen=True)
class SpeedControl:
    """Longitudinal driver until ``until`` (and never after brake onset): ``hold`` the initial
    speed (driveline PI), ``ramp`` a target speed rising from the initial speed at ``rate`` (a
    skidpad's slowly raised speed), or a fixed ``throttle`` position (0..1 of the maximum drive
    torque); ``coast`` (no drive torque) from the start. After ``until`` the car coasts."""

    mode: str = choice("hold", "ramp", "throttle", "coast", doc="speed hold, speed ramp, fixed throttle, or coast")
    until: float = quantity("s", min=0.0, doc="end of the speed hold, ramp or throttle")
    throttle: float = quantity("1", min=0.0, max=1.0, doc="throttle position in mode 'throttle'")
    rate: float = quantity("m/s^2", min=0.0, doc="rise of the target speed in mode 'ramp'")

    def active(self, time_s: float, brake_onset_s: float) -> bool:
        """Whether the driver is on the throttle (hold, ramp or fixed) at ``time_s``."""
        return time_s < self.active_until_s(brake_onset_s)

    def active_until_s(self, brake_onset_s: float) -> float:
        """Time (s) the driver leaves the throttle for good: ``until`` or the brake onset, whichever
        comes first; -inf when coasting from the start."""
        return -math.inf if self.mode == "coast" else min(self.until, brake_onset_s)
