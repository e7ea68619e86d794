"""Platform orientation and cable kinematics (docs/model.md §1.1 and §1.3).

Frame F: origin at the base centroid, z DOWN (along gravity) [R1]. Pose X = (x, y, z, ψ, θ, φ): CoM position
in F [m] and roll–pitch–yaw angles [rad], rotation body→F R = Rz(φ)·Ry(θ)·Rx(ψ).

The `*_into` functions are the single implementation used by the compiled closed loop; they fill caller-owned
buffers so that the hot loop allocates nothing. `cable_kinematics` wraps them for tests and notebooks.
"""

from typing import NamedTuple

import numpy as np

from cablebot_cli.jit import compiled, compiled_inline


@compiled_inline
def orientation_matrices_into(
    roll: float,
    pitch: float,
    yaw: float,
    roll_rate: float,
    pitch_rate: float,
    rotation: np.ndarray,
    rate_matrix: np.ndarray,
    rate_matrix_dot: np.ndarray,
) -> None:
    """Fill R = Rz(yaw)·Ry(pitch)·Rx(roll) (body → F), P with ω_b = P Θ̇, and Ṗ, each 3×3 (docs/model.md §1.1).

    One function for the three so that the six sines and cosines are computed once per evaluation.
    det P = cos(pitch): the coordinates are singular at pitch = ±90°.
    """
    cr, sr = np.cos(roll), np.sin(roll)
    cp, sp = np.cos(pitch), np.sin(pitch)
    cy, sy = np.cos(yaw), np.sin(yaw)
    rotation[0, 0] = cy * cp
    rotation[0, 1] = cy * sp * sr - sy * cr
    rotation[0, 2] = cy * sp * cr + sy * sr
    rotation[1, 0] = sy * cp
    rotation[1, 1] = sy * sp * sr + cy * cr
    rotation[1, 2] = sy * sp * cr - cy * sr
    rotation[2, 0] = -sp
    rotation[2, 1] = cp * sr
    rotation[2, 2] = cp * cr
    rate_matrix[0, 0] = 1.0
    rate_matrix[0, 1] = 0.0
    rate_matrix[0, 2] = -sp
    rate_matrix[1, 0] = 0.0
    rate_matrix[1, 1] = cr
    rate_matrix[1, 2] = sr * cp
    rate_matrix[2, 0] = 0.0
    rate_matrix[2, 1] = -sr
    rate_matrix[2, 2] = cr * cp
    rate_matrix_dot[0, 0] = 0.0
    rate_matrix_dot[0, 1] = 0.0
    rate_matrix_dot[0, 2] = -cp * pitch_rate
    rate_matrix_dot[1, 0] = 0.0
    rate_matrix_dot[1, 1] = -sr * roll_rate
    rate_matrix_dot[1, 2] = cr * cp * roll_rate - sr * sp * pitch_rate
    rate_matrix_dot[2, 0] = 0.0
    rate_matrix_dot[2, 1] = -cr * roll_rate
    rate_matrix_dot[2, 2] = -sr * cp * roll_rate - cr * sp * pitch_rate


