"""The quadratic method's fallback for the problems its dual iteration does not finish (shapes: n DOFs, m cables):
bounded least squares, which either proves that no tension in the box meets the equality or starts the primal
active-set method, which then finds the exact answer.
"""

import numpy as np

from cablebot_cli.jit import compiled, compiled_inline
from cablebot_cli.robot.distribution.common import (
    BOUND_LOWER,
    BOUND_UPPER,
    FEASIBILITY_TOLERANCE,
    NEWTON_TOLERANCE,
    SolverWorkspace,
    cholesky_factor_leading,
    relative_residual,
    zero_matrix,
)
from cablebot_cli.robot.linalg import cholesky_solve_leading_in_place

SPAN_TOLERANCE = 1e-12
"""A row adds a direction to the free rows' span when more than this fraction of its squared norm is outside it."""

# States of a cable in the bounded least squares and the primal active-set method.
_AT_LOWER = 0
_AT_UPPER = 1
_FREE = 2
_PARKED = 3  # both bounds infinite, held at 0 until it enters the free set
_FIXED = 4  # lo = hi


# Bounded least squares: min ‖S_jᵀT + F‖₂ over the box, for the problems with no feasible answer.


@compiled
def _bounded_least_squares_into(
    jacobian: np.ndarray, force: np.ndarray, work: SolverWorkspace, tensions: np.ndarray
) -> None:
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
        if relative_residual(jacobian, force, tensions, residual) <= NEWTON_TOLERANCE or free_count == n_dof:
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
            solved = cholesky_factor_leading(matrix, free_count)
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
    work: SolverWorkspace, tensions: np.ndarray,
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
        zero_matrix(basis)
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
        if not cholesky_factor_leading(basis, n_dof):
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


@compiled_inline
def least_squares_fallback(
    jacobian: np.ndarray, force: np.ndarray, lower: np.ndarray, upper: np.ndarray, weights: np.ndarray,
    crossed_cable: int, work: SolverWorkspace, tensions: np.ndarray,
) -> tuple:
    """The quadratic method's answer where the dual Newton iteration did not reach one: bounded least squares; if
    that meets the equality, the primal active-set method from there (the exact answer), else the verdict of the
    docstring of the package (`robot.distribution`). A cable with crossed bounds (lo > hi) is held at hi.

    Inlined into its two callers, the later stages' entry point and the m = n quadratic method: as a call of its
    own it was one more module that re-optimised the two methods' code linked into it, and the later stages took
    13.2–14.7 s to compile rather than 12.1–12.4 s."""
    n_cables, n_dof = jacobian.shape
    for i in range(n_cables):
        work.lower[i] = min(lower[i], upper[i])
        work.upper[i] = upper[i]
    _bounded_least_squares_into(jacobian, force, work, tensions)
    if crossed_cable >= 0:
        return False, crossed_cable, BOUND_LOWER
    if relative_residual(jacobian, force, tensions, work.residual) <= FEASIBILITY_TOLERANCE:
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
