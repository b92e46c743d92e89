"""Driver profiles and the pure-pursuit follower against their closed forms."""

import math

import numpy as np
import pytest

from vehicle.loop.driver import (
    ConstantSteer,
    DecelerationStep,
    NoBrake,
    NoSteer,
    PathSteer,
    PressureRamp,
    PressureStep,
    RampSteer,
    SineDwellSteer,
    SineSteer,
    SpeedControl,
    StepSteer,
    TableSteer,
    read_steer_table,
)
from wheelbrake.foundation.parameters import ParameterError


def test_sine_with_dwell_shape():
    f, dwell, a = 0.7, 0.5, math.radians(90.0)
    s = SineDwellSteer(start=1.0, amplitude=a, frequency=f, dwell=dwell)
    assert s.value(1.0) == 0.0
    assert s.value(1.0 + 0.25 / f) == pytest.approx(a)
    assert s.value(1.0 + 0.5 / f) == pytest.approx(0.0, abs=1e-12)
    for local in (0.75 / f, 0.75 / f + dwell / 2, 0.75 / f + dwell):
        assert s.value(1.0 + local) == pytest.approx(-a)
    assert s.value(1.0 + 0.75 / f + dwell + 1e-6) == pytest.approx(-a, rel=1e-6)  # continuous
    assert s.end_s == pytest.approx(1.0 + 1 / f + dwell)
    assert s.value(s.end_s - 1e-9) == pytest.approx(0.0, abs=1e-7) and s.value(s.end_s + 0.1) == 0.0


def test_ramp_step_and_table():
    ramp = RampSteer(start=1.0, rate=math.radians(13.5), limit=math.radians(270.0))
    assert ramp.value(3.0) == pytest.approx(math.radians(27.0))
    assert ramp.value(100.0) == pytest.approx(math.radians(270.0))
    step = StepSteer(start=0.5, angle=-0.4, rise_time=0.2)
    assert step.value(0.6) == pytest.approx(-0.2) and step.value(2.0) == -0.4
    table = TableSteer(time=(0.0, 1.0, 3.0), angle=(0.0, 1.0, -1.0))
    assert table.value(0.5) == 0.5 and table.value(2.0) == pytest.approx(0.0) and table.value(9.0) == -1.0
    with pytest.raises(ValueError):
        TableSteer(time=(0.0, 0.0), angle=(1.0, 2.0))


def test_steer_table_csv(tmp_path):
    good = tmp_path / "steer.csv"
    good.write_text("time_s,steer_deg\n0,0\n1,90\n")
    assert read_steer_table(good).value(0.5) == pytest.approx(math.radians(45.0))
    bad = tmp_path / "bad.csv"
    bad.write_text("time_s,steer_deg\n0,0\n1,x\n")
    with pytest.raises(ParameterError, match="line 3"):
        read_steer_table(bad)


def test_pedal_profiles_and_speed_hold():
    step = PressureStep(start=1.0, pressure=1e7, rise_time=0.1)
    assert step.value(0.99) == 0.0 and step.value(1.05) == pytest.approx(5e6) and step.value(5.0) == 1e7
    ramp = PressureRamp(start=0.0, rate=1e6, pressure=3e6)
    assert ramp.value(2.0) == pytest.approx(2e6) and ramp.value(10.0) == 3e6
    hold = SpeedControl(mode="hold", until=5.0, throttle=0.0, rate=0.0)
    assert hold.active(1.0, brake_onset_s=2.0) and not hold.active(2.5, brake_onset_s=2.0)
    assert not hold.active(5.0, brake_onset_s=math.inf)
    assert not SpeedControl(mode="coast", until=5.0, throttle=0.0, rate=0.0).active(1.0, brake_onset_s=math.inf)
    assert hold.active_until_s(2.0) == 2.0 and hold.active_until_s(math.inf) == 5.0
    assert SpeedControl(mode="coast", until=5.0, throttle=0.0, rate=0.0).active_until_s(math.inf) == -math.inf


def test_pure_pursuit_closed_form_and_sign():
    path = PathSteer(x=(0.0, 1000.0), y=(2.0, 2.0), lookahead_time=1.0, min_lookahead=5.0)
    L, ratio, v = 2.857, 16.0, 20.0
    angle = path.steer(x=0.0, y=0.0, yaw=0.0, speed=v, wheelbase=L, steering_ratio=ratio)
    ld = math.hypot(20.0, 2.0)
    assert angle == pytest.approx(ratio * math.atan(2 * L * (2.0 / ld) / ld))
    assert angle > 0.0  # path to the left -> steer left
    on_path = path.steer(x=10.0, y=2.0, yaw=0.0, speed=v, wheelbase=L, steering_ratio=ratio)
    assert on_path == pytest.approx(0.0, abs=1e-12)
    slow = path.steer(x=0.0, y=0.0, yaw=0.0, speed=1.0, wheelbase=L, steering_ratio=ratio)
    assert slow == pytest.approx(ratio * math.atan(2 * L * 2.0 / (math.hypot(5.0, 2.0) ** 2)))


