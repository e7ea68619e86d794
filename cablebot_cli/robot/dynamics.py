"""Rigid-body terms of the platform and the coupled cable/drum equations of motion (docs/model.md §1.2, §1.5).

Eq. 1 (corrected [R2]):  D(X) Ẍ + c(X, Ẋ) + g = −S_jᵀ T, in frame F with z down, so that gravity is +m g₀ ê_z.
The functions fill caller-owned buffers; they are the single implementation used by both the controller's
model (with its model mass) and the plant (with the true mass).
"""

import numpy as np

from cablebot_cli.jit import compiled_inline
from cablebot_cli.robot.linalg import cholesky_factor_in_place, cholesky_solve_in_place
from cablebot_cli.robot.motors import cable_tension


@compiled_inline
def rigid_body_terms_into(
    mass: float,
    inertia: np.ndarray,
    gravity: float,
    velocity: np.ndarray,
    rate_matrix: np.ndarray,
    rate_matrix_dot: np.ndarray,
    mass_matrix: np.ndarray,
    bias: np.ndarray,
) -> None:
    """Fill D(X) (6×6) and the bias c(X, Ẋ) + g (6,) of Eq. 1 (docs/model.md §1.2, [R2]).

    D = blkdiag(m I₃, Pᵀ I_b P);  c = [0₃ ; Pᵀ(I_b Ṗ Θ̇ + (PΘ̇) × I_b (PΘ̇))];  g = [0, 0, −m g₀, 0, 0, 0].

    These are the terms of the full spatial model; `restrict_to_class_into` keeps a robot class's rows and
    columns (docs/model.md §9).

    Parameters
    ----------
    mass : platform (+ payload) mass [kg].
    inertia : (3,) principal body-frame inertia Ixx, Iyy, Izz [kg·m²].
    gravity : g₀ [m/s²]; gravity acts along +z of frame F.
    velocity : (6,) the full Ẋ; only the Euler rates Θ̇ = velocity[3:] enter.
    rate_matrix, rate_matrix_dot : (3,3) P and Ṗ at the current pose.
    """
    for i in range(6):
        for j in range(6):
            mass_matrix[i, j] = 0.0
    for i in range(3):
        mass_matrix[i, i] = mass
    for i in range(3):
        for j in range(3):
            accumulated = 0.0
            for axis in range(3):
                accumulated += rate_matrix[axis, i] * inertia[axis] * rate_matrix[axis, j]
            mass_matrix[3 + i, 3 + j] = accumulated

    body_rate = (
        rate_matrix[0, 0] * velocity[3] + rate_matrix[0, 1] * velocity[4] + rate_matrix[0, 2] * velocity[5],
        rate_matrix[1, 0] * velocity[3] + rate_matrix[1, 1] * velocity[4] + rate_matrix[1, 2] * velocity[5],
        rate_matrix[2, 0] * velocity[3] + rate_matrix[2, 1] * velocity[4] + rate_matrix[2, 2] * velocity[5],
    )
    angular_momentum = (inertia[0] * body_rate[0], inertia[1] * body_rate[1], inertia[2] * body_rate[2])
    gyroscopic = (
        body_rate[1] * angular_momentum[2] - body_rate[2] * angular_momentum[1],
        body_rate[2] * angular_momentum[0] - body_rate[0] * angular_momentum[2],
        body_rate[0] * angular_momentum[1] - body_rate[1] * angular_momentum[0],
    )
    euler_torque = (
        inertia[0] * (rate_matrix_dot[0, 0] * velocity[3] + rate_matrix_dot[0, 1] * velocity[4] + rate_matrix_dot[0, 2] * velocity[5]) + gyroscopic[0],
        inertia[1] * (rate_matrix_dot[1, 0] * velocity[3] + rate_matrix_dot[1, 1] * velocity[4] + rate_matrix_dot[1, 2] * velocity[5]) + gyroscopic[1],
        inertia[2] * (rate_matrix_dot[2, 0] * velocity[3] + rate_matrix_dot[2, 1] * velocity[4] + rate_matrix_dot[2, 2] * velocity[5]) + gyroscopic[2],
    )
    bias[0] = 0.0
    bias[1] = 0.0
    bias[2] = -mass * gravity
    for i in range(3):
        bias[3 + i] = rate_matrix[0, i] * euler_torque[0] + rate_matrix[1, i] * euler_torque[1] + rate_matrix[2, i] * euler_torque[2]


@compiled_inline
def restrict_to_class_into(
    full_mass_matrix: np.ndarray, full_bias: np.ndarray, coordinates: np.ndarray, mass_matrix: np.ndarray, bias: np.ndarray
) -> None:
    """Keep the rows and columns `coordinates` (n,) of the spatial D (6×6) and c + g (6,): a class's D (n×n)
    and bias (n,) (docs/model.md §9). Exact because the class's geometry exerts nothing along the other coordinates."""
    for i in range(bias.shape[0]):
        bias[i] = full_bias[coordinates[i]]
        for j in range(bias.shape[0]):
            mass_matrix[i, j] = full_mass_matrix[coordinates[i], coordinates[j]]


