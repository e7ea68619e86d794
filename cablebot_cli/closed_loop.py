"""The compiled closed loop: plant + controller + monitors, integrated by fixed-step RK4 over a batch of payloads.

This is the hot path. Everything that does not depend on the state — the reference X_d, Ẋ_d, Ẍ_d
and the disturbances — arrives pre-sampled on the half-step grid t_j = j·dt/2 (j = 0 … 2n), so that the RK4
stages of step k read rows 2k (t_k), 2k+1 (t_k + dt/2) and 2k+2 (t_k + dt). The controller and the plant share one
kinematics evaluation per stage. Monitors reduce inside the loop (docs/model.md §6 `check`), so a DLCC trial needs no
time series and stops at its first violation; a recording run fills a preallocated trace.

Sizes: n DOFs (the robot class's coordinates of X, docs/model.md §9) and m ≥ n cables. With m = n the controller
solves S_jᵀT = −F directly (Part I); with m > n the tension distribution chooses T (docs/model.md §10).

Batch axis: element b carries payload b (its own plant mass/inertia and controller model mass/inertia);
slices of the batch run in parallel on the cores.
"""

from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor, wait
from typing import NamedTuple

import numba
import numpy as np
from numba.core import types

from cablebot_cli.controllers.smc import (
    LAW_OPEN_LOOP,
    commanded_acceleration_into,
    motor_torque_command_into,
    redundant_torque_command_into,
)
from cablebot_cli.jit import (
    announce_compile, available_cores, compiled, compiled_inline, compiled_nogil, kernel_specialisation,
    mark_kernel_cached,
)
from cablebot_cli.robot.distribution import DistributionWorkspace, new_distribution_workspace
from cablebot_cli.robot.dynamics import coupled_acceleration_into, restrict_to_class_into, rigid_body_terms_into
from cablebot_cli.robot.kinematics import cable_kinematics_into, embed_coordinates_into
from cablebot_cli.robot.linalg import lu_factor_in_place, one_norm_condition
from cablebot_cli.robot.motors import cable_tension, envelope_usage, torque_envelope, winding_speed

# Kernel status codes; their names are in outcome.STATUS_CODES.
STATUS_COMPLETED = 0
STATUS_TORQUE_LIMIT = 1
STATUS_ERROR_BOUND = 2
STATUS_MIN_TENSION = 3
STATUS_LEFT_WORKSPACE = 4
STATUS_ILL_CONDITIONED = 5
STATUS_NON_FINITE = 6
STATUS_ORIENTATION_SINGULAR = 7
STATUS_TENSION_INFEASIBLE = 8

TRACE_CHANNELS: tuple[tuple[str, str], ...] = (
    ("pose", "dof"),
    ("velocity", "dof"),
    ("surface", "dof"),
    ("torque", "cable"),
    ("tension", "cable"),
    ("speed", "cable"),
    ("length", "cable"),
    ("upper", "cable"),
    ("lower", "cable"),
    ("condition", "scalar"),
)
"""The channels of one recorded sample (the trace's last axis), in column order, each n (per DOF), m (per
cable) or 1 wide; `_record_sample` writes them in this order and `trace_channel` reads them back."""


class RobotArrays(NamedTuple):
    """The robot in SI units, frame F (docs/model.md §1–3, §9): n DOFs, m cables. Per-motor quantities are (m,)."""

    coordinates: np.ndarray  # (n,) int, indices into X = (x, y, z, ψ, θ, φ) of the class's DOFs
    translational_count: int  # the first this many DOFs are positions [m], the rest angles [rad]
    z_slot: int  # position of z among the DOFs
    pitch_slot: int  # position of the pitch θ among the DOFs, −1 when the class has none
    base_points: np.ndarray  # (m,3) A_i in F [m]
    platform_points: np.ndarray  # (m,3) b_i in the body frame [m]
    gravity: float  # g₀ [m/s²]
    frame_height: float  # H [m]; the workspace is 0 < z < H
    drum_radius: np.ndarray  # r [m]
    rotor_inertia: np.ndarray  # J [kg·m²]
    viscous_friction: np.ndarray  # c [N·m·s/rad]
    stall_torque: np.ndarray  # k1 [N·m]
    no_load_speed: np.ndarray  # ω_nl [rad/s]
    cap_at_stall: bool  # [R6]


class ControllerArrays(NamedTuple):
    """Control law, switching mode, per-DOF gains (n,) (docs/model.md §4) and the tension distribution (§10)."""

    law: int  # smc.LAW_*
    switching_mode: int  # smc.SWITCHING_*
    boundary_layer: float  # Φ [m/s]
    sliding_slope: np.ndarray  # λ [1/s]
    switching_gain: np.ndarray  # k [m/s², rad/s²]
    stiffness: np.ndarray  # k_p [1/s²]
    damping: np.ndarray  # k_d [1/s]
    distribution_method: int  # distribution.DISTRIBUTION_* (used when m > n)
    tension_weights: np.ndarray  # (m,) w_i of the quadratic distribution's Σ w_i T_i²


