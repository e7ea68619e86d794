"""Pott's closed-form method (the package docstring): the middle of the box, moved onto the equality by the
pseudo-inverse of S_jᵀ; feasible when that lies in the box."""

import numpy as np

from cablebot_cli.jit import compiled
from cablebot_cli.robot.distribution.common import (
    BOUND_LOWER,
    BOUND_UPPER,
    DistributionWorkspace,
    cholesky_factor_leading,
    relative_residual,
)
from cablebot_cli.robot.linalg import cholesky_solve_leading_in_place

@compiled
def closed_form_into(
    jacobian: np.ndarray, force: np.ndarray, lower: np.ndarray, upper: np.ndarray,
    work: DistributionWorkspace, tensions: np.ndarray,
) -> tuple:
    """Pott's closed form (module docstring; the package docstring for the verdict).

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
    relative_residual(jacobian, force, tensions, residual)
    for r in range(n_dof):
        for c in range(r + 1):
            product = 0.0
            for i in range(n_cables):
                product += jacobian[i, r] * jacobian[i, c]
            matrix[r, c] = product
    if not cholesky_factor_leading(matrix, n_dof):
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
