"""The closed loop's per-step monitors (docs/model.md §6, §10): what the kernel computes and checks at each step's
state once its RK4 stages are done — the cable tensions, winding speeds and torque envelopes, the divergence
checks, the running extremes, the first constraint violation — and the recorded sample.

Inlined into the kernel (`compiled_inline`), except where a function takes no arrays (a plain call costs nothing
then) or writes a recorded sample (one call per kept sample). Shapes: n DOFs, m cables.
"""

import numpy as np

from cablebot_cli.jit import compiled, compiled_inline
from cablebot_cli.kernel_arrays import (
    STATUS_COMPLETED,
    STATUS_ERROR_BOUND,
    STATUS_ILL_CONDITIONED,
    STATUS_LEFT_WORKSPACE,
    STATUS_MIN_TENSION,
    STATUS_NON_FINITE,
    STATUS_ORIENTATION_SINGULAR,
    STATUS_TENSION_INFEASIBLE,
    STATUS_TORQUE_LIMIT,
    BatchOutput,
)
from cablebot_cli.robot.linalg import lu_factor_in_place, one_norm_condition
from cablebot_cli.robot.motors import cable_tension, envelope_usage, torque_envelope, winding_speed

BOUND_ROUND_OFF = 1e-9
"""How far a torque or tension may pass its bound, relative to the step's scale (the envelope's larger side
[N·m], the largest tension or the bound's size [N]), and still count as on it. The tension distribution holds
a cable at its bound (a torque on the envelope, a tension at min_tension), and the plant's T = (τ + …)/r of
that τ comes back from the bound by round-off (1.9999999999999998 N for a bound of 2 N, −4e-18 N for 0):
without this margin such a cable read as a violation, and a DLCC trial as infeasible. It is the distribution's
own FEASIBILITY_TOLERANCE, far below any physical excess: 1e-7 N on a 100 N cable."""


