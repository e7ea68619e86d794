"""Static capacity: the heaviest payload the motors can hold at rest at a pose, as a batched linear program.

At rest the cables hold the weight alone (docs/model.md §1.2, §9–10): S_jᵀT = (m + m_p) g₀ ê_z in the class's
DOFs (frame F, z down), with every tension inside T_lowerᵢ = max(T_min, −k1ᵢ/rᵢ) ≤ Tᵢ ≤ k1ᵢ/rᵢ = T_upperᵢ (at rest
the torque–speed envelope is ±stall torque and τ = r T). The static capacity is

    max m_p   over (T, m_p)   s.t.   S_jᵀT − g₀ ê_z m_p = m g₀ ê_z,   T_lower ≤ T ≤ T_upper,   m_p ≥ −m,

a linear program in m + 1 unknowns. It is NaN where no m_p ≥ −m is feasible (no tensions within the bounds hold
even a weightless platform, possible only when T_min > 0); a negative capacity means even the empty platform
cannot be held. The LPs of different poses are independent, so a chunk of poses is solved as one sparse
block-diagonal LP with the objective Σ m_p (its maximum maximises every block), by scipy's HiGHS.

The Jacobians come from the package's one kinematics implementation, `cable_kinematics_into`, and the bounds
from the same robot arrays the closed loop uses.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy import sparse
from scipy.optimize import linprog

from cablebot_cli.kernel_arrays import RobotArrays
from cablebot_cli.robot.kinematics import cable_kinematics_into, jacobian_condition

DEFAULT_CHUNK_POSES = 500
"""Poses per block-diagonal LP: large enough that the solver's fixed cost is shared, small enough that one
chunk is a modest task (HiGHS's time grows faster than linearly with the size of one LP)."""


def tension_bounds(robot: RobotArrays, min_tension: float) -> tuple[np.ndarray, np.ndarray]:
    """The tensions (m,) [N] allowed at rest: max(T_min, −k1/r) and k1/r (`min_tension` −inf for none)."""
    upper = robot.stall_torque / robot.drum_radius
    return np.maximum(min_tension, -upper), upper


def jacobians(robot: RobotArrays, poses: np.ndarray) -> np.ndarray:
    """S_j (P, m, n) at each of the poses (P, n) (the class's DOFs, frame F [m, rad]), at rest."""
    poses = np.ascontiguousarray(poses, dtype=float)
    pose_count, dof_count = poses.shape
    cable_count = robot.base_points.shape[0]
    full_pose, at_rest = np.zeros(6), np.zeros(6)
    rotation, rate_matrix, rate_matrix_dot = np.empty((3, 3)), np.empty((3, 3)), np.empty((3, 3))
    lengths, rate_term = np.empty(cable_count), np.empty(cable_count)
    result = np.empty((pose_count, cable_count, dof_count))
    for index in range(pose_count):
        full_pose[robot.coordinates] = poses[index]
        cable_kinematics_into(
            full_pose, at_rest, robot.base_points, robot.platform_points, robot.coordinates,
            rotation, rate_matrix, rate_matrix_dot, lengths, result[index], rate_term,
        )
    return result


def jacobian_conditions(jacobian_stack: np.ndarray) -> np.ndarray:
    """cond(S_j) (P,) of each S_j in the stack (P, m, n), as the closed loop's monitor defines it."""
    return np.array([jacobian_condition(jacobian) for jacobian in jacobian_stack])


def static_capacity(
    robot: RobotArrays,
    poses: np.ndarray,
    platform_mass: float,
    *,
    min_tension: float,
    chunk_poses: int = DEFAULT_CHUNK_POSES,
    on_chunk: Callable[[int], None] | None = None,
) -> np.ndarray:
    """The static capacity m_p,max [kg] (P,) at each pose (P, n) of the class's DOFs (NaN where infeasible).

    `platform_mass` m [kg]; `min_tension` T_min [N] (−inf for none). Poses go `chunk_poses` at a time into one
    block-diagonal LP; `on_chunk(poses done)` is called after each chunk.
    """
    jacobian_stack = jacobians(robot, poses)
    lower, upper = tension_bounds(robot, min_tension)
    capacity = np.empty(len(jacobian_stack))
    for start in range(0, len(jacobian_stack), chunk_poses):
        stop = min(start + chunk_poses, len(jacobian_stack))
        capacity[start:stop] = capacity_of_jacobians(
            jacobian_stack[start:stop], robot.z_slot, robot.gravity, platform_mass, lower, upper
        )
        if on_chunk is not None:
            on_chunk(stop)
    return capacity


def capacity_of_jacobians(
    jacobian_stack: np.ndarray,
    z_slot: int,
    gravity: float,
    platform_mass: float,
    tension_lower: np.ndarray,
    tension_upper: np.ndarray,
) -> np.ndarray:
    """The static capacity [kg] (P,) for the Jacobians (P, m, n), solved as one block-diagonal LP.

    z_slot: the position of z among the DOFs; gravity g₀ [m/s²]; the tension bounds (m,) [N]. A chunk in which
    some pose is infeasible makes the joint LP infeasible: it is split in halves until the infeasible poses are
    alone (NaN), so the common all-feasible chunk costs one solve.
    """
    pose_count, cable_count, dof_count = jacobian_stack.shape
    if pose_count == 0:
        return np.empty(0)
    unknowns = cable_count + 1  # the m tensions, then m_p
    # Block p, row k: Σᵢ S_j[p, i, k] Tᵢ − g₀ δ(k, z) m_p = m g₀ δ(k, z).
    block = np.arange(pose_count)[:, None, None]
    rows = np.broadcast_to(block * dof_count + np.arange(dof_count)[None, None, :], jacobian_stack.shape)
    columns = np.broadcast_to(block * unknowns + np.arange(cable_count)[None, :, None], jacobian_stack.shape)
    payload_rows = np.arange(pose_count) * dof_count + z_slot
    payload_columns = np.arange(pose_count) * unknowns + cable_count
    constraints = sparse.csr_matrix(
        (
            np.concatenate([jacobian_stack.ravel(), np.full(pose_count, -gravity)]),
            (np.concatenate([rows.ravel(), payload_rows]), np.concatenate([columns.ravel(), payload_columns])),
        ),
        shape=(pose_count * dof_count, pose_count * unknowns),
    )
    right_side = np.zeros(pose_count * dof_count)
    right_side[payload_rows] = platform_mass * gravity
    bounds = np.empty((pose_count, unknowns, 2))
    bounds[:, :cable_count, 0], bounds[:, :cable_count, 1] = tension_lower, tension_upper
    bounds[:, cable_count] = (-platform_mass, np.inf)
    objective = np.zeros(pose_count * unknowns)
    objective[payload_columns] = -1.0  # linprog minimises: −Σ m_p
    solution = linprog(objective, A_eq=constraints, b_eq=right_side, bounds=bounds.reshape(-1, 2), method="highs")
    if solution.status == 0:
        return solution.x[payload_columns]
    if solution.status == 2 and pose_count == 1:  # infeasible
        return np.array([np.nan])
    if solution.status != 2:
        raise RuntimeError(f"the static-capacity LP failed: {solution.message}")
    half = pose_count // 2
    arguments = (z_slot, gravity, platform_mass, tension_lower, tension_upper)
    return np.concatenate(
        [capacity_of_jacobians(jacobian_stack[:half], *arguments), capacity_of_jacobians(jacobian_stack[half:], *arguments)]
    )
