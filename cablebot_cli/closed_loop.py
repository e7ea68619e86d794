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

import itertools
import os
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor, wait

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
    announce_compile,
    available_cores,
    compiled_nogil,
    kernel_specialisation,
    mark_kernel_cached,
)
from cablebot_cli.kernel_arrays import (
    STATUS_COMPLETED,
    BatchOutput,
    ControllerArrays,
    Excitation,
    LimitArrays,
    RobotArrays,
)
from cablebot_cli.robot.distribution import (
    DistributionWorkspace,
    distribution_workspace,
    later_stages,
    new_distribution_workspace,
)
from cablebot_cli.robot.dynamics import (
    coupled_acceleration_into,
    restrict_to_class_into,
    rigid_body_terms_into,
    set_body_mass_into,
)
from cablebot_cli.robot.kinematics import cable_kinematics_into, embed_coordinates_into
from cablebot_cli.robot.linalg import one_norm_condition
from cablebot_cli.stage import copy_rigid_body_terms_into, stage_point_into, tracking_errors_into
from cablebot_cli.step_monitors import (
    all_finite,
    cable_quantities_into,
    divergence_event,
    first_violation,
    norm_of_leading,
    record_sample,
    redundant_jacobian_condition,
    reset_cable_extremes,
    store_extremes,
    track_cable_extremes,
)
from cablebot_cli.unowned import keep_alive, stack_empty, stack_zeros, unowned

