"""Closed-loop simulation of a scenario: from the validated `Scenario` to `Run` results.

`prepare` turns a scenario into the compiled kernel's inputs once (robot arrays, gains, limits, and the
reference and disturbance sampled on the half-step grid); `run_payloads` integrates any batch of payloads with
it in one kernel call. `simulate` is the one-payload convenience used by `cablebot simulate`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np

from cablebot_cli.closed_loop import integrate_batch
from cablebot_cli.kernel_arrays import (
    BatchOutput,
    ControllerArrays,
    Excitation,
    LimitArrays,
    RobotArrays,
    allocate_output,
    trace_channel,
)
from cablebot_cli.controllers.design import design_gains
from cablebot_cli.controllers.lqr import GainSet
from cablebot_cli.controllers.smc import CONTROL_LAWS, SWITCHING_MODES
from cablebot_cli.errors import InputError
from cablebot_cli.outcome import BOUND_NAMES, DIVERGENCE_STATUSES, STATUS_CODES, Monitors, Recording, Run
from cablebot_cli.robot.classes import RobotClass
from cablebot_cli.robot.distribution import DISTRIBUTION_METHODS
from cablebot_cli.robot.kinematics import cable_kinematics, jacobian_condition
from cablebot_cli.scenario import NoDisturbance, Payload, Scenario, broadcast
from cablebot_cli.trajectories import (
    POSE_SIZE,
    ReferenceSamples,
    circle_reference,
    set_point_reference,
    waypoint_reference,
)


@dataclass(frozen=True)
class PreparedSimulation:
    """Everything the kernel needs for one scenario, built once and reused for every payload batch."""

    scenario: Scenario
    gains: GainSet
    robot: RobotArrays
    controller: ControllerArrays
    limits: LimitArrays
    excitation: Excitation
    n_steps: int
    initial_state: np.ndarray  # (2n,) [X(0), Ẋ(0)]
    platform_mass: float  # kg
    platform_inertia: np.ndarray  # (3,) kg·m²; zeros for a point mass (its rotations are not modelled)
    kernel_threads: int | None = None  # default threads of its kernel calls (None: one per core)

    @property
    def time_step(self) -> float:
        return self.excitation.time_step

    @property
    def robot_class(self) -> RobotClass:
        return self.scenario.robot_class

    @property
    def dof_count(self) -> int:
        """n, the robot class's DOFs."""
        return self.robot_class.dof_count

    @property
    def cable_count(self) -> int:
        """m, the robot's cables."""
        return self.scenario.robot.cable_count


def prepare(scenario: Scenario, *, check_start: bool = True) -> PreparedSimulation:
    """Build the kernel inputs of `scenario`. Raises InputError when the scenario cannot run (see `_check_start`).

    `check_start=False` skips the start-pose check, for a caller that makes it elsewhere: the background compile
    of the first run (compile_ahead.py), which would otherwise compile the kinematics for it before the kernel,
    while the command's own check compiles them at the same time.
    """
    time_step = scenario.simulation.time_step
    n_steps = _step_count(scenario.duration, time_step)
    grid_times = np.arange(2 * n_steps + 1) * (0.5 * time_step)
    reference = reference_samples(scenario, grid_times)
    disturbance_torque, disturbance_acceleration = disturbance_samples(scenario, grid_times)
    robot = robot_arrays(scenario)
    initial_pose = start_pose(scenario, reference)
    initial_velocity = scenario.simulation.initial_velocity
    initial_state = np.concatenate(
        [initial_pose, np.zeros(initial_pose.size) if initial_velocity is None else np.array(initial_velocity, float)]
    )
    if check_start:
        _check_start(scenario, robot, initial_pose)
    gains = design_gains(scenario.controller, scenario.robot_class)
    inertia = scenario.robot.platform.inertia
    return PreparedSimulation(
        scenario=scenario,
        gains=gains,
        robot=robot,
        controller=_controller_arrays(scenario, gains),
        limits=_limit_arrays(scenario, time_step),
        excitation=Excitation(
            time_step,
            np.ascontiguousarray(reference.pose),
            np.ascontiguousarray(reference.velocity),
            np.ascontiguousarray(reference.acceleration),
            disturbance_torque,
            disturbance_acceleration,
            _open_loop_feedforward(scenario) if scenario.controller.law == "open_loop"
            else np.zeros((0, scenario.robot.cable_count)),
        ),
        n_steps=n_steps,
        initial_state=initial_state,
        platform_mass=scenario.robot.platform.mass,
        platform_inertia=np.zeros(3) if inertia is None else np.array(inertia, dtype=float),
    )


