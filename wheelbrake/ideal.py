"""The ideal actuator: caliper pressure equals the setpoint, clipped to [0, p_max], at once."""

from __future__ import annotations

import dataclasses
from typing import Sequence

import numpy as np

from wheelbrake.bank import StepClock
from wheelbrake.faults import FaultMonitor, FaultSchedule, FaultSpec, MonitorParams, PressureSensor
from wheelbrake.parameters import quantity


@dataclasses.dataclass(frozen=True)
class IdealParams:
    """One corner of the ideal actuator."""

    max_pressure: float = quantity("Pa", gt=0.0, doc="highest pressure the actuator delivers")


class IdealBank:
    """N ideal actuators (see :mod:`wheelbrake.bank` for the interface).

    Faults: ``motor-dead`` -> pressure 0; ``stuck`` -> pressure frozen at onset; sensor faults
    change only the reading (``measured_pressure_pa``), which the tracking monitor checks.
    """

    def __init__(self, params: Sequence[IdealParams], *, monitor: MonitorParams,
                 faults: Sequence[FaultSpec] = ()) -> None:
        self.n_corners = len(params)
        self.params = tuple(params)
        self.max_pressure_pa = np.array([p.max_pressure for p in params])
        self.schedule = FaultSchedule(faults, self.n_corners)
        self.sensor = PressureSensor(self.schedule)
        self.monitor = FaultMonitor(monitor, self.schedule)
        self.pressure_pa = np.zeros(self.n_corners)
        self.setpoint_pa = np.zeros(self.n_corners)
        self._target = np.zeros(self.n_corners)
        self.clock = StepClock()
        self._signals = {"setpoint_pa": self.setpoint_pa, "pressure_pa": self.pressure_pa,
                         "measured_pressure_pa": self.sensor.reading_pa}

    @property
    def fault(self) -> np.ndarray:
        """(N,) bool: the latched fault flag per corner."""
        return self.monitor.fault

    def step(self, setpoint_pa: np.ndarray, dt: float) -> np.ndarray:
        """Advance by ``dt`` s towards ``setpoint_pa`` (N,) Pa; return the pressure (N,) Pa."""
        self.clock.tick(dt)
        s = self.schedule
        s.advance(self.clock.start_s)
        np.copyto(self.setpoint_pa, setpoint_pa)
        np.clip(self.setpoint_pa, 0.0, self.max_pressure_pa, out=self._target)
        self._target *= s.drive_ok
        np.copyto(self.pressure_pa, self._target, where=s.movable)
        self.monitor.update(self.setpoint_pa, self.sensor.sample(self.pressure_pa), dt)
        return self.pressure_pa

    def signals(self) -> dict[str, np.ndarray]:
        """setpoint_pa, pressure_pa, measured_pressure_pa: (N,) arrays, the same each call."""
        return self._signals

    def reset(self) -> None:
        """Back to rest: zero pressure, time 0, no fault active."""
        self.clock.reset()
        self.pressure_pa[:] = 0.0
        self.setpoint_pa[:] = 0.0
        self.schedule.reset()
        self.sensor.reset()
        self.monitor.reset()
