"""Pieces of one RK4 stage of the closed loop that the kernel inlines (shapes: n DOFs, m cables): where the stage
evaluates, the tracking errors there, and the copy of one body's rigid-body terms into another's buffers. The
kinematics, the control law, the rigid-body terms and the plant live with their physics (`robot`, `controllers`).

The stage itself is not a helper, for its first compile (the kernel's docstring), and its arrays are passed alone.
"""

import numpy as np

from cablebot_cli.jit import compiled_inline


@compiled_inline
def stage_point_into(
    stage: int, step: int, time_step: float, state: np.ndarray, slopes: np.ndarray, pose: np.ndarray,
    velocity: np.ndarray,
) -> tuple:
    """Fill the stage's X and Ẋ (n,) from the step's `state` (2n,) and the slopes k₁… (4, 2n) before it, and return
    (the row of the half-step grid it reads, the row of `slopes` it fills). Stage 0 (k₁ at the initial state) and
    stage 4 (k₁ of the next step, `state` already advanced) evaluate at t_k, grid row 2k; stages 1 and 2 at
    t_k + dt/2 (row 2k + 1), stage 3 at t_k + dt (row 2k + 2)."""
    dof_count = pose.shape[0]
    if stage == 0 or stage == 4:
        for i in range(dof_count):
            pose[i] = state[i]
            velocity[i] = state[dof_count + i]
        return 2 * step, 0
    fraction = 0.5 if stage < 3 else 1.0
    for i in range(dof_count):
        pose[i] = state[i] + fraction * time_step * slopes[stage - 1, i]
        velocity[i] = state[dof_count + i] + fraction * time_step * slopes[stage - 1, dof_count + i]
    return 2 * step + (1 if stage < 3 else 2), stage


@compiled_inline
def tracking_errors_into(
    pose: np.ndarray, velocity: np.ndarray, reference_pose: np.ndarray, reference_velocity: np.ndarray,
    grid_index: int, error: np.ndarray, error_rate: np.ndarray,
) -> None:
    """e = X − X_d and ė = Ẋ − Ẋ_d (n,) against row `grid_index` of the sampled reference (rows, n)."""
    for dof in range(pose.shape[0]):
        error[dof] = pose[dof] - reference_pose[grid_index, dof]
        error_rate[dof] = velocity[dof] - reference_velocity[grid_index, dof]


@compiled_inline
def copy_rigid_body_terms_into(
    mass_matrix: np.ndarray, bias: np.ndarray, copy_mass_matrix: np.ndarray, copy_bias: np.ndarray
) -> None:
    """Copy the class's mass matrix (n, n) and bias (n,) of one body into another's buffers."""
    for i in range(bias.shape[0]):
        copy_bias[i] = bias[i]
        for j in range(bias.shape[0]):
            copy_mass_matrix[i, j] = mass_matrix[i, j]
