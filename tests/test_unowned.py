"""Unowned array views (unowned.py): the same memory without a reference count, and a kernel that frees what it
allocates exactly once."""

import json
import os
import subprocess
import sys
from typing import NamedTuple

import numpy as np
import pytest
from numba.core.errors import TypingError

from cablebot_cli.jit import compiled
from cablebot_cli.unowned import keep_alive, unowned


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


_ALLOCATIONS = """
import json
from numba.core.runtime import rtsys
from cablebot_cli.scenario import load_scenario
from cablebot_cli.simulator import prepare, run_payloads

counts = {}
for name in ("icasbot_circle", "spatial_8cable_move"):
    scenario = load_scenario(f"scenarios/{name}.yaml", ["simulation.duration=0.05"])
    prepared = prepare(scenario)
    run_payloads(prepared, [0.0, 0.5], record=True, threads=2)  # load the kernel, start the threads
    before = rtsys.get_allocation_stats()
    run_payloads(prepared, [0.0, 0.5, 1.0], record=True, threads=2)
    after = rtsys.get_allocation_stats()
    counts[name] = [after.alloc - before.alloc, after.free - before.free, after.mi_alloc - before.mi_alloc,
                    after.mi_free - before.mi_free]
print(json.dumps(counts))
"""


def test_the_kernel_frees_every_buffer_it_allocates_once():
    """With NRT statistics on, a batch of runs allocates and frees the same number of blocks: the stage's
    buffers outlive their unowned views (a buffer freed early would still be freed once, but a view used after
    it would read freed memory: the fingerprints of benchmarks/kernel.py and the check baselines catch that) and
    none is freed twice or leaked."""
    environment = dict(os.environ, NUMBA_NRT_STATS="1")
    result = subprocess.run(
        [sys.executable, "-c", _ALLOCATIONS], capture_output=True, text=True, env=environment, check=True
    )
    counts = json.loads(result.stdout)
    for name, (allocated, freed, records_allocated, records_freed) in counts.items():
        assert allocated > 3 * 40 and allocated == freed, (name, counts)  # ≥ 40 buffers a run
        assert records_allocated == records_freed, (name, counts)