class LimitArrays(NamedTuple):
    """Constraints and divergence monitors (docs/model.md §6). Absent bounds are +inf (or −inf for min_tension)."""

    position_error_bound: float  # E on ‖e_xyz‖ [m]
    dof_error_bound: np.ndarray  # (n,) bounds on |e_j| [m, rad]
    error_window_final: bool  # True: only the final sample counts (point-to-point)
    error_window_start_step: int  # first step of the 'all' window
    min_tension: float  # [N]; below it is a violation (slack T < 0 is always flagged); the distribution's T_min
    max_condition: float  # cond(S_j) above which the run has diverged
    max_pitch: float  # |θ| at or above which the Euler coordinates are singular [rad]
    stop_on_violation: bool  # a DLCC trial stops at its first constraint violation


class Excitation(NamedTuple):
    """State-independent inputs sampled on the half-step grid of 2·n_steps + 1 rows."""

    time_step: float  # dt [s]
    reference_pose: np.ndarray  # (rows, n) X_d
    reference_velocity: np.ndarray  # (rows, n) Ẋ_d
    reference_acceleration: np.ndarray  # (rows, n) Ẍ_d
    disturbance_torque: np.ndarray  # (rows, m) d added to each motor's commanded torque [N·m]
    disturbance_acceleration: np.ndarray  # (rows, n) added to Ẍ [m/s², rad/s²]
    feedforward_torque: np.ndarray  # (4·n_steps + 1, m) the torques an open loop replays, one row per RK4 stage
    #                                 (row 4k + j: stage j of step k); (0, m) for a closed loop


class BatchOutput(NamedTuple):
    """Per-element monitor reductions (B leading axis) and, when recording, the trace."""

    status: np.ndarray  # (B,) int
    stopped: np.ndarray  # (B,) bool
    event_step: np.ndarray  # (B,) int, −1 when none
    event_index: np.ndarray  # (B,) int, −1 when none
    event_value: np.ndarray  # (B,)
    event_bound: np.ndarray  # (B,) int, smc.BOUND_FROM_* of a tension_infeasible event, else 0
    end_step: np.ndarray  # (B,) int
    max_torque_ratio: np.ndarray  # (B,m)
    max_torque_ratio_step: np.ndarray  # (B,m) int
    min_torque_margin: np.ndarray  # (B,m) N·m
    max_position_error: np.ndarray  # (B,) m, over the error window
    max_position_error_step: np.ndarray  # (B,) int
    final_position_error: np.ndarray  # (B,) m
    max_orientation_error: np.ndarray  # (B,) rad
    sum_squared_position_error: np.ndarray  # (B,) m², over all integrated steps
    max_dof_error: np.ndarray  # (B,n)
    min_tension: np.ndarray  # (B,m) N
    max_tension: np.ndarray  # (B,m) N
    first_slack_step: np.ndarray  # (B,) int, −1 when never slack
    max_condition: np.ndarray  # (B,)
    trace: np.ndarray  # (B, n_rec, trace_width(n, m)), n_rec = 0 when not recording
    trace_length: np.ndarray  # (B,) int, samples written per element
    stage_torque: np.ndarray  # (B, 4·n_steps + 1, m) commanded τ_c at every RK4 stage when asked for, else (B, 0, m)
    steps_done: np.ndarray  # (B,) int, steps integrated so far (PROGRESS_STRIDE apart), n_steps once finished


PROGRESS_STRIDE = 1024
"""Steps between the kernel's updates of `BatchOutput.steps_done`, which a waiting thread reads for progress."""
PROGRESS_INTERVAL_S = 0.1
"""How often `integrate_batch` reports progress, s."""


class _Workspace(NamedTuple):
    """One thread's buffers for a stage evaluation: n DOFs, m cables."""

    rotation: np.ndarray  # (3,3)
    rate_matrix: np.ndarray  # (3,3)
    rate_matrix_dot: np.ndarray  # (3,3)
    full_pose: np.ndarray  # (6,) X with the coordinates the class lacks at zero
    full_velocity: np.ndarray  # (6,)
    lengths: np.ndarray  # (m,)
    jacobian: np.ndarray  # (m,n)
    jacobian_rate_term: np.ndarray  # (m,)
    cable_speed: np.ndarray  # (m,)
    error: np.ndarray  # (n,)
    error_rate: np.ndarray  # (n,)
    surface: np.ndarray  # (n,)
    command: np.ndarray  # (n,)
    full_mass_matrix: np.ndarray  # (6,6) spatial D before the class's restriction
    full_bias: np.ndarray  # (6,)
    model_mass_matrix: np.ndarray  # (n,n)
    model_bias: np.ndarray  # (n,)
    transposed_factors: np.ndarray  # (n,n) LU of S_jᵀ (m = n) or of S_jᵀS_j (m > n, condition number)
    pivots: np.ndarray  # (n,) int
    model_tension: np.ndarray  # (m,)
    torque: np.ndarray  # (m,)
    applied_torque: np.ndarray  # (m,)
    plant_mass_matrix: np.ndarray  # (n,n)
    plant_bias: np.ndarray  # (n,)
    coupled_mass_matrix: np.ndarray  # (n,n)
    reflected_mass: np.ndarray  # (m,)
    drum_load: np.ndarray  # (m,)
    acceleration: np.ndarray  # (n,)
    scratch: np.ndarray  # (n,)
    generalised_force: np.ndarray  # (n,) F of the distribution
    commanded_cable_acceleration: np.ndarray  # (m,)
    tension_lower: np.ndarray  # (m,)
    tension_upper: np.ndarray  # (m,)
    gram: np.ndarray  # (n,n) S_jᵀS_j
    distribution_outcome: np.ndarray  # (3,) int: feasible (1/0), binding cable, smc.BOUND_FROM_* at the last stage


