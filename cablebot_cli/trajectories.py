"""Reference trajectories X_d(t), Ẋ_d(t), Ẍ_d(t) (docs/model.md §5).

Every reference is a pure function of an array of times t [s]. It returns the pose X_d = (x, y, z [m],
ψ, θ, φ [rad]) in frame F of docs/model.md §1.1 (origin at the base centroid, z down) and its first and second
time derivatives. Times of any shape are accepted; the outputs add a trailing axis of 6.
Outside its time range a reference holds its first or last pose at rest.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from cablebot_cli.errors import InputError

POSE_SIZE = 6
"""Entries of a pose X = (x, y, z, ψ, θ, φ)."""


class ReferenceSamples(NamedTuple):
    """A reference sampled at n times; each field is (n, 6) in frame F."""

    pose: np.ndarray
    """X_d: m, rad."""
    velocity: np.ndarray
    """Ẋ_d: m/s, rad/s."""
    acceleration: np.ndarray
    """Ẍ_d: m/s², rad/s²."""


def _bang_bang_phase(
    times: np.ndarray, duration: float, total_angle: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Rest-to-rest phase with constant angular acceleration for the first half, deceleration for the second.

    With α = 4·total/T²: ϑ = αt²/2 for 0 ≤ t ≤ T/2 and ϑ = total − α(T − t)²/2 for T/2 < t ≤ T; ϑ = 0 before
    and ϑ = total after, at rest. For T = 8 s and total = 2π this is docs/model.md §5's ϑ = πt²/16 and
    2π − π(8 − t)²/16.

    Returns
    -------
    phase, phase_rate, phase_acceleration : ndarray
        ϑ [rad], ϑ̇ [rad/s], ϑ̈ [rad/s²], each the shape of `times`. ϑ̈ jumps from +α to −α at T/2 (the
        first-half value is used at t = T/2).
    """
    angular_acceleration = 4.0 * total_angle / duration**2
    clipped = np.clip(times, 0.0, duration)
    first_half = clipped <= 0.5 * duration
    time_to_go = duration - clipped
    phase = np.where(
        first_half,
        0.5 * angular_acceleration * clipped**2,
        total_angle - 0.5 * angular_acceleration * time_to_go**2,
    )
    phase_rate = angular_acceleration * np.where(first_half, clipped, time_to_go)
    in_motion = (times >= 0.0) & (times <= duration)
    signed_acceleration = np.where(first_half, angular_acceleration, -angular_acceleration)
    phase_acceleration = np.where(in_motion, signed_acceleration, 0.0)
    return phase, phase_rate, phase_acceleration


CIRCLE_PLANES = {"xy": 1, "xz": 2}
"""Plane of a circle → the coordinate of X that carries its ρ sin ϑ (the other is always x)."""


CIRCLE_SENSES = {"positive": 1.0, "negative": -1.0}
"""Sense of a circle → the sign s of its ρ sin ϑ: positive turns from +x towards the plane's second axis of F."""


def circle_reference(
    times: ArrayLike, center: ArrayLike, radius: float, duration: float, plane: str = "xy", sense: str = "positive"
) -> ReferenceSamples:
    """One circle, rest to rest, zero orientation (Table 1, docs/model.md §5).

    x = c_x + ρ cos ϑ and, in the plane `xy` (horizontal, Table 1), y = c_y + s ρ sin ϑ, or in the plane `xz`
    (vertical), z = c_z + s ρ sin ϑ; the third coordinate stays at the centre's. The sign s is +1 for the sense
    `positive` (ϑ turns from +x towards +y, or +z) and −1 for `negative`, the mirror image of the positive circle
    in its second axis. The phase ϑ goes from 0 to 2π under constant angular acceleration for the first half of
    `duration` and constant deceleration for the second half. The path starts and ends at the centre + (ρ, 0, 0);
    the peak speed 4πρ/T is reached at T/2.

    Parameters
    ----------
    times : (n,) array_like
        Sample times, s. Before 0 the start pose is held, after `duration` the end pose, both at rest.
    center : (3,) array_like
        Circle centre (x, y, z) in frame F, m.
    radius : float
        ρ, m.
    duration : float
        T, s; > 0.
    plane : "xy" or "xz"
    sense : "positive" or "negative"

    Returns
    -------
    ReferenceSamples
        Pose, velocity and acceleration, each (n, 6).
    """
    times = np.asarray(times, dtype=float)
    center = np.asarray(center, dtype=float)
    sine_axis = CIRCLE_PLANES[plane]
    phase, rate, phase_acceleration = _bang_bang_phase(times, duration, 2.0 * np.pi)
    cos_phase, sin_phase = np.cos(phase), np.sin(phase)
    sense_sign = CIRCLE_SENSES[sense]
    centripetal = radius * rate**2
    tangential = radius * phase_acceleration
    pose = np.zeros(times.shape + (POSE_SIZE,))
    velocity = np.zeros_like(pose)
    acceleration = np.zeros_like(pose)
    pose[..., :3] = center
    pose[..., 0] = center[0] + radius * cos_phase
    pose[..., sine_axis] = center[sine_axis] + sense_sign * radius * sin_phase
    velocity[..., 0] = -radius * rate * sin_phase
    velocity[..., sine_axis] = sense_sign * radius * rate * cos_phase
    acceleration[..., 0] = -centripetal * cos_phase - tangential * sin_phase
    acceleration[..., sine_axis] = sense_sign * (-centripetal * sin_phase + tangential * cos_phase)
    return ReferenceSamples(pose, velocity, acceleration)


