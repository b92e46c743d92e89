"""Columns for ``send_columns``, built with little work per call.

``rr.Scalars.columns`` (and the other archetypes' ``columns``) partitions every column afresh (an
array of ones and its running sum) and converts it through rerun's batch classes; a recording sends
some dozens of such columns a window, of one or two lengths and a few widths. Here a column of
``n`` rows of ``k`` scalars (float64) each (an entity with ``k`` instances, one line each) is its
values, row after row, as an arrow array and the offsets 0, k, 2k, .., nk (int32), made once per
length and width: the same arrow array as
``rr.Scalars.columns(scalars=values).partition(lengths=[k] * n).as_arrow_array()``; a column of
vectors (float32: a translation, a quaternion, an arrow) likewise.
"""

from __future__ import annotations

import functools

import numpy as np
import pyarrow as pa
import rerun as rr


class ScalarColumn:
    """One ``Scalars:scalars`` column, ready for ``RecordingStream.send_columns``: ``values`` (n,)
    one scalar a row, or (n, k) ``k`` a row."""

    def __init__(self, values: np.ndarray) -> None:
        values = np.ascontiguousarray(values, dtype=np.float64)
        width = 1 if values.ndim == 1 else int(np.prod(values.shape[1:], dtype=int))
        self._array = pa.ListArray.from_arrays(_offsets(values.shape[0], width),
                                               pa.array(values.reshape(-1), type=pa.float64()))

    def component_descriptor(self) -> rr.ComponentDescriptor:
        return _scalars_descriptor()

    def as_arrow_array(self) -> pa.Array:
        return self._array


class VectorColumn:
    """One column of an archetype's vector component (float32, ``d`` components: e.g.
    ``rr.Transform3D``'s ``translation``, d 3), ready for ``RecordingStream.send_columns``:
    ``values`` (n, d) one vector a row, or (n, k, d) ``k`` a row; the same arrow array as
    ``archetype.columns(component=values)`` partitioned ``k`` a row."""

    def __init__(self, archetype: type, component: str, values: np.ndarray) -> None:
        values = np.ascontiguousarray(values, dtype=np.float32)
        d = values.shape[-1]
        width = 1 if values.ndim == 2 else int(np.prod(values.shape[1:-1], dtype=int))
        self._descriptor, item = _vector_component(archetype, component, d)
        items = pa.FixedSizeListArray.from_arrays(pa.array(values.reshape(-1), type=pa.float32()), type=item)
        self._array = pa.ListArray.from_arrays(_offsets(values.shape[0], width), items)

    def component_descriptor(self) -> rr.ComponentDescriptor:
        return self._descriptor

    def as_arrow_array(self) -> pa.Array:
        return self._array


@functools.cache
def _vector_component(archetype: type, component: str, d: int) -> tuple[rr.ComponentDescriptor, pa.DataType]:
    """The descriptor and item type (a vector of ``d``) of ``archetype``'s ``component``, from a one-row column."""
    (column,) = archetype.columns(**{component: np.zeros((1, d))})
    return column.component_descriptor(), column.as_arrow_array().type.value_type


@functools.cache
def _scalars_descriptor() -> rr.ComponentDescriptor:
    return next(iter(rr.Scalars.columns(scalars=[0.0]))).component_descriptor()


@functools.lru_cache(maxsize=16)
def _offsets(rows: int, width: int) -> pa.Array:
    """Offsets 0, ``width``, .., ``rows * width`` (int32): ``width`` values per row."""
    return pa.array(np.arange(0, rows * width + 1, width, dtype=np.int32))