@compiled_inline
def _new_workspace(dof_count: int, cable_count: int) -> _Workspace:
    return _Workspace(
        np.empty((3, 3)),
        np.empty((3, 3)),
        np.empty((3, 3)),
        np.zeros(6),
        np.zeros(6),
        np.empty(cable_count),
        np.empty((cable_count, dof_count)),
        np.empty(cable_count),
        np.empty(cable_count),
        np.empty(dof_count),
        np.empty(dof_count),
        np.empty(dof_count),
        np.empty(dof_count),
        np.empty((6, 6)),
        np.empty(6),
        np.empty((dof_count, dof_count)),
        np.empty(dof_count),
        np.empty((dof_count, dof_count)),
        np.empty(dof_count, dtype=np.int64),
        np.empty(cable_count),
        np.empty(cable_count),
        np.empty(cable_count),
        np.empty((dof_count, dof_count)),
        np.empty(dof_count),
        np.empty((dof_count, dof_count)),
        np.empty(cable_count),
        np.empty(cable_count),
        np.empty(dof_count),
        np.empty(dof_count),
        np.empty(dof_count),
        np.empty(cable_count),
        np.empty(cable_count),
        np.empty(cable_count),
        np.empty((dof_count, dof_count)),
        np.zeros(3, dtype=np.int64),
    )


@compiled_inline
def _redundant_jacobian_condition(
    jacobian: np.ndarray, transposed_factors: np.ndarray, pivots: np.ndarray, gram: np.ndarray, scratch: np.ndarray
) -> float:
    """The monitor's condition number of S_j (m×n, m > n) at the last evaluated stage: √cond₁(S_jᵀS_j), which is
    the 2-norm condition σ_max/σ_min of S_j up to the 1-norm's factor of at most n; infinite when S_j loses rank.
    `transposed_factors` and `pivots` (which it overwrites with the LU of S_jᵀS_j), `gram` (n×n) and `scratch`
    (n,) are workspace.
    """
    cable_count, dof_count = jacobian.shape
    for i in range(dof_count):
        for j in range(dof_count):
            accumulated = 0.0
            for cable in range(cable_count):
                accumulated += jacobian[cable, i] * jacobian[cable, j]
            gram[i, j] = accumulated
            transposed_factors[i, j] = accumulated
    if not lu_factor_in_place(transposed_factors, pivots):
        return np.inf
    return np.sqrt(one_norm_condition(gram, transposed_factors, pivots, scratch))


@compiled
def _record_sample(trace_row: np.ndarray, state: np.ndarray, surface: np.ndarray, torque: np.ndarray,
                   tension: np.ndarray, speed: np.ndarray, lengths: np.ndarray, upper: np.ndarray, lower: np.ndarray,
                   condition: float) -> None:
    """Write one sample in the column order of TRACE_CHANNELS."""
    dof_count = surface.shape[0]
    cable_count = torque.shape[0]
    for i in range(dof_count):
        trace_row[i] = state[i]
        trace_row[dof_count + i] = state[dof_count + i]
        trace_row[2 * dof_count + i] = surface[i]
    column = 3 * dof_count
    for i in range(cable_count):
        trace_row[column + i] = torque[i]
        trace_row[column + cable_count + i] = tension[i]
        trace_row[column + 2 * cable_count + i] = speed[i]
        trace_row[column + 3 * cable_count + i] = lengths[i]
        trace_row[column + 4 * cable_count + i] = upper[i]
        trace_row[column + 5 * cable_count + i] = lower[i]
    trace_row[column + 6 * cable_count] = condition


@compiled_inline
def _all_finite(values: np.ndarray) -> bool:
    for value in values:
        if not np.isfinite(value):
            return False
    return True


