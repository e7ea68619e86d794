"""The quadratic method (the package docstring): the weighted minimum-norm start, the answer when no bound is active
and the only stage inlined into the kernel; the semismooth Newton ascent on the dual when some are; and m = n by LU.
Where these do not end it, the least-squares fallback (`least_squares.py`).
"""

import numpy as np

from cablebot_cli.jit import compiled, compiled_inline
from cablebot_cli.robot.distribution.common import (
    FEASIBILITY_TOLERANCE,
    NEWTON_TOLERANCE,
    DistributionWorkspace,
    SolverWorkspace,
    cholesky_factor_leading,
    relative_residual,
    solve_transposed_square,
    solver_workspace,
    zero_matrix,
)
from cablebot_cli.robot.distribution.least_squares import least_squares_fallback
from cablebot_cli.robot.linalg import cholesky_solve_leading_in_place

MAX_NEWTON_STEPS = 20
"""Cap on dual Newton steps. Most problems take a few (one per change of the active set); those that take more
are finished by the bounded least squares and the primal active-set method."""
MAX_BACKTRACKS = 40
"""Cap on step halvings in the dual line search (2⁻⁴⁰ ≈ 1e-12 of a Newton step)."""
ARMIJO_FRACTION = 1e-4
"""Fraction of the predicted increase of the dual that a step must deliver (a full Newton step delivers ½)."""
RANK_DEFICIENT_REGULARISATION = 1e-6
"""Weight of the full matrix S_jᵀW⁻¹S_j added where the free cables do not span the n DOFs (an ascent direction
that still points along the free cables)."""

# Quadratic method: the dual of  min ½ Σ w_i T_i²  s.t.  S_jᵀT = b (= −F),  lo ≤ T ≤ hi.
#
# With the multiplier y (n,), the Lagrangian is minimised over the box by T_i(y) = clip(s_iᵀy / w_i, lo_i, hi_i),
# and the dual φ(y) = bᵀy + Σ_i (½ w_i T_i² − T_i s_iᵀy) is concave with gradient b − S_jᵀT(y), piecewise linear.
# For linear constraints the dual optimum is attained whenever the primal is feasible, and T(y*) is the answer.


@compiled_inline
def _dual_value_into(
    jacobian: np.ndarray, target: np.ndarray, lower: np.ndarray, upper: np.ndarray, weights: np.ndarray,
    multiplier: np.ndarray, tensions: np.ndarray,
) -> float:
    """Fill tensions = T(y) (m,) and return the dual value φ(y)."""
    n_cables, n_dof = jacobian.shape
    value = 0.0
    for j in range(n_dof):
        value += target[j] * multiplier[j]
    for i in range(n_cables):
        projection = 0.0
        for j in range(n_dof):
            projection += jacobian[i, j] * multiplier[j]
        tension = min(upper[i], max(lower[i], projection / weights[i]))
        tensions[i] = tension
        value += tension * (0.5 * weights[i] * tension - projection)
    return value


@compiled_inline
def _proves_infeasible(
    jacobian: np.ndarray, target: np.ndarray, lower: np.ndarray, upper: np.ndarray, direction: np.ndarray
) -> bool:
    """Farkas certificate: bᵀd > max over the box of (S_j d)ᵀT proves that no T in the box has S_jᵀT = b.

    Along an infeasible problem's dual iterates y/‖y‖ tends to such a d, so checking d = y ends the search early.
    """
    n_cables, n_dof = jacobian.shape
    gain = 0.0
    size = 0.0
    for j in range(n_dof):
        gain += target[j] * direction[j]
        size += abs(target[j] * direction[j])
    for i in range(n_cables):
        projection = 0.0
        for j in range(n_dof):
            projection += jacobian[i, j] * direction[j]
        if projection > 0.0:
            support = upper[i] * projection
        elif projection < 0.0:
            support = lower[i] * projection
        else:
            support = 0.0
        gain -= support
        size += abs(support)
    return gain > FEASIBILITY_TOLERANCE * size


