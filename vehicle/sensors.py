"""Sensor models: what the ECU's sensors read from the car, with noise, bias, quantisation and
each sensor's own sample rate (sample-and-hold between samples).

Channels: four wheel speeds (rad/s), yaw rate (rad/s), longitudinal and lateral acceleration
(m/s^2, body frame, without gravity), steering-wheel angle (rad), four caliper pressures (Pa).
A reading is ``quantise(true + bias + noise_std * N(0, 1))`` with ``quantise(x) = round(x / q) q``
(no quantisation for q = 0). The noise comes from one seeded ``numpy.random.Generator``, drawn in
blocks and consumed in a fixed order, so a run is reproducible bit for bit. The actuators' fault
flags pass through.

Parameters come from the scenario's ``[sensors]`` table laid over ``models/ecu/sensors.toml``.
"""

from __future__ import annotations

import dataclasses
from typing import Any, Union

import numpy as np

from stability.measurements import Measurements
from wheelbrake.parameters import quantity


@dataclasses.dataclass(frozen=True)
class WheelSpeedChannel:
    """A wheel-speed sensor (the same for each wheel); values in rad/s."""

    sample_time: float = quantity("s", gt=0.0, doc="sample period")
    noise_std: float = quantity("rad/s", min=0.0, doc="standard deviation of white noise")
    bias: float = quantity("rad/s", doc="constant offset")
    quantum: float = quantity("rad/s", min=0.0, doc="resolution (0: none)")


@dataclasses.dataclass(frozen=True)
class YawRateChannel:
    """The yaw-rate gyro; values in rad/s."""

    sample_time: float = quantity("s", gt=0.0, doc="sample period")
    noise_std: float = quantity("rad/s", min=0.0, doc="standard deviation of white noise")
    bias: float = quantity("rad/s", doc="constant offset")
    quantum: float = quantity("rad/s", min=0.0, doc="resolution (0: none)")


@dataclasses.dataclass(frozen=True)
class AccelChannel:
    """One accelerometer axis; values in m/s^2."""

    sample_time: float = quantity("s", gt=0.0, doc="sample period")
    noise_std: float = quantity("m/s^2", min=0.0, doc="standard deviation of white noise")
    bias: float = quantity("m/s^2", doc="constant offset")
    quantum: float = quantity("m/s^2", min=0.0, doc="resolution (0: none)")


@dataclasses.dataclass(frozen=True)
class AngleChannel:
    """The steering-wheel angle sensor; values in rad."""

    sample_time: float = quantity("s", gt=0.0, doc="sample period")
    noise_std: float = quantity("rad", min=0.0, doc="standard deviation of white noise")
    bias: float = quantity("rad", doc="constant offset")
    quantum: float = quantity("rad", min=0.0, doc="resolution (0: none)")


@dataclasses.dataclass(frozen=True)
class PressureChannel:
    """A caliper pressure sensor (the same for each wheel); values in Pa."""

    sample_time: float = quantity("s", gt=0.0, doc="sample period")
    noise_std: float = quantity("Pa", min=0.0, doc="standard deviation of white noise")
    bias: float = quantity("Pa", doc="constant offset")
    quantum: float = quantity("Pa", min=0.0, doc="resolution (0: none)")


@dataclasses.dataclass(frozen=True)
class SensorParams:
    """Every sensor channel of the ECU."""

    wheel_speed: WheelSpeedChannel
    yaw_rate: YawRateChannel
    accel_long: AccelChannel
    accel_lat: AccelChannel
    steer_wheel_angle: AngleChannel
    pressure: PressureChannel

    def sample_times(self) -> dict[str, float]:
        """Channel name -> sample period in s (for the runner's rate checks)."""
        return {f.name: getattr(self, f.name).sample_time for f in dataclasses.fields(self)}


_NOISE_BLOCK = 4096  # standard normals drawn per refill of the noise stream

ChannelParams = Union[WheelSpeedChannel, YawRateChannel, AccelChannel, AngleChannel, PressureChannel]


class _NoiseStream:
    """Standard normal numbers drawn in blocks from one seeded Generator and handed out in order:
    the same seed gives the same sequence however the draws are grouped."""

    def __init__(self, seed: int, *, block: int) -> None:
        self._seed = seed
        self._block = np.zeros(block)
        self._values: list[float] = []
        self._next = 0
        self.reset()

    def reset(self) -> None:
        """Back to the state after construction."""
        self._rng = np.random.default_rng(self._seed)
        self._next = len(self._block)
        self._values = []

    def take(self) -> float:
        if self._next >= len(self._block):
            self._rng.standard_normal(out=self._block)
            self._values = self._block.tolist()
            self._next = 0
        value = self._values[self._next]
        self._next += 1
        return value


