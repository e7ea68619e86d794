"""Arrays without a reference count (unowned.py): unowned views (the same memory as their owner's), arrays on the
calling function's stack, and a kernel that frees what it allocates exactly once."""

import json
import os
import subprocess
import sys
from typing import NamedTuple

import numpy as np
import pytest
from numba.core.errors import TypingError

from cablebot_cli.jit import compiled
from cablebot_cli.unowned import keep_alive, stack_empty, stack_zeros, unowned


class _Pair(NamedTuple):
    matrix: np.ndarray
    scale: float


@compiled
def _write_through_views(matrix: np.ndarray, vector: np.ndarray) -> tuple:
    pair = unowned(_Pair(matrix, 2.0))
    view_vector = unowned(vector)
    for row in range(pair.matrix.shape[0]):
        for column in range(pair.matrix.shape[1]):
            pair.matrix[row, column] = pair.scale * (10 * row + column)
    view_vector[:] = pair.matrix[1]
    return pair.matrix.shape, pair.matrix.strides, view_vector.shape, pair.scale


@compiled
def _view_after_other_allocations(size: int) -> np.ndarray:
    """The values a view of a buffer holds after two arrays of the buffer's size are allocated and filled. Had the
    buffer been freed after its last use (`unowned(buffer)`, without the `keep_alive`), the allocator would have
    handed its block to the first of them (glibc reuses the last freed block of a size first), and the view would
    read -1: so it did when this was written without `keep_alive`."""
    buffer = np.arange(size) * 1.0
    view = unowned(buffer)
    others = (np.full(size, -1.0), np.full(size, -2.0))
    seen = view.copy()
    keep_alive((buffer, others))
    return seen


@compiled
def _unowned_list(values: list) -> list:
    return unowned(values)


def test_a_view_reads_and_writes_the_owners_memory_with_its_shape_and_strides():
    matrix = np.zeros((3, 4))[:, ::2]  # not contiguous: the strides are the owner's
    vector = np.zeros(2)
    shape, strides, vector_shape, scale = _write_through_views(matrix, vector)
    expected = 2.0 * (10 * np.arange(3)[:, None] + np.array([0, 1]))
    np.testing.assert_array_equal(matrix, expected)
    np.testing.assert_array_equal(vector, expected[1])
    assert shape == matrix.shape and strides == matrix.strides and vector_shape == (2,) and scale == 2.0


def test_a_buffer_kept_alive_keeps_its_memory_for_its_view():
    np.testing.assert_array_equal(_view_after_other_allocations(64), np.arange(64.0))


def test_values_numba_would_count_other_than_arrays_are_refused():
    with pytest.raises(TypingError):
        _unowned_list([1.0, 2.0])


@compiled
def _stack_matrix_and_zeros() -> tuple:
    matrix = stack_empty((2, 3), np.float64)
    for row in range(2):
        for column in range(3):
            matrix[row, column] = 10.0 * row + column
    zeros_each_time = True
    for round_number in range(3):
        counts = stack_zeros(4, np.int64)  # the same memory each round, filled with zeros at each call
        for index in range(4):
            zeros_each_time = zeros_each_time and counts[index] == 0
            counts[index] = round_number + 1
    return matrix.copy(), matrix.strides, matrix.flags.c_contiguous, counts.copy(), zeros_each_time


@compiled
def _stack_array_of_runtime_size(size: int) -> float:
    return stack_empty(size, np.float64).sum()


def test_a_stack_array_has_its_shape_strides_and_dtype_and_zeros_are_zeros_at_each_call():
    matrix, strides, c_contiguous, counts, zeros_each_time = _stack_matrix_and_zeros()
    np.testing.assert_array_equal(matrix, 10.0 * np.arange(2)[:, None] + np.arange(3))
    assert matrix.dtype == np.float64 and strides == (24, 8) and c_contiguous
    assert counts.dtype == np.int64
    np.testing.assert_array_equal(counts, [3, 3, 3, 3])
    assert zeros_each_time


@compiled
def _stack_array_of_a_value_for_a_dtype() -> float:
    return stack_zeros(3, 1.0).sum()


