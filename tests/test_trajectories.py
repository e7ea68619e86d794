"""Reference trajectories: docs/model.md §5 (Table 1 circle, set point) and rest-to-rest quintic waypoints.

Expected values come from the closed forms of docs/model.md §5 (phase ϑ = πt²/16, 2π − π(8 − t)²/16 for T = 8 s,
peak speed ρπ/2) and of the quintic s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ (peak s′ = 1.875 at τ = 1/2), or from central
finite differences, as stated in each test.
"""

import numpy as np
import pytest

from cablebot_cli.errors import InputError
from cablebot_cli.trajectories import circle_reference, set_point_reference, waypoint_reference

TABLE1_CENTER = np.array([0.0, 0.0, 0.45])  # m, frame F (docs/model.md §5)
TABLE1_RADIUS = 0.05  # m
TABLE1_DURATION = 8.0  # s
TABLE1_REST_POSE = np.array([0.05, 0.0, 0.45, 0.0, 0.0, 0.0])

FINITE_DIFFERENCE_STEP = 1e-4  # s


def table1_circle(times):
    return circle_reference(times, TABLE1_CENTER, TABLE1_RADIUS, TABLE1_DURATION)


def central_difference(function, times):
    """(f(t + h) − f(t − h)) / 2h with h = FINITE_DIFFERENCE_STEP; error h²/6·|f‴| + O(ε|f|/h)."""
    step = FINITE_DIFFERENCE_STEP
    return (function(times + step) - function(times - step)) / (2.0 * step)


def test_table1_phase_matches_model_closed_form():
    """docs/model.md §5 for T = 8 s: x = ρ cos ϑ, y = ρ sin ϑ with ϑ = πt²/16 (t ≤ 4), 2π − π(8 − t)²/16 (t > 4).

    Same formula in another algebraic form, so only rounding differs: atol 1e-14 m.
    """
    times = np.linspace(0.0, 8.0, 161)
    phase = np.where(times <= 4.0, np.pi * times**2 / 16.0, 2.0 * np.pi - np.pi * (8.0 - times) ** 2 / 16.0)
    pose = table1_circle(times).pose
    np.testing.assert_allclose(pose[:, 0], 0.05 * np.cos(phase), rtol=0, atol=1e-14)
    np.testing.assert_allclose(pose[:, 1], 0.05 * np.sin(phase), rtol=0, atol=1e-14)
    np.testing.assert_array_equal(pose[:, 2], 0.45)
    np.testing.assert_array_equal(pose[:, 3:], 0.0)


def test_table1_speed_and_tangential_acceleration_match_closed_form():
    """docs/model.md §5: speed ρϑ̇ with ϑ̇ = πt/8 then π(8 − t)/8; |a|² = (ρϑ̈)² + (ρϑ̇²)² with ϑ̈ = ±π/8.

    Closed forms evaluated differently: rtol 1e-12.
    """
    times = np.linspace(0.0, 8.0, 161)
    phase_rate = np.where(times <= 4.0, np.pi * times / 8.0, np.pi * (8.0 - times) / 8.0)
    samples = table1_circle(times)
    speed = np.linalg.norm(samples.velocity, axis=1)
    np.testing.assert_allclose(speed, 0.05 * phase_rate, rtol=1e-12, atol=1e-16)
    acceleration_magnitude = np.linalg.norm(samples.acceleration, axis=1)
    expected_magnitude = 0.05 * np.hypot(np.pi / 8.0, phase_rate**2)
    np.testing.assert_allclose(acceleration_magnitude, expected_magnitude, rtol=1e-12)


def test_table1_starts_and_ends_at_rest_and_holds_outside():
    """docs/model.md §5: rest at (0.05, 0, 0.45) at t = 0 and t = 8 (closed form, cos 2π = 1: atol 1e-15 m).

    Outside [0, 8] s the end pose is held with zero velocity and acceleration (exact zeros).
    """
    samples = table1_circle(np.array([-1.0, 0.0, 8.0, 9.0]))
    np.testing.assert_allclose(samples.pose, np.tile(TABLE1_REST_POSE, (4, 1)), rtol=0, atol=1e-15)
    np.testing.assert_array_equal(samples.velocity, 0.0)
    np.testing.assert_array_equal(samples.acceleration[[0, 3]], 0.0)


