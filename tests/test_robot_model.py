"""The robot model against finite differences, closed forms, symmetry and conservation (docs/model.md §1–3, and
§7 checks 6–8).

Every function tested here is the one the compiled closed loop runs (numba functions are callable from Python).
"""

import numpy as np
import pytest

from cablebot_cli.controllers.smc import motor_torque_command_into
from cablebot_cli.presets import ROBOT_PRESETS
from cablebot_cli.robot.dynamics import coupled_acceleration_into, rigid_body_terms_into
from cablebot_cli.robot.kinematics import cable_kinematics
from cablebot_cli.robot.linalg import (
    cholesky_factor_in_place,
    cholesky_solve_in_place,
    lu_factor_in_place,
    lu_solve_in_place,
    one_norm_condition,
)
from cablebot_cli.robot.motors import cable_tension, envelope_usage, torque_envelope, torque_for_tension

PRESET = ROBOT_PRESETS["icasbot"]
BASE_POINTS = np.array([cable["base_point"] for cable in PRESET["cables"]], dtype=float)
PLATFORM_POINTS = np.array([cable["platform_point"] for cable in PRESET["cables"]], dtype=float)
PLATFORM_MASS = PRESET["platform"]["mass"]
PLATFORM_INERTIA = np.array(PRESET["platform"]["inertia"], dtype=float)
GRAVITY = PRESET["gravity"]
DRUM_RADIUS = np.full(6, PRESET["motors"]["drum_radius"])
ROTOR_INERTIA = np.full(6, PRESET["motors"]["rotor_inertia"])
VISCOUS_FRICTION = np.full(6, PRESET["motors"]["viscous_friction"])

RNG = np.random.default_rng(20261213)
# Seeded poses inside the workspace: within 0.1 m of the axis, z from 0.2 to 0.9 m, tilted by up to 0.3 rad (the
# platform hangs on positive static tensions at all five).
TEST_POSES = [
    np.array([0.0, 0.0, 0.45, 0.0, 0.0, 0.0]),
    *(np.concatenate([RNG.uniform(-0.1, 0.1, 2), RNG.uniform(0.2, 0.9, 1), RNG.uniform(-0.3, 0.3, 3)]) for _ in range(5)),
]
TEST_VELOCITIES = [RNG.uniform(-0.5, 0.5, 6) for _ in TEST_POSES]


def lengths_at(pose: np.ndarray) -> np.ndarray:
    return cable_kinematics(pose, np.zeros(6), BASE_POINTS, PLATFORM_POINTS).lengths


def static_tensions(pose: np.ndarray, mass: float = PLATFORM_MASS) -> np.ndarray:
    """T solving S_jᵀ T = −g at rest (Eq. 1 with Ẋ = Ẍ = 0), through the controller's production path."""
    tension, _ = _rest_torque_command(pose, mass)
    return tension


def _rest_torque_command(pose: np.ndarray, mass: float) -> tuple[np.ndarray, np.ndarray]:
    kinematics = cable_kinematics(pose, np.zeros(6), BASE_POINTS, PLATFORM_POINTS)
    mass_matrix, bias = np.empty((6, 6)), np.empty(6)
    rigid_body_terms_into(mass, PLATFORM_INERTIA, GRAVITY, np.zeros(6), kinematics.rate_matrix, kinematics.rate_matrix_dot, mass_matrix, bias)
    tension, torque = np.empty(6), np.empty(6)
    assert motor_torque_command_into(
        mass_matrix, bias, np.zeros(6), kinematics.jacobian, kinematics.jacobian_rate_term, np.zeros(6),
        DRUM_RADIUS, ROTOR_INERTIA, VISCOUS_FRICTION, np.empty((6, 6)), np.empty(6, dtype=np.int64), tension, torque,
    )
    return tension, torque


# --- Check 6 (docs/model.md §7): S_j, Ṡ_jẊ and P against finite differences, tolerance 1e-8 -------------------


@pytest.mark.parametrize("pose", TEST_POSES)
def test_jacobian_matches_central_differences_of_cable_lengths(pose):
    step = 1e-6  # central differences: truncation O(h²) ≈ 1e-12, round-off ≈ 1e-16/1e-6 = 1e-10
    jacobian = cable_kinematics(pose, np.zeros(6), BASE_POINTS, PLATFORM_POINTS).jacobian
    numeric = np.column_stack(
        [(lengths_at(pose + step * unit) - lengths_at(pose - step * unit)) / (2 * step) for unit in np.eye(6)]
    )
    np.testing.assert_allclose(jacobian, numeric, atol=1e-8, rtol=0)


