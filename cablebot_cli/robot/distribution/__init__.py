"""Tension distribution for robots with more cables than DOFs (docs/model.md §10 [R11]): the entry points.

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

The package's modules: `common` (bound codes, tolerances, workspaces, the residual), `quadratic` (the start, the
dual Newton iteration, m = n), `least_squares` (the fallback), `closed_form`, and `later_stages` (the closed-form
method and all of the quadratic one after its start, behind one C entry point that the kernel calls by address);
this one holds the entry points.
`distribute_tensions_into` is the compiled entry point for any m ≥ n and `distribute_redundant_tensions_into` the
kernel's, for m > n (one call per RK4 stage; allocation-free when no bound is active, the later stages allocate
their scratch when they run);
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

from cablebot_cli.jit import compiled_inline
from cablebot_cli.robot.distribution import later_stages
from cablebot_cli.robot.distribution.common import (
    BOUND_LOWER,
    BOUND_NAMES,
    BOUND_UPPER,
    DISTRIBUTION_CLOSED_FORM,
    DISTRIBUTION_QUADRATIC,
    DistributionWorkspace,
    distribution_workspace,
    new_distribution_workspace,
)
from cablebot_cli.robot.distribution.later_stages import later_stages_into
from cablebot_cli.robot.distribution.quadratic import crossed_cable_of, minimum_norm_start_into, square_quadratic_into

__all__ = [
    "BOUND_LOWER",
    "BOUND_NAMES",
    "BOUND_UPPER",
    "DISTRIBUTION_CLOSED_FORM",
    "DISTRIBUTION_METHODS",
    "DISTRIBUTION_QUADRATIC",
    "DistributionWorkspace",
    "TensionDistribution",
    "distribute_redundant_tensions_into",
    "distribute_tensions",
    "distribute_tensions_into",
    "distribution_workspace",
    "later_stages",
    "new_distribution_workspace",
]

DISTRIBUTION_METHODS = {"quadratic": DISTRIBUTION_QUADRATIC, "closed_form": DISTRIBUTION_CLOSED_FORM}
"""Scenario name of each method → the code the kernel passes."""


@compiled_inline
def distribute_tensions_into(
    method: int, jacobian: np.ndarray, force: np.ndarray, lower: np.ndarray, upper: np.ndarray,
    weights: np.ndarray, work: DistributionWorkspace, tensions: np.ndarray,
) -> tuple:
    """Cable tensions T (m,) [N] for the generalized force F, S_jᵀT = −F, into `tensions`; allocation-free unless a
    bound is active (the dual Newton iteration and the fallbacks allocate their scratch).

    method: DISTRIBUTION_QUADRATIC or DISTRIBUTION_CLOSED_FORM (any other code runs the quadratic method).
    jacobian: (m, n) S_j, m ≥ n. force: (n,) F [N, N·m]. lower, upper: (m,) bounds [N], ±inf allowed.
    weights: (m,) w_i > 0 of Σ w_i T_i² (quadratic only). work: `new_distribution_workspace(n,
    later_stages.address())` (`distribution_workspace` from Python). Every array C-contiguous.
    Returns (feasible, binding cable or −1, BOUND_LOWER / BOUND_UPPER or −1); the binding cable is −1 when feasible.

    quadratic, feasible: the unique minimiser of Σ w_i T_i² with S_jᵀT = −F and lo ≤ T ≤ hi (for m = n,
    T = −S_j⁻ᵀF by LU). Infeasible: tensions in the box minimising ‖S_jᵀT + F‖₂ (held at hi for crossed bounds).
    closed_form: T = T_m + S_j(S_jᵀS_j)⁻¹(−F − S_jᵀT_m), unclipped, feasible iff it lies in the box.
    How the verdict and the binding cable are decided: see the module docstring.
    """
    n_cables, n_dof = jacobian.shape
    if n_cables == n_dof and method != DISTRIBUTION_CLOSED_FORM:
        return square_quadratic_into(jacobian, force, lower, upper, weights, work, tensions)
    return distribute_redundant_tensions_into(method, jacobian, force, lower, upper, weights, work, tensions)


@compiled_inline
def distribute_redundant_tensions_into(
    method: int, jacobian: np.ndarray, force: np.ndarray, lower: np.ndarray, upper: np.ndarray,
    weights: np.ndarray, work: DistributionWorkspace, tensions: np.ndarray,
) -> tuple:
    """`distribute_tensions_into` for m > n only, the kernel's entry point: without the m = n branch, which its
    compile would otherwise include (numba compiles every function a function calls, whether or not it runs).

    The quadratic method's minimum-norm start is inlined here, the every-stage path when no bound is active; the
    rest, and the closed-form method, are the later stages, a call by address (`later_stages`)."""
    crossed_cable = crossed_cable_of(lower, upper)
    start = -1
    if method != DISTRIBUTION_CLOSED_FORM and crossed_cable < 0:
        start = minimum_norm_start_into(jacobian, force, lower, upper, weights, work.target, work.multiplier,
                                        work.normal_matrix, work.residual, tensions)
        if start == 1:
            return True, -1, -1
    return later_stages_into(method, jacobian, force, lower, upper, weights, crossed_cable, start, work, tensions)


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
        distribution_workspace(n_dof, later_stages.address()), tensions,
    )
    return TensionDistribution(tensions, bool(feasible), int(binding_cable), BOUND_NAMES.get(int(binding_bound)))
