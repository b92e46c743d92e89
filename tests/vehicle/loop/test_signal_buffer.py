"""SignalBuffer: views, 0-d views and dtypes come back exactly as recorded."""

import numpy as np
import pytest

from vehicle.loop.signal_buffer import SignalBuffer


class Owner:
    def __init__(self):
        self.state = np.zeros((4, 5))
        self.vector = np.zeros(6)
        self.flags = np.zeros(4, dtype=bool)
        self.scalars = np.zeros(2)
        self.speed = self.scalars[1:2].reshape(())  # a 0-d view, as VehiclePhysics.state_views gives

    @property
    def column(self):
        return self.state[:, 2]


def test_views_of_one_state_come_back_as_recorded():
    owner = Owner()
    buf = SignalBuffer(5)
    buf.add_array("column", owner.state[:, 2])
    buf.add_array("block", owner.state[:, 1:4])
    buf.add_array("head", owner.vector[0:3])
    buf.add_array("flags", owner.flags)
    buf.add_array("speed", owner.speed)
    buf.allocate()
    for j in range(4):
        owner.state[:] = np.arange(20).reshape(4, 5) * (j + 1)
        owner.vector[:] = np.arange(6) - j
        owner.flags[:] = [j % 2 == 0, True, False, j == 3]
        owner.speed[()] = 0.5 * j
        buf.record(j)
    out = buf.series(4)
    for j in range(4):
        state = np.arange(20).reshape(4, 5) * (j + 1)
        np.testing.assert_array_equal(out["column"][j], state[:, 2])
        np.testing.assert_array_equal(out["block"][j], state[:, 1:4])
        np.testing.assert_array_equal(out["head"][j], np.arange(3) - j)
    assert out["flags"].dtype == bool and out["flags"][3].tolist() == [False, True, False, True]
    assert out["speed"].tolist() == [0.0, 0.5, 1.0, 1.5]
    assert out["block"].shape == (4, 4, 3)


def test_first_nonfinite_names_row_and_signal():
    owner = Owner()
    buf = SignalBuffer(4)
    buf.add_array("vector", owner.vector)
    buf.add_array("speed", owner.speed)
    buf.allocate()
    buf.record(0)
    owner.speed[()] = float("nan")
    buf.record(1)
    owner.vector[2] = float("inf")
    buf.record(2)
    assert buf.first_nonfinite(0, 1) is None
    assert buf.first_nonfinite(0, 2) == (1, "speed")
    assert buf.first_nonfinite(0, 3) == (1, "speed")
    with pytest.raises(ValueError, match="twice"):
        buf.add_array("vector", owner.vector)


def test_record_outside_the_rows_raises():
    owner = Owner()
    buf = SignalBuffer(2)
    buf.add_array("vector", owner.vector)
    buf.allocate()
    buf.record(1)
    for j in (2, -1):
        with pytest.raises(IndexError, match="outside"):
            buf.record(j)


def test_series_are_the_buffers_own_arrays_one_per_signal():
    """series() gives each signal its own C-contiguous array, the buffer's (no copy: writing one
    changes what signal() reads of it, and no other signal); 0 rows work."""
    owner = Owner()
    buf = SignalBuffer(6)
    buf.add_array("column", owner.state[:, 2])
    buf.add_array("block", owner.state[:, 1:4])
    buf.add_array("flags", owner.flags)
    buf.add_array("speed", owner.speed)
    buf.add_array("vector", owner.vector)
    buf.allocate()
    written = {name: [] for name in ("column", "block", "flags", "speed", "vector")}
    for j in range(5):
        owner.state[:] = np.sin(np.arange(20.0) + j).reshape(4, 5)
        owner.vector[:] = np.cos(np.arange(6.0) * j)
        owner.flags[:] = [j % 2 == 0, True, False, j == 3]
        owner.speed[()] = 0.25 * j
        buf.record(j)
        for name, source in (("column", owner.state[:, 2]), ("block", owner.state[:, 1:4]), ("flags", owner.flags),
                             ("speed", owner.speed), ("vector", owner.vector)):
            written[name].append(np.array(source))
    out = buf.series(5)
    assert list(out) == ["column", "block", "flags", "speed", "vector"]
    for name, values in out.items():
        expected = np.stack(written[name])  # what the sources held at each record
        assert values.dtype == expected.dtype and values.shape == expected.shape
        assert values.tobytes() == expected.tobytes() and values.flags.c_contiguous
    block = out["block"].copy()
    out["column"][:] = -1.0
    assert out["block"].tobytes() == block.tobytes()
    assert buf.signal("column", 0, 5)[0, 0] == -1.0
    assert {name: values.shape for name, values in buf.series(0).items()} == {
        "column": (0, 4), "block": (0, 4, 3), "flags": (0, 4), "speed": (0,), "vector": (0, 6)}


def test_only_float64_floats_are_recorded():
    with pytest.raises(ValueError, match="float64"):
        SignalBuffer(2).add_array("single", np.zeros(3, dtype=np.float32))


def test_a_signal_kept_every_few_rows_holds_those_rows_only():
    """every=3 over 7 rows: rows 0, 3 and 6 (3 of them, in rows 0..2 of its own); the others
    neither copied nor checked."""
    owner = Owner()
    buf = SignalBuffer(7)
    buf.add_array("head", owner.vector[0:3])
    buf.add_array("sparse", owner.state[1], every=3)
    buf.allocate()
    for j in range(7):
        owner.vector[0] = j
        owner.state[1] = 10.0 * j
        if j == 4:
            owner.state[1, 0] = np.nan  # not kept: not seen
        buf.record(j)
    series = buf.series(7)
    assert series["head"][:, 0].tolist() == list(range(7))
    assert series["sparse"].shape == (3, 5) and series["sparse"][:, 0].tolist() == [0.0, 30.0, 60.0]
    assert buf.first_nonfinite(0, 7) is None
    assert buf.series(4)["sparse"].shape == (2, 5) and buf.series(3)["sparse"].shape == (1, 5)
    with pytest.raises(ValueError, match="every = 0"):
        SignalBuffer(3).add_array("x", owner.vector, every=0)