@compiled
def cable_kinematics_into(
    pose: np.ndarray,
    velocity: np.ndarray,
    base_points: np.ndarray,
    platform_points: np.ndarray,
    coordinates: np.ndarray,
    rotation: np.ndarray,
    rate_matrix: np.ndarray,
    rate_matrix_dot: np.ndarray,
    lengths: np.ndarray,
    jacobian: np.ndarray,
    jacobian_rate_term: np.ndarray,
) -> None:
    """Cable lengths q, Jacobian S_j = ∂q/∂X and the rate term Ṡ_j Ẋ at one state (docs/model.md §1.3), for any
    number m of cables and any robot class (the columns of the class's coordinates, see `robot.classes`).

    Parameters
    ----------
    pose, velocity : (6,) the full X and Ẋ in F [m, rad; m/s, rad/s], the coordinates a class lacks at zero.
    base_points : (m,3) cable exit points A_i in F [m].
    platform_points : (m,3) attachment points b_i in the body frame, relative to the CoM [m].
    coordinates : (n,) int, the indices into X of the class's DOFs (0…5 for a spatial robot).
    rotation, rate_matrix, rate_matrix_dot : (3,3) outputs R, P, Ṗ (filled here, reused by the dynamics).
    lengths : (m,) output q_i = ‖A_i − p − R b_i‖ [m].
    jacobian : (m,n) output; column k is column coordinates[k] of the spatial S_j, whose row i is
        [−u_iᵀ, −((R b_i) × u_i)ᵀ R P], u_i the unit vector platform → anchor.
    jacobian_rate_term : (m,) output (Ṡ_j Ẋ)_i = u_i·l̈⁰_i + (‖l̇_i‖² − (u_i·l̇_i)²)/q_i [m/s²], i.e. q̈ at Ẍ = 0.
    """
    orientation_matrices_into(pose[3], pose[4], pose[5], velocity[3], velocity[4], rotation, rate_matrix, rate_matrix_dot)

    # 3-vectors are tuples so that the hot loop never touches the heap.
    euler_rates = (velocity[3], velocity[4], velocity[5])
    omega = _matrix_times(rotation, _matrix_times(rate_matrix, euler_rates))
    # Velocity-only part of the world angular acceleration, ω̇⁰ = R Ṗ Θ̇ (the part that survives at Ẍ = 0).
    omega_dot = _matrix_times(rotation, _matrix_times(rate_matrix_dot, euler_rates))
    linear_velocity = (velocity[0], velocity[1], velocity[2])
    # Rows of R P, shared by every cable's angular Jacobian entries −(R b_i × u_i)ᵀ R P.
    rotation_times_rate = (
        _row_times(rotation, 0, rate_matrix),
        _row_times(rotation, 1, rate_matrix),
        _row_times(rotation, 2, rate_matrix),
    )

    for cable in range(base_points.shape[0]):
        attachment = _matrix_times(rotation, (platform_points[cable, 0], platform_points[cable, 1], platform_points[cable, 2]))
        cable_vector = (
            base_points[cable, 0] - pose[0] - attachment[0],
            base_points[cable, 1] - pose[1] - attachment[1],
            base_points[cable, 2] - pose[2] - attachment[2],
        )
        length = np.sqrt(_dot(cable_vector, cable_vector))
        inverse_length = 1.0 / length
        unit = (cable_vector[0] * inverse_length, cable_vector[1] * inverse_length, cable_vector[2] * inverse_length)
        lengths[cable] = length

        moment_arm = _cross(attachment, unit)
        for k in range(coordinates.shape[0]):
            coordinate = coordinates[k]
            if coordinate < 3:
                jacobian[cable, k] = -unit[coordinate]
            else:
                angle = coordinate - 3
                jacobian[cable, k] = -(
                    moment_arm[0] * rotation_times_rate[0][angle]
                    + moment_arm[1] * rotation_times_rate[1][angle]
                    + moment_arm[2] * rotation_times_rate[2][angle]
                )

        attachment_velocity = _cross(omega, attachment)
        cable_rate = (
            -(linear_velocity[0] + attachment_velocity[0]),
            -(linear_velocity[1] + attachment_velocity[1]),
            -(linear_velocity[2] + attachment_velocity[2]),
        )
        tangential = _cross(omega_dot, attachment)
        centripetal = _cross(omega, attachment_velocity)
        cable_acceleration = (
            -(tangential[0] + centripetal[0]),
            -(tangential[1] + centripetal[1]),
            -(tangential[2] + centripetal[2]),
        )
        along_rate = _dot(unit, cable_rate)
        jacobian_rate_term[cable] = _dot(unit, cable_acceleration) + (_dot(cable_rate, cable_rate) - along_rate**2) * inverse_length


@compiled_inline
def embed_coordinates_into(values: np.ndarray, coordinates: np.ndarray, full: np.ndarray) -> None:
    """Fill the full 6-vector `full` from a class's n `values` at indices `coordinates`, zeros elsewhere."""
    for index in range(6):
        full[index] = 0.0
    for k in range(values.shape[0]):
        full[coordinates[k]] = values[k]


