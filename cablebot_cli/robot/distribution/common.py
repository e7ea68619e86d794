"""What the tension distribution's methods share (shapes: n DOFs, m cables): the bound codes and the tolerances of
the verdict, the kernel's every-stage workspace and the solvers' scratch, the equality's relative residual, and a
Cholesky that refuses a block singular to working precision.
"""

from typing import NamedTuple

import numpy as np

from cablebot_cli.jit import compiled_inline
from cablebot_cli.robot.linalg import cholesky_factor_leading_in_place, lu_factor_in_place, lu_solve_in_place

BOUND_LOWER = 0
BOUND_UPPER = 1
BOUND_NAMES = {BOUND_LOWER: "lower", BOUND_UPPER: "upper"}

FEASIBILITY_TOLERANCE = 1e-9
"""Largest |S_jᵀT + F|_j, relative to max_j (|F_j| + Σ_i |S_ij T_i|) (the size of the terms), counted as equality."""
NEWTON_TOLERANCE = 1e-13
"""Relative residual (and relative step or multiplier) the iterative solvers count as zero: a few roundings of the
sums it is made of."""
PIVOT_TOLERANCE = 1e-13
"""Smallest Cholesky pivot, relative to the largest diagonal entry, taken as positive (below it: rank-deficient)."""


DISTRIBUTION_QUADRATIC = 0
DISTRIBUTION_CLOSED_FORM = 1


class DistributionWorkspace(NamedTuple):
    """The arrays of the distribution's every-stage path, for n DOFs, and where its later stages are: create with
    `new_distribution_workspace`.

    Only these five arrays: a tuple that enters inlined code costs a reference-count pair per array at every RK4
    stage (jit.py; the kernel's are unowned views, which cost none, but the statics and the tests pass owned
    arrays), and the later stages, which run only when some bound is active, allocate the rest of their scratch
    (`SolverWorkspace`) when they run.
    """

    normal_matrix: np.ndarray  # (n, n) S_jᵀW⁻¹S_j restricted to free cables, then its Cholesky factor
    target: np.ndarray  # (n,) b = −F
    multiplier: np.ndarray  # (n,) y, the dual variable of S_jᵀT = −F
    residual: np.ndarray  # (n,) −F − S_jᵀT
    step: np.ndarray  # (n,) Newton direction d, or a least-squares solve
    later_stages: int  # address of the compiled later stages in this process (`later_stages.address`)


@compiled_inline
def new_distribution_workspace(n_dof: int, later_stages: int) -> DistributionWorkspace:
    """Allocate the arrays of `distribute_tensions_into` for n_dof DOFs, with the later stages at the address
    `later_stages` (`later_stages.address()`)."""
    return DistributionWorkspace(
        np.empty((n_dof, n_dof)), np.empty(n_dof), np.empty(n_dof), np.empty(n_dof), np.empty(n_dof), later_stages
    )


def distribution_workspace(n_dof: int, later_stages: int) -> DistributionWorkspace:
    """`new_distribution_workspace` for a caller in Python: the same arrays, allocated by numpy, where calling the
    compiled helper from Python would compile a copy of it of its own first (0.25 s of a first run)."""
    return new_distribution_workspace.py_func(n_dof, later_stages)


class SolverWorkspace(NamedTuple):
    """Scratch of the dual Newton iteration, the bounded least squares and the active-set method: the
    every-stage arrays and the rest."""

    normal_matrix: np.ndarray  # (n, n) as in DistributionWorkspace
    pivots: np.ndarray  # (n,) int, LU row swaps (m = n)
    target: np.ndarray  # (n,)
    multiplier: np.ndarray  # (n,)
    trial_multiplier: np.ndarray  # (n,) y + α d during the line search
    step: np.ndarray  # (n,)
    residual: np.ndarray  # (n,)
    trial_tensions: np.ndarray  # (m,) T(y + α d)
    lower: np.ndarray  # (m,) bounds of the bounded least squares (crossed bounds collapsed onto hi)
    upper: np.ndarray  # (m,)
    candidate: np.ndarray  # (m,) least-squares solution on the free cables; s_iᵀy in the active-set method
    cable_state: np.ndarray  # (m,) int, _AT_LOWER … _FIXED
    free_cables: np.ndarray  # (m,) int, indices of the free cables (first `count` entries)
    blocked: np.ndarray  # (m,) bool, cables refused entry until the iterate moves