@compiled_nogil
def _integrate_one(
    element: int,
    initial_state: np.ndarray,
    n_steps: int,
    robot: RobotArrays,
    controller: ControllerArrays,
    limits: LimitArrays,
    excitation: Excitation,
    plant_mass: float,
    plant_inertia: np.ndarray,
    model_mass: float,
    model_inertia: np.ndarray,
    record_every: int,
    out: BatchOutput,
    distribution: DistributionWorkspace | None,
    dof_count: int,
    cable_count: int,
) -> None:
    """Integrate one batch element from t = 0 to n_steps·dt, with the monitors of docs/model.md §6 at every step.

    The RK4 stages are evaluated here rather than in a function of their own: a call would take every array of
    the robot, controller, excitation and workspace tuples (about 70) through its entry at each step.
    """
    state_size = 2 * dof_count
    translational_count = robot.translational_count
    work = _new_workspace(dof_count, cable_count)
    distribution_work = distribution
    if distribution is not None:
        # This run's own buffers at the kernel's constant sizes (the argument only selects the compiled variant),
        # so that the distribution's loops unroll like the rest of the stage.
        distribution_work = new_distribution_workspace(dof_count)
    state = initial_state.copy()
    # The stage's X and Ẋ in arrays of their own: views of one state vector would cost a reference-count pair
    # each per stage (jit.py).
    pose = np.empty(dof_count)
    velocity = np.empty(dof_count)
    slopes = np.empty((4, state_size))  # k₁ … k₄ of RK4
    # Every array field used below, out of its tuple once: each read of an array field of a tuple and each array
    # that enters a compiled call costs an atomic reference-count pair (jit.py), and the loop runs 4·n_steps stages.
    coordinates = robot.coordinates
    base_points = robot.base_points
    platform_points = robot.platform_points
    drum_radius = robot.drum_radius
    rotor_inertia = robot.rotor_inertia
    viscous_friction = robot.viscous_friction
    stall_torque = robot.stall_torque
    no_load_speed = robot.no_load_speed
    sliding_slope = controller.sliding_slope
    switching_gain = controller.switching_gain
    stiffness = controller.stiffness
    damping = controller.damping
    tension_weights = controller.tension_weights
    dof_error_bound = limits.dof_error_bound
    reference_pose = excitation.reference_pose
    reference_velocity = excitation.reference_velocity
    reference_acceleration = excitation.reference_acceleration
    disturbance_torque = excitation.disturbance_torque
    disturbance_acceleration = excitation.disturbance_acceleration
    feedforward_torque = excitation.feedforward_torque
    open_loop = controller.law == LAW_OPEN_LOOP
    stage_torque = out.stage_torque[element]
    recording_stage_torque = stage_torque.shape[0] > 0
    rotation = work.rotation
    rate_matrix = work.rate_matrix
    rate_matrix_dot = work.rate_matrix_dot
    full_pose = work.full_pose
    full_velocity = work.full_velocity
    lengths = work.lengths
    jacobian = work.jacobian
    jacobian_rate_term = work.jacobian_rate_term
    cable_speed = work.cable_speed
    error = work.error
    error_rate = work.error_rate
    surface = work.surface
    command = work.command
    full_mass_matrix = work.full_mass_matrix
    full_bias = work.full_bias
    model_mass_matrix = work.model_mass_matrix
    model_bias = work.model_bias
    transposed_factors = work.transposed_factors
    pivots = work.pivots
    model_tension = work.model_tension
    torque = work.torque
    applied_torque = work.applied_torque
    plant_mass_matrix = work.plant_mass_matrix
    plant_bias = work.plant_bias
    coupled_mass_matrix = work.coupled_mass_matrix
    reflected_mass = work.reflected_mass
    drum_load = work.drum_load
    acceleration = work.acceleration
    scratch = work.scratch
    generalised_force = work.generalised_force
    commanded_cable_acceleration = work.commanded_cable_acceleration
    tension_lower = work.tension_lower
    tension_upper = work.tension_upper
    gram = work.gram
    distribution_outcome = work.distribution_outcome
    dt = excitation.time_step
    tension = np.empty(cable_count)
    speed = np.empty(cable_count)
    upper = np.empty(cable_count)
    lower = np.empty(cable_count)
    recording = out.trace.shape[1] > 0

    status = STATUS_COMPLETED
    stopped = False
    event_step = -1
    event_index = -1
    event_value = np.nan
    event_bound = 0
    # Running reductions live in this thread's own buffers: rows of `out` share cache lines between threads.
    max_ratio = np.empty(cable_count)
    max_ratio_step = np.empty(cable_count, dtype=np.int64)
    min_margin = np.empty(cable_count)
    min_tension = np.empty(cable_count)
    max_tension = np.empty(cable_count)
    max_dof_error = np.zeros(dof_count)
    for motor in range(cable_count):
        max_ratio[motor] = -np.inf
        max_ratio_step[motor] = -1
        min_margin[motor] = np.inf
        min_tension[motor] = np.inf
        max_tension[motor] = -np.inf
    max_position_error = 0.0
    max_position_error_step = -1
    max_orientation_error = 0.0
    sum_squared_error = 0.0
    first_slack_step = -1
    max_condition = 0.0
    position_error = 0.0
    n_recorded = 0
    step = 0

    known_payload = plant_mass == model_mass and plant_inertia[0] == model_inertia[0] \
        and plant_inertia[1] == model_inertia[1] and plant_inertia[2] == model_inertia[2]
    # RK4 stages: 0 is k₁ at the initial state; 1–3 are k₂, k₃, k₄ of step `step`; 4 advances `state` to step + 1
    # and evaluates its k₁. Each evaluation fills its row of `slopes` with [Ẋ, Ẍ] and the workspace, so that the
    # monitors below read k₁'s evaluation at the state they check.
    first_stage, last_stage = 0, 0
    while True:
        solved = True
        for stage in range(first_stage, last_stage + 1):
            if stage == 4:
                for i in range(state_size):
                    state[i] += dt / 6.0 * (slopes[0, i] + 2.0 * slopes[1, i] + 2.0 * slopes[2, i] + slopes[3, i])
                step += 1
            if stage == 0 or stage == 4:
                for i in range(dof_count):
                    pose[i] = state[i]
                    velocity[i] = state[dof_count + i]
                grid_index = 2 * step
                row = 0
            else:
                # Stages 1 and 2 at t_k + dt/2 (grid row 2k + 1), stage 3 at t_k + dt.
                fraction = 0.5 if stage < 3 else 1.0
                for i in range(dof_count):
                    pose[i] = state[i] + fraction * dt * slopes[stage - 1, i]
                    velocity[i] = state[dof_count + i] + fraction * dt * slopes[stage - 1, dof_count + i]
                grid_index = 2 * step + (1 if stage < 3 else 2)
                row = stage

            embed_coordinates_into(pose, coordinates, full_pose)
            embed_coordinates_into(velocity, coordinates, full_velocity)
            cable_kinematics_into(
                full_pose, full_velocity, base_points, platform_points, coordinates, rotation, rate_matrix,
                rate_matrix_dot, lengths, jacobian, jacobian_rate_term,
            )
            for cable in range(cable_count):
                rate = 0.0
                for j in range(dof_count):
                    rate += jacobian[cable, j] * velocity[j]
                cable_speed[cable] = rate
            for dof in range(dof_count):
                error[dof] = pose[dof] - reference_pose[grid_index, dof]
                error_rate[dof] = velocity[dof] - reference_velocity[grid_index, dof]
            commanded_acceleration_into(
                controller.law, controller.switching_mode, controller.boundary_layer, sliding_slope,
                switching_gain, stiffness, damping, error, error_rate,
                reference_acceleration[grid_index], surface, command,
            )
            # The rigid-body terms of the controller's model (body 0) and, when it does not know the payload, of the
            # plant (body 1), from one inlined copy of their code: a second copy made the stage's machine code
            # larger and the ICaSbot run 12% slower (jit.py).
            for body in range(1 if known_payload else 2):
                body_mass = model_mass if body == 0 else plant_mass
                body_inertia = model_inertia if body == 0 else plant_inertia
                body_mass_matrix = model_mass_matrix if body == 0 else plant_mass_matrix
                body_bias = model_bias if body == 0 else plant_bias
                rigid_body_terms_into(body_mass, body_inertia, robot.gravity, full_velocity, rate_matrix,
                                      rate_matrix_dot, full_mass_matrix, full_bias)
                restrict_to_class_into(full_mass_matrix, full_bias, coordinates, body_mass_matrix, body_bias)
            if distribution is None:  # as many cables as DOFs: numba compiles this branch alone
                solved = motor_torque_command_into(
                    model_mass_matrix, model_bias, command, jacobian, jacobian_rate_term, cable_speed, drum_radius,
                    rotor_inertia, viscous_friction, transposed_factors, pivots, model_tension, torque,
                )
                if not solved:
                    continue  # S_j is singular: the stage's row of `slopes` is left as it was
            else:
                feasible, binding_cable, binding_bound = redundant_torque_command_into(
                    model_mass_matrix, model_bias, command, jacobian, jacobian_rate_term, cable_speed, drum_radius,
                    rotor_inertia, viscous_friction, stall_torque, no_load_speed, robot.cap_at_stall,
                    limits.min_tension, controller.distribution_method, tension_weights, distribution_work,
                    generalised_force, commanded_cable_acceleration, tension_lower, tension_upper,
                    model_tension, torque,
                )
                distribution_outcome[0] = 1 if feasible else 0
                distribution_outcome[1] = binding_cable
                distribution_outcome[2] = binding_bound
            stage_slot = 4 * step + row
            if open_loop:
                # No feedback: the recorded torques of this stage replace the controller's (which still ran, for
                # the surfaces and the LU the condition monitor reads); there is no distribution to fail.
                for cable in range(cable_count):
                    torque[cable] = feedforward_torque[stage_slot, cable]
                distribution_outcome[0] = 1
            if recording_stage_torque:
                for cable in range(cable_count):
                    stage_torque[stage_slot, cable] = torque[cable]
            for cable in range(cable_count):
                applied_torque[cable] = torque[cable] + disturbance_torque[grid_index, cable]
            if known_payload:
                # A controller that knows the payload has the plant's own rigid-body terms.
                for i in range(dof_count):
                    plant_bias[i] = model_bias[i]
                    for j in range(dof_count):
                        plant_mass_matrix[i, j] = model_mass_matrix[i, j]
            solved = coupled_acceleration_into(
                plant_mass_matrix, plant_bias, jacobian, jacobian_rate_term, cable_speed, applied_torque,
                drum_radius, rotor_inertia, viscous_friction, disturbance_acceleration[grid_index],
                coupled_mass_matrix, reflected_mass, drum_load, acceleration,
            )
            for dof in range(dof_count):
                slopes[row, dof] = velocity[dof]
                slopes[row, dof_count + dof] = acceleration[dof]
        first_stage, last_stage = 1, 4

        condition = np.inf
        if solved:
            # The branch of this robot's size alone is compiled (the other one cost 1.3 s of the ICaSbot's first
            # compile). m = n: ‖S_jᵀ‖₁‖S_j⁻ᵀ‖₁ from the LU of S_jᵀ the controller already has.
            if distribution is None:
                condition = one_norm_condition(jacobian.T, transposed_factors, pivots, scratch)
            else:
                condition = _redundant_jacobian_condition(jacobian, transposed_factors, pivots, gram, scratch)
        for cable in range(cable_count):
            cable_acceleration = jacobian_rate_term[cable]
            for j in range(dof_count):
                cable_acceleration += jacobian[cable, j] * acceleration[j]
            tension[cable] = cable_tension(applied_torque[cable], cable_acceleration, cable_speed[cable],
                                           drum_radius[cable], rotor_inertia[cable],
                                           viscous_friction[cable])
            speed[cable] = winding_speed(cable_speed[cable], drum_radius[cable])
            lower[cable], upper[cable] = torque_envelope(speed[cable], stall_torque[cable],
                                                         no_load_speed[cable], robot.cap_at_stall)

        diverged = STATUS_COMPLETED
        divergence_index = -1
        divergence_value = np.nan
        if not (solved and _all_finite(state) and _all_finite(slopes[0]) and _all_finite(torque)):
            diverged = STATUS_NON_FINITE
        elif not (0.0 < state[robot.z_slot] < robot.frame_height):
            diverged, divergence_index, divergence_value = STATUS_LEFT_WORKSPACE, robot.z_slot, state[robot.z_slot]
        elif robot.pitch_slot >= 0 and abs(state[robot.pitch_slot]) >= limits.max_pitch:
            diverged, divergence_index, divergence_value = (
                STATUS_ORIENTATION_SINGULAR, robot.pitch_slot, abs(state[robot.pitch_slot])
            )
        elif condition > limits.max_condition:
            diverged, divergence_index, divergence_value = STATUS_ILL_CONDITIONED, -1, condition
        if diverged != STATUS_COMPLETED:
            status = diverged
            event_step = step
            event_index = divergence_index
            event_value = divergence_value
            stopped = step < n_steps
            if recording:
                _record_sample(out.trace[element, n_recorded], state, surface, torque, tension, speed, lengths,
                           upper, lower, condition)
                n_recorded += 1
            break

        # Monitors that only report.
        squared_position_error = 0.0
        for dof in range(translational_count):
            squared_position_error += error[dof] ** 2
        position_error = np.sqrt(squared_position_error)
        sum_squared_error += position_error**2
        for angle in range(translational_count, dof_count):
            max_orientation_error = max(max_orientation_error, abs(error[angle]))
        max_condition = max(max_condition, condition)
        worst_motor = -1
        worst_ratio = -np.inf
        for motor in range(cable_count):
            ratio = envelope_usage(torque[motor], lower[motor], upper[motor])
            if ratio > max_ratio[motor]:
                max_ratio[motor] = ratio
                max_ratio_step[motor] = step
            min_margin[motor] = min(min_margin[motor], upper[motor] - torque[motor], torque[motor] - lower[motor])
            if (torque[motor] > upper[motor] or torque[motor] < lower[motor]) and ratio > worst_ratio:
                worst_motor = motor
                worst_ratio = ratio
            min_tension[motor] = min(min_tension[motor], tension[motor])
            max_tension[motor] = max(max_tension[motor], tension[motor])
            if tension[motor] < 0.0 and first_slack_step < 0:
                first_slack_step = step

        # Constraints (docs/model.md §6, §10): the first violation is the run's event.
        violation = STATUS_COMPLETED
        violation_index = -1
        violation_value = np.nan
        violation_bound = 0
        if cable_count > dof_count and distribution_outcome[0] == 0:
            violation, violation_index = STATUS_TENSION_INFEASIBLE, distribution_outcome[1]
            violation_value = model_tension[violation_index]
            violation_bound = distribution_outcome[2]
        elif worst_motor >= 0:
            violation, violation_index, violation_value = STATUS_TORQUE_LIMIT, worst_motor, worst_ratio
        in_error_window = step == n_steps if limits.error_window_final else step >= limits.error_window_start_step
        if in_error_window:
            if position_error > max_position_error:
                max_position_error = position_error
                max_position_error_step = step
            for dof in range(dof_count):
                max_dof_error[dof] = max(max_dof_error[dof], abs(error[dof]))
            if violation == STATUS_COMPLETED:
                if position_error > limits.position_error_bound:
                    largest = 0
                    for dof in range(1, translational_count):
                        if abs(error[dof]) > abs(error[largest]):
                            largest = dof
                    violation, violation_index, violation_value = STATUS_ERROR_BOUND, largest, position_error
                else:
                    for dof in range(dof_count):
                        if abs(error[dof]) > dof_error_bound[dof]:
                            violation, violation_index, violation_value = STATUS_ERROR_BOUND, dof, abs(error[dof])
                            break
        if violation == STATUS_COMPLETED:
            for motor in range(cable_count):
                if tension[motor] < limits.min_tension:
                    violation, violation_index, violation_value = STATUS_MIN_TENSION, motor, tension[motor]
                    break
        if violation != STATUS_COMPLETED and status == STATUS_COMPLETED:
            status = violation
            event_step = step
            event_index = violation_index
            event_value = violation_value
            event_bound = violation_bound

        stop_now = violation != STATUS_COMPLETED and limits.stop_on_violation
        # The sample where the run ends is always kept, so a recording ends where the run did.
        if recording and (step % record_every == 0 or stop_now or step == n_steps):
            _record_sample(out.trace[element, n_recorded], state, surface, torque, tension, speed, lengths,
                           upper, lower, condition)
            n_recorded += 1
        if stop_now:
            stopped = step < n_steps
            break
        if step == n_steps:
            break
        if step % PROGRESS_STRIDE == 0:
            out.steps_done[element] = step


    # Element-wise copies: a slice assignment would compile a shape-mismatch error path (seconds of compile).
    for motor in range(cable_count):
        out.max_torque_ratio[element, motor] = max_ratio[motor]
        out.max_torque_ratio_step[element, motor] = max_ratio_step[motor]
        out.min_torque_margin[element, motor] = min_margin[motor]
        out.min_tension[element, motor] = min_tension[motor]
        out.max_tension[element, motor] = max_tension[motor]
    for dof in range(dof_count):
        out.max_dof_error[element, dof] = max_dof_error[dof]
    out.status[element] = status
    out.stopped[element] = stopped
    out.event_step[element] = event_step
    out.event_index[element] = event_index
    out.event_value[element] = event_value
    out.event_bound[element] = event_bound
    out.end_step[element] = step
    out.max_position_error[element] = max_position_error
    out.max_position_error_step[element] = max_position_error_step
    out.final_position_error[element] = position_error
    out.max_orientation_error[element] = max_orientation_error
    out.sum_squared_position_error[element] = sum_squared_error
    out.first_slack_step[element] = first_slack_step
    out.max_condition[element] = max_condition
    out.trace_length[element] = n_recorded
    out.steps_done[element] = n_steps  # a run that stopped early leaves nothing more to do