def test_pure_pursuit_on_a_circle_steers_the_ackermann_angle():
    """On a circle of radius R, heading along it, the target l_d ahead on the arc is seen at half the arc's
    angle, alpha = l_d / (2R), across the chord 2R sin(alpha): delta = atan(2L sin(alpha) / chord) =
    atan(L / R) whatever the look-ahead. The polygon wraps round (closed) from its last point."""
    radius, L, ratio = 30.0, 2.857, 16.0
    theta = np.radians(np.arange(0.0, 360.0, 0.5))
    path = PathSteer(x=tuple(radius * np.sin(theta)), y=tuple(radius - radius * np.cos(theta)), lookahead_time=0.8,
                     min_lookahead=6.0, closed=True)
    for heading in (0.0, 2.0, 6.1):  # the last at 349.5 deg: the target lies past the closing segment
        x, y = radius * math.sin(heading), radius - radius * math.cos(heading)
        angle = path.steer(x=x, y=y, yaw=heading, speed=15.0, wheelbase=L, steering_ratio=ratio)
        assert angle == pytest.approx(ratio * math.atan(L / radius), rel=2e-3)
    on_circle = (radius * math.sin(1.0), radius - radius * math.cos(1.0))
    assert path.point_at(path.nearest_arc(*on_circle)) == pytest.approx(on_circle, abs=1e-3)
    assert path.nearest_arc(*on_circle) == pytest.approx(radius * 1.0, rel=1e-4)
    # an open path runs on straight past its last point
    line = PathSteer(x=(0.0, 10.0), y=(0.0, 10.0), lookahead_time=1.0, min_lookahead=5.0)
    assert line.point_at(math.hypot(10.0, 10.0) + 5.0) == pytest.approx((10.0 + 5.0 / math.sqrt(2.0),) * 2)
    with pytest.raises(ValueError, match="differ"):
        PathSteer(x=(0.0, 0.0, 1.0), y=(0.0, 0.0, 1.0), lookahead_time=1.0, min_lookahead=5.0)


def test_deceleration_demand_becomes_pressure_through_the_brake_gain():
    demand = DecelerationStep(start=0.5, deceleration=4.0, rise_time=0.2)
    step = demand.as_pressure(mass_kg=2000.0, rolling_radius_m=0.35, torque_per_pa_sum=1e-3)
    # m a = sum(k_i P) / R  ->  P = m a R / sum(k_i)
    assert step.pressure == pytest.approx(2000.0 * 4.0 * 0.35 / 1e-3)
    assert step.start == 0.5 and step.rise_time == 0.2 and step.onset_s == 0.5


@pytest.mark.parametrize("profile", [
    NoSteer(), ConstantSteer(angle=0.3),
    RampSteer(start=1.0, rate=-math.radians(13.5), limit=math.radians(270.0)),
    StepSteer(start=0.5, angle=-0.4, rise_time=0.2), StepSteer(start=0.5, angle=0.4, rise_time=0.0),
    SineSteer(start=0.25, amplitude=0.7, frequency=0.5, cycles=2.5),
    SineDwellSteer(start=1.0, amplitude=math.radians(141.0), frequency=0.7, dwell=0.5),
    TableSteer(time=(0.2, 1.0, 3.0, 3.5), angle=(0.1, 1.0, -1.0, 0.25)),
    NoBrake(), PressureStep(start=1.0, pressure=1e7, rise_time=0.1), PressureStep(start=1.0, pressure=1e7, rise_time=0.0),
    PressureRamp(start=0.5, rate=1e6, pressure=3e6),
], ids=lambda p: type(p).__name__)
def test_values_at_many_times_are_value_at_each_bit_for_bit(profile):
    """The compiled loop tabulates the driver's ticks with ``values``: the very numbers of ``value``,
    at the ticks' times (k dt) and at every boundary of the profile."""
    ticks = np.arange(0, 12_000, 3) * 1e-3
    edges = np.array([0.0, 0.2, 0.25, 0.5, 0.7, 1.0, 1.1, 3.0, 3.5, 1.0 + 0.75 / 0.7, 1.0 + 0.75 / 0.7 + 0.5,
                      1.0 + 1 / 0.7 + 0.5, 5.25, 100.0])
    for times in (ticks, edges):
        expected = np.array([profile.value(float(t)) for t in times])
        assert profile.values(times).tobytes() == expected.tobytes()