@pytest.mark.parametrize("pose, velocity", list(zip(TEST_POSES, TEST_VELOCITIES)))
def test_jacobian_rate_term_is_the_time_derivative_of_the_jacobian_along_the_velocity(pose, velocity):
    """Ṡ_jẊ = d/dt[S_j(X(t))] Ẋ at Ẍ = 0, i.e. the directional derivative of S_j along Ẋ, applied to Ẋ."""
    step = 1e-6

    def jacobian_at(p):
        return cable_kinematics(p, np.zeros(6), BASE_POINTS, PLATFORM_POINTS).jacobian

    numeric = (jacobian_at(pose + step * velocity) - jacobian_at(pose - step * velocity)) @ velocity / (2 * step)
    analytic = cable_kinematics(pose, velocity, BASE_POINTS, PLATFORM_POINTS).jacobian_rate_term
    np.testing.assert_allclose(analytic, numeric, atol=1e-8, rtol=0)


@pytest.mark.parametrize("pose, velocity", list(zip(TEST_POSES, TEST_VELOCITIES)))
def test_euler_rate_matrix_gives_the_body_angular_velocity_of_the_rotation(pose, velocity):
    """P Θ̇ = ω_b with [ω_b]× = Rᵀ Ṙ (docs/model.md §1.1); Ṗ = dP/dt along Θ̇."""
    step = 1e-6
    kinematics = cable_kinematics(pose, velocity, BASE_POINTS, PLATFORM_POINTS)
    after = cable_kinematics(pose + step * velocity, velocity, BASE_POINTS, PLATFORM_POINTS)
    before = cable_kinematics(pose - step * velocity, velocity, BASE_POINTS, PLATFORM_POINTS)
    skew = kinematics.rotation.T @ (after.rotation - before.rotation) / (2 * step)
    body_rate = np.array([skew[2, 1], skew[0, 2], skew[1, 0]])
    np.testing.assert_allclose(kinematics.rate_matrix @ velocity[3:], body_rate, atol=1e-8)
    np.testing.assert_allclose(
        kinematics.rate_matrix_dot, (after.rate_matrix - before.rate_matrix) / (2 * step), atol=1e-8
    )
    np.testing.assert_allclose(kinematics.rotation @ kinematics.rotation.T, np.eye(3), atol=1e-14)


def test_jacobian_condition_at_the_home_pose_matches_the_reference_prototype():
    """docs/model.md §2: cond₂(S_j) = 15.6 at (0, 0, 0.45) and 70 at (0, 0, 0.1) (reference prototype, 3 digits)."""
    for height, expected in [(0.45, 15.6), (0.1, 70.0)]:
        jacobian = cable_kinematics(np.array([0, 0, height, 0, 0, 0.0]), np.zeros(6), BASE_POINTS, PLATFORM_POINTS).jacobian
        assert np.linalg.cond(jacobian) == pytest.approx(expected, rel=0.01)


# --- Checks 7 and 8: statics ----------------------------------------------------------------------------------


@pytest.mark.parametrize("height, tension, torque", [(0.45, 3.1200, 0.046799), (0.1, 11.6125, 0.17419)])
def test_home_pose_statics_match_the_closed_form(height, tension, torque):
    """docs/model.md §2/§7 check 7: T_i = m g₀ √(z² + d_h²)/(6z), d_h² = R_a² + R_b² − R_a R_b, all six equal.

    The closed form is exact (rel 1e-9 here); the printed values are rounded to 5 digits (rel 1e-4 there).
    """
    pose = np.array([0.0, 0.0, height, 0.0, 0.0, 0.0])
    base_radius, platform_radius = 2 * 0.59 / np.sqrt(3), 2 * 0.085 / np.sqrt(3)
    reach = np.sqrt(base_radius**2 + platform_radius**2 - base_radius * platform_radius)
    closed_form = PLATFORM_MASS * GRAVITY * np.sqrt(height**2 + reach**2) / (6 * height)
    tensions, torques = _rest_torque_command(pose, PLATFORM_MASS)
    np.testing.assert_allclose(tensions, closed_form, rtol=1e-9)
    np.testing.assert_allclose(tensions, tension, rtol=1e-4)
    np.testing.assert_allclose(torques, torque, rtol=1e-4)


def test_statics_off_centre_match_the_reference_prototype():
    """docs/model.md §7 check 8 at (0.05, 0, 0.45), rel 1e-4 (values printed to 5 digits)."""
    expected = [2.8812, 3.3677, 2.9771, 2.7188, 3.4755, 3.2483]
    np.testing.assert_allclose(static_tensions(np.array([0.05, 0, 0.45, 0, 0, 0])), expected, rtol=1e-4)