PROGRESS_STRIDE = 1024
"""Steps between the kernel's updates of `BatchOutput.steps_done`, which a waiting thread reads for progress."""
PROGRESS_INTERVAL_S = 0.1
"""How often `integrate_batch` reports progress, s."""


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
    square: bool | None,
    dof_count: int,
    cable_count: int,
) -> None:
    """Integrate one batch element from t = 0 to n_steps·dt, with the monitors of docs/model.md §6 at every step.

    The RK4 stages are evaluated here rather than in a function of their own, for the first compile: numba
    inlines a function by deep-copying its IR with everything it has inlined itself, and a stage helper
    (inlined, taking the kernel's tuples and a tuple of its buffers) cost 10.5 s of the ICaSbot's first compile
    (11.5 -> 22.8 s), also because it inlined both torque commands, m = n and the distribution, before numba
    pruned the one this robot's size does not run.

    Which branches a robot size compiles: numba prunes a branch on `argument is None` before it inlines the
    branch's calls, but only where the argument's type is None (of any other type it cannot tell the value). So
    the m > n code tests `distribution` (None for m = n) and the m = n code tests `square` (True for m = n, None
    for m > n): each size's kernel inlines its own torque command and condition monitor alone (an m > n kernel
    inlined, typed and lowered the m = n ones as well, for LLVM to drop).

    The arrays the stage uses are on the kernel's stack or unowned views of heap arrays (unowned.py), whose
    reference counts the optimiser removes: the ICaSbot kernel's optimised code keeps one call that counts up and
    three that count down, for its heap buffers.
    """
    robot, controller, limits, excitation, out = (
        unowned(robot), unowned(controller), unowned(limits), unowned(excitation), unowned(out)
    )
    plant_inertia, model_inertia = unowned(plant_inertia), unowned(model_inertia)
    state_size = 2 * dof_count
    translational_count = robot.translational_count
    dt = excitation.time_step
    coordinates, base_points, platform_points = robot.coordinates, robot.base_points, robot.platform_points
    drum_radius, rotor_inertia, viscous_friction = robot.drum_radius, robot.rotor_inertia, robot.viscous_friction
    stall_torque, no_load_speed = robot.stall_torque, robot.no_load_speed
    sliding_slope, switching_gain = controller.sliding_slope, controller.switching_gain
    stiffness, damping, tension_weights = controller.stiffness, controller.damping, controller.tension_weights
    reference_pose, reference_velocity = excitation.reference_pose, excitation.reference_velocity
    reference_acceleration = excitation.reference_acceleration
    disturbance_torque, disturbance_acceleration = excitation.disturbance_torque, excitation.disturbance_acceleration
    feedforward_torque = excitation.feedforward_torque
    dof_error_bound = limits.dof_error_bound
    open_loop = controller.law == LAW_OPEN_LOOP
    stage_torque = out.stage_torque[element]
    recording_stage_torque = stage_torque.shape[0] > 0
    recording = out.trace.shape[1] > 0
    # A plant with the model's inertia differs from the controller's model at most in its mass (a payload at the
    # CoM without inertia scaling): its rigid-body terms are the model's with the mass entries set.
    same_inertia = plant_inertia[0] == model_inertia[0] and plant_inertia[1] == model_inertia[1] \
        and plant_inertia[2] == model_inertia[2]

    # The stage's buffers, at the kernel's constant sizes so that their loops unroll, on the kernel's stack
    # (unowned.py): no allocation, no reference count, and the optimiser keeps what it can in registers. The
    # stage's X and Ẋ have arrays of their own rather than being views of the state vector.
    float64, int64 = np.float64, np.int64
    pose, velocity = stack_empty(dof_count, float64), stack_empty(dof_count, float64)
    # X, Ẋ with the coordinates the class lacks at zero
    full_pose, full_velocity = stack_zeros(6, float64), stack_zeros(6, float64)
    rotation, rate_matrix = stack_empty((3, 3), float64), stack_empty((3, 3), float64)
    rate_matrix_dot = stack_empty((3, 3), float64)
    lengths, jacobian = stack_empty(cable_count, float64), stack_empty((cable_count, dof_count), float64)  # q, S_j
    # Ṡ_jẊ and q̇ = S_jẊ (m,)
    jacobian_rate_term, cable_speed = stack_empty(cable_count, float64), stack_empty(cable_count, float64)
    error, error_rate = stack_empty(dof_count, float64), stack_empty(dof_count, float64)  # e = X − X_d, ė
    surface, command = stack_empty(dof_count, float64), stack_empty(dof_count, float64)  # s, the commanded Ẍ
    full_mass_matrix, full_bias = stack_empty((6, 6), float64), stack_empty(6, float64)  # D, the 6-DOF body's bias
    # The controller's model's and the plant's mass matrices and biases
    model_mass_matrix, model_bias = stack_empty((dof_count, dof_count), float64), stack_empty(dof_count, float64)
    plant_mass_matrix, plant_bias = stack_empty((dof_count, dof_count), float64), stack_empty(dof_count, float64)
    # LU of S_jᵀ (m = n) or of S_jᵀS_j (m > n, for the condition number), and S_jᵀS_j.
    transposed_factors, pivots = stack_empty((dof_count, dof_count), float64), stack_empty(dof_count, int64)
    gram, scratch = stack_empty((dof_count, dof_count), float64), stack_empty(dof_count, float64)
    model_tension, torque = stack_empty(cable_count, float64), stack_empty(cable_count, float64)
    applied_torque = stack_empty(cable_count, float64)
    coupled_mass_matrix, acceleration = stack_empty((dof_count, dof_count), float64), stack_empty(dof_count, float64)
    reflected_mass, drum_load = stack_empty(cable_count, float64), stack_empty(cable_count, float64)
    generalised_force = stack_empty(dof_count, float64)
    commanded_cable_acceleration = stack_empty(cable_count, float64)
    tension_lower, tension_upper = stack_empty(cable_count, float64), stack_empty(cable_count, float64)
    distribution_outcome = stack_zeros(3, int64)  # feasible (1/0), binding cable, smc.BOUND_FROM_*
    tension, speed = stack_empty(cable_count, float64), stack_empty(cable_count, float64)
    lower, upper = stack_empty(cable_count, float64), stack_empty(cable_count, float64)
    # Sized at run time (2n is not a literal to the compiler) or by a helper, these stay on the heap, owned by
    # `heap_buffers` until the run ends (keep_alive below); the stage uses their unowned views.
    state = initial_state.copy()
    slopes = np.empty((4, state_size))  # k₁ … k₄ of RK4, rows [Ẋ, Ẍ]
    distribution_work = distribution
    if distribution is not None:
        # This run's own buffers at the kernel's constant sizes (the argument selects the compiled variant and
        # says where the later stages are).
        distribution_work = new_distribution_workspace(dof_count, distribution.later_stages)
    heap_buffers = (state, slopes, distribution_work)
    state, slopes, distribution_work = unowned(heap_buffers)

    # Running reductions, in this thread's own buffers: rows of `out` share cache lines between threads.
    max_ratio, max_ratio_step = stack_empty(cable_count, float64), stack_empty(cable_count, int64)
    min_margin, min_tension = stack_empty(cable_count, float64), stack_empty(cable_count, float64)
    max_tension, max_dof_error = stack_empty(cable_count, float64), stack_zeros(dof_count, float64)
    reset_cable_extremes(max_ratio, max_ratio_step, min_margin, min_tension, max_tension)
    max_position_error, max_position_error_step = 0.0, -1
    max_orientation_error = sum_squared_error = max_condition = position_error = 0.0
    first_slack_step = -1
    # The run's event: the first constraint violation, or a divergence, which ends the run and supersedes it.
    status, event_step, event_index, event_value, event_bound = STATUS_COMPLETED, -1, -1, np.nan, 0
    n_recorded = 0
    step = 0

    # RK4 stages: 0 is k₁ at the initial state; 1–3 are k₂, k₃, k₄ of step `step`; 4 advances `state` to step + 1
    # and evaluates its k₁. Each evaluation fills its row of `slopes` and the buffers, so that the monitors below
    # read k₁'s evaluation at the state they check.
    first_stage, last_stage = 0, 0
    while True:
        solved = True
        for stage in range(first_stage, last_stage + 1):
            if stage == 4:
                for i in range(state_size):
                    state[i] += dt / 6.0 * (slopes[0, i] + 2.0 * slopes[1, i] + 2.0 * slopes[2, i] + slopes[3, i])
                step += 1
            grid_index, row = stage_point_into(stage, step, dt, state, slopes, pose, velocity)
            # The kinematics and the applied torques stay written out here: through an inlined helper, each array
            # passed on to the compiled kinematics call cost a reference-count pair per stage (ICaSbot run +40 %),
            # and the torque block cost 8 % (measured with benchmarks/kernel.py, before the unowned views).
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
            tracking_errors_into(pose, velocity, reference_pose, reference_velocity, grid_index, error, error_rate)
            commanded_acceleration_into(
                controller.law, controller.switching_mode, controller.boundary_layer, sliding_slope,
                switching_gain, stiffness, damping, error, error_rate,
                reference_acceleration[grid_index], surface, command,
            )
            # The rigid-body terms of the controller's model (body 0) and, when the plant's inertia differs, of the
            # plant (body 1), from one inlined copy of their code: a second copy made the stage's machine code
            # larger and the ICaSbot run 12% slower (jit.py).
            for body in range(1 if same_inertia else 2):
                body_mass = model_mass if body == 0 else plant_mass
                body_inertia = model_inertia if body == 0 else plant_inertia
                body_mass_matrix = model_mass_matrix if body == 0 else plant_mass_matrix
                body_bias = model_bias if body == 0 else plant_bias
                rigid_body_terms_into(body_mass, body_inertia, robot.gravity, full_velocity, rate_matrix,
                                      rate_matrix_dot, full_mass_matrix, full_bias)
                restrict_to_class_into(full_mass_matrix, full_bias, coordinates, body_mass_matrix, body_bias)
            if square is not None:  # as many cables as DOFs: numba compiles this branch alone (docstring)
                solved = motor_torque_command_into(
                    model_mass_matrix, model_bias, command, jacobian, jacobian_rate_term, cable_speed, drum_radius,
                    rotor_inertia, viscous_friction, transposed_factors, pivots, model_tension, torque,
                )
                if not solved:
                    continue  # S_j is singular: the stage's row of `slopes` is left as it was
            if distribution is not None:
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
            # An open loop replays recorded torques instead (the controller still ran, for the surfaces and the LU
            # the condition monitor reads): there is no distribution to fail.
            stage_slot = 4 * step + row
            if open_loop:
                for cable in range(cable_count):
                    torque[cable] = feedforward_torque[stage_slot, cable]
                distribution_outcome[0] = 1
            if recording_stage_torque:
                for cable in range(cable_count):
                    stage_torque[stage_slot, cable] = torque[cable]
            for cable in range(cable_count):
                applied_torque[cable] = torque[cable] + disturbance_torque[grid_index, cable]
            if same_inertia:
                copy_rigid_body_terms_into(model_mass_matrix, model_bias, plant_mass_matrix, plant_bias)
                set_body_mass_into(plant_mass, robot.gravity, coordinates, plant_mass_matrix, plant_bias)
            solved = coupled_acceleration_into(
                plant_mass_matrix, plant_bias, jacobian, jacobian_rate_term, cable_speed, applied_torque,
                drum_radius, rotor_inertia, viscous_friction, disturbance_acceleration[grid_index],
                coupled_mass_matrix, reflected_mass, drum_load, acceleration,
            )
            for dof in range(dof_count):
                slopes[row, dof] = velocity[dof]
                slopes[row, dof_count + dof] = acceleration[dof]
        first_stage, last_stage = 1, 4

        # The step's monitors, at `state` (step·dt) from k₁'s evaluation.
        condition = np.inf
        if solved:
            # The branch of this robot's size alone is compiled (the other one cost 1.3 s of the ICaSbot's first
            # compile). m = n: ‖S_jᵀ‖₁‖S_j⁻ᵀ‖₁ from the LU of S_jᵀ the controller already has.
            if square is not None:
                condition = one_norm_condition(jacobian.T, transposed_factors, pivots, scratch)
            if distribution is not None:
                condition = redundant_jacobian_condition(jacobian, transposed_factors, pivots, gram, scratch)
        cable_quantities_into(
            jacobian, jacobian_rate_term, acceleration, applied_torque, cable_speed, drum_radius, rotor_inertia,
            viscous_friction, stall_torque, no_load_speed, robot.cap_at_stall, tension, speed, lower, upper,
        )
        finite = solved and all_finite(state) and all_finite(slopes[0]) and all_finite(torque)
        diverged, divergence_index, divergence_value = divergence_event(
            finite, robot.z_slot, state[robot.z_slot], robot.frame_height, robot.pitch_slot,
            state[robot.pitch_slot], limits.max_pitch, condition, limits.max_condition,
        )
        if diverged != STATUS_COMPLETED:
            status, event_step, event_index, event_value, event_bound = (
                diverged, step, divergence_index, divergence_value, 0
            )
            if recording:
                record_sample(out.trace[element, n_recorded], state, surface, error, torque, applied_torque, tension,
                              speed, lengths, upper, lower, condition)
                n_recorded += 1
            break

        position_error = norm_of_leading(error, translational_count)
        sum_squared_error += position_error**2
        for angle in range(translational_count, dof_count):
            max_orientation_error = max(max_orientation_error, abs(error[angle]))
        max_condition = max(max_condition, condition)
        worst_motor, worst_ratio, slack = track_cable_extremes(
            step, torque, lower, upper, tension, max_ratio, max_ratio_step, min_margin, min_tension, max_tension
        )
        if slack and first_slack_step < 0:
            first_slack_step = step
        in_error_window = step == n_steps if limits.error_window_final else step >= limits.error_window_start_step
        if in_error_window:
            if position_error > max_position_error:
                max_position_error, max_position_error_step = position_error, step
            for dof in range(dof_count):
                max_dof_error[dof] = max(max_dof_error[dof], abs(error[dof]))

        violation, violation_index, violation_value, violation_bound = first_violation(
            cable_count > dof_count and distribution_outcome[0] == 0, distribution_outcome[1],
            distribution_outcome[2], model_tension, worst_motor, worst_ratio, in_error_window, error,
            translational_count, position_error, limits.position_error_bound, dof_error_bound, tension,
            limits.min_tension,
        )
        if violation != STATUS_COMPLETED and status == STATUS_COMPLETED:
            status, event_step, event_index, event_value, event_bound = (
                violation, step, violation_index, violation_value, violation_bound
            )
        stop_now = violation != STATUS_COMPLETED and limits.stop_on_violation
        # The sample where the run ends is always kept, so a recording ends where the run did.
        if recording and (step % record_every == 0 or stop_now or step == n_steps):
            record_sample(out.trace[element, n_recorded], state, surface, error, torque, applied_torque, tension,
                          speed, lengths, upper, lower, condition)
            n_recorded += 1
        if stop_now or step == n_steps:
            break
        if step % PROGRESS_STRIDE == 0:
            out.steps_done[element] = step

    store_extremes(out, element, max_ratio, max_ratio_step, min_margin, min_tension, max_tension, max_dof_error)
    keep_alive(heap_buffers)
    out.status[element] = status
    out.event_step[element] = event_step
    out.event_index[element] = event_index
    out.event_value[element] = event_value
    out.event_bound[element] = event_bound
    out.stopped[element] = step < n_steps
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
    compile_only: bool = False,
) -> None:
    """Integrate B closed loops, filling `out` (allocate it with `allocate_output`), on `threads` threads
    (default: one per core), each running its share of the batch in compiled code without the GIL. With
    `compile_only`, compile (or load from the cache) the kernel these arguments need and return: a process that
    only compiles it then never compiles the distribution's later stages (`later_stages`), which only a run calls.

    Each thread claims the next element not yet claimed, in batch order, until none is left: runs that stop
    early (a DLCC grid's heavy, infeasible payloads, at the end of the batch) leave a thread free for the next
    run rather than idle behind a fixed share.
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
    distribution = _distribution_workspace(robot, compile_only)  # selects the kernel; each run allocates its own
    square = True if distribution is None else None  # which branches the kernel compiles (_integrate_one)
    kernel = _specialised_kernel(
        (0, initial_state[0], n_steps, *inputs, *(values[0] for values in masses), record_every, out,
         distribution, square, *sizes)
    )
    if compile_only:
        return

    claims = itertools.count()  # next() on it is one C call, atomic under the GIL: no element is run twice

    def run_share() -> None:
        # One kernel call per element, from Python: the kernel is then the only compiled entry point (a compiled
        # loop over the share would be a second one, re-optimising and re-emitting all of the kernel's code at
        # its first compile), and a call costs microseconds beside a run's milliseconds. The threads share the
        # read-only inputs: private copies cost 3.5 ms a batch and gained nothing measurable (best of 15: batch
        # of 32, 326 ms copied and 323 ms shared; 8-cable batch of 8, 148 and 139 ms).
        while (element := next(claims)) < batch_size:
            kernel(element, initial_state[element], n_steps, *inputs,
                   *(values[element] for values in masses), record_every, out, distribution, square, *sizes)
    if threads == 1 and on_progress is None:
        run_share()
        return
    shares = [_kernel_threads(threads).submit(run_share) for _ in range(threads)]
    steps_in_all = batch_size * n_steps
    while wait(shares, timeout=PROGRESS_INTERVAL_S).not_done:
        if on_progress is not None:
            on_progress(int(out.steps_done.sum()), steps_in_all)
    for finished in shares:
        finished.result()
    if on_progress is not None:
        on_progress(steps_in_all, steps_in_all)


_kernel_pools: dict[int, ThreadPoolExecutor] = {}
"""The kernel's threads, by count: started once per process (a pool started per batch costs 0.4 ms a call)."""
os.register_at_fork(after_in_child=_kernel_pools.clear)  # a forked child has none of the parent's threads