@compiled
def _dot(a: tuple, b: tuple) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@compiled
def _cross(a: tuple, b: tuple) -> tuple:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


@compiled_inline
def _row_times(left: np.ndarray, row: int, right: np.ndarray) -> tuple:
    """Row `row` of the 3×3 product left @ right."""
    return (
        left[row, 0] * right[0, 0] + left[row, 1] * right[1, 0] + left[row, 2] * right[2, 0],
        left[row, 0] * right[0, 1] + left[row, 1] * right[1, 1] + left[row, 2] * right[2, 1],
        left[row, 0] * right[0, 2] + left[row, 1] * right[1, 2] + left[row, 2] * right[2, 2],
    )


@compiled_inline
def _matrix_times(matrix: np.ndarray, vector: tuple) -> tuple:
    return (
        matrix[0, 0] * vector[0] + matrix[0, 1] * vector[1] + matrix[0, 2] * vector[2],
        matrix[1, 0] * vector[0] + matrix[1, 1] * vector[1] + matrix[1, 2] * vector[2],
        matrix[2, 0] * vector[0] + matrix[2, 1] * vector[1] + matrix[2, 2] * vector[2],
    )


class CableKinematics(NamedTuple):
    """Result of `cable_kinematics` (frame F, SI units; m cables, n DOFs)."""

    rotation: np.ndarray  # (3,3) R, body → F
    rate_matrix: np.ndarray  # (3,3) P
    rate_matrix_dot: np.ndarray  # (3,3) Ṗ
    lengths: np.ndarray  # (m,) q [m]
    jacobian: np.ndarray  # (m,n) S_j
    jacobian_rate_term: np.ndarray  # (m,) Ṡ_j Ẋ [m/s²]


SPATIAL_COORDINATES = np.arange(6)
"""The coordinates of a spatial robot: all of X."""


def cable_kinematics(
    pose: np.ndarray,
    velocity: np.ndarray,
    base_points: np.ndarray,
    platform_points: np.ndarray,
    coordinates: np.ndarray = SPATIAL_COORDINATES,
) -> CableKinematics:
    """Allocating wrapper of `cable_kinematics_into` for one state.

    `pose` and `velocity` are the class's n values (the coordinates `coordinates` of X, default all six); see
    `cable_kinematics_into` for the other shapes and the units.
    """
    coordinates = np.ascontiguousarray(coordinates, dtype=np.int64)
    full_pose, full_velocity = np.zeros(6), np.zeros(6)
    full_pose[coordinates] = pose
    full_velocity[coordinates] = velocity
    cable_count = len(base_points)
    outputs = CableKinematics(
        rotation=np.empty((3, 3)),
        rate_matrix=np.empty((3, 3)),
        rate_matrix_dot=np.empty((3, 3)),
        lengths=np.empty(cable_count),
        jacobian=np.empty((cable_count, coordinates.size)),
        jacobian_rate_term=np.empty(cable_count),
    )
    cable_kinematics_into(
        full_pose,
        full_velocity,
        np.ascontiguousarray(base_points, dtype=np.float64),
        np.ascontiguousarray(platform_points, dtype=np.float64),
        coordinates,
        *outputs,
    )
    return outputs


def jacobian_condition(jacobian: np.ndarray) -> float:
    """The condition number the closed loop monitors for S_j (m×n): ‖S_jᵀ‖₁‖S_j⁻ᵀ‖₁ when m = n, √cond₁(S_jᵀS_j)
    when m > n (the 2-norm condition of S_j up to a factor of at most n); infinite when S_j loses rank."""
    with np.errstate(divide="ignore", invalid="ignore"):
        if jacobian.shape[0] == jacobian.shape[1]:
            return float(np.linalg.cond(jacobian.T, 1))
        return float(np.sqrt(np.linalg.cond(jacobian.T @ jacobian, 1)))
