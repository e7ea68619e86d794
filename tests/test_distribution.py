"""Tension distribution (the robot.distribution package, docs/model.md §10): against closed forms and independent
solvers; "check N" is the row of the reference checks in docs/model.md §7.

The cable Jacobians are built here from anchors and attachment points with their own small numpy formula
(docs/model.md §1.3, §9), not with the package's kinematics: S_j row i = ∂q_i/∂X, u_i the unit vector from the
platform toward anchor i.
"""

import numpy as np
import pytest
import quadprog
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy.optimize import linprog, lsq_linear

from cablebot_cli.jit import compiled
from cablebot_cli.robot.distribution import (
    BOUND_LOWER,
    BOUND_UPPER,
    DISTRIBUTION_CLOSED_FORM,
    DISTRIBUTION_QUADRATIC,
    distribute_redundant_tensions_into,
    distribute_tensions,
    distribute_tensions_into,
    later_stages,
    new_distribution_workspace,
)
from cablebot_cli.robot.linalg import lu_factor_in_place, lu_solve_in_place

GRAVITY = 9.81
CLASSES = ("spatial", "point_mass", "planar", "planar_point")
N_DOF = {"spatial": 6, "point_mass": 3, "planar": 3, "planar_point": 2}
MAX_CONDITION = 1e3
"""Random geometries with cond(S_j) above this are drawn again: the kernel's `max_condition` monitor stops a run
long before (the ICaSbot reaches 70), and the 1e-7 agreement would otherwise measure the conditioning."""


def unit_rows(vectors: np.ndarray) -> np.ndarray:
    return vectors / np.linalg.norm(vectors, axis=1)[:, None]