def integrate_batch(
    initial_state: np.ndarray,
    n_steps: int,
    robot: RobotArrays,
    controller: ControllerArrays,
    limits: LimitArrays,
    excitation: Excitation,
    plant_mass: np.ndarray,
    plant_inertia: np.ndarray,
    model_mass: np.ndarray,
    model_inertia: np.ndarray,
    record_every: int,
    out: BatchOutput,
    threads: int | None = None,
    on_progress: Callable[[int, int], None] | None = None,
) -> None:
    """Integrate B closed loops, filling `out` (allocate it with `allocate_output`), on `threads` threads
    (default: one per core), each running its share of the batch in compiled code without the GIL.

    Thread k takes elements k, k + threads, …: in a DLCC grid the light (feasible, full-length) and heavy
    (infeasible, stopped early) payloads sit at opposite ends of the batch, and interleaving balances them.
    `on_progress(steps_done, steps_in_all)` is called from the calling thread about every PROGRESS_INTERVAL_S
    while the batch runs, and once at its end.

    Parameters
    ----------
    initial_state : (B,2n) [X(0), Ẋ(0)].
    n_steps : number of RK4 steps; the excitation has 2·n_steps + 1 rows.
    plant_mass, model_mass : (B,) true and controller-model mass [kg].
    plant_inertia, model_inertia : (B,3) true and model principal inertia [kg·m²].
    record_every : keep every n-th step in `out.trace` (ignored when the trace has no rows).
    """
    batch_size = initial_state.shape[0]
    if batch_size == 0:
        return
    threads = min(batch_size, threads or available_cores())
    inputs = (robot, controller, limits, excitation)
    sizes = (robot.coordinates.shape[0], robot.base_points.shape[0])
    masses = (plant_mass, plant_inertia, model_mass, model_inertia)
    distribution = _distribution_workspace(robot)  # selects the kernel; each run allocates its own
    kernel = _specialised_kernel(
        (0, initial_state[0], n_steps, *inputs, *(values[0] for values in masses), record_every, out,
         distribution, *sizes)
    )

    def run_share(first: int) -> None:
        # One kernel call per element, from Python: the kernel is then the only compiled entry point (a compiled
        # loop over the share would be a second one, re-optimising and re-emitting all of the kernel's code at
        # its first compile), and a call costs microseconds beside a run's milliseconds. The threads share the
        # read-only inputs: private copies cost 3.5 ms a batch and gained nothing measurable (best of 15: batch
        # of 32, 326 ms copied and 323 ms shared; 8-cable batch of 8, 148 and 139 ms).
        for element in range(first, batch_size, threads):
            kernel(element, initial_state[element], n_steps, *inputs,
                   *(values[element] for values in masses), record_every, out, distribution, *sizes)
    if threads == 1 and on_progress is None:
        run_share(0)
        return
    with ThreadPoolExecutor(max_workers=threads) as pool:
        shares = [pool.submit(run_share, first) for first in range(threads)]
        steps_in_all = batch_size * n_steps
        while wait(shares, timeout=PROGRESS_INTERVAL_S).not_done:
            if on_progress is not None:
                on_progress(int(out.steps_done.sum()), steps_in_all)
        for finished in shares:
            finished.result()
    if on_progress is not None:
        on_progress(steps_in_all, steps_in_all)


