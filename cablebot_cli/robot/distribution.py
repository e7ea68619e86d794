"""Tension distribution for robots with more cables than DOFs (docs/model.md §10 [R11]).

The controller wants a generalized force F (n,) [N, N·m] and needs cable tensions T (m,) [N], m ≥ n, with

    S_jᵀ T = −F,        lo_i ≤ T_i ≤ hi_i,

where S_j (m×n) is the cable Jacobian (row i = ∂q_i/∂X). Bounds may be infinite (lo = −inf, hi = +inf), and
lo_i > hi_i is allowed (then no tension is feasible). Two methods:

* `quadratic` (default): the unique minimiser of Σ w_i T_i² in the box on the equality (CASPR's standard objective).
  Solved exactly, in up to three stages: (1) the weighted minimum-norm solution, the answer when no bound is active
  (one n×n Cholesky; the only stage inlined into the kernel); (2) semismooth Newton ascent on the n-dimensional
  dual, a few steps when some bounds are active (`_dual_newton_into`); (3) where that crawls or finds no answer,
  bounded least squares (`_bounded_least_squares_into`), which either proves that no T in the box satisfies the
  equality (its answer, the tensions in the box minimising ‖S_jᵀT + F‖₂, is then returned) or gives a feasible
  start for the primal active-set method (`_primal_active_set_into`). m = n: T = −S_j⁻ᵀF by LU when in the box.
* `closed_form` (Pott's closed-form method): T = T_m + (S_jᵀ)⁺(−F − S_jᵀT_m), (S_jᵀ)⁺ = S_j(S_jᵀS_j)⁻¹, T_m the
  middle of the box, (lo + hi)/2; the finite bound where the other is infinite, 0 where both are.

`distribute_tensions_into` is the entry point of the compiled kernel (one call per RK4 stage; allocation-free when
no bound is active, the later stages allocate their scratch when they run);
`distribute_tensions` wraps it for tests, notebooks and the statics command.

Infeasibility and the binding cable (0-based) are decided as follows:
* `quadratic`, some lo_i > hi_i: infeasible; the first such cable binds at its LOWER bound, which it cannot reach.
  Such a cable is held at hi_i (its physical limit: in the kernel, hi is the motor envelope and lo ≥ T_min) and the
  others minimise the residual.
* `quadratic`, otherwise: feasible when the equality holds to FEASIBILITY_TOLERANCE (relative to the size of the
  terms of S_jᵀT and F). When it cannot, the returned T is the bounded least-squares answer, and the binding cable is
  the one at a bound with the largest multiplier |s_iᵀ(S_jᵀT + F)|: the rate at which relaxing that bound would
  reduce ½‖S_jᵀT + F‖², i.e. the bound that stands most in the way. −1 when no bound stands in the way (S_j
  rank-deficient and F outside the range of S_jᵀ).
* `closed_form`: feasible when the computed T lies in the box (no tolerance: the formula meets the equality
  exactly). Otherwise the tensions are returned as computed (NOT clipped, so that the equality still holds) and the
  binding cable is the one with the largest violation max(lo_i − T_i, T_i − hi_i) [N], at the bound it violates.
  With S_j rank-deficient the formula is undefined: T = T_m is returned, infeasible, binding −1.
"""

from typing import NamedTuple

import numpy as np

from cablebot_cli.jit import compiled, compiled_inline
from cablebot_cli.robot.linalg import (
    cholesky_factor_leading_in_place,
    cholesky_solve_leading_in_place,
    lu_factor_in_place,
    lu_solve_in_place,
)

DISTRIBUTION_QUADRATIC = 0
DISTRIBUTION_CLOSED_FORM = 1
DISTRIBUTION_METHODS = {"quadratic": DISTRIBUTION_QUADRATIC, "closed_form": DISTRIBUTION_CLOSED_FORM}
"""Scenario name of each method → the code the kernel passes."""

BOUND_LOWER = 0
BOUND_UPPER = 1
BOUND_NAMES = {BOUND_LOWER: "lower", BOUND_UPPER: "upper"}

