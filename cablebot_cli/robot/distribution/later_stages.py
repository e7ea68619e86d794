"""The distribution's later stages (the package docstring) behind one C entry point, which the kernel calls by its
address: the closed-form method, and the quadratic method after its minimum-norm start (the dual Newton iteration
and the least-squares fallback).

Why by address: numba links the code of every compiled function a function calls into the caller's own machine
code module and optimises and emits all of it again there. The later stages are most of the distribution's code
(three quarters of an m > n kernel's module) and run only when some bound is active, yet the kernel's first
compile re-optimised them, and waited for them to be compiled first. Called through a pointer the kernel
never sees their code: it compiles without them, and the process that runs it compiles (or loads) them once, in
their own module, with `address()`. The numbers are the same: the same compiled functions run, on the same
arrays.

The entry point takes the arrays' data pointers and the sizes (C has no arrays): jacobian (m×n) and the workspace's
normal matrix (n×n) in C order, the n- and m-vectors contiguous, and returns (feasible, binding cable, bound) in a
3-vector of int64.
"""

from typing import Any

import numpy as np
from llvmlite import ir
from numba import carray, types
from numba.core import cgutils
from numba.core.errors import TypingError
from numba.extending import intrinsic

from cablebot_cli.jit import announce_compile_of, compiled_c_callback, compiled_inline, mark_compiled_code_cached
from cablebot_cli.robot.distribution.closed_form import closed_form_into
from cablebot_cli.robot.distribution.common import DISTRIBUTION_CLOSED_FORM, DistributionWorkspace
from cablebot_cli.robot.distribution.quadratic import quadratic_from_start_into
from cablebot_cli.unowned import stack_empty

_DATA = types.CPointer(types.float64)
_C_SIGNATURE = types.void(
    types.int64,  # method: DISTRIBUTION_QUADRATIC or DISTRIBUTION_CLOSED_FORM
    _DATA, _DATA, _DATA, _DATA, _DATA,  # jacobian (m×n), force (n), lower, upper, weights (m)
    types.int64, types.int64,  # crossed cable, start (quadratic: `minimum_norm_start_into`'s code)
    _DATA, _DATA, _DATA, _DATA, _DATA,  # the workspace: normal matrix (n×n), target, multiplier, residual, step (n)
    _DATA,  # tensions (m), in and out
    types.int64, types.int64,  # m cables, n DOFs
    types.CPointer(types.int64),  # outcome (3): feasible (1/0), binding cable, bound
)


def _later_stages(
    method: int, jacobian_data: Any, force_data: Any, lower_data: Any, upper_data: Any, weights_data: Any,
    crossed_cable: int, start: int, normal_matrix_data: Any, target_data: Any, multiplier_data: Any,
    residual_data: Any, step_data: Any, tensions_data: Any, cable_count: int, dof_count: int, outcome_data: Any,
) -> None:
    """The C entry point's body (`_C_SIGNATURE`): the arrays back from their pointers, then the stage."""
    jacobian = carray(jacobian_data, (cable_count, dof_count))
    force = carray(force_data, dof_count)
    lower, upper = carray(lower_data, cable_count), carray(upper_data, cable_count)
    weights, tensions = carray(weights_data, cable_count), carray(tensions_data, cable_count)
    work = DistributionWorkspace(
        carray(normal_matrix_data, (dof_count, dof_count)), carray(target_data, dof_count),
        carray(multiplier_data, dof_count), carray(residual_data, dof_count), carray(step_data, dof_count), 0,
    )
    outcome = carray(outcome_data, 3)
    if method == DISTRIBUTION_CLOSED_FORM:
        feasible, cable, bound = closed_form_into(jacobian, force, lower, upper, work, tensions)
    else:
        feasible, cable, bound = quadratic_from_start_into(
            jacobian, force, lower, upper, weights, crossed_cable, start, work, tensions
        )
    outcome[0] = 1 if feasible else 0
    outcome[1] = cable
    outcome[2] = bound


_entry_point: list = []
_CACHED_AS = "later-stages"
"""The name the entry point is recorded under once cached (`jit.mark_compiled_code_cached`)."""
_DESCRIPTION = "the tension distribution of robots with more cables than DOFs"
"""What the compile notice names (one compile serves every robot size)."""


