"""Array views that carry no reference count, for the closed loop's hot path.

numba counts the references to every array with atomic operations on the array's memory record (its meminfo):
each time an array is assigned to a variable, it is counted up, and down when the variable dies. Inlined helpers
make this frequent: every array argument of an inlined call becomes an assignment, and where the helper has
loops or branches the optimiser cannot pair the count away. In the 8-cable kernel that left some 70 atomic
operations per RK4 stage (found with gdb, breaking on NRT_incref/NRT_decref): under perf, NRT_incref and
NRT_decref took 35 % of the compiled code's time (25 % for the ICaSbot).

`unowned(value)` returns the same arrays with no memory record: numba's counting functions return at once for
a null record, so the stage keeps its helpers and pays for no atomic operation. A view owns nothing: whatever
owns the memory must outlive it. The kernel's inputs are owned by its caller for the whole call; the buffers the
kernel allocates are kept alive by passing them to `keep_alive` after its last use of their views.
"""

from typing import Any

from numba.core import cgutils, types
from numba.extending import intrinsic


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