FEASIBILITY_TOLERANCE = 1e-9
"""Largest |S_jᵀT + F|_j, relative to max_j (|F_j| + Σ_i |S_ij T_i|) (the size of the terms), counted as equality."""
NEWTON_TOLERANCE = 1e-13
"""Relative residual at which the dual Newton iteration stops: a few roundings of the sums it is made of."""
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
PIVOT_TOLERANCE = 1e-13
"""Smallest Cholesky pivot, relative to the largest diagonal entry, taken as positive (below it: rank-deficient)."""

SPAN_TOLERANCE = 1e-12
"""A row adds a direction to the free rows' span when more than this fraction of its squared norm is outside it."""

# States of a cable in the bounded least squares and the primal active-set method.
_AT_LOWER = 0
_AT_UPPER = 1
_FREE = 2
_PARKED = 3  # both bounds infinite, held at 0 until it enters the free set
_FIXED = 4  # lo = hi


class DistributionWorkspace(NamedTuple):
    """The arrays of the distribution's every-stage path, for n DOFs: create with `new_distribution_workspace`.

    Only these five: a tuple that enters inlined code costs a reference-count pair per array at every RK4 stage
    (jit.py), and the later stages, which run only when some bound is active, allocate the rest of their scratch
    (`_SolverWorkspace`) when they run.
    """

    normal_matrix: np.ndarray  # (n, n) S_jᵀW⁻¹S_j restricted to free cables, then its Cholesky factor
    target: np.ndarray  # (n,) b = −F
    multiplier: np.ndarray  # (n,) y, the dual variable of S_jᵀT = −F
    residual: np.ndarray  # (n,) −F − S_jᵀT
    step: np.ndarray  # (n,) Newton direction d, or a least-squares solve


@compiled_inline
def new_distribution_workspace(n_dof: int) -> DistributionWorkspace:
    """Allocate the arrays of `distribute_tensions_into` for n_dof DOFs."""
    return DistributionWorkspace(
        np.empty((n_dof, n_dof)), np.empty(n_dof), np.empty(n_dof), np.empty(n_dof), np.empty(n_dof)
    )


