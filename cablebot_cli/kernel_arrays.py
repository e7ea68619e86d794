"""The compiled closed loop's inputs and outputs: the robot, controller, limits and excitation as arrays in SI
units, the per-run monitor reductions and recorded trace it fills, and its status codes.

Shapes: n DOFs (the robot class's coordinates of X, docs/model.md §9), m ≥ n cables, B batch elements (payloads).
These tuples are what crosses from Python into compiled code; their field order and types are part of the
compiled kernel's signature (jit.py fingerprints this file with the compiled modules).
"""

from typing import NamedTuple

import numpy as np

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
    ("error", "dof"),
    ("torque", "cable"),
    ("applied_torque", "cable"),
    ("tension", "cable"),
    ("speed", "cable"),
    ("length", "cable"),
    ("upper", "cable"),
    ("lower", "cable"),
    ("condition", "scalar"),
)
"""The channels of one recorded sample (the trace's last axis), in column order, each n (per DOF), m (per
cable) or 1 wide; `step_monitors.record_sample` writes them in this order and `trace_channel` reads them back."""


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
