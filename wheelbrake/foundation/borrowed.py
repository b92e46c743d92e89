"""Arrays borrowed by a compiled kernel for the length of one call: no reference counting inside.

numba counts references to every array a kernel touches: taking a row (``state[i]``), a slice, a
member of a tuple or passing an array to another kernel adds one and drops it again, each an atomic
increment or decrement of the array's counter (~5-10 ns). A loop step of the car, its tires, the
actuator bank and the ECU made ~460 of them a step, a fifth of its time. An array whose
counter is missing (a null ``meminfo``, as numba.carray makes from a raw pointer) is counted by a
test and a jump instead. :func:`borrowed` gives such views of every array in a value (an array, or
a tuple or NamedTuple of them, nested to any depth; other members as they are): the same data,
shape and strides, so the kernel computes the very same numbers.

Only for the length of the call that borrows them: the caller's arrays keep the memory alive (as
the arguments of a call from Python do), and a borrowed array must not be returned or stored where
it outlives the call.
"""

from __future__ import annotations

from llvmlite import ir
from numba import types
from numba.extending import intrinsic


def _borrow(context, builder, typ, value):
    """``value`` of numba type ``typ`` with each of its arrays' meminfo and parent set to null."""
    if isinstance(typ, types.Array):
        array = context.make_array(typ)(context, builder, value)
        array.meminfo = ir.Constant(array.meminfo.type, None)
        array.parent = ir.Constant(array.parent.type, None)
        return array._getvalue()
    if isinstance(typ, types.BaseTuple):
        out = value
        for i, member in enumerate(typ):
            out = builder.insert_value(out, _borrow(context, builder, member, builder.extract_value(value, i)), i)
        return out
    return value


@intrinsic
def borrowed(typingctx, value):
    """``value`` (an array, or a possibly nested tuple holding arrays) with every array borrowed
    (module docstring); the same numba type."""

    def codegen(context, builder, signature, args):
        return _borrow(context, builder, signature.args[0], args[0])

    return value(value), codegen
