"""A preallocated buffer of named signals, filled one row per sample without allocation."""

from __future__ import annotations

import math

import numpy as np
from llvmlite import ir
from numba import njit, types
from numba.core import cgutils
from numba.extending import intrinsic

# copy table: a header (rows, runs, first non-finite row and its signal), then one entry per run
_ROWS, _RUNS, _BAD_ROW, _BAD_SIGNAL = range(4)
_HEADER = 4
# a run's entry: source address, destination address of row 0, bytes between rows, bytes, signal, float64
# words, the signal's rows every how many rows (1: each)
_SOURCE, _DESTINATION, _STRIDE, _BYTES, _SIGNAL, _FLOATS, _EVERY = range(7)
_RUN_SIZE = 7


@intrinsic
def _copy_bytes(typingctx, destination, source, count):
    """memcpy(destination, source, count) on int64 addresses."""
    signature = types.void(types.int64, types.int64, types.int64)

    def codegen(context, builder, sig, args):
        byte = ir.IntType(8).as_pointer()
        cgutils.raw_memcpy(builder, builder.inttoptr(args[0], byte), builder.inttoptr(args[1], byte), args[2], 1)
        return context.get_dummy_value()

    return signature, codegen


@intrinsic
def _copy_float(typingctx, destination, source):
    """Copy the float64 at int64 address ``source`` to ``destination``; returns it."""
    signature = types.float64(types.int64, types.int64)

    def codegen(context, builder, sig, args):
        word = ir.DoubleType().as_pointer()
        value = builder.load(builder.inttoptr(args[1], word))
        builder.store(value, builder.inttoptr(args[0], word))
        return value

    return signature, codegen


@njit(cache=True)
def _gather(table, j):
    """Copy every run of the copy table into row ``j`` (a signal kept every k rows: at the rows j
    that k divides, into its row j / k), noting the first non-finite float64 (row, signal) met;
    False (nothing copied) if j is out of range."""
    if not 0 <= j < table[_ROWS]:
        return False
    for r in range(table[_RUNS]):
        run = _HEADER + r * _RUN_SIZE
        source, count = table[run + _SOURCE], table[run + _BYTES]
        row = j
        every = table[run + _EVERY]
        if every != 1:  # no division for the signals kept each row
            if j % every != 0:
                continue
            row = j // every
        destination = table[run + _DESTINATION] + row * table[run + _STRIDE]
        if table[run + _FLOATS]:
            for offset in range(0, count, 8):
                if not math.isfinite(_copy_float(destination + offset, source + offset)) and table[_BAD_ROW] < 0:
                    table[_BAD_ROW] = j
                    table[_BAD_SIGNAL] = table[run + _SIGNAL]
        else:
            _copy_bytes(destination, source, count)
    return True


class SignalBuffer:
    """``n`` preallocated rows of named signals, each row filled by one compiled copy.

    Register sources with :meth:`add_array` (an array its owner updates in place; a scalar as a 0-d
    view), then :meth:`allocate`; :meth:`record` copies every source into one row; :meth:`series`
    gives each signal's rows, shape (rows, *source shape). Each signal has its own array of ``n``
    rows, so only the named elements are kept, once: the series are these arrays (no copy at the
    end), and rows never recorded are never touched (nor resident). :meth:`record` copies the
    sources' bytes from their addresses, taken at :meth:`allocate` (the buffer keeps every source
    alive, and owners update them in place), one run of adjacent bytes at a time, float64 words one
    by one, noting the first non-finite one (:meth:`first_nonfinite`) as it goes.
    """

    def __init__(self, n: int) -> None:
        self.n = n
        self._sources: dict[str, np.ndarray] = {}
        self._arrays: dict[str, np.ndarray] = {}
        self._every: dict[str, int] = {}
        self._names: list[str] = []
        self._table: np.ndarray | None = None

    def add_array(self, name: str, source: np.ndarray, *, every: int = 1) -> None:
        """Record ``source`` (any shape, updated in place by its owner; floats as float64) as ``name``,
        at each row, or at the rows ``every`` divides (row j into its row j / every)."""
        if name in self._sources:
            raise ValueError(f"signal {name!r} is recorded twice")
        if source.dtype.kind == "f" and source.dtype != np.float64:
            raise ValueError(f"signal {name!r}: a float signal is recorded as float64, got {source.dtype}")
        if every < 1:
            raise ValueError(f"signal {name!r}: every = {every}, expected a whole number >= 1")
        self._sources[name] = source
        self._every[name] = every

    def allocate(self) -> None:
        """Fix the layout once every signal is added: each signal's array, and the copy table's runs
        (a source's elements in C order, adjacent ones merged into one run)."""
        self._names = list(self._sources)
        runs: list[tuple[int, int, int, int, int, int, int]] = []
        for s, name in enumerate(self._names):
            source, every = self._sources[name], self._every[name]
            array = self._arrays[name] = np.empty((_kept(self.n, every), *source.shape), dtype=source.dtype)
            itemsize, stride = source.itemsize, array.strides[0]
            floats = int(source.dtype == np.float64)
            offsets = _byte_offsets(source)
            start = 0
            for e in range(1, offsets.size + 1):
                if e == offsets.size or offsets[e] != offsets[e - 1] + itemsize:
                    runs.append((source.ctypes.data + int(offsets[start]), array.ctypes.data + start * itemsize,
                                 stride, (e - start) * itemsize, s, floats, every))
                    start = e
        self._table = np.array([self.n, len(runs), -1, -1] + [v for run in runs for v in run], dtype=np.int64)

    def record(self, j: int) -> None:
        """Copy every source into row ``j`` (IndexError outside 0..n-1)."""
        if not _gather(self._table, j):
            raise IndexError(f"row {j} is outside the buffer's {self.n} rows")

    def copy_table(self) -> np.ndarray:
        """The copy table (int64) that ``_gather(table, j)`` fills row ``j`` from, once allocated
        (for compiled loops that record rows themselves)."""
        if self._table is None:
            raise RuntimeError("allocate() the buffer before taking its copy table")
        return self._table

    def signal(self, name: str, start: int, stop: int) -> np.ndarray:
        """One named signal over its rows start..stop (a view of the buffer)."""
        return self._arrays[name][start:stop]

    def series(self, count: int) -> dict[str, np.ndarray]:
        """Every named signal over the first ``count`` rows (a signal kept every k rows: over those
        of them k divides): the buffer's own arrays, cut (each C-contiguous, none sharing memory
        with another)."""
        return {name: self._arrays[name][:_kept(count, self._every[name])] for name in self._names}

    def first_nonfinite(self, start: int, stop: int) -> tuple[int, str] | None:
        """(row, signal name) of the first non-finite recorded float64 if it is in rows start..stop, or None."""
        row = int(self._table[_BAD_ROW])
        if not start <= row < stop:
            return None
        return row, self._names[int(self._table[_BAD_SIGNAL])]


def _kept(rows: int, every: int) -> int:
    """How many of rows 0..rows-1 a signal kept at the rows ``every`` divides holds."""
    return -(-rows // every)


def _byte_offsets(view: np.ndarray) -> np.ndarray:
    """Byte offset from ``view``'s first element of each of its elements, in C order (flat)."""
    offsets = np.zeros(view.shape, dtype=np.int64)
    for axis, stride in enumerate(view.strides):
        shape = [1] * view.ndim
        shape[axis] = view.shape[axis]
        offsets += (np.arange(view.shape[axis]) * stride).reshape(shape)
    return offsets.reshape(-1)