def address() -> int:
    """The address of the later stages' entry point in this process, compiled (or loaded from the cache) at the
    first call. A process that only compiles the kernel never needs it. A compile gives the command's notice,
    if it has not been given (`jit.notify_before_compiling`): a first run interrupted once its kernel was cached
    would otherwise compile these for 10–20 s in silence."""
    if not _entry_point:
        announce_compile_of(_CACHED_AS, _DESCRIPTION)
        _entry_point.append(compiled_c_callback(_C_SIGNATURE)(_later_stages))
        mark_compiled_code_cached(_CACHED_AS)
    return _entry_point[0].address


_VECTOR, _MATRIX = types.Array(types.float64, 1, "C"), types.Array(types.float64, 2, "C")
_ARRAY_ARGUMENTS = {2: _MATRIX, 3: _VECTOR, 4: _VECTOR, 5: _VECTOR, 6: _VECTOR, 9: _MATRIX, 10: _VECTOR,
                    11: _VECTOR, 12: _VECTOR, 13: _VECTOR, 14: _VECTOR, 15: types.Array(types.int64, 1, "C")}
"""Positions and types of the array arguments of `_call_at`; the others are integers."""
_ARGUMENT_NAMES = ("address", "method", "jacobian", "force", "lower", "upper", "weights", "crossed_cable", "start",
                   "normal_matrix", "target", "multiplier", "residual", "step", "tensions", "outcome")


@intrinsic
def _call_at(
    typing_context: Any, address: types.Type, method: types.Type, jacobian: types.Type, force: types.Type,
    lower: types.Type, upper: types.Type, weights: types.Type, crossed_cable: types.Type, start: types.Type,
    normal_matrix: types.Type, target: types.Type, multiplier: types.Type, residual: types.Type,
    step: types.Type, tensions: types.Type, outcome: types.Type,
) -> Any:
    """Call the entry point at `address` on these arrays' data (C-contiguous, float64; outcome int64)."""
    arguments = (address, method, jacobian, force, lower, upper, weights, crossed_cable, start, normal_matrix,
                 target, multiplier, residual, step, tensions, outcome)
    for position, (name, argument) in enumerate(zip(_ARGUMENT_NAMES, arguments)):
        expected = _ARRAY_ARGUMENTS.get(position)
        if expected is None:
            if not isinstance(argument, types.Integer):
                raise TypingError(f"the later stages' {name} must be an integer, got {argument}")
        elif not (isinstance(argument, types.Array) and (argument.dtype, argument.ndim, argument.layout)
                  == (expected.dtype, expected.ndim, expected.layout)):
            raise TypingError(f"the later stages' {name} must be a C-contiguous {expected}, got {argument}")

    def codegen(context: Any, builder: Any, signature: Any, values: Any) -> Any:
        def as_int64(position: int) -> Any:
            return context.cast(builder, values[position], signature.args[position], types.int64)

        def data(position: int) -> Any:
            return context.make_array(signature.args[position])(context, builder, value=values[position]).data

        jacobian = context.make_array(signature.args[2])(context, builder, value=values[2])
        cable_count, dof_count = cgutils.unpack_tuple(builder, jacobian.shape, 2)
        call_values = [as_int64(1), *map(data, range(2, 7)), as_int64(7), as_int64(8), *map(data, range(9, 15)),
                       cable_count, dof_count, data(15)]
        function_type = ir.FunctionType(ir.VoidType(), [value.type for value in call_values])
        builder.call(builder.inttoptr(as_int64(0), function_type.as_pointer()), call_values)
        return context.get_dummy_value()

    return types.none(*arguments), codegen


@compiled_inline
def later_stages_into(
    method: int, jacobian: np.ndarray, force: np.ndarray, lower: np.ndarray, upper: np.ndarray,
    weights: np.ndarray, crossed_cable: int, start: int, work: DistributionWorkspace, tensions: np.ndarray,
) -> tuple:
    """The later stage of `method` through the entry point at `work.later_stages`: (feasible, binding cable,
    bound), the tensions in `tensions` (the package docstring). Every array C-contiguous."""
    outcome = stack_empty(3, np.int64)
    _call_at(work.later_stages, method, jacobian, force, lower, upper, weights, crossed_cable, start,
             work.normal_matrix, work.target, work.multiplier, work.residual, work.step, tensions, outcome)
    return outcome[0] == 1, outcome[1], outcome[2]
