"""Actuator fault modes with an onset time, and the monitor that raises a corner's fault flag.

Four fault modes apply to every actuator kind (ideal, lag, eccentric, ball screw, valve):

=============  ===============================================  ==============================
kind           effect                                           detected by
=============  ===============================================  ==============================
motor-dead     the drive delivers nothing from onset: zero      the drive's own diagnostics
               motor current (electric actuators), zero drive   (open circuit / no current):
               (ideal, lag), de-energised solenoids and pump    flagged at onset
               (valve: inlet open, outlet shut, so the wheel
               follows the master cylinder, the base brake)
stuck          the mechanism freezes where it is at onset:      tracking monitor: the measured
               motor angle / piston (electric), pressure        pressure stays away from the
               (ideal, lag), valve positions (valve)            setpoint for ``persistence_s``
sensor-bias    the pressure reading is offset by ``value`` Pa   open-loop kinds: tracking
                                                                monitor; closed-loop electric
                                                                kinds: plausibility monitor
                                                                (reading vs. the pressure the
                                                                piston position implies); a
                                                                closed-loop valve hides it
sensor-loss    the reading freezes at its last value and is     range/validity check of the
               marked invalid; the corner's controller holds    sensor: flagged at onset
               its last output
=============  ===============================================  ==============================

The flag latches: once raised it stays up until :meth:`FaultMonitor.reset`.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Literal, Sequence

import numpy as np

from wheelbrake.parameters import load, quantity
from wheelbrake.paths import CONTROLLERS_DIR, model_file

FaultKind = Literal["motor-dead", "stuck", "sensor-bias", "sensor-loss"]
FAULT_KINDS: tuple[str, ...] = ("motor-dead", "stuck", "sensor-bias", "sensor-loss")
DEFAULT_MONITOR_FILE = CONTROLLERS_DIR / "fault_monitor.toml"


@dataclasses.dataclass(frozen=True)
class FaultSpec:
    """One fault: ``corner`` index (0..N-1, order FL FR RL RR), ``kind``, onset time in s and
    ``value`` (the bias in Pa for ``sensor-bias``; unused otherwise)."""

    corner: int
    kind: FaultKind
    onset_s: float
    value: float = 0.0

    def __post_init__(self) -> None:
        if self.kind not in FAULT_KINDS:
            raise ValueError(f"fault kind must be one of {', '.join(FAULT_KINDS)}, got {self.kind!r}")
        if not self.onset_s >= 0.0:
            raise ValueError(f"fault onset_s must be >= 0, got {self.onset_s!r}")
        if not np.isfinite(self.value):
            raise ValueError(f"fault value must be finite, got {self.value!r}")


@dataclasses.dataclass(frozen=True)
class MonitorParams:
    """Thresholds of the fault monitor."""

    tracking_threshold: float = quantity("Pa", gt=0.0, doc="|setpoint - reading| that counts as lost tracking")
    plausibility_threshold: float = quantity("Pa", gt=0.0, doc="|reading - position-implied pressure| limit")
    persistence: float = quantity("s", gt=0.0, doc="how long a residual must persist before the flag rises")


def load_monitor_params(path: str | Path = DEFAULT_MONITOR_FILE) -> MonitorParams:
    """Load :class:`MonitorParams` from a TOML file (bare names resolve in models/controllers)."""
    return load(MonitorParams, model_file(path, CONTROLLERS_DIR))


class FaultSchedule:
    """Per-corner fault masks that switch on at their onset times.

    Attributes (all shape (N,), updated in place by :meth:`advance`): ``drive_dead``, ``stuck``,
    ``sensor_lost`` (bool), their complements ``drive_ok``, ``movable``, ``sensor_ok``,
    ``sensor_bias_pa`` (float, Pa) and ``active`` (any fault active).
    """

    def __init__(self, faults: Sequence[FaultSpec], n_corners: int) -> None:
        for spec in faults:
            if not isinstance(spec, FaultSpec):
                raise TypeError(f"faults must be FaultSpec, got {type(spec).__name__}")
            if not 0 <= spec.corner < n_corners:
                raise ValueError(f"fault corner must be in 0..{n_corners - 1}, got {spec.corner}")
        self.faults = tuple(sorted(faults, key=lambda s: s.onset_s))
        self.n_corners = n_corners
        self.drive_dead = np.zeros(n_corners, dtype=bool)
        self.stuck = np.zeros(n_corners, dtype=bool)
        self.sensor_lost = np.zeros(n_corners, dtype=bool)
        self.sensor_bias_pa = np.zeros(n_corners)
        self.active = np.zeros(n_corners, dtype=bool)
        self.drive_ok = np.ones(n_corners, dtype=bool)
        self.movable = np.ones(n_corners, dtype=bool)
        self.sensor_ok = np.ones(n_corners, dtype=bool)
        self._next = 0

    def reset(self) -> None:
        """Clear every mask (back to before the first onset)."""
        for mask in (self.drive_dead, self.stuck, self.sensor_lost, self.active):
            mask[:] = False
        for mask in (self.drive_ok, self.movable, self.sensor_ok):
            mask[:] = True
        self.sensor_bias_pa[:] = 0.0
        self._next = 0

    def advance(self, time_s: float) -> bool:
        """Switch on the faults whose onset is <= ``time_s``; True when a mask changed."""
        changed = False
        while self._next < len(self.faults) and self.faults[self._next].onset_s <= time_s:
            spec = self.faults[self._next]
            k = spec.corner
            if spec.kind == "motor-dead":
                self.drive_dead[k], self.drive_ok[k] = True, False
            elif spec.kind == "stuck":
                self.stuck[k], self.movable[k] = True, False
            elif spec.kind == "sensor-bias":
                self.sensor_bias_pa[k] = spec.value
            else:
                self.sensor_lost[k], self.sensor_ok[k] = True, False
            self.active[spec.corner] = True
            self._next += 1
            changed = True
        return changed


class PressureSensor:
    """The pressure reading each controller and monitor sees: true pressure plus bias; a lost
    sensor's reading freezes at its last value. ``reading_pa`` (N,) is updated in place."""

    def __init__(self, schedule: FaultSchedule) -> None:
        self.schedule = schedule
        self.reading_pa = np.zeros(schedule.n_corners)
        self._fresh = np.zeros(schedule.n_corners)

    def reset(self) -> None:
        self.reading_pa[:] = 0.0

    def sample(self, pressure_pa: np.ndarray) -> np.ndarray:
        """Update and return ``reading_pa`` from the true pressure (N,) in Pa."""
        s = self.schedule
        np.add(pressure_pa, s.sensor_bias_pa, out=self._fresh)
        np.copyto(self.reading_pa, self._fresh, where=s.sensor_ok)
        return self.reading_pa