def _specialised_kernel(arguments: tuple) -> Callable[..., None]:
    """`_integrate_one` compiled (or loaded from the cache) for these arguments' types, with the DOF and cable
    counts (its last two arguments) as compile-time constants (jit.py: sizes as constants).

    The signature is named rather than left to the dispatcher, which types plain ints as int64 and would compile
    a kernel with runtime sizes.
    """
    *leading, dof_count, cable_count = arguments
    signature = tuple(numba.typeof(value) for value in leading) + (types.literal(dof_count), types.literal(cable_count))
    specialisation = kernel_specialisation(dof_count, cable_count)
    announce_compile(specialisation)
    kernel = _integrate_one.compile(signature)
    mark_kernel_cached(specialisation)
    return kernel


def _distribution_workspace(robot: RobotArrays) -> DistributionWorkspace | None:
    """A tension-distribution workspace, or None when the robot has as many cables as DOFs: it only selects the
    kernel (each run allocates its own buffers at the kernel's constant sizes).

    None is a type of its own to numba: the kernel is then compiled without the distribution (whose fallbacks
    are most of its machine code) and with the condition monitor's m = n branch alone, so a 6 × 6 robot's first
    run compiles only what it runs.
    """
    dof_count, cable_count = robot.coordinates.shape[0], robot.base_points.shape[0]
    return None if cable_count == dof_count else new_distribution_workspace(dof_count)


