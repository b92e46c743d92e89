"""Degraded mode: a failed corner's force moves to its side's other axle; asymmetry is limited."""

import numpy as np
import pytest

from stability.degraded import DegradedMode

GRIP = {"friction": np.ones(4), "load_n": np.full(4, 20000.0)}  # grip not limiting


def _moment(pressure, vehicle):
    side = np.array([1, -1, 1, -1]) * vehicle.half_track
    force = pressure * np.array(vehicle.brake_torque_per_pa) / vehicle.rolling_radius
    return float(np.dot(side, force))


def test_no_fault_leaves_the_base_brake_alone(default_params, vehicle_data):
    mode = DegradedMode(default_params.degraded, vehicle_data)
    base = np.array([100e5, 100e5, 40e5, 40e5])
    out = mode.update(base, fault=np.zeros(4, bool), measured_pa=base, **GRIP)
    np.testing.assert_array_equal(out, base)
    assert not mode.degraded.any()


def test_front_left_failure_moves_its_force_to_the_rear_left(default_params, vehicle_data):
    p = default_params.degraded
    mode = DegradedMode(p, vehicle_data)
    base = np.array([100e5, 100e5, 40e5, 40e5])
    fault = np.array([True, False, False, False])
    out = mode.update(base, fault=fault, measured_pa=np.zeros(4), **GRIP).copy()
    gain = np.array(vehicle_data.brake_torque_per_pa)
    # the rear-left is asked for the failed front-left's torque on top of its own
    assert out[2] == pytest.approx(40e5 + p.redistribution_share * 100e5 * gain[0] / gain[2])
    actual = out.copy()
    actual[0] = 0.0  # the failed corner gives nothing
    assert abs(_moment(actual, vehicle_data)) <= p.max_asymmetric_yaw_moment
    assert mode.degraded[0]


def test_without_redistribution_the_strong_side_is_cut_to_the_moment_limit(make_params, vehicle_data):
    p = make_params(degraded={"redistribution_share": 0.0}).degraded
    mode = DegradedMode(p, vehicle_data)
    base = np.array([100e5, 100e5, 40e5, 40e5])
    out = mode.update(base, fault=np.array([True, False, False, False]), measured_pa=np.zeros(4), **GRIP).copy()
    actual = out.copy()
    actual[0] = 0.0
    assert _moment(actual, vehicle_data) == pytest.approx(-p.max_asymmetric_yaw_moment, rel=1e-9)
    assert out[2] == 40e5  # the weak side keeps its brake
    assert out[1] / 100e5 == pytest.approx(out[3] / 40e5)  # the strong side scaled as a whole
    assert mode.asymmetric_moment[0] == pytest.approx(-p.max_asymmetric_yaw_moment)


def test_redistribution_stops_at_the_partner_wheels_grip(default_params, vehicle_data):
    mode = DegradedMode(default_params.degraded, vehicle_data)
    base = np.array([100e5, 100e5, 40e5, 40e5])
    friction, load = np.full(4, 0.8), np.array([6000.0, 6000.0, 2500.0, 2500.0])
    out = mode.update(base, fault=np.array([True, False, False, False]), measured_pa=np.zeros(4),
                      friction=friction, load_n=load)
    rear_force = out[2] * vehicle_data.brake_torque_per_pa[2] / vehicle_data.rolling_radius
    assert rear_force == pytest.approx(0.8 * 2500.0)


def test_after_abs_the_moment_of_all_commands_is_limited_unless_esc_asks_for_it(default_params, vehicle_data):
    p = default_params.degraded
    mode = DegradedMode(p, vehicle_data)
    fault = np.array([True, False, False, False])
    measured = np.array([30e5, 0.0, 0.0, 0.0])  # the failed corner still gives 30 bar
    # ABS held the rear-left far below its redistributed request: the right side is now stronger
    command = np.array([150e5, 80e5, 20e5, 40e5])
    actual = command.copy()
    actual[0] = measured[0]
    assert _moment(actual, vehicle_data) < -p.max_asymmetric_yaw_moment
    limited = command.copy()
    mode.limit_command(limited, fault=fault, measured_pa=measured, esc_moment_nm=0.0, **GRIP)
    actual = limited.copy()
    actual[0] = measured[0]
    assert _moment(actual, vehicle_data) == pytest.approx(-p.max_asymmetric_yaw_moment)
    assert limited[0] == command[0] and limited[2] == command[2]  # only the strong side's healthy wheels
    assert limited[1] / command[1] == pytest.approx(limited[3] / command[3]) and limited[1] < command[1]
    # an ESC demand towards the stronger side widens the limit by that demand
    widened = command.copy()
    mode.limit_command(widened, fault=fault, measured_pa=measured, esc_moment_nm=-2000.0, **GRIP)
    actual = widened.copy()
    actual[0] = measured[0]
    assert _moment(actual, vehicle_data) == pytest.approx(-p.max_asymmetric_yaw_moment - 2000.0)
    assert widened[1] > limited[1]
    # no fault: the commands are left alone
    untouched = command.copy()
    mode.limit_command(untouched, fault=np.zeros(4, bool), measured_pa=measured, esc_moment_nm=0.0, **GRIP)
    np.testing.assert_array_equal(untouched, command)