def set_point_reference(times: ArrayLike, target: ArrayLike) -> ReferenceSamples:
    """A constant set point X_d = target, Ẋ_d = Ẍ_d = 0 (point-to-point regulation, docs/model.md §5).

    Parameters
    ----------
    times : (n,) array_like
        Sample times, s.
    target : (6,) array_like
        Set-point pose in frame F, m and rad.

    Returns
    -------
    ReferenceSamples
        Pose, velocity and acceleration, each (n, 6).
    """
    times = np.asarray(times, dtype=float)
    pose = np.broadcast_to(np.asarray(target, dtype=float), times.shape + (POSE_SIZE,)).copy()
    return ReferenceSamples(pose, np.zeros_like(pose), np.zeros_like(pose))


def _quintic_blend(fraction: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ and its τ-derivatives; s, s′, s″ go 0→1, 0→0, 0→0 over τ ∈ [0, 1]."""
    blend = fraction**3 * (10.0 - 15.0 * fraction + 6.0 * fraction**2)
    blend_rate = 30.0 * fraction**2 * (1.0 - fraction) ** 2
    blend_acceleration = 60.0 * fraction * (1.0 - fraction) * (1.0 - 2.0 * fraction)
    return blend, blend_rate, blend_acceleration


def waypoint_reference(
    times: ArrayLike, waypoint_times: ArrayLike, waypoint_poses: ArrayLike
) -> ReferenceSamples:
    """Rest-to-rest quintic segments through waypoints (docs/model.md §5, point-to-point moves).

    Between waypoints j and j+1, X_d = P_j + s(τ)(P_{j+1} − P_j) with τ = (t − t_j)/(t_{j+1} − t_j) and
    s(τ) = 10τ³ − 15τ⁴ + 6τ⁵, so velocity and acceleration are zero at every waypoint and the peak speed of a
    segment, 1.875·|ΔP|/Δt, is reached at its midpoint. Angles are blended like positions.

    Parameters
    ----------
    times : (n,) array_like
        Sample times, s. Before the first waypoint its pose is held, after the last one the last pose.
    waypoint_times : (k,) array_like
        Strictly increasing waypoint times, s; k ≥ 1.
    waypoint_poses : (k, 6) array_like
        Waypoint poses in frame F, m and rad.

    Returns
    -------
    ReferenceSamples
        Pose, velocity and acceleration, each (n, 6).

    Raises
    ------
    InputError
        If the waypoint arrays are empty, disagree in length, or the times are not strictly increasing.
    """
    times = np.asarray(times, dtype=float)
    waypoint_times = np.asarray(waypoint_times, dtype=float)
    waypoint_poses = np.asarray(waypoint_poses, dtype=float)
    count = waypoint_times.shape[0] if waypoint_times.ndim == 1 else 0
    if count == 0 or waypoint_poses.shape != (count, POSE_SIZE):
        raise InputError(
            "Waypoints need k ≥ 1 times (k,) and poses (k, 6); "
            f"got {waypoint_times.shape} and {waypoint_poses.shape}."
        )
    if not np.all(np.diff(waypoint_times) > 0.0):
        raise InputError(f"Waypoint times must be strictly increasing, got {waypoint_times.tolist()}.")
    if count == 1:
        return set_point_reference(times, waypoint_poses[0])
    segment = np.clip(np.searchsorted(waypoint_times, times, side="right") - 1, 0, count - 2)
    segment_duration = waypoint_times[segment + 1] - waypoint_times[segment]
    fraction = np.clip((times - waypoint_times[segment]) / segment_duration, 0.0, 1.0)
    blend, blend_rate, blend_acceleration = _quintic_blend(fraction)
    displacement = waypoint_poses[segment + 1] - waypoint_poses[segment]
    pose = waypoint_poses[segment] + blend[..., None] * displacement
    velocity = (blend_rate / segment_duration)[..., None] * displacement
    acceleration = (blend_acceleration / segment_duration**2)[..., None] * displacement
    return ReferenceSamples(pose, velocity, acceleration)
