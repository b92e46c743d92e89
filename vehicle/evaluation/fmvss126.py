"""FMVSS 126 / UN GTR 8 processing: the slowly increasing steer (SIS) angle A at 0.3 g, and the
sine with dwell: BOS, COS, first yaw-rate peak, yaw-rate ratios at COS + 1.00 s and COS + 1.75 s,
lateral displacement at BOS + 1.07 s, and the verdict.

Processing follows the standard: the steering-wheel angle is filtered by a 12-pole phaseless
Butterworth (a 6-pole filter run forward and backward) at 10 Hz, yaw rate and lateral
acceleration at 6 Hz; the lateral displacement is the double integral of the filtered lateral
acceleration from BOS (zero velocity and position there). Simulated signals carry no sensor offset
or roll contamination, so the standard's zeroing and roll correction are not applied.
"""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np

from vehicle.evaluation.lowpass import butterworth_sos, sosfiltfilt
from wheelbrake.foundation.parameters import quantity


@dataclasses.dataclass(frozen=True)
class Fmvss126Params:
    """The standard's processing constants and limits (a scenario's ``[fmvss126]`` table)."""


    steer_cutoff: float = quantity("Hz", gt=0.0, doc="steering-angle filter cutoff (10 Hz)")
    yaw_rate_cutoff: float = quantity("Hz", gt=0.0, doc="yaw-rate filter cutoff (6 Hz)")
    lateral_accel_cutoff: float = quantity("Hz", gt=0.0, doc="lateral-acceleration filter cutoff (6 Hz)")
    filter_order: int = quantity("1", min=1, doc="poles per pass; phaseless filtering doubles them")
    bos_angle: float = quantity("rad", gt=0.0, doc="steering angle that marks BOS (5 deg)")
    first_check_delay: float = quantity("s", gt=0.0, doc="first yaw check after COS (1.00 s)")
    first_ratio_max: float = quantity("1", gt=0.0, doc="largest yaw-rate ratio at the first check (0.35)")
    second_check_delay: float = quantity("s", gt=0.0, doc="second yaw check after COS (1.75 s)")
    second_ratio_max: float = quantity("1", gt=0.0, doc="largest yaw-rate ratio at the second check (0.20)")
    lateral_check_delay: float = quantity("s", gt=0.0, doc="lateral displacement check after BOS (1.07 s)")
    lateral_min: float = quantity("m", gt=0.0, doc="smallest lateral displacement (1.83 m, mass <= 3500 kg)")
    sis_target_accel: float = quantity("m/s^2", gt=0.0, doc="SIS: lateral acceleration that defines A (0.3 g)")
    sis_fit_min_accel: float = quantity("m/s^2", min=0.0, doc="SIS: regression window, lower |a_y|")
    sis_fit_max_accel: float = quantity("m/s^2", gt=0.0, doc="SIS: regression window, upper |a_y|")
    sis_angle_resolution: float = quantity("rad", gt=0.0, doc="SIS: A is rounded to this (0.1 deg)")
    check_lateral: bool = dataclasses.field(
        default=True, metadata={"doc": "apply the lateral criterion (runs at 5A and above)"}
    )


@dataclasses.dataclass(frozen=True)
class SineDwellResult:
    """Processed sine-with-dwell run (times in s, yaw rates in rad/s, displacement in m)."""

    bos_s: float
    cos_s: float
    yaw_peak_rad_s: float
    yaw_peak_time_s: float
    first_ratio: float
    second_ratio: float
    lateral_displacement_m: float
    first_ratio_passed: bool
    second_ratio_passed: bool
    lateral_passed: bool

    @property
    def passed(self) -> bool:
        return self.first_ratio_passed and self.second_ratio_passed and self.lateral_passed

    def as_dict(self) -> dict[str, float | bool]:
        """Metric-style names -> values (``fmvss126_`` prefix)."""
        out: dict[str, float | bool] = {f"fmvss126_{k}": v for k, v in dataclasses.asdict(self).items()}
        out["fmvss126_passed"] = self.passed
        return out