def test_table1_peak_speed_at_half_time():
    """docs/model.md §5: peak speed 0.0785 m/s = ρπ/2 (closed form) at t = 4 s, rtol 1e-12; no sample faster."""
    times = np.linspace(0.0, 8.0, 801)
    speed = np.linalg.norm(table1_circle(times).velocity, axis=1)
    np.testing.assert_allclose(speed[400], 0.05 * np.pi / 2.0, rtol=1e-12)
    assert times[np.argmax(speed)] == 4.0
    assert abs(speed[400] - 0.0785) < 5e-5  # the 3-significant-digit value printed in docs/model.md §5


def test_circle_phase_scales_with_duration():
    """Generalised phase, T = 5 s: half the circle (ϑ = π, at (c_x − ρ, c_y)) at T/2, peak speed 4πρ/T.

    Closed form of the constant-acceleration profile α = 8π/T²: rtol 1e-12.
    """
    center, radius, duration = np.array([0.1, -0.2, 0.3]), 0.07, 5.0
    samples = circle_reference(np.array([2.5]), center, radius, duration)
    np.testing.assert_allclose(samples.pose[0, :3], [0.1 - 0.07, -0.2, 0.3], rtol=1e-12)
    peak_speed = 4.0 * np.pi * radius / duration
    np.testing.assert_allclose(np.linalg.norm(samples.velocity[0]), peak_speed, rtol=1e-12)


@pytest.mark.parametrize("segment", [(0.1, 3.9), (4.1, 7.9)])
def test_table1_derivatives_match_finite_differences(segment):
    """Velocity and acceleration equal central differences of pose and velocity, atol 1e-8.

    h = 1e-4 s: truncation h²/6·|f‴| ≤ 2e-9·(ρϑ̇³ + 3ρϑ̇ϑ̈ ≲ 0.3) ≈ 5e-10, rounding ε·0.45/h ≈ 1e-12.
    Samples stay more than h from the kinks at t = 0, 4, 8 s, where ϑ̈ jumps and the difference is O(h).
    """
    times = np.linspace(*segment, 77)
    samples = table1_circle(times)
    pose_difference = central_difference(lambda t: table1_circle(t).pose, times)
    velocity_difference = central_difference(lambda t: table1_circle(t).velocity, times)
    np.testing.assert_allclose(samples.velocity, pose_difference, rtol=0, atol=1e-8)
    np.testing.assert_allclose(samples.acceleration, velocity_difference, rtol=0, atol=1e-8)


def test_set_point_reference_is_constant_at_rest():
    """docs/model.md §5 point-to-point: X_d constant, Ẋ_d = Ẍ_d = 0 (exact)."""
    target = np.array([0.0, 0.0, 0.1, 0.0, 0.0, 0.0])
    samples = set_point_reference(np.linspace(0.0, 15.0, 7), target)
    np.testing.assert_array_equal(samples.pose, np.tile(target, (7, 1)))
    np.testing.assert_array_equal(samples.velocity, 0.0)
    np.testing.assert_array_equal(samples.acceleration, 0.0)


WAYPOINT_TIMES = np.array([0.0, 2.0, 5.0])  # s
WAYPOINT_POSES = np.array(
    [
        [0.05, 0.05, 1.0, 0.0, 0.0, 0.0],
        [0.0, 0.02, 0.9, 0.1, -0.05, 0.2],
        [-0.05, 0.0, 0.8, 0.0, 0.0, 0.0],
    ]
)


def waypoints(times):
    return waypoint_reference(times, WAYPOINT_TIMES, WAYPOINT_POSES)