@compiled_inline
def set_body_mass_into(mass: float, gravity: float, coordinates: np.ndarray, mass_matrix: np.ndarray, bias: np.ndarray) -> None:
    """Set the entries of a class's D (n×n) and bias (n,) that the body's mass [kg] alone sets: m on the diagonal
    of the translations and −m g₀ along z (`rigid_body_terms_into`, the same products). Applied to a copy of
    another body's terms, it gives those of a body that differs from it only in mass, bit for bit."""
    for i in range(bias.shape[0]):
        if coordinates[i] < 3:
            mass_matrix[i, i] = mass
        if coordinates[i] == 2:
            bias[i] = -mass * gravity


@compiled_inline
def coupled_acceleration_into(
    rigid_mass_matrix: np.ndarray,
    bias: np.ndarray,
    jacobian: np.ndarray,
    jacobian_rate_term: np.ndarray,
    cable_speed: np.ndarray,
    applied_torque: np.ndarray,
    drum_radius: np.ndarray,
    rotor_inertia: np.ndarray,
    viscous_friction: np.ndarray,
    disturbance_acceleration: np.ndarray,
    coupled_mass_matrix: np.ndarray,
    reflected_mass: np.ndarray,
    drum_load: np.ndarray,
    acceleration: np.ndarray,
) -> bool:
    """Solve the coupled platform + drum equations for Ẍ given the motor torques (docs/model.md §1.5).

    With the drum equation of `motors.cable_tension`, T = τ/r + (J/r²)(S_jẌ + Ṡ_jẊ) + (c/r²) q̇, Eq. 1 becomes

        M Ẍ = −S_jᵀ[τ/r + (J/r²) Ṡ_jẊ + (c/r²) q̇] − (c + g) + M d_a,   M = D + S_jᵀ diag(J/r²) S_j,

    where d_a (6,) is an external acceleration disturbance applied as the generalised force M d_a, so that it
    adds exactly d_a to the closed-loop acceleration. Per-motor r, J, c are (m,) arrays. Given τ, Ẍ is unique
    for any number of cables m ≥ n (docs/model.md §9).

    Parameters
    ----------
    rigid_mass_matrix, bias : D (n×n) and c + g (n,) of the robot class, with the TRUE mass.
    jacobian, jacobian_rate_term : S_j (m×n) and Ṡ_jẊ (m,) [m/s²].
    cable_speed : (m,) q̇ = S_j Ẋ [m/s].
    applied_torque : (m,) τ = τ_c + d acting on each drum [N·m].
    disturbance_acceleration : (n,) d_a [m/s², rad/s²].
    coupled_mass_matrix : (n×n) output: the Cholesky factor of M (lower triangle).
    reflected_mass, drum_load : (m,) outputs: J/r² [kg] and the drum load τ/r + (J/r²) Ṡ_jẊ + (c/r²) q̇ [N],
        the tension the drum equation gives at Ẍ = 0.
    acceleration : (n,) output Ẍ.

    Returns False when M is not numerically positive definite (it always is for a physical robot).
    """
    # Per-cable drum terms, shared by every row.
    cable_count, dof_count = jacobian.shape
    for cable in range(cable_count):
        radius_squared = drum_radius[cable] * drum_radius[cable]
        reflected_mass[cable] = rotor_inertia[cable] / radius_squared
        # The tension at Ẍ = 0 (q̈ = Ṡ_jẊ); the rest, (J/r²) S_jẌ, moves to the left-hand side as reflected mass.
        drum_load[cable] = cable_tension(
            applied_torque[cable],
            jacobian_rate_term[cable],
            cable_speed[cable],
            drum_radius[cable],
            rotor_inertia[cable],
            viscous_friction[cable],
        )
    for i in range(dof_count):
        for j in range(i, dof_count):
            reflected = 0.0
            for cable in range(cable_count):
                reflected += jacobian[cable, i] * reflected_mass[cable] * jacobian[cable, j]
            coupled_mass_matrix[i, j] = rigid_mass_matrix[i, j] + reflected
            coupled_mass_matrix[j, i] = coupled_mass_matrix[i, j]
    for i in range(dof_count):
        generalised_force = -bias[i]
        for cable in range(cable_count):
            generalised_force -= jacobian[cable, i] * drum_load[cable]
        for j in range(dof_count):
            generalised_force += coupled_mass_matrix[i, j] * disturbance_acceleration[j]
        acceleration[i] = generalised_force
    if not cholesky_factor_in_place(coupled_mass_matrix):
        return False
    cholesky_solve_in_place(coupled_mass_matrix, acceleration)
    return True