def phaseless_lowpass(values: np.ndarray, *, cutoff_hz: float, sample_rate_hz: float, order: int) -> np.ndarray:
    """Butterworth low-pass of ``order`` poles run forward and backward (zero phase, 2 x order
    poles); ``values`` shape (n,) float64 sampled uniformly at ``sample_rate_hz`` (Hz), cutoff in Hz.
    The same bits as scipy.signal.sosfiltfilt of scipy.signal.butter's sections (vehicle.evaluation.lowpass)."""
    return sosfiltfilt(_butterworth(order, cutoff_hz, sample_rate_hz), values)


@functools.cache
def _butterworth(order: int, cutoff_hz: float, sample_rate_hz: float) -> np.ndarray:
    """The low-pass's second-order sections, designed once per filter."""
    sos = butterworth_sos(order, cutoff_hz, sample_rate_hz)
    sos.flags.writeable = False
    return sos


def _interp_crossing(t: np.ndarray, y: np.ndarray, i: int, level: float) -> float:
    """Time between samples i-1 and i where ``y`` crosses ``level``."""
    if i == 0 or y[i] == y[i - 1]:
        return float(t[i])
    w = (level - y[i - 1]) / (y[i] - y[i - 1])
    return float(t[i - 1] + w * (t[i] - t[i - 1]))


def _double_integral(values: np.ndarray, dt: float, start: int, lead_s: float) -> np.ndarray:
    """Trapezoidal double integral of ``values`` (n,) from a time ``lead_s`` before sample
    ``start`` (zero rate and value there; the first part taken at ``values[start]``); zero before."""
    a = values[start:]
    rate = np.empty_like(a)
    rate[0] = a[0] * lead_s
    rate[1:] = rate[0] + np.cumsum(0.5 * (a[1:] + a[:-1]) * dt)
    level = np.empty_like(a)
    level[0] = 0.5 * a[0] * lead_s**2
    level[1:] = level[0] + np.cumsum(0.5 * (rate[1:] + rate[:-1]) * dt)
    out = np.zeros_like(values)
    out[start:] = level
    return out