def nominal_scenario(scenario: Scenario) -> Scenario:
    """The closed loop whose torques an open loop replays (docs/model.md §11): the `open_loop_law` on the nominal
    plant — the controller's model (the platform without payload) and no disturbance — from the same start."""
    controller = scenario.controller.model_copy(update={"law": scenario.controller.open_loop_law})
    return scenario.model_copy(
        update={"controller": controller, "payload": Payload(), "disturbance": NoDisturbance()}
    )


def _open_loop_feedforward(scenario: Scenario) -> np.ndarray:
    """The torque τ_c [N·m] of every RK4 stage of the nominal closed loop, (4·n_steps + 1, m): what the open loop
    of `scenario` replays, stage by stage, so that on the nominal plant it retraces the closed-loop path."""
    nominal = prepare(nominal_scenario(scenario))
    output = allocate_output(1, nominal.n_steps, None, nominal.dof_count, nominal.cable_count, stage_torque=True)
    integrate_batch(
        nominal.initial_state[None, :], nominal.n_steps, nominal.robot, nominal.controller, nominal.limits,
        nominal.excitation, np.array([nominal.platform_mass]), nominal.platform_inertia[None, :],
        np.array([nominal.platform_mass]), nominal.platform_inertia[None, :], 1, output, threads=1,
    )
    if STATUS_CODES[int(output.status[0])] in DIVERGENCE_STATUSES:
        raise InputError(
            f"controller.law: the nominal closed loop that the open loop replays diverges "
            f"({STATUS_CODES[int(output.status[0])]} at t = {output.event_step[0] * nominal.time_step:g} s), so there "
            "is no torque history to replay"
        )
    return output.stage_torque[0]


def simulate(scenario: Scenario, *, record: bool = True) -> Run:
    """One closed-loop run of `scenario` with its own payload (`payload.mass`)."""
    return run_payloads(prepare(scenario), [scenario.payload.mass], record=record)[0]


def run_payloads(
    prepared: PreparedSimulation,
    payload_masses: Sequence[float],
    *,
    record: bool,
    stop_on_violation: bool = False,
    threads: int | None = None,
    on_progress: Callable[[int, int], None] | None = None,
    compile_only: bool = False,
) -> list[Run]:
    """Integrate one closed loop per payload mass [kg] in a single batched kernel call, on `threads` kernel threads
    (default: the prepared simulation's `kernel_threads`, else one per core; a sweep task asks for 1, its
    parallelism being the Dask workers').

    `stop_on_violation` ends each run at its first constraint violation, as a DLCC trial does (divergence
    always ends a run); otherwise violations are reported and the run goes on. `on_progress(steps_done,
    steps_in_all)` is called about every 0.1 s while the batch integrates (`closed_loop.integrate_batch`).
    With `compile_only`, only the kernel is compiled (or loaded), and no run is returned.

    The plant carries platform + payload (a point mass at the CoM, or with the inertia scaled by (m+m_p)/m when
    `payload.inertia_scaling`); the controller's model carries the platform alone (`model_mass: nominal`) or
    the same as the plant (`known_payload`).
    """
    payloads = np.asarray(payload_masses, dtype=float)
    batch_size = payloads.size
    plant_mass = prepared.platform_mass + payloads
    inertia_factor = plant_mass / prepared.platform_mass if prepared.scenario.payload.inertia_scaling else np.ones(batch_size)
    plant_inertia = prepared.platform_inertia[None, :] * inertia_factor[:, None]
    if prepared.scenario.controller.model_mass == "known_payload":
        model_mass, model_inertia = plant_mass.copy(), plant_inertia.copy()
    else:
        model_mass = np.full(batch_size, prepared.platform_mass)
        model_inertia = np.tile(prepared.platform_inertia, (batch_size, 1))
    record_every = prepared.scenario.simulation.record_every
    output = allocate_output(
        batch_size, prepared.n_steps, record_every if record else None, prepared.dof_count, prepared.cable_count
    )
    integrate_batch(
        np.tile(prepared.initial_state, (batch_size, 1)),
        prepared.n_steps,
        prepared.robot,
        prepared.controller,
        prepared.limits._replace(stop_on_violation=stop_on_violation),
        prepared.excitation,
        plant_mass,
        plant_inertia,
        model_mass,
        model_inertia,
        record_every,
        output,
        threads=threads if threads is not None else prepared.kernel_threads,
        on_progress=on_progress,
        compile_only=compile_only,
    )
    if compile_only:
        return []
    return [
        Run(
            payload_mass=float(payloads[element]),
            monitors=_monitors(output, element, prepared.time_step, prepared.robot_class.dof_names),
            recording=_recording(output, element, prepared, record_every) if record else None,
        )
        for element in range(batch_size)
    ]


