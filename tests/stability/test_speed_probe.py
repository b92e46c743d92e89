"""Reference-speed probes: schedule, alternation, held pressure, and when they stay off."""

import numpy as np
import pytest

from stability.speed_probe import RL, RR, SpeedProbe

DT = 5e-3


def _probe(params):
    return SpeedProbe(params.speed_probe, dt=DT, min_speed=params.antilock.min_speed,
                      braking_threshold=params.distribution.braking_threshold)


def _schedule(probe, n, **changes):
    kwargs = dict(abs_active=np.ones(4, bool), command_pa=np.array([100e5, 100e5, 40e5, 30e5]),
                  speed_mps=20.0, fault=np.zeros(4, bool), esc_pa=np.zeros(4))
    kwargs.update(changes)
    return np.array([probe.schedule(**kwargs).copy() for _ in range(n)])


def test_probes_alternate_between_the_rear_wheels_for_their_duration(default_params):
    p = default_params.speed_probe
    probe = _probe(default_params)
    flags = _schedule(probe, int(round(2 * p.period / DT)))
    per_probe = int(round(p.duration / DT))
    first, second = flags[: int(round(p.period / DT))], flags[int(round(p.period / DT)):]
    assert first[:, RL].sum() == per_probe and not first[:, RR].any()
    assert second[:, RR].sum() == per_probe and not second[:, RL].any()
    assert not flags[:, :2].any()  # never a front wheel


def test_the_probed_wheel_is_held_at_its_fraction(default_params):
    probe = _probe(default_params)
    _schedule(probe, 1)
    command = np.array([100e5, 100e5, 40e5, 30e5])
    probe.apply(command)
    assert command[RL] == pytest.approx(default_params.speed_probe.pressure_fraction * 40e5)
    assert command[RR] == 30e5 and command[0] == 100e5


@pytest.mark.parametrize("changes", [
    {"fault": np.array([True, False, False, False])},
    {"esc_pa": np.array([0.0, 0.0, 20e5, 20e5])},  # ESC braking both rear wheels
    {"abs_active": np.zeros(4, bool)},
    {"speed_mps": 1.0},
])
def test_no_probe_when_it_could_hurt_or_is_not_needed(default_params, changes):
    assert not _schedule(_probe(default_params), 100, **changes).any()


def test_a_wheel_esc_brakes_is_not_probed_the_other_one_is(default_params):
    flags = _schedule(_probe(default_params), 5, esc_pa=np.array([0.0, 0.0, 20e5, 0.0]))
    assert flags[:, RR].all() and not flags[:, RL].any()