def process_sine_dwell(
    time_s: np.ndarray,
    steer_wheel_angle_rad: np.ndarray,
    yaw_rate_rad_s: np.ndarray,
    lateral_accel_mps2: np.ndarray,
    params: Fmvss126Params,
) -> SineDwellResult:
    """Score one sine-with-dwell run from uniformly sampled signals of shape (n,).

    Raises ValueError when the signals do not hold a complete maneuver (no BOS, no sign change,
    no COS, or the checks fall after the last sample).
    """
    dt = float(time_s[1] - time_s[0])
    if not np.allclose(np.diff(time_s), dt, rtol=1e-6, atol=1e-12):
        raise ValueError("FMVSS 126 processing needs uniformly sampled signals")
    fs = 1.0 / dt
    steer = phaseless_lowpass(steer_wheel_angle_rad, cutoff_hz=params.steer_cutoff, sample_rate_hz=fs,
                              order=params.filter_order)
    yaw = phaseless_lowpass(yaw_rate_rad_s, cutoff_hz=params.yaw_rate_cutoff, sample_rate_hz=fs,
                            order=params.filter_order)
    ay = phaseless_lowpass(lateral_accel_mps2, cutoff_hz=params.lateral_accel_cutoff, sample_rate_hz=fs,
                           order=params.filter_order)

    over = np.flatnonzero(np.abs(steer) >= params.bos_angle)
    if not over.size:
        raise ValueError(f"the steering angle never reaches {math.degrees(params.bos_angle):g} deg (no BOS)")
    i_bos = int(over[0])
    direction = math.copysign(1.0, steer[i_bos])
    signed_steer = direction * steer
    bos = _interp_crossing(time_s, signed_steer, i_bos, params.bos_angle)

    reversed_ = np.flatnonzero(signed_steer[i_bos:] < 0.0)
    if not reversed_.size:
        raise ValueError("the steering angle never changes sign after BOS")
    i_change = i_bos + int(reversed_[0])
    back = np.flatnonzero(signed_steer[i_change:] >= 0.0)
    if not back.size:
        raise ValueError("the steering angle never returns to zero (no COS)")
    i_cos = i_change + int(back[0])
    cos = _interp_crossing(time_s, signed_steer, i_cos, 0.0)

    counter_yaw = -direction * yaw
    tail = counter_yaw[i_change:]
    peaks = np.flatnonzero((tail[1:-1] >= tail[:-2]) & (tail[1:-1] > tail[2:]) & (tail[1:-1] > 0.0))
    if not peaks.size:
        raise ValueError("no yaw-rate peak after the steering angle changes sign")
    i_peak = i_change + 1 + int(peaks[0])
    peak = float(counter_yaw[i_peak])

    last = float(time_s[-1])
    checks = (cos + params.first_check_delay, cos + params.second_check_delay, bos + params.lateral_check_delay)
    if max(checks) > last:
        raise ValueError(f"the run ends at {last:g} s, before the last FMVSS 126 check at {max(checks):g} s")
    first_ratio = float(np.interp(checks[0], time_s, counter_yaw)) / peak
    second_ratio = float(np.interp(checks[1], time_s, counter_yaw)) / peak

    lateral = _double_integral(ay, dt, i_bos, float(time_s[i_bos]) - bos)
    displacement = direction * float(np.interp(checks[2], time_s, lateral))

    return SineDwellResult(
        bos_s=bos,
        cos_s=cos,
        yaw_peak_rad_s=peak,
        yaw_peak_time_s=float(time_s[i_peak]),
        first_ratio=first_ratio,
        second_ratio=second_ratio,
        lateral_displacement_m=displacement,
        first_ratio_passed=first_ratio <= params.first_ratio_max,
        second_ratio_passed=second_ratio <= params.second_ratio_max,
        lateral_passed=(not params.check_lateral) or displacement >= params.lateral_min,
    )


def slowly_increasing_steer_angle(
    time_s: np.ndarray, steer_wheel_angle_rad: np.ndarray, lateral_accel_mps2: np.ndarray, params: Fmvss126Params
) -> float:
    """SIS: the steering-wheel angle magnitude A (rad) that gives ``sis_target_accel``.

    Both signals (n,) are filtered as for the sine with dwell; the angle is regressed linearly on
    the lateral acceleration over the samples with ``sis_fit_min_accel <= |a_y| <=
    sis_fit_max_accel`` before the peak |a_y|, evaluated at the target and rounded to
    ``sis_angle_resolution``. ValueError when the run never reaches the window's upper end.
    """
    dt = float(time_s[1] - time_s[0])
    fs = 1.0 / dt
    steer = phaseless_lowpass(steer_wheel_angle_rad, cutoff_hz=params.steer_cutoff, sample_rate_hz=fs,
                              order=params.filter_order)
    ay = np.abs(phaseless_lowpass(lateral_accel_mps2, cutoff_hz=params.lateral_accel_cutoff, sample_rate_hz=fs,
                                  order=params.filter_order))
    peak = int(np.argmax(ay))
    if ay[peak] < params.sis_fit_max_accel:
        raise ValueError(f"the lateral acceleration peaks at {ay[peak]:.3g} m/s^2, under the SIS window's "
                         f"upper end {params.sis_fit_max_accel:.3g} m/s^2")
    window = (ay[: peak + 1] >= params.sis_fit_min_accel) & (ay[: peak + 1] <= params.sis_fit_max_accel)
    slope, intercept = np.polyfit(ay[: peak + 1][window], np.abs(steer[: peak + 1][window]), 1)
    angle = slope * params.sis_target_accel + intercept
    return round(angle / params.sis_angle_resolution) * params.sis_angle_resolution
