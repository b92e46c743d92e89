"""Atomic file output (wheelbrake.foundation.atomic): the target holds the old file or the whole new
one, never a part, and no temporary file stays behind."""

import os
import threading

import pytest

from wheelbrake.foundation import atomic
from wheelbrake.foundation.atomic import atomic_path


def _removals_done():
    for thread in threading.enumerate():
        if thread.name == "old file removal":
            thread.join()


def _names(folder):
    return sorted(p.name for p in folder.iterdir())


@pytest.mark.parametrize("can_swap", [True, False])
def test_a_new_file_takes_the_place_of_the_old_one(tmp_path, monkeypatch, can_swap):
    if not can_swap:
        monkeypatch.setattr(atomic, "swapped", lambda new, target: False)
    target = tmp_path / "run.rrd"
    target.write_bytes(b"old" * 1000)
    with atomic_path(target) as tmp:
        tmp.write_bytes(b"new")
        assert target.read_bytes() == b"old" * 1000  # nothing changes until the block ends
    assert target.read_bytes() == b"new"
    umask = os.umask(0)
    os.umask(umask)
    assert target.stat().st_mode & 0o777 == 0o666 & ~umask
    _removals_done()
    assert _names(tmp_path) == ["run.rrd"]


def test_swapped_exchanges_two_files(tmp_path):
    if atomic._RENAMEAT2 is None:
        pytest.skip("no renameat2 on this system")
    a, b = tmp_path / "a", tmp_path / "b"
    a.write_text("a")
    b.write_text("b")
    assert atomic.swapped(a, b)
    assert (a.read_text(), b.read_text()) == ("b", "a")
    assert not atomic.swapped(a, tmp_path / "missing")  # a failed swap changes nothing
    assert a.read_text() == "b"


def test_a_new_target_is_created(tmp_path):
    target = tmp_path / "deeper" / "result.json"
    atomic.write_text(target, "{}")
    assert target.read_text() == "{}"
    assert _names(target.parent) == ["result.json"]


def test_an_error_leaves_the_old_file_and_no_temporary_file(tmp_path):
    target = tmp_path / "run.rrd"
    target.write_bytes(b"old")
    with pytest.raises(KeyError), atomic_path(target) as tmp:
        tmp.write_bytes(b"part")
        raise KeyError("interrupted")
    assert target.read_bytes() == b"old"
    assert _names(tmp_path) == ["run.rrd"]


def test_where_no_thread_can_start_the_old_file_goes_at_once(tmp_path, monkeypatch):
    if atomic._RENAMEAT2 is None:
        pytest.skip("no renameat2 on this system")

    def refused(*args, **kwargs):
        raise RuntimeError("can't create new thread at interpreter shutdown")

    monkeypatch.setattr(threading.Thread, "start", refused)
    target = tmp_path / "run.rrd"
    target.write_text("old")
    atomic.write_text(target, "new")
    assert target.read_text() == "new"
    assert _names(tmp_path) == ["run.rrd"]