def test_mirror_symmetry_swaps_odd_and_even_cables():
    """docs/model.md §2: odd and even cables mirror under x → −x (V2 ↔ V3, P2 ↔ P3): 1↔2, 3↔6, 4↔5."""
    pose = np.array([0.07, 0.03, 0.6, 0.0, 0.0, 0.0])
    mirrored = pose * np.array([-1, 1, 1, 1, 1, 1])
    np.testing.assert_allclose(static_tensions(mirrored), static_tensions(pose)[[1, 0, 5, 4, 3, 2]], rtol=1e-12)


def test_static_tension_scales_linearly_with_mass():
    pose = np.array([0.05, -0.02, 0.5, 0.1, -0.05, 0.2])
    np.testing.assert_allclose(static_tensions(pose, 3.3), 3.0 * static_tensions(pose, 1.1), rtol=1e-12)


# --- Dynamics ---------------------------------------------------------------------------------------------------


def test_torque_free_rigid_body_conserves_angular_momentum_and_energy():
    """[R2] c(X, Ẋ): integrating Pᵀ I_b P Θ̈ + c = 0 must conserve the world angular momentum R I_b ω_b and the
    kinetic energy ½ ω_bᵀ I_b ω_b (Euler's equations). RK4, dt = 1e-4 s over 1 s: error O(dt⁴) ≪ 1e-9."""
    inertia = np.array([1.8478e-3, 2.5e-3, 3.6956e-3])  # asymmetric, so the motion is not trivial

    def angles_acceleration(angles, rates):
        kinematics = cable_kinematics(np.r_[0, 0, 0.5, angles], np.r_[0, 0, 0, rates], BASE_POINTS, PLATFORM_POINTS)
        mass_matrix, bias = np.empty((6, 6)), np.empty(6)
        rigid_body_terms_into(1.0, inertia, 0.0, np.r_[0, 0, 0, rates], kinematics.rate_matrix, kinematics.rate_matrix_dot, mass_matrix, bias)
        return np.linalg.solve(mass_matrix[3:, 3:], -bias[3:]), kinematics

    def invariants(angles, rates):
        _, kinematics = angles_acceleration(angles, rates)
        body_rate = kinematics.rate_matrix @ rates
        return kinematics.rotation @ (inertia * body_rate), 0.5 * body_rate @ (inertia * body_rate)

    angles, rates = np.array([0.1, -0.2, 0.3]), np.array([2.0, -1.0, 3.0])
    momentum0, energy0 = invariants(angles, rates)
    dt = 1e-4
    for _ in range(10000):
        k1a, k1r = rates, angles_acceleration(angles, rates)[0]
        k2a, k2r = rates + dt / 2 * k1r, angles_acceleration(angles + dt / 2 * k1a, rates + dt / 2 * k1r)[0]
        k3a, k3r = rates + dt / 2 * k2r, angles_acceleration(angles + dt / 2 * k2a, rates + dt / 2 * k2r)[0]
        k4a, k4r = rates + dt * k3r, angles_acceleration(angles + dt * k3a, rates + dt * k3r)[0]
        angles = angles + dt / 6 * (k1a + 2 * k2a + 2 * k3a + k4a)
        rates = rates + dt / 6 * (k1r + 2 * k2r + 2 * k3r + k4r)
    momentum, energy = invariants(angles, rates)
    np.testing.assert_allclose(momentum, momentum0, rtol=0, atol=1e-9 * np.linalg.norm(momentum0))
    assert energy == pytest.approx(energy0, rel=1e-9)


@pytest.mark.parametrize("pose, velocity", list(zip(TEST_POSES, TEST_VELOCITIES)))
def test_coupled_dynamics_satisfy_both_the_platform_and_the_drum_equations(pose, velocity):
    """§1.5: the Ẍ returned must satisfy D Ẍ + c + g = −S_jᵀ T with T from the drum equation (Eq. 2, [R3])
    evaluated at that Ẍ, and the acceleration disturbance must add exactly to Ẍ."""
    kinematics = cable_kinematics(pose, velocity, BASE_POINTS, PLATFORM_POINTS)
    mass_matrix, bias = np.empty((6, 6)), np.empty(6)
    rigid_body_terms_into(2.3, PLATFORM_INERTIA, GRAVITY, velocity, kinematics.rate_matrix, kinematics.rate_matrix_dot, mass_matrix, bias)
    cable_speed = kinematics.jacobian @ velocity
    torque = RNG.uniform(0.02, 0.2, 6)
    rotor_inertia = ROTOR_INERTIA * 50  # exaggerated so the drum terms matter at the tested tolerance

    def solve(disturbance):
        acceleration = np.empty(6)
        assert coupled_acceleration_into(
            mass_matrix, bias, kinematics.jacobian, kinematics.jacobian_rate_term, cable_speed, torque, DRUM_RADIUS,
            rotor_inertia, VISCOUS_FRICTION, disturbance, np.empty((6, 6)), np.empty(6), np.empty(6), acceleration,
        )
        return acceleration

    acceleration = solve(np.zeros(6))
    cable_acceleration = kinematics.jacobian @ acceleration + kinematics.jacobian_rate_term
    tension = np.array([
        cable_tension(torque[i], cable_acceleration[i], cable_speed[i], DRUM_RADIUS[i], rotor_inertia[i], VISCOUS_FRICTION[i])
        for i in range(6)
    ])
    np.testing.assert_allclose(mass_matrix @ acceleration + bias, -kinematics.jacobian.T @ tension, atol=1e-10)
    disturbance = RNG.uniform(-0.5, 0.5, 6)
    np.testing.assert_allclose(solve(disturbance), acceleration + disturbance, atol=1e-10)