def reference_samples(scenario: Scenario, times: np.ndarray) -> ReferenceSamples:
    """X_d, Ẋ_d, Ẍ_d of the scenario's trajectory at `times` (k,), each (k, n) for the robot class's n DOFs,
    frame F (docs/model.md §5). The trajectories are defined on the full X; a class keeps its coordinates' columns."""
    trajectory = scenario.trajectory
    coordinates = list(scenario.robot_class.coordinates)
    if trajectory.kind == "circle":
        full = circle_reference(
            times, trajectory.center, trajectory.radius, trajectory.duration, trajectory.plane, trajectory.sense
        )
    elif trajectory.kind == "set_point":
        full = set_point_reference(times, _full_pose(trajectory.target, coordinates))
    else:
        waypoint_times = [waypoint.time for waypoint in trajectory.waypoints]
        waypoint_poses = [_full_pose(waypoint.pose, coordinates) for waypoint in trajectory.waypoints]
        full = waypoint_reference(times, waypoint_times, waypoint_poses)
    if coordinates == list(range(POSE_SIZE)):  # a spatial robot keeps all six: no copies (1 ms a run)
        return ReferenceSamples(*(np.ascontiguousarray(samples) for samples in full))
    return ReferenceSamples(*(np.ascontiguousarray(samples[..., coordinates]) for samples in full))


def _full_pose(pose: Sequence[float], coordinates: Sequence[int]) -> np.ndarray:
    """The full X (6,) of a class's pose (n,), the coordinates it lacks at zero."""
    full = np.zeros(POSE_SIZE)
    full[list(coordinates)] = pose
    return full


def start_pose(scenario: Scenario, reference: ReferenceSamples) -> np.ndarray:
    """X(0) (n,): `simulation.initial_pose`, else a set point's `start`, else the reference at t = 0."""
    if scenario.simulation.initial_pose is not None:
        return np.array(scenario.simulation.initial_pose, dtype=float)
    if scenario.trajectory.kind == "set_point":
        return np.array(scenario.trajectory.start, dtype=float)
    return np.array(reference.pose[0], dtype=float)


