"""MuJoCo's profiler switched off while the car steps.

MuJoCo times each stage of every step (``mjData.timer``) by reading the clock some 40 times a step,
~0.5 us of a bare 3.6 us step of this car; nothing here reads those timers. :func:`untimed` gives
MuJoCo a clock that always reads 0 (its ``mjcb_time`` callback, process-wide) for the length of a
``with`` block and puts the one it had back after the last block still open ends: runs in
several threads of one process share it. Timing changes nothing else: the steps' numbers are
the same bit for bit.
"""

from __future__ import annotations

import contextlib
import threading
from typing import Iterator

import mujoco
from numba import cfunc, types


@cfunc(types.float64(), cache=True)
def _zero_clock() -> float:
    return 0.0


_lock = threading.Lock()
_open = 0  # blocks open now
_saved = None  # the callback MuJoCo had before the first of them


@contextlib.contextmanager
def untimed() -> Iterator[None]:
    """MuJoCo's step timers off inside the block (module docstring)."""
    global _open, _saved
    with _lock:
        if _open == 0:
            _saved = mujoco.get_mjcb_time()
            mujoco.set_mjcb_time(_zero_clock.ctypes)
        _open += 1
    try:
        yield
    finally:
        with _lock:
            _open -= 1
            if _open == 0:
                mujoco.set_mjcb_time(_saved)
                _saved = None