def test_quintic_passes_through_waypoints_at_rest():
    """s(0) = 0, s(1) = 1, s′ = s″ = 0 at both ends (closed form): pose atol 1e-15, derivatives atol 1e-12."""
    samples = waypoints(WAYPOINT_TIMES)
    np.testing.assert_allclose(samples.pose, WAYPOINT_POSES, rtol=0, atol=1e-15)
    np.testing.assert_allclose(samples.velocity, 0.0, rtol=0, atol=1e-12)
    np.testing.assert_allclose(samples.acceleration, 0.0, rtol=0, atol=1e-12)


def test_quintic_holds_outside_the_waypoint_range():
    """Before the first and after the last waypoint the pose is held at rest (exact values)."""
    samples = waypoints(np.array([-3.0, 7.0]))
    np.testing.assert_array_equal(samples.pose, WAYPOINT_POSES[[0, -1]])
    np.testing.assert_array_equal(samples.velocity, 0.0)
    np.testing.assert_array_equal(samples.acceleration, 0.0)


def test_quintic_peak_speed_at_mid_segment():
    """Closed form: s′(1/2) = 30·(1/4)² = 1.875, so Ẋ_d = 1.875·ΔP/Δt at mid-segment, rtol 1e-12.

    On a fine grid no sample is faster than that (s′ has its maximum at τ = 1/2).
    """
    samples = waypoints(np.array([1.0, 3.5]))
    displacement = np.diff(WAYPOINT_POSES, axis=0)
    segment_duration = np.diff(WAYPOINT_TIMES)
    np.testing.assert_allclose(samples.velocity, 1.875 * displacement / segment_duration[:, None], rtol=1e-12)
    # Midpoint pose: s(1/2) = 1/2 exactly by symmetry of the blend.
    np.testing.assert_allclose(samples.pose[0], 0.5 * (WAYPOINT_POSES[0] + WAYPOINT_POSES[1]), rtol=1e-12)
    fine_speed = np.abs(waypoints(np.linspace(0.0, 2.0, 2001)).velocity[:, 2])
    assert fine_speed.max() <= 1.875 * 0.1 / 2.0 * (1.0 + 1e-12)


@pytest.mark.parametrize("segment", [(0.01, 1.99), (2.01, 4.99)])
def test_quintic_derivatives_match_finite_differences(segment):
    """Velocity and acceleration equal central differences, atol 1e-8.

    h = 1e-4 s: truncation h²/6·|f‴| with |f‴| ≤ 60·|ΔP|/Δt³ ≤ 60·0.1/8 → ≈ 1.3e-9; rounding ε·1/h ≈ 2e-12.
    Samples stay more than h from the waypoints, where s‴ jumps.
    """
    times = np.linspace(*segment, 99)
    samples = waypoints(times)
    pose_difference = central_difference(lambda t: waypoints(t).pose, times)
    velocity_difference = central_difference(lambda t: waypoints(t).velocity, times)
    np.testing.assert_allclose(samples.velocity, pose_difference, rtol=0, atol=1e-8)
    np.testing.assert_allclose(samples.acceleration, velocity_difference, rtol=0, atol=1e-8)


def test_single_waypoint_is_a_set_point():
    """k = 1: the only pose is held at rest (exact)."""
    samples = waypoint_reference(np.array([0.0, 1.0]), np.array([0.5]), WAYPOINT_POSES[:1])
    np.testing.assert_array_equal(samples.pose, np.tile(WAYPOINT_POSES[0], (2, 1)))
    np.testing.assert_array_equal(samples.velocity, 0.0)


@pytest.mark.parametrize(
    "waypoint_times, waypoint_poses",
    [
        (np.array([0.0, 2.0, 2.0]), WAYPOINT_POSES),  # repeated time
        (np.array([0.0, 3.0, 2.0]), WAYPOINT_POSES),  # decreasing time
        (np.array([0.0, 2.0]), WAYPOINT_POSES),  # 2 times, 3 poses
        (np.array([]), np.zeros((0, 6))),  # no waypoint
    ],
)
def test_invalid_waypoints_raise_input_error(waypoint_times, waypoint_poses):
    """Malformed waypoints are the user's to fix: InputError."""
    with pytest.raises(InputError):
        waypoint_reference(np.array([0.0]), waypoint_times, waypoint_poses)
