"""Allocation-free dense linear algebra for the small (n×n, n ≤ 6) systems of the closed loop.

The functions are inlined into their callers: measured, that makes the kernel about 10% faster and its
one-time compile shorter (fewer separately compiled functions).

The kernel solves two n×n systems per RK4 stage (the controller's S_jᵀ solve, or the tension distribution's,
and the plant's mass matrix); calling LAPACK through numpy would allocate on every call, so LU with partial
pivoting and Cholesky are written out here. Every function works in place on caller-owned buffers; the size is
the matrix's.
"""

import numpy as np

from cablebot_cli.jit import compiled_inline

@compiled_inline
def lu_factor_in_place(matrix: np.ndarray, pivots: np.ndarray) -> bool:
    """Overwrite `matrix` (n×n) with its LU factors: unit lower L below the diagonal, U above it, and the
    RECIPROCALS 1/u_ii on the diagonal (the solves are latency-bound, and a multiply is cheaper than a divide).

    `pivots` (n,) int receives the row swapped into place at each step. Returns False when a pivot is exactly
    zero (singular matrix); the caller decides what that means physically.
    """
    size = matrix.shape[0]
    for col in range(size):
        best_row = col
        best_abs = abs(matrix[col, col])
        for row in range(col + 1, size):
            candidate = abs(matrix[row, col])
            if candidate > best_abs:
                best_abs = candidate
                best_row = row
        pivots[col] = best_row
        if best_abs == 0.0:
            return False
        if best_row != col:
            for j in range(size):
                swap = matrix[col, j]
                matrix[col, j] = matrix[best_row, j]
                matrix[best_row, j] = swap
        inverse_pivot = 1.0 / matrix[col, col]
        for row in range(col + 1, size):
            factor = matrix[row, col] * inverse_pivot
            matrix[row, col] = factor
            for j in range(col + 1, size):
                matrix[row, j] -= factor * matrix[col, j]
        matrix[col, col] = inverse_pivot
    return True


@compiled_inline
def lu_solve_in_place(factors: np.ndarray, pivots: np.ndarray, rhs: np.ndarray) -> None:
    """Overwrite `rhs` (n,) with the solution of A x = rhs, given A's factors from `lu_factor_in_place`."""
    size = rhs.shape[0]
    for col in range(size):
        swap_row = pivots[col]
        if swap_row != col:
            swap = rhs[col]
            rhs[col] = rhs[swap_row]
            rhs[swap_row] = swap
    for row in range(size):
        accumulated = rhs[row]
        for j in range(row):
            accumulated -= factors[row, j] * rhs[j]
        rhs[row] = accumulated
    for row in range(size - 1, -1, -1):
        accumulated = rhs[row]
        for j in range(row + 1, size):
            accumulated -= factors[row, j] * rhs[j]
        rhs[row] = accumulated * factors[row, row]


@compiled_inline
def one_norm_condition(matrix: np.ndarray, factors: np.ndarray, pivots: np.ndarray, column: np.ndarray) -> float:
    """1-norm condition number ‖A‖₁ ‖A⁻¹‖₁ of `matrix` (n×n), given its LU `factors` and `pivots`.

    ‖A⁻¹‖₁ is the largest column sum of A⁻¹, built one column at a time in the scratch vector `column` (n,).
    """
    size = matrix.shape[0]
    matrix_norm = 0.0
    for j in range(size):
        column_sum = 0.0
        for i in range(size):
            column_sum += abs(matrix[i, j])
        matrix_norm = max(matrix_norm, column_sum)
    inverse_norm = 0.0
    for j in range(size):
        for i in range(size):
            column[i] = 0.0
        column[j] = 1.0
        lu_solve_in_place(factors, pivots, column)
        column_sum = 0.0
        for i in range(size):
            column_sum += abs(column[i])
        inverse_norm = max(inverse_norm, column_sum)
    return matrix_norm * inverse_norm


@compiled_inline
def cholesky_factor_leading_in_place(matrix: np.ndarray, size: int, smallest_pivot: float) -> bool:
    """Overwrite the lower triangle of the leading size×size block of the symmetric `matrix` with L, A = L Lᵀ,
    except that the diagonal holds the reciprocals 1/l_ii (see `lu_factor_in_place` for why).

    Returns False when a pivot is not above `smallest_pivot` (0: the block is not positive definite).
    """
    for col in range(size):
        diagonal = matrix[col, col]
        for k in range(col):
            diagonal -= matrix[col, k] * matrix[col, k]
        if not diagonal > smallest_pivot:
            return False
        inverse_diagonal = 1.0 / np.sqrt(diagonal)
        matrix[col, col] = inverse_diagonal
        for row in range(col + 1, size):
            accumulated = matrix[row, col]
            for k in range(col):
                accumulated -= matrix[row, k] * matrix[col, k]
            matrix[row, col] = accumulated * inverse_diagonal
    return True


@compiled_inline
def cholesky_solve_leading_in_place(factor: np.ndarray, rhs: np.ndarray, size: int) -> None:
    """Overwrite rhs[:size] with the solution of A x = rhs, given the factor of A's leading size×size block from
    `cholesky_factor_leading_in_place`."""
    for row in range(size):
        accumulated = rhs[row]
        for k in range(row):
            accumulated -= factor[row, k] * rhs[k]
        rhs[row] = accumulated * factor[row, row]
    for row in range(size - 1, -1, -1):
        accumulated = rhs[row]
        for k in range(row + 1, size):
            accumulated -= factor[k, row] * rhs[k]
        rhs[row] = accumulated * factor[row, row]


@compiled_inline
def cholesky_factor_in_place(matrix: np.ndarray) -> bool:
    """`cholesky_factor_leading_in_place` of the whole symmetric positive definite `matrix` (n×n); False when a
    pivot is not positive."""
    return cholesky_factor_leading_in_place(matrix, matrix.shape[0], 0.0)


@compiled_inline
def cholesky_solve_in_place(factor: np.ndarray, rhs: np.ndarray) -> None:
    """Overwrite `rhs` (n,) with the solution of A x = rhs, given the factor from `cholesky_factor_in_place`."""
    cholesky_solve_leading_in_place(factor, rhs, rhs.shape[0])