def rotation_y(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def random_rotation(rng: np.random.Generator, spread: float) -> np.ndarray:
    """exp of a random skew matrix (Rodrigues), angle up to `spread` rad."""
    axis = unit_rows(rng.normal(size=(1, 3)))[0]
    angle = rng.uniform(-spread, spread)
    skew = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    return np.eye(3) + np.sin(angle) * skew + (1.0 - np.cos(angle)) * skew @ skew


def cable_jacobian(robot_class: str, anchors: np.ndarray, attachments: np.ndarray, position: np.ndarray,
                   rotation: np.ndarray) -> np.ndarray:
    """S_j (m×n): spatial rows [−u_iᵀ, −((R b_i)×u_i)ᵀ] (world angular velocity), point mass −u_iᵀ,
    planar [−u_x, −u_z, −((R b_i)×u_i)_y], planar point [−u_x, −u_z]."""
    offsets = attachments @ rotation.T
    directions = unit_rows(anchors - position - offsets)
    moments = np.cross(offsets, directions)
    if robot_class == "spatial":
        return np.hstack([-directions, -moments])
    if robot_class == "point_mass":
        return -directions
    if robot_class == "planar":
        return np.column_stack([-directions[:, 0], -directions[:, 2], -moments[:, 1]])
    return np.column_stack([-directions[:, 0], -directions[:, 2]])


def random_jacobian(rng: np.random.Generator, robot_class: str, n_cables: int) -> np.ndarray:
    """A random robot of the class: anchors spread over a 2 m × 2 m × 1 m frame around the platform (z down),
    attachment points within 0.15 m of the CoM, a random pose and tilt."""
    while True:
        anchors = rng.uniform([-1.0, -1.0, -0.5], [1.0, 1.0, 0.5], size=(n_cables, 3))
        attachments = rng.uniform(-0.15, 0.15, size=(n_cables, 3))
        position = rng.uniform([-0.2, -0.2, 0.2], [0.2, 0.2, 0.6])
        rotation = random_rotation(rng, 0.4)
        if robot_class in ("planar", "planar_point"):
            anchors[:, 1] = attachments[:, 1] = position[1] = 0.0
            rotation = rotation_y(rng.uniform(-0.4, 0.4))
        if robot_class in ("point_mass", "planar_point"):
            attachments[:] = 0.0
        jacobian = cable_jacobian(robot_class, anchors, attachments, position, rotation)
        if np.linalg.cond(jacobian) < MAX_CONDITION:
            return jacobian


def quadprog_tensions(jacobian, force, lower, upper, weights):
    """min ½ TᵀWT s.t. S_jᵀT = −F, T ≥ lo, −T ≥ −hi (finite bounds only), by quadprog; None if it finds none."""
    n_cables, n_dof = jacobian.shape
    columns = [jacobian]
    offsets = [-force]
    finite_lower = np.isfinite(lower)
    finite_upper = np.isfinite(upper)
    columns += [np.eye(n_cables)[:, finite_lower], -np.eye(n_cables)[:, finite_upper]]
    offsets += [lower[finite_lower], -upper[finite_upper]]
    try:
        return quadprog.solve_qp(np.diag(weights), np.zeros(n_cables), np.hstack(columns), np.concatenate(offsets),
                                 meq=n_dof)[0]
    except ValueError:  # "constraints are inconsistent, no solution"
        return None


def residual_scale(jacobian, force, tensions) -> float:
    """max_j (|F_j| + Σ_i |S_ij T_i|), the size of the terms of S_jᵀT + F: what its rounding is relative to."""
    return (np.abs(force) + np.abs(jacobian * tensions[:, None]).sum(axis=0)).max()


def random_problem(rng: np.random.Generator):
    """A random class, size, geometry, force and bound set. The force is −S_jᵀT_ref for a reference tension T_ref,
    plus sometimes a push; the bounds are drawn around T_ref in five kinds, so that all three outcomes occur: no
    active bound, some active bound, no feasible tension."""
    robot_class = CLASSES[rng.integers(len(CLASSES))]
    n_dof = N_DOF[robot_class]
    n_cables = int(rng.integers(n_dof, 13))
    jacobian = random_jacobian(rng, robot_class, n_cables)
    reference = rng.uniform(2.0, 20.0, n_cables)
    force = -jacobian.T @ reference
    kind = rng.integers(5)
    if kind == 0:  # wide: usually nothing active
        lower, upper = np.full(n_cables, -1e3), np.full(n_cables, 1e3)
    elif kind == 1:  # one-sided, as with T_min only
        lower, upper = np.zeros(n_cables), np.full(n_cables, np.inf)
    elif kind == 2:  # tight around the reference: active bounds, still feasible
        lower = reference - rng.uniform(0.0, 3.0, n_cables)
        upper = reference + rng.uniform(0.0, 3.0, n_cables)
    elif kind == 3:  # a push: often infeasible
        lower, upper = np.zeros(n_cables), reference + rng.uniform(0.0, 2.0, n_cables)
        force = force + rng.normal(0.0, 20.0, n_dof)
    else:  # mixed infinite and finite bounds, random weights below
        lower = np.where(rng.random(n_cables) < 0.3, -np.inf, rng.uniform(0.0, 8.0, n_cables))
        upper = np.where(rng.random(n_cables) < 0.3, np.inf, rng.uniform(10.0, 25.0, n_cables))
    weights = np.ones(n_cables) if kind != 4 else rng.uniform(0.5, 2.0, n_cables)
    return jacobian, force, lower, upper, weights


def test_quadratic_matches_quadprog_and_bounded_least_squares_on_random_robots():
    """Check 20: the quadratic method equals quadprog's QP answer to 1e-7 (relative to ‖T‖∞) whenever quadprog
    finds one; where it finds none, the residual ‖S_jᵀT + F‖ equals scipy's BVLS minimum (lsq_linear) to 1e-9 of
    the force scale, T is in the box, and the binding cable sits at the bound named."""
    rng = np.random.default_rng(20)
    outcomes = {"inactive": 0, "active": 0, "infeasible": 0}
    for _ in range(300):
        jacobian, force, lower, upper, weights = random_problem(rng)
        result = distribute_tensions(jacobian, force, lower, upper, weights)
        expected = quadprog_tensions(jacobian, force, lower, upper, weights)
        if expected is not None:
            assert result.feasible
            assert result.binding_cable == -1 and result.binding_bound is None
            np.testing.assert_allclose(result.tensions, expected, rtol=0, atol=1e-7 * np.abs(expected).max())
            on_bound = np.isclose(expected, lower, rtol=1e-9, atol=1e-9) | np.isclose(expected, upper, rtol=1e-9, atol=1e-9)
            outcomes["active" if on_bound.any() else "inactive"] += 1
            continue
        outcomes["infeasible"] += 1
        assert not result.feasible
        assert np.all(result.tensions >= lower) and np.all(result.tensions <= upper)
        reference = lsq_linear(jacobian.T, -force, bounds=(lower, upper), method="bvls", tol=1e-14)
        residual = np.linalg.norm(jacobian.T @ result.tensions + force)
        scale = np.abs(force).max() + np.abs(jacobian.T @ reference.x).max()
        assert abs(residual - np.linalg.norm(reference.fun)) <= 1e-9 * scale
        bound = lower if result.binding_bound == "lower" else upper
        assert 0 <= result.binding_cable < len(lower)
        assert result.tensions[result.binding_cable] == bound[result.binding_cable]
    assert min(outcomes.values()) >= 30, outcomes


def test_quadratic_matches_quadprog_with_narrow_boxes_and_uneven_weights():
    """Check 20 where the dual Newton iteration crawls and the primal active-set method finishes: boxes
    1e-4 N to 10 N wide around a feasible T_ref, so that many cables sit at bounds and the free ones may not span,
    and weights over six decades. Same T as quadprog to 1e-7 relative."""
    rng = np.random.default_rng(16)
    for _ in range(150):
        robot_class = CLASSES[rng.integers(len(CLASSES))]
        n_cables = int(rng.integers(N_DOF[robot_class] + 1, 17))
        jacobian = random_jacobian(rng, robot_class, n_cables)
        reference = rng.uniform(-5.0, 20.0, n_cables)
        width = 10.0 ** rng.uniform(-4.0, 1.0, n_cables)
        lower = reference - width * rng.random(n_cables)
        upper = lower + width
        weights = 10.0 ** rng.uniform(-3.0, 3.0, n_cables)
        force = -jacobian.T @ reference
        expected = quadprog_tensions(jacobian, force, lower, upper, weights)
        result = distribute_tensions(jacobian, force, lower, upper, weights)
        assert result.feasible
        np.testing.assert_allclose(result.tensions, expected, rtol=0, atol=1e-7 * np.abs(expected).max())


def spatial_eight_cable_jacobian() -> np.ndarray:
    """An 8-cable spatial robot: anchors at the corners of a 2 × 2 × 0.4 m frame, attachments at the corners of a
    0.2 × 0.2 × 0.1 m box, crossed in pairs; platform at (0.05, −0.03, 0.45), slightly tilted."""
    corners = np.array([[x, y, z] for z in (-0.2, 0.2) for x, y in ((1, 1), (-1, 1), (-1, -1), (1, -1))], dtype=float)
    anchors = corners
    attachments = corners[[1, 0, 3, 2, 5, 4, 7, 6]] * [0.1, 0.1, 0.25]
    rotation = random_rotation(np.random.default_rng(8), 0.2)
    return cable_jacobian("spatial", anchors, attachments, np.array([0.05, -0.03, 0.45]), rotation)


def test_inactive_bounds_give_the_minimum_norm_solution_on_an_eight_cable_spatial_robot():
    """Check 21: with no active bound, T = −S_j(S_jᵀS_j)⁻¹F (pseudo-inverse) to 1e-9 relative; with weights,
    T = −W⁻¹S_j(S_jᵀW⁻¹S_j)⁻¹F (closed forms)."""
    jacobian = spatial_eight_cable_jacobian()
    force = np.array([1.5, -2.0, -3.0 * GRAVITY, 0.1, -0.2, 0.05])
    minimum_norm = -jacobian @ np.linalg.solve(jacobian.T @ jacobian, force)
    result = distribute_tensions(jacobian, force, np.full(8, -1e4), np.full(8, 1e4))
    assert result.feasible
    np.testing.assert_allclose(result.tensions, minimum_norm, rtol=1e-9)
    weights = np.linspace(0.5, 2.0, 8)
    inverse_weighted = jacobian / weights[:, None]
    weighted = -inverse_weighted @ np.linalg.solve(jacobian.T @ inverse_weighted, force)
    result = distribute_tensions(jacobian, force, -np.inf, np.inf, weights)
    assert result.feasible
    np.testing.assert_allclose(result.tensions, weighted, rtol=1e-9)


def test_as_many_cables_as_dofs_gives_the_inverse_transpose():
    """m = n: T = −S_j⁻ᵀF (to 1e-12 relative, a linear solve either way); outside the box it is infeasible."""
    jacobian = random_jacobian(np.random.default_rng(6), "spatial", 6)
    force = np.array([0.3, 0.2, -1.1 * GRAVITY, 0.01, 0.02, -0.01])
    expected = np.linalg.solve(jacobian.T, -force)
    result = distribute_tensions(jacobian, force, -np.inf, np.inf)
    assert result.feasible
    np.testing.assert_allclose(result.tensions, expected, rtol=1e-12)
    lower = np.full(6, -np.inf)
    lower[np.argmax(expected)] = expected.max() + 1.0
    result = distribute_tensions(jacobian, force, lower, np.inf)
    assert not result.feasible
    assert result.tensions[result.binding_cable] == lower[result.binding_cable]


@compiled
def part_one_tensions(jacobian, force):
    """T = −S_j⁻ᵀF as the Part I controller solves it (smc.motor_torque_command_into): LU of S_jᵀ from linalg."""
    factors = np.empty((6, 6))
    pivots = np.empty(6, dtype=np.int64)
    tensions = np.empty(6)
    for i in range(6):
        tensions[i] = -force[i]
        for j in range(6):
            factors[i, j] = jacobian[j, i]
    lu_factor_in_place(factors, pivots)
    lu_solve_in_place(factors, pivots, tensions)
    return tensions


def test_six_cables_reproduce_the_part_one_solve_bit_for_bit():
    """Check 17 for the distribution: with m = n = 6 inside the box, the same bits as Part I's LU solve."""
    rng = np.random.default_rng(17)
    for _ in range(50):
        jacobian = random_jacobian(rng, "spatial", 6)
        force = rng.normal(0.0, 5.0, 6)
        expected = part_one_tensions(jacobian, force)
        np.testing.assert_array_equal(distribute_tensions(jacobian, force, -np.inf, np.inf).tensions, expected)


def test_symmetric_four_cable_point_mass_at_rest():
    """Check 18: anchors (±a, ±a, 0), mass m at (0, 0, z), at rest F = g = (0, 0, −m g₀): every
    T_i = m g₀ √(2a² + z²)/(4z) = 7.58118 N for a = 0.5, z = 0.6, m = 2 (1e-9 relative, closed form)."""
    a, z, mass = 0.5, 0.6, 2.0
    anchors = np.array([[a, a, 0.0], [-a, a, 0.0], [-a, -a, 0.0], [a, -a, 0.0]])
    jacobian = cable_jacobian("point_mass", anchors, np.zeros((4, 3)), np.array([0.0, 0.0, z]), np.eye(3))
    expected = mass * GRAVITY * np.sqrt(2 * a**2 + z**2) / (4 * z)
    assert expected == pytest.approx(7.58118, abs=5e-6)
    for method in ("quadratic", "closed_form"):
        result = distribute_tensions(jacobian, np.array([0.0, 0.0, -mass * GRAVITY]), 0.0, 100.0, method=method)
        assert result.feasible
        np.testing.assert_allclose(result.tensions, expected, rtol=1e-9)


def test_fig9_planar_point_statics():
    """Check 19: the Fig. 9 robot (anchors x = −0.59, 0, 0.59 on z = 0, 1.1 kg), static minimum-norm
    tensions of docs/model.md §12 to 1e-5 N."""
    anchors = np.array([[-0.59, 0.0, 0.0], [0.0, 0.0, 0.0], [0.59, 0.0, 0.0]])
    expected = {(0.0, 0.45): (3.77065, 6.21759, 3.77065), (0.05, 0.45): (3.24713, 6.17895, 4.34589),
                (0.0, 0.1): (1.70788, 10.2202, 1.70788)}
    for (x, z), tensions in expected.items():
        jacobian = cable_jacobian("planar_point", anchors, np.zeros((3, 3)), np.array([x, 0.0, z]), np.eye(3))
        result = distribute_tensions(jacobian, np.array([0.0, -1.1 * GRAVITY]), 0.0, np.inf)
        assert result.feasible
        np.testing.assert_allclose(result.tensions, tensions, atol=1e-5 if z > 0.2 else 1e-4)


def closed_form_formula(jacobian, force, middle):
    return middle + np.linalg.pinv(jacobian.T) @ (-force - jacobian.T @ middle)


def test_closed_form_equals_its_formula_and_is_feasible_inside_the_box():
    """Pott's closed form T = T_m + (S_jᵀ)⁺(−F − S_jᵀT_m), T_m = (lo + hi)/2, to 1e-12 relative (numpy's pinv)."""
    jacobian = spatial_eight_cable_jacobian()
    force = np.array([0.5, -0.4, -2.0 * GRAVITY, 0.05, -0.02, 0.01])
    lower, upper = np.full(8, 1.0), np.full(8, 40.0)
    result = distribute_tensions(jacobian, force, lower, upper, method="closed_form")
    expected = closed_form_formula(jacobian, force, (lower + upper) / 2)
    np.testing.assert_allclose(result.tensions, expected, rtol=1e-12)
    assert np.all((expected > lower) & (expected < upper))
    assert result.feasible and result.binding_cable == -1 and result.binding_bound is None
    # With one bound infinite T_m is the finite bound; with both infinite, 0 (the pseudo-inverse solution).
    lower_only = distribute_tensions(jacobian, force, lower, np.inf, method="closed_form")
    np.testing.assert_allclose(lower_only.tensions, closed_form_formula(jacobian, force, lower), rtol=1e-12)
    unbounded = distribute_tensions(jacobian, force, -np.inf, np.inf, method="closed_form")
    np.testing.assert_allclose(unbounded.tensions, closed_form_formula(jacobian, force, np.zeros(8)), rtol=1e-12)


def test_closed_form_leaving_the_box_is_infeasible_where_the_quadratic_method_is_not():
    """Point mass hanging from 4 anchors, pulled sideways: with boxes of unequal width the middle T_m has a
    component along the null space of S_jᵀ, (1, −1, 1, −1), that the closed form keeps and that drives cable 3
    below its lower bound, while the quadratic method still finds tensions in the box. The closed form's tensions
    come back unclipped (they meet S_jᵀT = −F exactly) with the most violated bound named."""
    a, z, mass = 0.5, 0.6, 2.0
    anchors = np.array([[a, a, 0.0], [-a, a, 0.0], [-a, -a, 0.0], [a, -a, 0.0]])
    jacobian = cable_jacobian("point_mass", anchors, np.zeros((4, 3)), np.array([0.0, 0.0, z]), np.eye(3))
    force = np.array([-12.0, 0.0, -mass * GRAVITY])
    lower, upper = np.zeros(4), np.array([60.0, 14.0, 60.0, 14.0])
    quadratic = distribute_tensions(jacobian, force, lower, upper)
    assert quadratic.feasible
    closed_form = distribute_tensions(jacobian, force, lower, upper, method="closed_form")
    expected = closed_form_formula(jacobian, force, (lower + upper) / 2)
    np.testing.assert_allclose(closed_form.tensions, expected, rtol=1e-12)
    assert not closed_form.feasible
    assert (closed_form.binding_cable, closed_form.binding_bound) == (3, "lower")
    assert np.argmax(np.maximum(lower - expected, expected - upper)) == 3 and expected[3] < 0.0


def test_crossed_bounds_are_infeasible_at_the_lower_bound_and_hold_the_upper():
    jacobian = spatial_eight_cable_jacobian()
    force = np.array([0.0, 0.0, -GRAVITY, 0.0, 0.0, 0.0])
    lower, upper = np.zeros(8), np.full(8, 50.0)
    lower[3], upper[3] = 5.0, 2.0
    result = distribute_tensions(jacobian, force, lower, upper)
    assert not result.feasible
    assert (result.binding_cable, result.binding_bound) == (3, "lower")
    assert result.tensions[3] == 2.0
    assert np.all(result.tensions >= np.minimum(lower, upper)) and np.all(result.tensions <= upper)


def test_kernel_entry_points_reuse_one_workspace():
    """The compiled entry points with one workspace per size give the wrapper's answers bit for bit, call after
    call: `distribute_tensions_into` for any m ≥ n, and the kernel's `distribute_redundant_tensions_into` (which
    leaves out the m = n branch) wherever m > n."""
    rng = np.random.default_rng(3)
    redundant_problems = 0
    for _ in range(40):
        jacobian, force, lower, upper, weights = random_problem(rng)
        n_cables, n_dof = jacobian.shape
        entry_points = [distribute_tensions_into]
        if n_cables > n_dof:
            entry_points.append(distribute_redundant_tensions_into)
            redundant_problems += 1
        work = new_distribution_workspace(n_dof, later_stages.address())
        tensions = np.empty(n_cables)
        for method, name in ((DISTRIBUTION_QUADRATIC, "quadratic"), (DISTRIBUTION_CLOSED_FORM, "closed_form")):
            expected = distribute_tensions(jacobian, force, lower, upper, weights, method=name)
            for entry_point in entry_points:
                for _ in range(2):
                    feasible, cable, bound = entry_point(method, jacobian, force, lower, upper, weights, work, tensions)
                    np.testing.assert_array_equal(tensions, expected.tensions)
                    assert feasible == expected.feasible and cable == expected.binding_cable
                    assert {BOUND_LOWER: "lower", BOUND_UPPER: "upper", -1: None}[bound] == expected.binding_bound
    assert redundant_problems >= 20  # random_problem draws m from n … 12: most draws have m > n (36 of 40 with this seed)


@st.composite
def distribution_problems(draw):
    """Random Jacobian entries, reference tensions, bounds (some infinite, some crossed) and a force near −S_jᵀT_ref."""
    n_dof = draw(st.sampled_from([2, 3, 6]))
    n_cables = draw(st.integers(n_dof, 12))
    entry = st.floats(-1.0, 1.0, allow_nan=False)
    jacobian = np.array(draw(st.lists(entry, min_size=n_cables * n_dof, max_size=n_cables * n_dof))).reshape(n_cables, n_dof)
    assume(np.linalg.cond(jacobian) < MAX_CONDITION)
    reference = np.array(draw(st.lists(st.floats(-5.0, 20.0), min_size=n_cables, max_size=n_cables)))
    push = np.array(draw(st.lists(st.floats(-10.0, 10.0), min_size=n_dof, max_size=n_dof)))
    lower_choice = st.one_of(st.just(-np.inf), st.floats(-5.0, 15.0))
    width_choice = st.one_of(st.just(np.inf), st.floats(-1.0, 20.0))
    lower = np.array(draw(st.lists(lower_choice, min_size=n_cables, max_size=n_cables)))
    width = np.array(draw(st.lists(width_choice, min_size=n_cables, max_size=n_cables)))
    upper = np.array([low + wide if np.isfinite(low) else (wide if np.isfinite(wide) else np.inf)
                      for low, wide in zip(lower, width)])
    return jacobian, -jacobian.T @ reference + push, lower, upper


def box_is_feasible(jacobian, force, lower, upper) -> bool:
    """Whether some T in [lower, upper] has S_jᵀT = −F: a feasibility LP (HiGHS)."""
    if np.any(lower > upper):
        return False
    result = linprog(np.zeros(len(lower)), A_eq=jacobian.T, b_eq=-force, bounds=list(zip(lower, upper)), method="highs")
    return result.status == 0


LARGEST_TENSION = 1e3
"""[N] Feasible means feasible with |T_i| ≤ this: a problem whose only answers are huge tensions (a free set of
cables that nearly fails to span, e.g. a row (0, 1e-7, 1)) is ill-conditioned whatever cond(S_j) says."""


@settings(max_examples=150, deadline=None, database=None)
@given(distribution_problems())
def test_property_feasible_whenever_an_lp_finds_a_feasible_tension(problem):
    """Where the LP finds T in the box shrunk by δ (and within ±LARGEST_TENSION), the result meets S_jᵀT = −F to
    1e-9 of the term scale inside the box and is `feasible`; where even the box grown by δ admits none, it is
    infeasible with a valid binding cable. δ = 1e-6 N (the LP's own tolerance is 1e-7): problems within δ of the
    feasibility boundary, or feasible only with larger tensions, are skipped."""
    jacobian, force, lower, upper = problem
    margin = 1e-6
    shrunk_feasible = box_is_feasible(jacobian, force, np.maximum(lower, -LARGEST_TENSION) + margin,
                                      np.minimum(upper, LARGEST_TENSION) - margin)
    grown_feasible = box_is_feasible(jacobian, force, lower - margin, upper + margin)
    assume(shrunk_feasible or not grown_feasible)
    result = distribute_tensions(jacobian, force, lower, upper)
    if shrunk_feasible:
        assert result.feasible
        residual = np.abs(jacobian.T @ result.tensions + force)
        assert np.all(residual <= 1e-9 * residual_scale(jacobian, force, result.tensions))
        assert np.all(result.tensions >= lower) and np.all(result.tensions <= upper)
    else:
        # The LP cannot see an answer of astronomically large tensions (a column of 1e-142 beside a unit one);
        # the distribution may find it, and such a problem is skipped as the docstring says.
        assume(not (result.feasible and np.max(np.abs(result.tensions)) > LARGEST_TENSION))
        assert not result.feasible
        assert 0 <= result.binding_cable < len(lower)
        assert result.binding_bound in ("lower", "upper")


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        ({"jacobian": np.ones(4)}, "jacobian must be a 2-D array"),
        ({"jacobian": np.ones((2, 3))}, "at least as many cables as DOFs"),
        ({"jacobian": np.full((4, 3), np.nan)}, "jacobian contains non-finite"),
        ({"force": np.ones(4)}, r"force must have shape \(3,\)"),
        ({"lower": np.zeros(3)}, r"lower must be a scalar or have shape \(4,\)"),
        ({"upper": np.full(4, np.nan)}, "upper contains NaN"),
        ({"lower": np.inf}, "lower may not be \\+inf"),
        ({"weights": np.ones(5)}, r"weights must have shape \(4,\)"),
        ({"weights": np.array([1.0, 0.0, 1.0, 1.0])}, "weights must be positive"),
        ({"method": "least_squares"}, "unknown distribution method 'least_squares'"),
    ],
)
def test_bad_inputs_raise_clear_value_errors(arguments, message):
    problem = {"jacobian": np.vstack([np.eye(3), np.ones((1, 3))]), "force": np.zeros(3), "lower": np.zeros(4),
               "upper": np.full(4, 10.0)}
    problem.update(arguments)
    with pytest.raises(ValueError, match=message):
        distribute_tensions(**problem)


def test_the_later_stages_take_only_contiguous_arrays():
    """The later stages are called with the arrays' data pointers (later_stages.py), so an array whose elements are
    not in C order is refused when compiling, by name, rather than read in the wrong order."""
    from numba.core.errors import TypingError

    jacobian = np.asfortranarray(spatial_eight_cable_jacobian())
    force = np.array([0.0, 0.0, -GRAVITY, 0.0, 0.0, 0.0])
    work = new_distribution_workspace(6, later_stages.address())
    with pytest.raises(TypingError, match="the later stages' jacobian must be a C-contiguous"):
        distribute_redundant_tensions_into(DISTRIBUTION_QUADRATIC, jacobian, force, np.zeros(8), np.full(8, 100.0),
                                           np.ones(8), work, np.empty(8))