@compiled_inline
def _weighted_normal_matrix(
    jacobian: np.ndarray, weights: np.ndarray, free_only: bool, tensions: np.ndarray,
    lower: np.ndarray, upper: np.ndarray, scale: float, matrix: np.ndarray,
) -> None:
    """matrix += scale · Σ s_i s_iᵀ / w_i over all cables, or only over the free ones (lo_i < T_i < hi_i)."""
    n_cables, n_dof = jacobian.shape
    for i in range(n_cables):
        if free_only and not (lower[i] < tensions[i] < upper[i]):
            continue
        factor = scale / weights[i]
        for r in range(n_dof):
            row_factor = factor * jacobian[i, r]
            for c in range(r + 1):
                matrix[r, c] += row_factor * jacobian[i, c]


@compiled_inline
def minimum_norm_start_into(
    jacobian: np.ndarray, force: np.ndarray, lower: np.ndarray, upper: np.ndarray, weights: np.ndarray,
    target: np.ndarray, multiplier: np.ndarray, matrix: np.ndarray, residual: np.ndarray, tensions: np.ndarray,
) -> int:
    """The dual's starting point, the unconstrained weighted minimum-norm multiplier y₀ = (S_jᵀW⁻¹S_j)⁻¹b, and
    T(y₀) in `tensions`. Returns 1 when T(y₀) meets the equality (no bound active: the answer, for one n×n
    Cholesky), 0 when the Newton iteration must go on from y₀, −1 when S_jᵀW⁻¹S_j is singular (S_j rank-deficient).

    target (n,) b = −F, multiplier (n,) y₀, matrix (n×n) the Cholesky factor and residual (n,) are workspace arrays
    passed alone: this runs at every RK4 stage, and inlined code counts a reference to every array of a tuple it is
    given (with the five-array workspace instead, the 8-cable run took 36.7–37.0 ms rather than 34.7 ms).
    """
    n_dof = jacobian.shape[1]
    for j in range(n_dof):
        target[j] = -force[j]
        multiplier[j] = -force[j]
    zero_matrix(matrix)
    _weighted_normal_matrix(jacobian, weights, False, tensions, lower, upper, 1.0, matrix)
    if not cholesky_factor_leading(matrix, n_dof):
        return -1
    cholesky_solve_leading_in_place(matrix, multiplier, n_dof)
    _dual_value_into(jacobian, target, lower, upper, weights, multiplier, tensions)
    return 1 if relative_residual(jacobian, force, tensions, residual) <= NEWTON_TOLERANCE else 0


@compiled
def _dual_newton_into(
    jacobian: np.ndarray, force: np.ndarray, lower: np.ndarray, upper: np.ndarray, weights: np.ndarray,
    work: SolverWorkspace, tensions: np.ndarray,
) -> bool:
    """Semismooth Newton ascent on the dual from y = work.multiplier, T(y) = `tensions`; True when it reached
    S_jᵀT = −F (the answer in `tensions`, in the box).

    Step: d = H⁻¹(b − S_jᵀT(y)) with H = Σ_free s_i s_iᵀ/w_i, the dual's generalized Hessian; once the free set is
    the optimal one the dual is quadratic there and a full step lands on the answer (finite termination). Where the
    free cables do not span, H gets RANK_DEFICIENT_REGULARISATION·S_jᵀW⁻¹S_j added. An Armijo line search on φ makes
    every step an ascent. Returns False on a Farkas certificate of infeasibility, a stalled line search or the step
    cap, unless the equality holds to FEASIBILITY_TOLERANCE. Not inlined: it runs only when a bound is active.
    """
    n_cables, n_dof = jacobian.shape
    target = work.target
    multiplier = work.multiplier
    trial_multiplier = work.trial_multiplier
    step = work.step
    residual = work.residual
    matrix = work.normal_matrix
    trial_tensions = work.trial_tensions
    value = _dual_value_into(jacobian, target, lower, upper, weights, multiplier, tensions)
    for _ in range(MAX_NEWTON_STEPS):
        if relative_residual(jacobian, force, tensions, residual) <= NEWTON_TOLERANCE:
            return True
        if _proves_infeasible(jacobian, target, lower, upper, multiplier):
            return False
        factored = False
        for regularisation in (0.0, RANK_DEFICIENT_REGULARISATION):
            zero_matrix(matrix)
            _weighted_normal_matrix(jacobian, weights, True, tensions, lower, upper, 1.0, matrix)
            if regularisation > 0.0:
                _weighted_normal_matrix(jacobian, weights, False, tensions, lower, upper, regularisation, matrix)
            if cholesky_factor_leading(matrix, n_dof):
                factored = True
                break
        if not factored:
            break
        for j in range(n_dof):
            step[j] = residual[j]
        cholesky_solve_leading_in_place(matrix, step, n_dof)
        slope = 0.0
        for j in range(n_dof):
            slope += residual[j] * step[j]
        accepted = False
        fraction = 1.0
        for _ in range(MAX_BACKTRACKS):
            for j in range(n_dof):
                trial_multiplier[j] = multiplier[j] + fraction * step[j]
            trial_value = _dual_value_into(jacobian, target, lower, upper, weights, trial_multiplier, trial_tensions)
            if trial_value >= value + ARMIJO_FRACTION * fraction * slope:
                accepted = True
                break
            fraction *= 0.5
        if not accepted:
            break
        value = trial_value
        for j in range(n_dof):
            multiplier[j] = trial_multiplier[j]
        for i in range(n_cables):
            tensions[i] = trial_tensions[i]
    return relative_residual(jacobian, force, tensions, residual) <= FEASIBILITY_TOLERANCE