@compiled_inline
def redundant_jacobian_condition(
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
def record_sample(trace_row: np.ndarray, state: np.ndarray, surface: np.ndarray, error: np.ndarray,
                  torque: np.ndarray, applied_torque: np.ndarray, tension: np.ndarray, speed: np.ndarray,
                  lengths: np.ndarray, upper: np.ndarray, lower: np.ndarray, condition: float) -> None:
    """Write one sample in the column order of TRACE_CHANNELS."""
    dof_count = surface.shape[0]
    cable_count = torque.shape[0]
    for i in range(dof_count):
        trace_row[i] = state[i]
        trace_row[dof_count + i] = state[dof_count + i]
        trace_row[2 * dof_count + i] = surface[i]
        trace_row[3 * dof_count + i] = error[i]
    column = 4 * dof_count
    for i in range(cable_count):
        trace_row[column + i] = torque[i]
        trace_row[column + cable_count + i] = applied_torque[i]
        trace_row[column + 2 * cable_count + i] = tension[i]
        trace_row[column + 3 * cable_count + i] = speed[i]
        trace_row[column + 4 * cable_count + i] = lengths[i]
        trace_row[column + 5 * cable_count + i] = upper[i]
        trace_row[column + 6 * cable_count + i] = lower[i]
    trace_row[column + 7 * cable_count] = condition


@compiled_inline
def all_finite(values: np.ndarray) -> bool:
    for value in values:
        if not np.isfinite(value):
            return False
    return True


@compiled_inline
def cable_quantities_into(
    jacobian: np.ndarray, jacobian_rate_term: np.ndarray, acceleration: np.ndarray, applied_torque: np.ndarray,
    cable_speed: np.ndarray, drum_radius: np.ndarray, rotor_inertia: np.ndarray, viscous_friction: np.ndarray,
    stall_torque: np.ndarray, no_load_speed: np.ndarray, cap_at_stall: bool,
    tension: np.ndarray, speed: np.ndarray, lower: np.ndarray, upper: np.ndarray,
) -> None:
    """Per cable (m,), at the state of k₁'s evaluation: the tension T [N] the applied torque and the drum's motion
    leave in it (Eq. 2), the shaft speed β̇ [rad/s] and the torque–speed envelope [τ_l, τ_u] at it [N·m] (Eq. 21–22).
    q̈ = S_jẌ + Ṡ_jẊ comes from the plant's acceleration Ẍ (n,) and the kinematics' Ṡ_jẊ."""
    cable_count, dof_count = jacobian.shape
    for cable in range(cable_count):
        cable_acceleration = jacobian_rate_term[cable]
        for j in range(dof_count):
            cable_acceleration += jacobian[cable, j] * acceleration[j]
        tension[cable] = cable_tension(applied_torque[cable], cable_acceleration, cable_speed[cable],
                                       drum_radius[cable], rotor_inertia[cable], viscous_friction[cable])
        speed[cable] = winding_speed(cable_speed[cable], drum_radius[cable])
        lower[cable], upper[cable] = torque_envelope(speed[cable], stall_torque[cable], no_load_speed[cable],
                                                     cap_at_stall)


@compiled
def divergence_event(
    finite: bool, z_slot: int, height: float, frame_height: float, pitch_slot: int, pitch: float,
    max_pitch: float, condition: float, max_condition: float,
) -> tuple:
    """Whether the run has diverged at this step (docs/model.md §6), as (status, DOF index, value), in this order:
    a non-finite state or a failed solve (`finite` False; index −1); the height z [m] outside (0, H) (z_slot, z);
    the pitch at the singular |θ| (pitch_slot, |θ| [rad]; only when the class has a pitch, pitch_slot ≥ 0);
    cond(S_j) above its bound (−1, the condition number). STATUS_COMPLETED when none.

    A plain function of scalars, which the compiler inlines for free: inlined at the IR level with the state, slope
    and torque arrays (the finiteness check, now the caller's) it made the ICaSbot run 30 % slower."""
    if not finite:
        return STATUS_NON_FINITE, -1, np.nan
    if not 0.0 < height < frame_height:
        return STATUS_LEFT_WORKSPACE, z_slot, height
    if pitch_slot >= 0 and abs(pitch) >= max_pitch:
        return STATUS_ORIENTATION_SINGULAR, pitch_slot, abs(pitch)
    if condition > max_condition:
        return STATUS_ILL_CONDITIONED, -1, condition
    return STATUS_COMPLETED, -1, np.nan


@compiled_inline
def reset_cable_extremes(max_ratio: np.ndarray, max_ratio_step: np.ndarray, min_margin: np.ndarray,
                         min_tension: np.ndarray, max_tension: np.ndarray) -> None:
    """Start the running per-cable extremes of `track_cable_extremes` (m,): before any step, every comparison
    replaces them (loops, not np.full: its arrays made the planar bar's run 6 % slower)."""
    for motor in range(max_ratio.shape[0]):
        max_ratio[motor] = -np.inf
        max_ratio_step[motor] = -1
        min_margin[motor] = np.inf
        min_tension[motor] = np.inf
        max_tension[motor] = -np.inf


@compiled_inline
def track_cable_extremes(
    step: int, torque: np.ndarray, lower: np.ndarray, upper: np.ndarray, tension: np.ndarray,
    max_ratio: np.ndarray, max_ratio_step: np.ndarray, min_margin: np.ndarray, min_tension: np.ndarray,
    max_tension: np.ndarray,
) -> tuple:
    """Fold this step's torques, envelopes and tensions (m,) into the running per-cable extremes (envelope usage
    and its step, the smallest torque margin [N·m], the extreme tensions [N]). Returns (the motor whose torque is
    furthest outside its envelope, −1 when all are inside; its envelope usage; whether a cable is slack, T < 0),
    each beyond BOUND_ROUND_OFF."""
    worst_motor = -1
    worst_ratio = -np.inf
    slack = False
    slack_below = -BOUND_ROUND_OFF * largest_magnitude(tension)
    for motor in range(torque.shape[0]):
        ratio = envelope_usage(torque[motor], lower[motor], upper[motor])
        if ratio > max_ratio[motor]:
            max_ratio[motor] = ratio
            max_ratio_step[motor] = step
        min_margin[motor] = min(min_margin[motor], upper[motor] - torque[motor], torque[motor] - lower[motor])
        round_off = BOUND_ROUND_OFF * max(abs(upper[motor]), abs(lower[motor]))
        outside = torque[motor] > upper[motor] + round_off or torque[motor] < lower[motor] - round_off
        if outside and ratio > worst_ratio:
            worst_motor = motor
            worst_ratio = ratio
        min_tension[motor] = min(min_tension[motor], tension[motor])
        max_tension[motor] = max(max_tension[motor], tension[motor])
        slack = slack or tension[motor] < slack_below
    return worst_motor, worst_ratio, slack


@compiled_inline
def largest_magnitude(values: np.ndarray) -> float:
    """max |values| (0 for none): the scale of BOUND_ROUND_OFF for this step's tensions [N]."""
    largest = 0.0
    for value in values:
        largest = max(largest, abs(value))
    return largest


@compiled_inline
def first_violation(
    distribution_failed: bool, binding_cable: int, binding_bound: int, model_tension: np.ndarray,
    worst_motor: int, worst_ratio: float, in_error_window: bool, error: np.ndarray, translational_count: int,
    position_error: float, position_error_bound: float, dof_error_bound: np.ndarray, tension: np.ndarray,
    min_tension: float,
) -> tuple:
    """The constraint this step violates (docs/model.md §6, §10), as (status, index, value, bound), in order of
    precedence: no tension in the bounds realises the controller's force (the binding cable, its model tension
    [N], its smc.BOUND_FROM_*); a torque outside its envelope (the worst motor, its envelope usage); in the error
    window, ‖e_xyz‖ above E (the largest translational error's DOF, ‖e_xyz‖ [m]) or a DOF's |e_j| above its own
    bound; a tension below min_tension by more than BOUND_ROUND_OFF (the cable, T [N]). STATUS_COMPLETED when
    none."""
    if distribution_failed:
        return STATUS_TENSION_INFEASIBLE, binding_cable, model_tension[binding_cable], binding_bound
    if worst_motor >= 0:
        return STATUS_TORQUE_LIMIT, worst_motor, worst_ratio, 0
    if in_error_window:
        if position_error > position_error_bound:
            largest = 0
            for dof in range(1, translational_count):
                if abs(error[dof]) > abs(error[largest]):
                    largest = dof
            return STATUS_ERROR_BOUND, largest, position_error, 0
        for dof in range(error.shape[0]):
            if abs(error[dof]) > dof_error_bound[dof]:
                return STATUS_ERROR_BOUND, dof, abs(error[dof]), 0
    below = min_tension - BOUND_ROUND_OFF * max(largest_magnitude(tension), abs(min_tension))
    for motor in range(tension.shape[0]):
        if tension[motor] < below:
            return STATUS_MIN_TENSION, motor, tension[motor], 0
    return STATUS_COMPLETED, -1, np.nan, 0


@compiled_inline
def norm_of_leading(values: np.ndarray, count: int) -> float:
    """‖values[:count]‖₂: the position error ‖e_xyz‖ [m] from the translational DOFs of e."""
    squared = 0.0
    for i in range(count):
        squared += values[i] ** 2
    return np.sqrt(squared)


@compiled_inline
def store_extremes(out: BatchOutput, element: int, max_ratio: np.ndarray, max_ratio_step: np.ndarray,
                   min_margin: np.ndarray, min_tension: np.ndarray, max_tension: np.ndarray,
                   max_dof_error: np.ndarray) -> None:
    """Copy a run's per-cable (m,) and per-DOF (n,) extremes into its rows of `out`, element by element: a slice
    assignment would compile a shape-mismatch error path (seconds of compile)."""
    for motor in range(max_ratio.shape[0]):
        out.max_torque_ratio[element, motor] = max_ratio[motor]
        out.max_torque_ratio_step[element, motor] = max_ratio_step[motor]
        out.min_torque_margin[element, motor] = min_margin[motor]
        out.min_tension[element, motor] = min_tension[motor]
        out.max_tension[element, motor] = max_tension[motor]
    for dof in range(max_dof_error.shape[0]):
        out.max_dof_error[element, dof] = max_dof_error[dof]