class _SolverWorkspace(NamedTuple):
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
def _solver_workspace(work: DistributionWorkspace, n_cables: int) -> _SolverWorkspace:
    """`work`'s arrays (shared, not copied: the dual iteration starts from its multiplier) and fresh scratch for
    the rest."""
    n_dof = work.target.shape[0]
    return _SolverWorkspace(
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


# ---------------------------------------------------------------------------------------------------------------
# Cholesky of a leading block, singular to working precision below PIVOT_TOLERANCE of its largest diagonal.


@compiled_inline
def _cholesky_factor_leading(matrix: np.ndarray, size: int) -> bool:
    """linalg's Cholesky of the leading size×size block of `matrix`, refusing (False) a pivot at most
    PIVOT_TOLERANCE times the largest diagonal entry: singular to working precision (for a Gram matrix, its
    vectors do not span)."""
    largest_diagonal = 0.0
    for k in range(size):
        largest_diagonal = max(largest_diagonal, matrix[k, k])
    return cholesky_factor_leading_in_place(matrix, size, PIVOT_TOLERANCE * largest_diagonal)


@compiled_inline
def _solve_transposed_square(jacobian: np.ndarray, rhs: np.ndarray, work: _SolverWorkspace, solution: np.ndarray) -> bool:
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


# ---------------------------------------------------------------------------------------------------------------
# Residual of the equality and its scale.


@compiled_inline
def _relative_residual(jacobian: np.ndarray, force: np.ndarray, tensions: np.ndarray, residual: np.ndarray) -> float:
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


# ---------------------------------------------------------------------------------------------------------------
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
def _zero_matrix(matrix: np.ndarray) -> None:
    for r in range(matrix.shape[0]):
        for c in range(matrix.shape[1]):
            matrix[r, c] = 0.0


@compiled_inline
def _minimum_norm_start_into(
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
    _zero_matrix(matrix)
    _weighted_normal_matrix(jacobian, weights, False, tensions, lower, upper, 1.0, matrix)
    if not _cholesky_factor_leading(matrix, n_dof):
        return -1
    cholesky_solve_leading_in_place(matrix, multiplier, n_dof)
    _dual_value_into(jacobian, target, lower, upper, weights, multiplier, tensions)
    return 1 if _relative_residual(jacobian, force, tensions, residual) <= NEWTON_TOLERANCE else 0


@compiled
def _dual_newton_into(
    jacobian: np.ndarray, force: np.ndarray, lower: np.ndarray, upper: np.ndarray, weights: np.ndarray,
    work: _SolverWorkspace, tensions: np.ndarray,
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
        if _relative_residual(jacobian, force, tensions, residual) <= NEWTON_TOLERANCE:
            return True
        if _proves_infeasible(jacobian, target, lower, upper, multiplier):
            return False
        factored = False
        for regularisation in (0.0, RANK_DEFICIENT_REGULARISATION):
            _zero_matrix(matrix)
            _weighted_normal_matrix(jacobian, weights, True, tensions, lower, upper, 1.0, matrix)
            if regularisation > 0.0:
                _weighted_normal_matrix(jacobian, weights, False, tensions, lower, upper, regularisation, matrix)
            if _cholesky_factor_leading(matrix, n_dof):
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
    return _relative_residual(jacobian, force, tensions, residual) <= FEASIBILITY_TOLERANCE


# ---------------------------------------------------------------------------------------------------------------
# Bounded least squares: min ‖S_jᵀT + F‖₂ over the box, for the problems with no feasible answer.


@compiled
def _bounded_least_squares_into(jacobian: np.ndarray, force: np.ndarray, work: _SolverWorkspace, tensions: np.ndarray) -> None:
    """Fill `tensions` with a minimiser of ‖S_jᵀT + F‖₂ over work.lower ≤ T ≤ work.upper (lower ≤ upper).

    Active-set method of Lawson–Hanson / Stark–Parker (BVLS). Every cable starts at a bound (at 0 when it has none);
    each round frees the cable whose bound most hinders the descent of the residual, solves least squares on the
    free cables (normal equations, k ≤ n unknowns) and walks toward that solution until a free cable meets a bound,
    which leaves the free set. A cable enters only with s_iᵀ(residual) ≠ 0, i.e. outside the span of the free
    cables' rows, so the free set stays linearly independent (k ≤ n). The residual decreases at every round and the
    number of rounds is capped: it always ends, with T in the box. Not inlined: it runs only when the problem is
    infeasible, and keeping it out of the kernel's body keeps the kernel's compile short.
    """
    n_cables, n_dof = jacobian.shape
    lower = work.lower
    upper = work.upper
    state = work.cable_state
    free = work.free_cables
    blocked = work.blocked
    candidate = work.candidate
    residual = work.residual
    reduced_target = work.trial_multiplier
    rhs = work.step
    matrix = work.normal_matrix
    for i in range(n_cables):
        blocked[i] = False
        if lower[i] == upper[i]:
            state[i] = _FIXED
            tensions[i] = lower[i]
        elif np.isfinite(lower[i]):
            state[i] = _AT_LOWER
            tensions[i] = lower[i]
        elif np.isfinite(upper[i]):
            state[i] = _AT_UPPER
            tensions[i] = upper[i]
        else:
            state[i] = _PARKED
            tensions[i] = 0.0
    free_count = 0
    for _ in range(4 * n_cables + 20):
        if _relative_residual(jacobian, force, tensions, residual) <= NEWTON_TOLERANCE or free_count == n_dof:
            return
        entering = -1
        largest_gradient = 0.0
        for i in range(n_cables):
            if blocked[i] or state[i] == _FREE or state[i] == _FIXED:
                continue
            gradient = 0.0
            noise = 0.0
            for j in range(n_dof):
                gradient += jacobian[i, j] * residual[j]
                noise += abs(jacobian[i, j] * residual[j])
            descends = (
                (state[i] == _AT_LOWER and gradient > 0.0)
                or (state[i] == _AT_UPPER and gradient < 0.0)
                or state[i] == _PARKED
            )
            # A gradient within rounding of zero is not a direction: taking it could cycle.
            if descends and abs(gradient) > NEWTON_TOLERANCE * noise and abs(gradient) > largest_gradient:
                largest_gradient = abs(gradient)
                entering = i
        if entering < 0:
            return
        entering_state = state[entering]
        state[entering] = _FREE
        free[free_count] = entering
        free_count += 1
        for first_pass in range(n_dof + 1):
            # Least squares on the free cables: min ‖S_Fᵀ z − (b − Σ_bound s_i T_i)‖.
            for j in range(n_dof):
                accumulated = -force[j]
                for i in range(n_cables):
                    if state[i] != _FREE:
                        accumulated -= jacobian[i, j] * tensions[i]
                reduced_target[j] = accumulated
            for k in range(free_count):
                row = free[k]
                projected = 0.0
                for j in range(n_dof):
                    projected += jacobian[row, j] * reduced_target[j]
                rhs[k] = projected
                for col in range(k + 1):
                    other = free[col]
                    product = 0.0
                    for j in range(n_dof):
                        product += jacobian[row, j] * jacobian[other, j]
                    matrix[k, col] = product
            solved = _cholesky_factor_leading(matrix, free_count)
            if solved:
                cholesky_solve_leading_in_place(matrix, rhs, free_count)
                for k in range(free_count):
                    candidate[free[k]] = rhs[k]
            if first_pass == 0:
                wrong_way = (entering_state == _AT_LOWER and candidate[entering] <= lower[entering]) or (
                    entering_state == _AT_UPPER and candidate[entering] >= upper[entering]
                )
                if not solved or wrong_way:
                    # Rounding made the entering cable dependent or turned its direction: put it back, try another.
                    state[entering] = entering_state
                    free_count -= 1
                    blocked[entering] = True
                    break
            elif not solved:
                return
            fraction = 1.0
            limiting = -1
            for k in range(free_count):
                i = free[k]
                if candidate[i] < lower[i]:
                    reach = (lower[i] - tensions[i]) / (candidate[i] - tensions[i])
                elif candidate[i] > upper[i]:
                    reach = (upper[i] - tensions[i]) / (candidate[i] - tensions[i])
                else:
                    continue
                if reach < fraction:
                    fraction = reach
                    limiting = i
            if limiting < 0:
                for k in range(free_count):
                    tensions[free[k]] = candidate[free[k]]
                for i in range(n_cables):
                    blocked[i] = False
                break
            kept = 0
            for k in range(free_count):
                i = free[k]
                moved = tensions[i] + fraction * (candidate[i] - tensions[i])
                # The cable that limited the step goes exactly onto its bound, whatever the rounding of `moved`.
                if moved <= lower[i] or (i == limiting and candidate[i] < lower[i]):
                    tensions[i] = lower[i]
                    state[i] = _AT_LOWER
                elif moved >= upper[i] or i == limiting:
                    tensions[i] = upper[i]
                    state[i] = _AT_UPPER
                else:
                    tensions[i] = moved
                    free[kept] = i
                    kept += 1
            free_count = kept
            for i in range(n_cables):
                blocked[i] = False


@compiled
def _primal_active_set_into(
    jacobian: np.ndarray, lower: np.ndarray, upper: np.ndarray, weights: np.ndarray,
    work: _SolverWorkspace, tensions: np.ndarray,
) -> None:
    """From a feasible T (S_jᵀT = −F in the box: the bounded least squares' answer, its cable states in
    work.cable_state), the minimiser of Σ w_i T_i² on the same set: primal active-set method (Nocedal & Wright,
    Algorithm 16.3), for the problems where the dual Newton iteration crawls (many cables at bounds, so that the
    free cables at the answer do not span and the dual has a kink there).

    The working set is the equality plus the bounds of the cables held at a bound; it is kept linearly independent,
    i.e. the free cables' rows span the n DOFs (the start is completed to a spanning set by Gram–Schmidt). Each
    step solves the equality-constrained problem on the free cables, T_F* = W_F⁻¹S_F y with S_FᵀT_F* = S_FᵀT_F, and
    walks toward it until a free cable meets a bound; at T_F* it frees the held cable with the most negative
    multiplier (w_i lo_i − s_iᵀy at a lower bound, s_iᵀy − w_i hi_i at an upper one) or stops when none is
    negative. T stays feasible throughout; the number of steps is capped.
    """
    n_cables, n_dof = jacobian.shape
    state = work.cable_state
    basis = work.normal_matrix  # first the orthonormal basis of the free rows (as its rows), then H's factor
    projection = work.step
    multiplier = work.multiplier
    target = work.target
    for i in range(n_cables):
        if state[i] == _PARKED:  # no bound to hold it
            state[i] = _FREE
    rank = 0
    for sweep in range(2):  # the free cables first, then held ones where they add a direction
        for i in range(n_cables):
            if rank == n_dof or state[i] == _FIXED or (sweep == 0) != (state[i] == _FREE):
                continue
            norm = 0.0
            for j in range(n_dof):
                projection[j] = jacobian[i, j]
                norm += jacobian[i, j] * jacobian[i, j]
            for k in range(rank):
                overlap = 0.0
                for j in range(n_dof):
                    overlap += basis[k, j] * projection[j]
                for j in range(n_dof):
                    projection[j] -= overlap * basis[k, j]
            remainder = 0.0
            for j in range(n_dof):
                remainder += projection[j] * projection[j]
            if remainder > SPAN_TOLERANCE * norm:
                scale = 1.0 / np.sqrt(remainder)
                for j in range(n_dof):
                    basis[rank, j] = projection[j] * scale
                rank += 1
                state[i] = _FREE
    if rank < n_dof:
        return
    at_subproblem_minimum = False
    for _ in range(4 * n_cables + 20):
        _zero_matrix(basis)
        for j in range(n_dof):
            target[j] = 0.0
        for i in range(n_cables):
            if state[i] != _FREE:
                continue
            for r in range(n_dof):
                target[r] += jacobian[i, r] * tensions[i]
                row_factor = jacobian[i, r] / weights[i]
                for c in range(r + 1):
                    basis[r, c] += row_factor * jacobian[i, c]
        if not _cholesky_factor_leading(basis, n_dof):
            return
        for j in range(n_dof):
            multiplier[j] = target[j]
        cholesky_solve_leading_in_place(basis, multiplier, n_dof)
        fraction = 1.0
        blocking = -1
        blocking_at_lower = False
        largest_step = 0.0
        largest_tension = 0.0
        for i in range(n_cables):
            projected = 0.0
            for j in range(n_dof):
                projected += jacobian[i, j] * multiplier[j]
            work.candidate[i] = projected
            largest_tension = max(largest_tension, abs(tensions[i]))
            if state[i] != _FREE:
                continue
            change = projected / weights[i] - tensions[i]
            largest_step = max(largest_step, abs(change))
            if change < 0.0 and lower[i] - tensions[i] > fraction * change:
                fraction = (lower[i] - tensions[i]) / change
                blocking = i
                blocking_at_lower = True
            elif change > 0.0 and upper[i] - tensions[i] < fraction * change:
                fraction = (upper[i] - tensions[i]) / change
                blocking = i
                blocking_at_lower = False
        if at_subproblem_minimum or largest_step <= NEWTON_TOLERANCE * largest_tension:
            releasing = -1
            most_negative = 0.0
            for i in range(n_cables):
                if state[i] == _AT_LOWER:
                    multiplier_i = weights[i] * lower[i] - work.candidate[i]
                elif state[i] == _AT_UPPER:
                    multiplier_i = work.candidate[i] - weights[i] * upper[i]
                else:
                    continue
                size = abs(weights[i] * tensions[i]) + abs(work.candidate[i])
                if multiplier_i < -NEWTON_TOLERANCE * size and multiplier_i < most_negative:
                    most_negative = multiplier_i
                    releasing = i
            if releasing < 0:
                return
            state[releasing] = _FREE
            at_subproblem_minimum = False
            continue
        for i in range(n_cables):
            if state[i] == _FREE:
                tensions[i] += fraction * (work.candidate[i] / weights[i] - tensions[i])
        at_subproblem_minimum = blocking < 0
        if blocking >= 0:  # exactly onto the bound, whatever the rounding of the step
            tensions[blocking] = lower[blocking] if blocking_at_lower else upper[blocking]
            state[blocking] = _AT_LOWER if blocking_at_lower else _AT_UPPER


@compiled
def _least_squares_fallback(
    jacobian: np.ndarray, force: np.ndarray, lower: np.ndarray, upper: np.ndarray, weights: np.ndarray,
    crossed_cable: int, work: _SolverWorkspace, tensions: np.ndarray,
) -> tuple:
    """The quadratic method's answer where the dual Newton iteration did not reach one: bounded least squares; if
    that meets the equality, the primal active-set method from there (the exact answer), else the verdict of the
    module docstring. A cable with crossed bounds (lo > hi) is held at hi."""
    n_cables, n_dof = jacobian.shape
    for i in range(n_cables):
        work.lower[i] = min(lower[i], upper[i])
        work.upper[i] = upper[i]
    _bounded_least_squares_into(jacobian, force, work, tensions)
    if crossed_cable >= 0:
        return False, crossed_cable, BOUND_LOWER
    if _relative_residual(jacobian, force, tensions, work.residual) <= FEASIBILITY_TOLERANCE:
        _primal_active_set_into(jacobian, lower, upper, weights, work, tensions)
        return True, -1, -1
    binding_cable = -1
    binding_bound = -1
    largest_multiplier = 0.0
    for i in range(n_cables):
        # Descent direction of ½‖S_jᵀT + F‖² along T_i: positive wants more tension, negative less.
        gradient = 0.0
        for j in range(n_dof):
            gradient += jacobian[i, j] * work.residual[j]
        at_lower = tensions[i] == work.lower[i]
        at_upper = tensions[i] == work.upper[i]
        if at_upper and gradient > largest_multiplier:
            largest_multiplier = gradient
            binding_cable = i
            binding_bound = BOUND_UPPER
        elif at_lower and -gradient > largest_multiplier:
            largest_multiplier = -gradient
            binding_cable = i
            binding_bound = BOUND_LOWER
    return False, binding_cable, binding_bound


# ---------------------------------------------------------------------------------------------------------------
# The methods and the kernel's entry point.


@compiled
def _square_into(
    jacobian: np.ndarray, force: np.ndarray, lower: np.ndarray, upper: np.ndarray, work: _SolverWorkspace,
    tensions: np.ndarray,
) -> bool:
    """m = n: T = −S_j⁻ᵀF (m,) into `tensions`; True when S_j is regular and T lies in the box.

    Not inlined, like the rest of `_quadratic_from_start_into`: the kernel distributes only for m > n, where this
    branch is dead, and inlining it there cost 8 s of its first compile (jit.py).
    """
    n_cables, n_dof = jacobian.shape
    for j in range(n_dof):
        work.target[j] = -force[j]
    if not _solve_transposed_square(jacobian, work.target, work, tensions):
        return False
    inside = True
    for i in range(n_cables):
        inside = inside and lower[i] <= tensions[i] <= upper[i]
    return inside


@compiled_inline
def _quadratic_into(
    jacobian: np.ndarray, force: np.ndarray, lower: np.ndarray, upper: np.ndarray, weights: np.ndarray,
    work: DistributionWorkspace, tensions: np.ndarray,
) -> tuple:
    n_cables, n_dof = jacobian.shape
    crossed_cable = -1
    for i in range(n_cables):
        if lower[i] > upper[i]:
            crossed_cable = i
            break
    start = -1
    if crossed_cable < 0 and n_cables > n_dof:
        start = _minimum_norm_start_into(jacobian, force, lower, upper, weights, work.target, work.multiplier,
                                         work.normal_matrix, work.residual, tensions)
        if start == 1:
            return True, -1, -1
    return _quadratic_from_start_into(jacobian, force, lower, upper, weights, crossed_cable, start, work, tensions)


@compiled
def _quadratic_from_start_into(
    jacobian: np.ndarray, force: np.ndarray, lower: np.ndarray, upper: np.ndarray, weights: np.ndarray,
    crossed_cable: int, start: int, work: DistributionWorkspace, tensions: np.ndarray,
) -> tuple:
    """The quadratic method after its start (`_quadratic_into`), with the scratch it allocates: m = n by LU; the
    dual Newton iteration from the minimum-norm multiplier (`start`: the code `_minimum_norm_start_into` returned,
    0 to go on from its multiplier, −1 for a singular S_jᵀW⁻¹S_j; −1 also where it did not run); the
    least-squares fallback where those do not end it (crossed bounds, a singular S_jᵀW⁻¹S_j, a Newton iteration
    without an answer)."""
    n_cables, n_dof = jacobian.shape
    solver_work = _solver_workspace(work, n_cables)
    if crossed_cable < 0:
        if n_cables == n_dof:
            if _square_into(jacobian, force, lower, upper, solver_work, tensions):
                return True, -1, -1
        elif start == 0 and _dual_newton_into(jacobian, force, lower, upper, weights, solver_work, tensions):
            return True, -1, -1
    return _least_squares_fallback(jacobian, force, lower, upper, weights, crossed_cable, solver_work, tensions)


@compiled
def _closed_form_into(
    jacobian: np.ndarray, force: np.ndarray, lower: np.ndarray, upper: np.ndarray,
    work: DistributionWorkspace, tensions: np.ndarray,
) -> tuple:
    """Pott's closed form (module docstring).

    Not inlined: inlined into the kernel it cost 5 s of the first compile, for a closed-form run ~7% faster.
    """
    n_cables, n_dof = jacobian.shape
    residual, matrix, step = work.residual, work.normal_matrix, work.step
    for i in range(n_cables):
        # T_m, the middle of the box; with one bound infinite, the finite one; with neither, 0.
        lower_finite = np.isfinite(lower[i])
        upper_finite = np.isfinite(upper[i])
        if lower_finite and upper_finite:
            tensions[i] = 0.5 * (lower[i] + upper[i])
        elif lower_finite:
            tensions[i] = lower[i]
        elif upper_finite:
            tensions[i] = upper[i]
        else:
            tensions[i] = 0.0
    _relative_residual(jacobian, force, tensions, residual)
    for r in range(n_dof):
        for c in range(r + 1):
            product = 0.0
            for i in range(n_cables):
                product += jacobian[i, r] * jacobian[i, c]
            matrix[r, c] = product
    if not _cholesky_factor_leading(matrix, n_dof):
        return False, -1, -1
    for j in range(n_dof):
        step[j] = residual[j]
    cholesky_solve_leading_in_place(matrix, step, n_dof)
    for i in range(n_cables):
        correction = 0.0
        for j in range(n_dof):
            correction += jacobian[i, j] * step[j]
        tensions[i] += correction
    binding_cable = -1
    binding_bound = -1
    largest_violation = 0.0
    for i in range(n_cables):
        if lower[i] - tensions[i] > largest_violation:
            largest_violation = lower[i] - tensions[i]
            binding_cable = i
            binding_bound = BOUND_LOWER
        if tensions[i] - upper[i] > largest_violation:
            largest_violation = tensions[i] - upper[i]
            binding_cable = i
            binding_bound = BOUND_UPPER
    return binding_cable < 0, binding_cable, binding_bound


@compiled_inline
def distribute_tensions_into(
    method: int, jacobian: np.ndarray, force: np.ndarray, lower: np.ndarray, upper: np.ndarray,
    weights: np.ndarray, work: DistributionWorkspace, tensions: np.ndarray,
) -> tuple:
    """Cable tensions T (m,) [N] for the generalized force F, S_jᵀT = −F, into `tensions`; allocation-free unless a
    bound is active (the dual Newton iteration and the fallbacks allocate their scratch).

    method: DISTRIBUTION_QUADRATIC or DISTRIBUTION_CLOSED_FORM (any other code runs the quadratic method).
    jacobian: (m, n) S_j, m ≥ n. force: (n,) F [N, N·m]. lower, upper: (m,) bounds [N], ±inf allowed.
    weights: (m,) w_i > 0 of Σ w_i T_i² (quadratic only). work: `new_distribution_workspace(n)`.
    Returns (feasible, binding cable or −1, BOUND_LOWER / BOUND_UPPER or −1); the binding cable is −1 when feasible.

    quadratic, feasible: the unique minimiser of Σ w_i T_i² with S_jᵀT = −F and lo ≤ T ≤ hi (for m = n,
    T = −S_j⁻ᵀF by LU). Infeasible: tensions in the box minimising ‖S_jᵀT + F‖₂ (held at hi for crossed bounds).
    closed_form: T = T_m + S_j(S_jᵀS_j)⁻¹(−F − S_jᵀT_m), unclipped, feasible iff it lies in the box.
    How the verdict and the binding cable are decided: see the module docstring.
    """
    if method == DISTRIBUTION_CLOSED_FORM:
        return _closed_form_into(jacobian, force, lower, upper, work, tensions)
    return _quadratic_into(jacobian, force, lower, upper, weights, work, tensions)


class TensionDistribution(NamedTuple):
    """Result of `distribute_tensions`."""

    tensions: np.ndarray  # (m,) T [N]
    feasible: bool  # S_jᵀT = −F inside the box (see the module docstring for the tolerance)
    binding_cable: int  # 0-based cable whose bound binds when infeasible, else −1
    binding_bound: str | None  # "lower" or "upper" when infeasible, else None


def _bound_vector(bound: object, name: str, n_cables: int) -> np.ndarray:
    values = np.asarray(bound, dtype=np.float64)
    if values.ndim == 0:
        values = np.full(n_cables, float(values))
    if values.shape != (n_cables,):
        raise ValueError(f"{name} must be a scalar or have shape ({n_cables},) (one per cable), got {values.shape}")
    if np.isnan(values).any():
        raise ValueError(f"{name} contains NaN")
    return np.ascontiguousarray(values)


def distribute_tensions(
    jacobian: np.ndarray,
    force: np.ndarray,
    lower: np.ndarray | float,
    upper: np.ndarray | float,
    weights: np.ndarray | None = None,
    method: str = "quadratic",
) -> TensionDistribution:
    """Cable tensions T [N] with S_jᵀT = −F for one pose: the checked, allocating wrapper of
    `distribute_tensions_into` (see there and the module docstring for what each method returns).

    jacobian: (m, n) S_j with m ≥ n ≥ 1, finite. force: (n,) F [N, N·m], finite. lower, upper: (m,) or scalars [N];
    lower may be −inf, upper +inf; lower > upper is allowed (infeasible). weights: (m,) positive, default 1.
    method: "quadratic" or "closed_form". Raises ValueError on anything else.
    """
    if method not in DISTRIBUTION_METHODS:
        raise ValueError(f"unknown distribution method {method!r}; expected one of {sorted(DISTRIBUTION_METHODS)}")
    jacobian = np.ascontiguousarray(jacobian, dtype=np.float64)
    if jacobian.ndim != 2 or jacobian.shape[1] < 1:
        raise ValueError(f"jacobian must be a 2-D array (cables × DOFs), got shape {jacobian.shape}")
    n_cables, n_dof = jacobian.shape
    if n_cables < n_dof:
        raise ValueError(f"need at least as many cables as DOFs: jacobian has {n_cables} rows and {n_dof} columns")
    if not np.isfinite(jacobian).all():
        raise ValueError("jacobian contains non-finite values")
    force = np.ascontiguousarray(force, dtype=np.float64)
    if force.shape != (n_dof,):
        raise ValueError(f"force must have shape ({n_dof},) (one per DOF, the jacobian's columns), got {force.shape}")
    if not np.isfinite(force).all():
        raise ValueError("force contains non-finite values")
    lower = _bound_vector(lower, "lower", n_cables)
    upper = _bound_vector(upper, "upper", n_cables)
    if (lower == np.inf).any() or (upper == -np.inf).any():
        raise ValueError("lower may not be +inf and upper may not be -inf")
    if weights is None:
        weights = np.ones(n_cables)
    weights = np.ascontiguousarray(weights, dtype=np.float64)
    if weights.shape != (n_cables,):
        raise ValueError(f"weights must have shape ({n_cables},) (one per cable), got {weights.shape}")
    if not (np.isfinite(weights) & (weights > 0.0)).all():
        raise ValueError("weights must be positive and finite")
    tensions = np.empty(n_cables)
    feasible, binding_cable, binding_bound = distribute_tensions_into(
        DISTRIBUTION_METHODS[method], jacobian, force, lower, upper, weights,
        new_distribution_workspace(n_dof), tensions,
    )
    return TensionDistribution(tensions, bool(feasible), int(binding_cable), BOUND_NAMES.get(int(binding_bound)))