@compiled
def _square_into(
    jacobian: np.ndarray, force: np.ndarray, lower: np.ndarray, upper: np.ndarray, work: SolverWorkspace,
    tensions: np.ndarray,
) -> bool:
    """m = n: T = −S_j⁻ᵀF (m,) into `tensions`; True when S_j is regular and T lies in the box.

    Not in the kernel's call chain at all (`distribute_redundant_tensions_into`): the kernel distributes only for
    m > n, and typing compiles every callee of a function, taken or not (0.7 s of the 8-cable kernel's first
    compile).
    """
    n_cables, n_dof = jacobian.shape
    for j in range(n_dof):
        work.target[j] = -force[j]
    if not solve_transposed_square(jacobian, work.target, work, tensions):
        return False
    inside = True
    for i in range(n_cables):
        inside = inside and lower[i] <= tensions[i] <= upper[i]
    return inside


@compiled_inline
def crossed_cable_of(lower: np.ndarray, upper: np.ndarray) -> int:
    """The first cable whose bounds cross (lo > hi), or −1."""
    for i in range(lower.shape[0]):
        if lower[i] > upper[i]:
            return i
    return -1


@compiled
def square_quadratic_into(
    jacobian: np.ndarray, force: np.ndarray, lower: np.ndarray, upper: np.ndarray, weights: np.ndarray,
    work: DistributionWorkspace, tensions: np.ndarray,
) -> tuple:
    """The quadratic method for m = n: T = −S_j⁻ᵀF by LU when the bounds do not cross and it lies in the box, else
    the least-squares fallback."""
    crossed_cable = crossed_cable_of(lower, upper)
    solver_work = solver_workspace(work, jacobian.shape[0])
    if crossed_cable < 0 and _square_into(jacobian, force, lower, upper, solver_work, tensions):
        return True, -1, -1
    return least_squares_fallback(jacobian, force, lower, upper, weights, crossed_cable, solver_work, tensions)


@compiled_inline
def quadratic_from_start_into(
    jacobian: np.ndarray, force: np.ndarray, lower: np.ndarray, upper: np.ndarray, weights: np.ndarray,
    crossed_cable: int, start: int, work: DistributionWorkspace, tensions: np.ndarray,
) -> tuple:
    """The quadratic method for m > n after its start (`distribute_redundant_tensions_into`), with the scratch it
    allocates: the dual Newton iteration from the minimum-norm multiplier (`start`: the code
    `minimum_norm_start_into` returned, 0 to go on from its multiplier, −1 for a singular S_jᵀW⁻¹S_j; −1 also
    where it did not run); the least-squares fallback where that does not end it (crossed bounds, a singular
    S_jᵀW⁻¹S_j, a Newton iteration without an answer). Inlined into the later stages' entry point
    (`later_stages`), which the kernel calls: as a compiled function of its own it would be one more module that
    numba links and optimises again."""
    solver_work = solver_workspace(work, jacobian.shape[0])
    if crossed_cable < 0 and start == 0 and _dual_newton_into(jacobian, force, lower, upper, weights, solver_work, tensions):
        return True, -1, -1
    return least_squares_fallback(jacobian, force, lower, upper, weights, crossed_cable, solver_work, tensions)
