"""First-order lag with dead time: a generic actuator baseline, one time constant per corner.

    p(t + dt) = p + (1 - exp(-dt / tau)) (u(t - t_dead) - p)      (exact for u held over dt)

u is the setpoint clipped to [0, p_max]; optionally the change per step is limited to
+-max_rate dt. The dead time is rounded to a whole number of steps of the first ``dt`` used
(a later different ``dt`` is a ValueError, as for every bank).
"""

from __future__ import annotations

import dataclasses
from typing import Sequence

import numpy as np

from wheelbrake.bank import StepClock
from wheelbrake.faults import FaultMonitor, FaultSchedule, FaultSpec, MonitorParams, PressureSensor
from wheelbrake.parameters import quantity


@dataclasses.dataclass(frozen=True)
class LagParams:
    """One corner of the lag actuator."""

    time_constant: float = quantity("s", gt=0.0, doc="first-order time constant tau")
    dead_time: float = quantity("s", min=0.0, doc="pure delay before the lag")
    max_pressure: float = quantity("Pa", gt=0.0, doc="highest pressure the actuator delivers")
    limit_rate: bool = dataclasses.field(metadata={"doc": "apply max_rate"})
    max_rate: float = quantity("Pa/s", gt=0.0, doc="rate limit |dp/dt| when limit_rate")


class LagBank:
    """N first-order-lag actuators (see :mod:`wheelbrake.bank` for the interface).

    Faults: ``motor-dead`` -> the lag decays to 0; ``stuck`` -> pressure frozen at onset;
    sensor faults change only the reading, which the tracking monitor checks.
    """

    def __init__(self, params: Sequence[LagParams], *, monitor: MonitorParams,
                 faults: Sequence[FaultSpec] = ()) -> None:
        n = self.n_corners = len(params)
        self.params = tuple(params)
        self.time_constant_s = np.array([p.time_constant for p in params])
        self.dead_time_s = np.array([p.dead_time for p in params])
        self.max_pressure_pa = np.array([p.max_pressure for p in params])
        self.max_rate_pa_s = np.array([p.max_rate if p.limit_rate else np.inf for p in params])
        self.schedule = FaultSchedule(faults, n)
        self.sensor = PressureSensor(self.schedule)
        self.monitor = FaultMonitor(monitor, self.schedule)
        self.pressure_pa = np.zeros(n)
        self.setpoint_pa = np.zeros(n)
        self._change = np.zeros(n)
        self._delayed = np.zeros(n)
        self._index = np.zeros(n, dtype=np.int64)
        self.clock = StepClock()
        self._signals = {"setpoint_pa": self.setpoint_pa, "pressure_pa": self.pressure_pa,
                         "measured_pressure_pa": self.sensor.reading_pa}

    @property
    def fault(self) -> np.ndarray:
        """(N,) bool: the latched fault flag per corner."""
        return self.monitor.fault

    def _bind_step(self, dt: float) -> None:
        """Fix the step: delay line length, per-corner delays and the lag factor."""
        n = self.n_corners
        self._delay_steps = np.rint(self.dead_time_s / dt).astype(np.int64)
        self._length = int(self._delay_steps.max()) + 1
        self._line = np.zeros(self._length * n)
        self._slots = [self._line[k * n:(k + 1) * n] for k in range(self._length)]  # views, one per step
        self._column = np.arange(n, dtype=np.int64)
        self._head = 0
        self._gain = -np.expm1(-dt / self.time_constant_s)
        self._max_change = self.max_rate_pa_s * dt
        self._min_change = -self._max_change

    def step(self, setpoint_pa: np.ndarray, dt: float) -> np.ndarray:
        """Advance by ``dt`` s towards ``setpoint_pa`` (N,) Pa; return the pressure (N,) Pa."""
        if self.clock.tick(dt):
            self._bind_step(dt)
        s = self.schedule
        s.advance(self.clock.start_s)
        n = self.n_corners
        np.copyto(self.setpoint_pa, setpoint_pa)
        # delay line: write the newest clipped setpoint, read each corner's delayed one
        head = self._head
        line = self._slots[head]
        np.clip(self.setpoint_pa, 0.0, self.max_pressure_pa, out=line)
        line *= s.drive_ok
        np.subtract(head, self._delay_steps, out=self._index)
        np.mod(self._index, self._length, out=self._index)
        self._index *= n
        self._index += self._column
        np.take(self._line, self._index, out=self._delayed)
        self._head = (head + 1) % self._length
        # lag, rate limit, stuck corners keep their pressure
        np.subtract(self._delayed, self.pressure_pa, out=self._change)
        self._change *= self._gain
        np.clip(self._change, self._min_change, self._max_change, out=self._change)
        self._change *= s.movable
        self.pressure_pa += self._change
        self.monitor.update(self.setpoint_pa, self.sensor.sample(self.pressure_pa), dt)
        return self.pressure_pa

    def signals(self) -> dict[str, np.ndarray]:
        """setpoint_pa, pressure_pa, measured_pressure_pa: (N,) arrays, the same each call."""
        return self._signals

    def reset(self) -> None:
        """Back to rest: zero pressure, empty delay line, time 0, no fault active."""
        self.clock.reset()
        self.pressure_pa[:] = 0.0
        self.setpoint_pa[:] = 0.0
        if self.clock.dt is not None:
            self._line[:] = 0.0
            self._head = 0
        self.schedule.reset()
        self.sensor.reset()
        self.monitor.reset()