@compiled_inline
def solver_workspace(work: DistributionWorkspace, n_cables: int) -> SolverWorkspace:
    """`work`'s arrays (shared, not copied: the dual iteration starts from its multiplier) and fresh scratch for
    the rest."""
    n_dof = work.target.shape[0]
    return SolverWorkspace(
        work.normal_matrix,
        np.empty(n_dof, dtype=np.int64),
        work.target,
        work.multiplier,
        np.empty(n_dof),
        work.step,
        work.residual,
        np.empty(n_cables),
        np.empty(n_cables),
        np.empty(n_cables),
        np.empty(n_cables),
        np.empty(n_cables, dtype=np.int64),
        np.empty(n_cables, dtype=np.int64),
        np.empty(n_cables, dtype=np.bool_),
    )


# Cholesky of a leading block, singular to working precision below PIVOT_TOLERANCE of its largest diagonal.


@compiled_inline
def cholesky_factor_leading(matrix: np.ndarray, size: int) -> bool:
    """linalg's Cholesky of the leading size×size block of `matrix`, refusing (False) a pivot at most
    PIVOT_TOLERANCE times the largest diagonal entry: singular to working precision (for a Gram matrix, its
    vectors do not span)."""
    largest_diagonal = 0.0
    for k in range(size):
        largest_diagonal = max(largest_diagonal, matrix[k, k])
    return cholesky_factor_leading_in_place(matrix, size, PIVOT_TOLERANCE * largest_diagonal)


@compiled_inline
def solve_transposed_square(jacobian: np.ndarray, rhs: np.ndarray, work: SolverWorkspace, solution: np.ndarray) -> bool:
    """solution = S_j⁻ᵀ rhs for square S_j (n×n) by the LU of `linalg`, as the Part I controller solves it (so m = n
    reproduces it). False if singular."""
    size = jacobian.shape[1]
    factors = work.normal_matrix
    pivots = work.pivots
    for i in range(size):
        for j in range(size):
            factors[i, j] = jacobian[j, i]
    if not lu_factor_in_place(factors, pivots):
        return False
    for i in range(size):
        solution[i] = rhs[i]
    lu_solve_in_place(factors, pivots, solution)
    return True


# Residual of the equality and its scale.


@compiled_inline
def relative_residual(jacobian: np.ndarray, force: np.ndarray, tensions: np.ndarray, residual: np.ndarray) -> float:
    """Fill residual = −F − S_jᵀT (n,) and return max_j |residual_j| / max_j (|F_j| + Σ_i |S_ij T_i|) (0 if both 0).

    The denominator is the size of the terms the residual sums, i.e. what its rounding is relative to; one scale
    for all DOFs, so that a DOF whose terms are all rounding noise does not count as a large relative error.
    """
    n_cables, n_dof = jacobian.shape
    largest_residual = 0.0
    largest_size = 0.0
    for j in range(n_dof):
        accumulated = -force[j]
        size = abs(force[j])
        for i in range(n_cables):
            term = jacobian[i, j] * tensions[i]
            accumulated -= term
            size += abs(term)
        residual[j] = accumulated
        largest_residual = max(largest_residual, abs(accumulated))
        largest_size = max(largest_size, size)
    if largest_residual == 0.0:
        return 0.0
    return largest_residual / largest_size


@compiled_inline
def zero_matrix(matrix: np.ndarray) -> None:
    for r in range(matrix.shape[0]):
        for c in range(matrix.shape[1]):
            matrix[r, c] = 0.0