def trace_width(dof_count: int, cable_count: int) -> int:
    """Columns of one recorded sample for n DOFs and m cables (see TRACE_CHANNELS)."""
    widths = {"dof": dof_count, "cable": cable_count, "scalar": 1}
    return sum(widths[size] for _, size in TRACE_CHANNELS)


def allocate_output(
    batch_size: int, n_steps: int, record_every: int | None, dof_count: int, cable_count: int,
    *, stage_torque: bool = False,
) -> BatchOutput:
    """Output buffers for `integrate_batch` for n DOFs and m cables; `record_every=None` keeps no trace (a DLCC
    trial); `stage_torque` keeps the commanded torque of every RK4 stage (what an open loop replays)."""
    n_trace = 0 if record_every is None else n_steps // record_every + 2
    return BatchOutput(
        status=np.zeros(batch_size, dtype=np.int64),
        stopped=np.zeros(batch_size, dtype=np.bool_),
        event_step=np.zeros(batch_size, dtype=np.int64),
        event_index=np.zeros(batch_size, dtype=np.int64),
        event_value=np.zeros(batch_size),
        event_bound=np.zeros(batch_size, dtype=np.int64),
        end_step=np.zeros(batch_size, dtype=np.int64),
        max_torque_ratio=np.zeros((batch_size, cable_count)),
        max_torque_ratio_step=np.zeros((batch_size, cable_count), dtype=np.int64),
        min_torque_margin=np.zeros((batch_size, cable_count)),
        max_position_error=np.zeros(batch_size),
        max_position_error_step=np.zeros(batch_size, dtype=np.int64),
        final_position_error=np.zeros(batch_size),
        max_orientation_error=np.zeros(batch_size),
        sum_squared_position_error=np.zeros(batch_size),
        max_dof_error=np.zeros((batch_size, dof_count)),
        min_tension=np.zeros((batch_size, cable_count)),
        max_tension=np.zeros((batch_size, cable_count)),
        first_slack_step=np.zeros(batch_size, dtype=np.int64),
        max_condition=np.zeros(batch_size),
        trace=np.zeros((batch_size, n_trace, trace_width(dof_count, cable_count))),
        trace_length=np.zeros(batch_size, dtype=np.int64),
        stage_torque=np.zeros((batch_size, 4 * n_steps + 1 if stage_torque else 0, cable_count)),
        steps_done=np.zeros(batch_size, dtype=np.int64),
    )


def trace_channel(trace: np.ndarray, channel: str, dof_count: int, cable_count: int) -> np.ndarray:
    """The (..., width) channel `channel` (a name of TRACE_CHANNELS) of a trace of n DOFs and m cables; the
    scalar channel comes back as (...,)."""
    widths = {"dof": dof_count, "cable": cable_count, "scalar": 1}
    column = 0
    for name, size in TRACE_CHANNELS:
        if name == channel:
            if size == "scalar":
                return trace[..., column]
            return trace[..., column : column + widths[size]]
        column += widths[size]
    raise KeyError(f"no trace channel {channel!r}")
