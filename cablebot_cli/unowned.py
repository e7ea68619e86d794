"""Arrays that carry no reference count, for the closed loop's hot path: views of arrays owned elsewhere, and
arrays on the stack of the compiled function that makes them.

numba counts the references to every array with atomic operations on the array's memory record (its meminfo):
each time an array is assigned to a variable, it is counted up, and down when the variable dies. Inlined helpers
make this frequent: every array argument of an inlined call becomes an assignment, and where the helper has
loops or branches the optimiser cannot pair the count away. In the 8-cable kernel that left some 70 atomic
operations per RK4 stage (found with gdb, breaking on NRT_incref/NRT_decref): under perf, NRT_incref and
NRT_decref took 35 % of the compiled code's time (25 % for the ICaSbot).

`unowned(value)` returns the same arrays with no memory record: numba's counting functions return at once for
a null record, so the stage keeps its helpers and pays for no atomic operation. A view owns nothing: whatever
owns the memory must outlive it. The kernel's inputs are owned by its caller for the whole call; the buffers the
kernel allocates on the heap are kept alive by passing them to `keep_alive` after its last use of their views.

`stack_empty(shape, dtype)` and `stack_zeros(shape, dtype)` make an array of a compile-time shape in the stack
frame of the compiled function that calls them, also with no memory record: no allocation, nothing to free, and
the optimiser sees every access to memory nothing else can reach, so that it keeps small buffers in registers.
Such an array lives until that function returns: it must not be returned or kept beyond the call (an inlined
helper's call is its caller's, so a helper with `inline="always"` may make one for its caller). Each call site
has one piece of stack, made once on entry to the function: a call inside a loop gives the same memory each
time round, and the stack does not grow.
"""

import math
from typing import Any

from llvmlite import ir
from numba.core import cgutils, types
from numba.core.errors import TypingError
from numba.extending import intrinsic
from numba.np.arrayobj import populate_array


_MEMINFO, _PARENT = 0, 1
"""Positions of the memory record and the parent object in numba's array struct (numba.core.datamodel)."""


def _is_unownable(value_type: types.Type) -> bool:
    """Arrays, and tuples whose items are arrays, numbers, booleans, None or such tuples (nothing else that numba
    counts: those would be handed on uncounted)."""
    if isinstance(value_type, (types.Array, types.Number, types.Boolean, types.NoneType)):
        return True
    return isinstance(value_type, types.BaseTuple) and all(_is_unownable(item) for item in value_type)


def _unowned_value(context: Any, builder: Any, value_type: types.Type, value: Any) -> Any:
    if isinstance(value_type, types.Array):
        # The array's struct with its first two members, the memory record and the Python parent, set to null.
        for member in (_MEMINFO, _PARENT):
            value = builder.insert_value(value, cgutils.get_null_value(value.type.elements[member]), member)
        return value
    if isinstance(value_type, types.BaseTuple):
        for index, item_type in enumerate(value_type):
            item = _unowned_value(context, builder, item_type, builder.extract_value(value, index))
            value = builder.insert_value(value, item, index)
    return value


@intrinsic
def unowned(typing_context: Any, value: types.Type) -> Any:
    """`value` (an array, or a tuple or NamedTuple of arrays and scalars, nested) with every array a view of the
    same memory, shape and strides that has no memory record: numba does not count references to it."""
    if not _is_unownable(value):
        return None

    def codegen(context: Any, builder: Any, signature: Any, arguments: Any) -> Any:
        return _unowned_value(context, builder, value, arguments[0])

    return value(value), codegen


@intrinsic
def keep_alive(typing_context: Any, owners: types.Type) -> Any:
    """Hold `owners` (anything, e.g. a tuple of arrays) until this call and compile to nothing: a variable lives
    until its last use, and an unowned view of its memory does not keep it. (A call to an intrinsic is not
    removed as dead code, and an intrinsic needs no compile of its own.)"""

    def codegen(context: Any, builder: Any, signature: Any, arguments: Any) -> Any:
        return context.get_dummy_value()

    return types.none(owners), codegen


def _literal_shape(function: str, shape: types.Type) -> tuple[int, ...]:
    """The dimensions of a stack array's shape: an integer or a tuple of integers known when compiling (literal
    ints, or sizes the kernel has as literal types); anything else cannot size a stack frame."""
    items = shape.types if isinstance(shape, types.BaseTuple) else (shape,)
    if not items or not all(isinstance(item, types.IntegerLiteral) and item.literal_value >= 0 for item in items):
        raise TypingError(
            f"{function}: the shape must be a non-negative integer or a tuple of them known when compiling "
            f"(a literal, or a size the function has as a literal type); got {shape}"
        )
    return tuple(item.literal_value for item in items)


def _stack_array(function: str, shape: types.Type, dtype: types.Type, zero_fill: bool) -> Any:
    """The typing and code of `stack_empty` / `stack_zeros`: a C-contiguous array of `dtype` (a NumPy scalar
    type such as np.float64) on the caller's stack, filled with zeros at the call if `zero_fill`."""
    dimensions = _literal_shape(function, shape)
    if not isinstance(dtype, types.NumberClass):
        raise TypingError(f"{function}: the dtype must be a NumPy number type such as np.float64; got {dtype}")
    array_type = types.Array(dtype.dtype, len(dimensions), "C")

    def codegen(context: Any, builder: Any, signature: Any, arguments: Any) -> Any:
        element = context.get_data_type(array_type.dtype)
        # One LLVM array, so that the fill (once on entry, and at the call for `stack_zeros`) covers all of it.
        storage = cgutils.alloca_once(builder, ir.ArrayType(element, math.prod(dimensions)), zfill=zero_fill)
        itemsize = context.get_abi_sizeof(element)
        strides = [itemsize * math.prod(dimensions[axis + 1 :]) for axis in range(len(dimensions))]  # C order
        array = context.make_array(array_type)(context, builder)
        populate_array(
            array,
            data=builder.bitcast(storage, element.as_pointer()),
            shape=[context.get_constant(types.intp, size) for size in dimensions],
            strides=[context.get_constant(types.intp, size) for size in strides],
            itemsize=context.get_constant(types.intp, itemsize),
            meminfo=None,
        )
        return array._getvalue()

    return array_type(shape, dtype), codegen


@intrinsic
def stack_empty(typing_context: Any, shape: types.Type, dtype: types.Type) -> Any:
    """A C-contiguous array of `shape` (known when compiling) and `dtype` on the calling function's stack, its
    contents unspecified at the call (module docstring: how long it lives)."""
    return _stack_array("stack_empty", shape, dtype, zero_fill=False)


@intrinsic
def stack_zeros(typing_context: Any, shape: types.Type, dtype: types.Type) -> Any:
    """As `stack_empty`, filled with zeros at each call."""
    return _stack_array("stack_zeros", shape, dtype, zero_fill=True)