def disturbance_samples(scenario: Scenario, times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Motor-torque [N·m] (k, m) and acceleration [m/s², rad/s²] (k, n) disturbances at `times` (k,) (Eq. 23)."""
    dof_count, cable_count = scenario.robot_class.dof_count, scenario.robot.cable_count
    torque = np.zeros((times.size, cable_count))
    acceleration = np.zeros((times.size, dof_count))
    disturbance = scenario.disturbance
    if disturbance.kind == "none":
        return torque, acceleration
    count = cable_count if disturbance.kind == "motor_torque" else dof_count
    sinusoid = np.array(broadcast(disturbance.amplitude, count)) * np.sin(
        np.outer(times, broadcast(disturbance.frequency, count)) + np.array(broadcast(disturbance.phase, count))
    )
    if disturbance.kind == "motor_torque":
        return sinusoid, acceleration
    return torque, sinusoid


def robot_arrays(scenario: Scenario) -> RobotArrays:
    """The scenario's robot as kernel arrays (SI, frame F)."""
    robot = scenario.robot
    robot_class = robot.robot_class
    motors = robot.motor_list

    def per_motor(field: str) -> np.ndarray:
        return np.array([getattr(motor, field) for motor in motors], dtype=float)

    cap_flags = {motor.cap_at_stall for motor in motors}
    if len(cap_flags) > 1:
        raise InputError("robot.motors: cap_at_stall must be the same for every motor.")
    return RobotArrays(
        coordinates=np.array(robot_class.coordinates, dtype=np.int64),
        translational_count=robot_class.translational_count,
        z_slot=robot_class.z_slot,
        pitch_slot=robot_class.pitch_slot,
        base_points=np.array([cable.base_point for cable in robot.cables], dtype=float),
        platform_points=np.array([cable.platform_point for cable in robot.cables], dtype=float),
        gravity=float(robot.gravity),
        frame_height=float(robot.frame_height),
        drum_radius=per_motor("drum_radius"),
        rotor_inertia=per_motor("rotor_inertia"),
        viscous_friction=per_motor("viscous_friction"),
        stall_torque=per_motor("stall_torque"),
        no_load_speed=per_motor("no_load_speed"),
        cap_at_stall=cap_flags.pop(),
    )


def _controller_arrays(scenario: Scenario, gains: GainSet) -> ControllerArrays:
    controller = scenario.controller
    return ControllerArrays(
        law=CONTROL_LAWS[controller.law],
        switching_mode=SWITCHING_MODES[controller.switching],
        boundary_layer=float(controller.boundary_layer),
        sliding_slope=np.ascontiguousarray(gains.sliding_slope, dtype=float),
        switching_gain=np.ascontiguousarray(gains.switching_gain, dtype=float),
        stiffness=np.ascontiguousarray(gains.stiffness, dtype=float),
        damping=np.ascontiguousarray(gains.damping, dtype=float),
        distribution_method=DISTRIBUTION_METHODS[controller.distribution],
        tension_weights=np.array(broadcast(controller.tension_weights, scenario.robot.cable_count)),
    )


def _limit_arrays(scenario: Scenario, time_step: float) -> LimitArrays:
    limits = scenario.limits
    dof_count = scenario.robot_class.dof_count
    return LimitArrays(
        position_error_bound=math.inf if limits.position_error is None else float(limits.position_error),
        dof_error_bound=np.full(dof_count, math.inf)
        if limits.dof_error is None
        else np.array(broadcast(limits.dof_error, dof_count)),
        error_window_final=limits.error_window == "final",
        error_window_start_step=int(math.ceil(limits.error_window_start / time_step - 1e-9)),
        min_tension=-math.inf if limits.min_tension is None else float(limits.min_tension),
        max_condition=float(limits.max_condition),
        max_pitch=float(limits.max_pitch),
        stop_on_violation=False,
    )


def _step_count(duration: float, time_step: float) -> int:
    steps = duration / time_step
    n_steps = int(round(steps))
    if n_steps < 1 or abs(steps - n_steps) > 1e-6 * max(1.0, steps):
        raise InputError(
            f"simulation.time_step: the duration {duration:g} s must be a whole number of time steps "
            f"(time_step = {time_step:g} s gives {steps:.6g})."
        )
    return n_steps


def _check_start(scenario: Scenario, robot: RobotArrays, initial_pose: np.ndarray) -> None:
    """Refuse a start the model cannot integrate: a rank-deficient or ill-conditioned Jacobian at X(0)."""
    check_controllable_pose(scenario, robot, initial_pose, field="robot.cables", pose_name="the start pose")


def check_controllable_pose(
    scenario: Scenario, robot: RobotArrays, pose: np.ndarray, *, field: str, pose_name: str
) -> None:
    """Refuse (InputError naming `field`) a pose (n,) where the cable Jacobian S_j is rank-deficient or
    ill-conditioned, cond(S_j) above `limits.max_condition`: the cables cannot control every DOF there, and the
    model's solve of the tensions means nothing. `pose_name` says which pose it is ("the start pose")."""
    kinematics = cable_kinematics(pose, np.zeros(pose.size), robot.base_points, robot.platform_points, robot.coordinates)
    condition = jacobian_condition(kinematics.jacobian)
    if not np.isfinite(condition) or condition > scenario.limits.max_condition:
        raise InputError(
            f"{field}: the cable Jacobian S_j is rank-deficient or ill-conditioned at {pose_name} "
            f"{np.array2string(pose, precision=4)} (cond = {condition:.3g} > limits.max_condition = "
            f"{scenario.limits.max_condition:.3g}); the cables cannot control every DOF of the "
            f"{scenario.robot.kind} robot there: the geometry is degenerate or {pose_name} is outside the "
            "workspace the cables can control."
        )


def _event_time(step: int, time_step: float) -> float:
    return float("nan") if step < 0 else step * time_step


def _monitors(output: BatchOutput, element: int, time_step: float, dof_names: tuple[str, ...]) -> Monitors:
    end_step = int(output.end_step[element])
    return Monitors(
        status=STATUS_CODES[int(output.status[element])],
        stopped=bool(output.stopped[element]),
        event_time=_event_time(int(output.event_step[element]), time_step),
        event_index=int(output.event_index[element]),
        event_value=float(output.event_value[element]),
        event_bound=BOUND_NAMES[int(output.event_bound[element])],
        end_time=end_step * time_step,
        max_torque_ratio=output.max_torque_ratio[element].copy(),
        max_torque_ratio_time=output.max_torque_ratio_step[element] * time_step,
        min_torque_margin=output.min_torque_margin[element].copy(),
        max_position_error=float(output.max_position_error[element]),
        max_position_error_time=_event_time(int(output.max_position_error_step[element]), time_step),
        final_position_error=float(output.final_position_error[element]),
        max_orientation_error=float(output.max_orientation_error[element]),
        rms_position_error=float(np.sqrt(output.sum_squared_position_error[element] / (end_step + 1))),
        max_dof_error=output.max_dof_error[element].copy(),
        min_tension=output.min_tension[element].copy(),
        max_tension=output.max_tension[element].copy(),
        slack=bool(output.first_slack_step[element] >= 0),
        first_slack_time=_event_time(int(output.first_slack_step[element]), time_step),
        max_condition=float(output.max_condition[element]),
        dof_names=dof_names,
    )


def _recorded_steps(end_step: int, record_every: int, n_samples: int) -> np.ndarray:
    """Step index of each recorded sample: every `record_every`-th step, then the step where the run ended."""
    steps = np.arange(n_samples) * record_every
    steps[-1] = end_step
    return steps


def _recording(output: BatchOutput, element: int, prepared: PreparedSimulation, record_every: int) -> Recording:
    """The element's time series: views into the kernel's trace (the error and the applied torque among its
    channels, written by the kernel from the values its stage used) and into the sampled reference; only the
    times are computed here."""
    n_samples = int(output.trace_length[element])
    trace = output.trace[element, :n_samples]
    end_step = int(output.end_step[element])
    steps = _recorded_steps(end_step, record_every, n_samples)
    # Rows of the half-step grid at the recorded steps. Evenly spaced (the run ended on a recorded step), they are
    # a slice, and the reference columns are views instead of copies (0.8 ms a recorded run of 8000 steps).
    evenly_spaced = end_step == (n_samples - 1) * record_every
    grid_rows = slice(0, 2 * end_step + 1, 2 * record_every) if evenly_spaced else 2 * steps
    excitation = prepared.excitation

    def channel(name: str) -> np.ndarray:
        return trace_channel(trace, name, prepared.dof_count, prepared.cable_count)

    return Recording(
        time=steps * prepared.time_step,
        pose=channel("pose"),
        velocity=channel("velocity"),
        reference_pose=excitation.reference_pose[grid_rows],
        reference_velocity=excitation.reference_velocity[grid_rows],
        reference_acceleration=excitation.reference_acceleration[grid_rows],
        error=channel("error"),
        sliding_surface=channel("surface"),
        motor_torque=channel("torque"),
        motor_torque_applied=channel("applied_torque"),
        motor_speed=channel("speed"),
        torque_upper=channel("upper"),
        torque_lower=channel("lower"),
        cable_tension=channel("tension"),
        cable_length=channel("length"),
        jacobian_condition=channel("condition"),
    )
