"""Borrowed arrays in a kernel: the same memory, shape and strides as the arrays they borrow, in
nested tuples and NamedTuples too, the other members as they were."""

from typing import NamedTuple

import numpy as np
from numba import njit

from wheelbrake.foundation.borrowed import borrowed


class Pair(NamedTuple):
    table: np.ndarray
    count: int


@njit
def _write_through(value):
    """Add 1 to each array of ``value`` = (vector, (Pair, matrix column), 2.5) through its
    borrowed views; returns what the kernel reads of them."""
    vector, (pair, column), scale = borrowed(value)
    p = Pair(*pair)
    for i in range(vector.shape[0]):
        vector[i] += 1.0
    for i in range(p.table.shape[0]):
        for j in range(p.table.shape[1]):
            p.table[i, j] += 1.0
    column[1] += 1.0
    return vector.sum(), p.table.shape, p.table.strides, column.strides, p.count, scale


def test_borrowed_arrays_are_the_arrays_they_borrow():
    vector, table = np.arange(3.0), np.zeros((2, 3))
    matrix = np.zeros((3, 4))
    total, shape, strides, column_strides, count, scale = _write_through(
        (vector, (tuple(Pair(table, 7)), matrix[:, 2]), 2.5))
    assert vector.tolist() == [1.0, 2.0, 3.0] and total == 6.0
    assert (table == 1.0).all() and shape == (2, 3) and strides == table.strides
    assert matrix[1, 2] == 1.0 and matrix.sum() == 1.0 and column_strides == (32,)
    assert count == 7 and scale == 2.5