def _kernel_threads(count: int) -> ThreadPoolExecutor:
    pool = _kernel_pools.get(count)
    if pool is None:
        pool = _kernel_pools.setdefault(count, ThreadPoolExecutor(max_workers=count, thread_name_prefix="kernel"))
    return pool


_kernels: dict[tuple, Callable[..., None]] = {}
"""The compiled kernel by `_type_key` of its arguments: typing ~50 arrays for numba costs 0.3 ms a batch."""


def _specialised_kernel(arguments: tuple) -> Callable[..., None]:
    """`_integrate_one` compiled (or loaded from the cache) for these arguments' types, with the DOF and cable
    counts (its last two arguments) as compile-time constants (jit.py: sizes as constants).

    The signature is named rather than left to the dispatcher, which types plain ints as int64 and would compile
    a kernel with runtime sizes.
    """
    key = (_type_key(arguments[:-2]), *arguments[-2:])
    kernel = _kernels.get(key)
    if kernel is None:
        kernel = _kernels.setdefault(key, _compile_kernel(arguments))
    return kernel


def _type_key(value: object) -> object:
    """What numba's type of `value` depends on: an array's dtype, dimensions, layout and flags, a tuple's class
    and items, another value's class. Equal keys give equal types, so the key can stand for the signature."""
    if isinstance(value, np.ndarray):
        flags = value.flags
        return value.dtype, value.ndim, flags.c_contiguous, flags.f_contiguous, flags.writeable, flags.aligned
    if isinstance(value, tuple):
        return type(value), *map(_type_key, value)
    return type(value)


def _compile_kernel(arguments: tuple) -> Callable[..., None]:
    *leading, dof_count, cable_count = arguments
    signature = tuple(numba.typeof(value) for value in leading) + (types.literal(dof_count), types.literal(cable_count))
    specialisation = kernel_specialisation(dof_count, cable_count)
    announce_compile(specialisation)
    kernel = _integrate_one.compile(signature)
    mark_kernel_cached(specialisation)
    return kernel


def _distribution_workspace(robot: RobotArrays, compile_only: bool) -> DistributionWorkspace | None:
    """A tension-distribution workspace, or None when the robot has as many cables as DOFs: it selects the kernel
    and gives the address of the later stages (each run allocates its own buffers at the kernel's constant sizes).
    To compile only, the address is 0: the type is the same, and nothing calls it.

    None is a type of its own to numba: the kernel is then compiled without the distribution (whose fallbacks
    are most of its machine code) and with the condition monitor's m = n branch alone, so a 6 × 6 robot's first
    run compiles only what it runs.
    """
    dof_count, cable_count = robot.coordinates.shape[0], robot.base_points.shape[0]
    if cable_count == dof_count:
        return None
    return distribution_workspace(dof_count, 0 if compile_only else later_stages.address())