# --- Motors (Eq. 2, 21–22) ----------------------------------------------------------------------------------------


def test_torque_for_tension_inverts_the_drum_equation():
    for tension, cable_acceleration, cable_speed in RNG.uniform(-3, 3, (20, 3)):
        torque = torque_for_tension(tension, cable_acceleration, cable_speed, 0.015, 3.3e-6, 1e-4)
        assert cable_tension(torque, cable_acceleration, cable_speed, 0.015, 3.3e-6, 1e-4) == pytest.approx(tension, abs=1e-12)


def test_winding_torque_raises_tension_with_positive_reflected_inertia():
    """[R3]: with β the winding angle, positive torque raises T, and winding in (q̈ < 0) costs extra torque."""
    at_rest = cable_tension(0.1, 0.0, 0.0, 0.015, 3.3e-6, 0.0)
    assert at_rest == pytest.approx(0.1 / 0.015)
    # Accelerating the winding (cable shortening, q̈ < 0) takes part of the torque: less tension is left.
    assert cable_tension(0.1, -1.0, 0.0, 0.015, 3.3e-6, 0.0) == pytest.approx(at_rest - 3.3e-6 / 0.015**2)


@pytest.mark.parametrize("speed", [-10.0, 0.0, 5.0, 300.0])
def test_torque_envelope_is_the_linear_dc_motor_line(speed):
    """Eq. 21–22 [R6]: τ_u = k1 − k2 β̇, τ_l = −k1 − k2 β̇, k2 = k1/ω_nl; the cap clips to ±k1."""
    stall, no_load = 0.75, 286.47
    lower, upper = torque_envelope(speed, stall, no_load, False)
    assert upper == pytest.approx(stall - stall / no_load * speed, rel=1e-14)
    assert lower == pytest.approx(-stall - stall / no_load * speed, rel=1e-14)
    capped_lower, capped_upper = torque_envelope(speed, stall, no_load, True)
    assert capped_upper == pytest.approx(min(stall, upper)) and capped_lower == pytest.approx(max(-stall, lower))


def test_envelope_usage_is_one_on_the_boundary():
    assert envelope_usage(0.7, -0.8, 0.7) == pytest.approx(1.0)
    assert envelope_usage(-0.4, -0.8, 0.7) == pytest.approx(0.5)
    assert envelope_usage(0.1, -1.5, -0.01) == np.inf  # past the no-load speed no positive torque is available


# --- Small linear algebra ----------------------------------------------------------------------------------------


def test_lu_and_cholesky_solves_and_condition_match_numpy():
    matrix = RNG.normal(size=(6, 6))
    rhs = RNG.normal(size=6)
    factors, pivots, solution = matrix.copy(), np.empty(6, dtype=np.int64), rhs.copy()
    assert lu_factor_in_place(factors, pivots)
    lu_solve_in_place(factors, pivots, solution)
    np.testing.assert_allclose(solution, np.linalg.solve(matrix, rhs), rtol=1e-10)
    assert one_norm_condition(matrix, factors, pivots, np.empty(6)) == pytest.approx(np.linalg.cond(matrix, 1), rel=1e-10)
    spd = matrix @ matrix.T + 6 * np.eye(6)
    factor, solution = spd.copy(), rhs.copy()
    assert cholesky_factor_in_place(factor)
    cholesky_solve_in_place(factor, solution)
    np.testing.assert_allclose(solution, np.linalg.solve(spd, rhs), rtol=1e-10)
    assert not lu_factor_in_place(np.zeros((6, 6)), pivots)
    assert not cholesky_factor_in_place(-np.eye(6))