class FaultMonitor:
    """Raises and latches ``fault`` (N,) bool from the schedule and two residual monitors.

    Detectable at onset: ``motor-dead`` and ``sensor-loss``. Tracking monitor: |setpoint -
    reading| > ``tracking_threshold`` for longer than ``persistence``. Plausibility monitor
    (banks that know their piston position): |reading - position-implied pressure| >
    ``plausibility_threshold`` for longer than ``persistence``.
    """

    def __init__(self, params: MonitorParams, schedule: FaultSchedule) -> None:
        n = schedule.n_corners
        self.params = params
        self.schedule = schedule
        self.fault = np.zeros(n, dtype=bool)
        self._tracking_time = np.zeros(n)
        self._plausibility_time = np.zeros(n)
        self._residual = np.zeros(n)
        self._over = np.zeros(n, dtype=bool)

    def reset(self) -> None:
        self.fault[:] = False
        self._tracking_time[:] = 0.0
        self._plausibility_time[:] = 0.0

    def update(
        self,
        setpoint_pa: np.ndarray,
        reading_pa: np.ndarray,
        dt: float,
        *,
        implied_pressure_pa: np.ndarray | None = None,
    ) -> np.ndarray:
        """Advance the monitors by ``dt`` s and return ``fault`` (N,) bool."""
        s, p = self.schedule, self.params
        self.fault |= s.drive_dead
        self.fault |= s.sensor_lost
        self._persist(setpoint_pa, reading_pa, p.tracking_threshold, self._tracking_time, dt)
        if implied_pressure_pa is not None:
            self._persist(implied_pressure_pa, reading_pa, p.plausibility_threshold,
                          self._plausibility_time, dt)
        return self.fault

    def _persist(self, expected: np.ndarray, reading: np.ndarray, threshold: float,
                 timer: np.ndarray, dt: float) -> None:
        np.subtract(expected, reading, out=self._residual)
        np.abs(self._residual, out=self._residual)
        np.greater(self._residual, threshold, out=self._over)
        timer += dt
        timer *= self._over
        np.greater(timer, self.params.persistence, out=self._over)
        self.fault |= self._over