def test_a_stack_array_needs_a_shape_known_when_compiling_and_a_number_type():
    with pytest.raises(TypingError, match="stack_empty: the shape must be"):
        _stack_array_of_runtime_size(3)
    with pytest.raises(TypingError, match="stack_zeros: the dtype must be a NumPy number type"):
        _stack_array_of_a_value_for_a_dtype()


_STACK_IN_A_LOOP = """
import numpy as np
from numba import njit  # not the package's `compiled`: code from -c has no file to cache against
from cablebot_cli.unowned import stack_empty

@njit
def total(rounds):
    # 8 KiB a round: 8 GiB of stack if each call took new stack, where the stack is 8 MiB.
    total = 0.0
    for round_number in range(rounds):
        values = stack_empty(1024, np.float64)
        for index in range(1024):
            values[index] = round_number + index
        total += values[round_number % 1024]
    return total

rounds = 1_000_000
print(total(rounds) == sum(float(r + r % 1024) for r in range(rounds)))
"""


def test_a_stack_array_made_in_a_loop_takes_its_stack_once():
    """The piece of stack is made on entry to the function, not at each call: a million calls in a loop run in
    the 8 MiB a thread has (a crash otherwise, hence the separate process)."""
    result = subprocess.run([sys.executable, "-c", _STACK_IN_A_LOOP], capture_output=True, text=True, check=True)
    assert result.stdout.strip() == "True"


_ALLOCATIONS = """
import json
import numpy as np
from numba.core.runtime import rtsys
from cablebot_cli.kernel_arrays import allocate_output
from cablebot_cli.scenario import load_scenario
from cablebot_cli.simulator import prepare, run_payloads

def arrays_in(value):
    if isinstance(value, np.ndarray):
        return 1
    return sum(map(arrays_in, value)) if isinstance(value, tuple) else 0

counts = {}
for name in ("icasbot_circle", "spatial_8cable_move"):
    scenario = load_scenario(f"scenarios/{name}.yaml", ["simulation.duration=0.05"])
    prepared = prepare(scenario)
    run_payloads(prepared, [0.0, 0.5], record=True, threads=2)  # load the kernel, start the threads
    before = rtsys.get_allocation_stats()
    run_payloads(prepared, [0.0, 0.5, 1.0], record=True, threads=2)
    after = rtsys.get_allocation_stats()
    # A kernel call's array arguments: X(0), the input tuples, the plant's and the model's inertia, the output.
    output = allocate_output(1, prepared.n_steps, 1, prepared.dof_count, prepared.cable_count)
    arguments = (prepared.initial_state, prepared.robot, prepared.controller, prepared.limits, prepared.excitation,
                 np.zeros(3), np.zeros(3), output)
    counts[name] = [after.alloc - before.alloc, after.free - before.free, after.mi_alloc - before.mi_alloc,
                    after.mi_free - before.mi_free, arrays_in(arguments)]
print(json.dumps(counts))
"""


def test_the_kernel_frees_every_buffer_it_allocates_once_and_keeps_its_stage_buffers_on_its_stack():
    """With NRT statistics on, a batch of runs allocates and frees the same number of blocks: the heap buffers
    outlive their unowned views (a buffer freed early would still be freed once, but a view used after it would
    read freed memory: the fingerprints of benchmarks/kernel.py and the check baselines catch that) and none is
    freed twice or leaked. An ICaSbot run allocates a block for each array argument (numba gives each one a
    memory record) and two buffers, the state and the RK4 slopes: the stage's other 47 are on the stack (with
    them on the heap, 96 blocks a run)."""
    environment = dict(os.environ, NUMBA_NRT_STATS="1")
    result = subprocess.run(
        [sys.executable, "-c", _ALLOCATIONS], capture_output=True, text=True, env=environment, check=True
    )
    counts = json.loads(result.stdout)
    for name, (allocated, freed, records_allocated, records_freed, _) in counts.items():
        assert allocated > 0 and allocated == freed, (name, counts)
        assert records_allocated == records_freed, (name, counts)
    allocated, *_, array_arguments = counts["icasbot_circle"]
    assert allocated == 3 * (array_arguments + 2), counts