class _Channel:
    """Sample-and-hold state of one channel of ``size`` values (plain floats: a handful of
    values per sample, where numpy calls would cost more than the arithmetic)."""

    def __init__(self, params: ChannelParams, size: int) -> None:
        self.params = params
        self.value = [0.0] * size
        self.next_time_s = 0.0
        # due at t >= next - tolerance: times are sums of the physics step
        self._tolerance = 1e-6 * params.sample_time

    def due(self, time_s: float) -> bool:
        if time_s + self._tolerance < self.next_time_s:
            return False
        self.next_time_s += self.params.sample_time
        if self.next_time_s + self._tolerance <= time_s:  # first sample, or a late call
            self.next_time_s = time_s + self.params.sample_time
        return True

    def read(self, true_values: list[float], noise: _NoiseStream) -> list[float]:
        """Store and return one noisy, biased, quantised reading of ``true_values``."""
        p = self.params
        value = self.value
        for i, true in enumerate(true_values):
            reading = true + p.bias
            if p.noise_std > 0.0:
                reading += p.noise_std * noise.take()
            if p.quantum > 0.0:
                reading = round(reading / p.quantum) * p.quantum
            value[i] = reading
        return value

    def reset(self) -> None:
        """Back to the state after construction."""
        self.value[:] = [0.0] * len(self.value)
        self.next_time_s = 0.0


class Sensors:
    """The ECU's sensors on one car: ``sample(physics, time_s, ...) -> Measurements``."""

    def __init__(self, params: SensorParams, *, seed: int) -> None:
        self.params = params
        self.seed = seed
        self._noise = _NoiseStream(seed, block=_NOISE_BLOCK)
        self._wheel_speed = _Channel(params.wheel_speed, 4)
        self._yaw_rate = _Channel(params.yaw_rate, 1)
        self._accel_long = _Channel(params.accel_long, 1)
        self._accel_lat = _Channel(params.accel_lat, 1)
        self._steer = _Channel(params.steer_wheel_angle, 1)
        self._pressure = _Channel(params.pressure, 4)
        self.measurements = Measurements()

    def sample(self, physics: Any, time_s: float, *, pressure_pa: np.ndarray,
               actuator_fault: np.ndarray, steer_wheel_angle_rad: float) -> Measurements:
        """Update the channels that are due at ``time_s`` and return the (same) Measurements.

        physics: a ``vehicle.physics.VehiclePhysics`` (its read-only state arrays);
        pressure_pa (4,): caliper pressures in Pa; actuator_fault (4,) bool: the bank's flags;
        steer_wheel_angle_rad: the steering-wheel angle in rad.
        """
        noise = self._noise
        m = self.measurements
        m.time_s = time_s
        if self._wheel_speed.due(time_s):
            m.wheel_speed_rad_s[:] = self._wheel_speed.read(physics.wheel_speed_rad_s.tolist(), noise)
        if self._yaw_rate.due(time_s):
            m.yaw_rate_rad_s = self._yaw_rate.read([physics.yaw_rate_rad_s], noise)[0]
        accel = physics.accel_body_mps2
        if self._accel_long.due(time_s):
            m.accel_long_mps2 = self._accel_long.read([float(accel[0])], noise)[0]
        if self._accel_lat.due(time_s):
            m.accel_lat_mps2 = self._accel_lat.read([float(accel[1])], noise)[0]
        if self._steer.due(time_s):
            m.steer_wheel_angle_rad = self._steer.read([steer_wheel_angle_rad], noise)[0]
        if self._pressure.due(time_s):
            m.pressure_pa[:] = self._pressure.read(pressure_pa.tolist(), noise)
        np.copyto(m.actuator_fault, actuator_fault)
        m.true_speed_long_mps = float(physics.velocity_body_mps[0])
        m.true_sideslip_rad = float(physics.sideslip_rad)
        np.copyto(m.true_mu, physics.mu)
        return m

    def reset(self) -> None:
        """Back to the state after construction (the generator re-seeded)."""
        self._noise.reset()
        for channel in (self._wheel_speed, self._yaw_rate, self._accel_long, self._accel_lat,
                        self._steer, self._pressure):
            channel.reset()
        self.measurements.reset()
