"""The robot at rest at one pose: the tensions that hold it, the motor torques, and whether the motors can.

At rest (Ẋ = 0, a = 0) the controller's law reduces to statics: the generalised force it must balance is the
weight, F = g = (0, 0, −(m + m_p) g₀, 0, 0, 0) restricted to the class's DOFs, and the tensions satisfy
S_jᵀT = −F (docs/model.md §1.2, §9–10). This module evaluates exactly the kernel's torque command at that state — the
direct solve when m = n, the tension distribution with its bounds when m > n — so `cablebot statics` and the
closed loop can never disagree about a pose. At rest the envelope is ±stall torque and τ = r T.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numba
import numpy as np

from cablebot_cli.kernel_arrays import RobotArrays
from cablebot_cli.controllers.smc import motor_torque_command_into, redundant_torque_command_into
from cablebot_cli.errors import InputError
from cablebot_cli.jit import mark_compiled_code_cached
from cablebot_cli.outcome import BOUND_NAMES
from cablebot_cli.robot.distribution import (
    DISTRIBUTION_CLOSED_FORM,
    DISTRIBUTION_METHODS,
    distribution_workspace,
    later_stages,
)
from cablebot_cli.robot.dynamics import restrict_to_class_into, rigid_body_terms_into
from cablebot_cli.robot.kinematics import cable_kinematics, jacobian_condition
from cablebot_cli.robot.motors import envelope_usage
from cablebot_cli.scenario import Scenario, broadcast, workspace_problem
from cablebot_cli.simulator import check_controllable_pose, reference_samples, robot_arrays, start_pose


@dataclass(frozen=True)
class EquilibriumOptions:
    """The controller settings that shape the tensions at rest: the scenario's `limits.min_tension` [N] (−inf for
    none), its tension distribution (distribution.DISTRIBUTION_*) and the weights (m,)."""

    min_tension: float
    distribution_method: int
    tension_weights: np.ndarray

    @classmethod
    def of(cls, scenario: Scenario) -> EquilibriumOptions:
        controller, limits = scenario.controller, scenario.limits
        return cls(
            min_tension=-np.inf if limits.min_tension is None else float(limits.min_tension),
            distribution_method=DISTRIBUTION_METHODS[controller.distribution],
            tension_weights=np.array(broadcast(controller.tension_weights, scenario.robot.cable_count), dtype=float),
        )


@dataclass(frozen=True)
class StaticEquilibrium:
    """The tensions, torques and verdict at one pose at rest (m cables, n DOFs; frame F, SI units)."""

    pose: np.ndarray  # (n,) X [m, rad]
    total_mass: float  # platform + payload [kg]
    tension: np.ndarray  # (m,) T [N]
    torque: np.ndarray  # (m,) τ = r T [N·m]
    torque_ratio: np.ndarray  # (m,) envelope usage of τ against ±stall torque (> 1 = outside)
    tension_lower: np.ndarray  # (m,) the lowest tension allowed [N]: max(T_min, −stall/r)
    tension_upper: np.ndarray  # (m,) the highest [N]: stall/r
    distributed: bool  # more cables than DOFs: T came from the tension distribution
    # Some tension within the bounds holds the weight (always True when m = n and S_j is regular); for the
    # closed-form distribution, which may leave the bounds where tensions within them exist: its T is within them.
    realisable: bool
    closed_form: bool  # T came from the closed-form distribution
    binding_cable: int  # 0-based cable whose bound the distribution could not meet, −1 when none
    binding_bound: str  # "min_tension", "motor_lower" or "motor_upper" for that cable, "" when none
    condition: float  # condition number of S_j (the monitors' definition)

    @property
    def feasible(self) -> bool:
        """Every tension realisable within [T_lower, T_upper]: the motors can hold this pose at rest."""
        tolerance = 1e-9 * max(1.0, float(np.max(np.abs(self.tension_upper))))
        within = np.all(self.tension >= self.tension_lower - tolerance) and np.all(
            self.tension <= self.tension_upper + tolerance
        )
        return bool(self.realisable and within)

    @property
    def limiting_cable(self) -> int:
        """0-based cable that makes the pose infeasible, −1 when it is feasible: the cable whose bound the
        distribution could not meet, else the cable furthest outside its bounds."""
        if self.feasible:
            return -1
        if self.binding_cable >= 0:
            return self.binding_cable
        return int(np.argmax(np.maximum(self.tension_lower - self.tension, self.tension - self.tension_upper)))


def static_equilibrium(
    robot: RobotArrays,
    pose: np.ndarray,
    total_mass: float,
    *,
    min_tension: float,
    distribution_method: int,
    tension_weights: np.ndarray,
) -> StaticEquilibrium:
    """Tensions and torques that hold the robot at rest at `pose` (n,) carrying `total_mass` [kg].

    `min_tension` [N] (−inf for none), the distribution method (distribution.DISTRIBUTION_*) and the weights (m,)
    are the controller's. With m = n the tensions are −S_j⁻ᵀF whatever their sign; a tension below
    `min_tension` or a torque beyond stall makes the pose infeasible (`feasible`).
    """
    pose = np.ascontiguousarray(pose, dtype=float)
    dof_count, cable_count = pose.size, robot.base_points.shape[0]
    at_rest = np.zeros(dof_count)
    kinematics = cable_kinematics(pose, at_rest, robot.base_points, robot.platform_points, robot.coordinates)
    full_mass_matrix, full_bias = np.empty((6, 6)), np.empty(6)
    rigid_body_terms_into(
        float(total_mass), np.ones(3), robot.gravity, np.zeros(6), kinematics.rate_matrix,
        kinematics.rate_matrix_dot, full_mass_matrix, full_bias,
    )
    mass_matrix, bias = np.empty((dof_count, dof_count)), np.empty(dof_count)
    restrict_to_class_into(full_mass_matrix, full_bias, robot.coordinates, mass_matrix, bias)
    zero_cable = np.zeros(cable_count)
    tension, torque = np.empty(cable_count), np.empty(cable_count)
    lower = np.maximum(min_tension, -robot.stall_torque / robot.drum_radius)
    upper = robot.stall_torque / robot.drum_radius
    realisable, binding_cable, binding_bound = True, -1, 0
    if cable_count == dof_count:
        realisable = motor_torque_command_into(
            mass_matrix, bias, at_rest, kinematics.jacobian, zero_cable, zero_cable, robot.drum_radius,
            robot.rotor_inertia, robot.viscous_friction, np.empty((dof_count, dof_count)),
            np.empty(dof_count, dtype=np.int64), tension, torque,
        )
    else:
        realisable, binding_cable, binding_bound = redundant_torque_command_into(
            mass_matrix, bias, at_rest, kinematics.jacobian, zero_cable, zero_cable, robot.drum_radius,
            robot.rotor_inertia, robot.viscous_friction, robot.stall_torque, robot.no_load_speed,
            robot.cap_at_stall, float(min_tension), int(distribution_method),
            np.ascontiguousarray(tension_weights, dtype=float),
            distribution_workspace(dof_count, later_stages.address()), np.empty(dof_count), np.empty(cable_count),
            np.empty(cable_count), np.empty(cable_count), tension, torque,
        )
    ratio = np.array([envelope_usage(t, -k1, k1) for t, k1 in zip(torque, robot.stall_torque)])
    mark_compiled_code_cached(compiled_statics_name(distributed=cable_count > dof_count))
    return StaticEquilibrium(
        pose=pose,
        total_mass=float(total_mass),
        tension=tension,
        torque=torque,
        torque_ratio=ratio,
        tension_lower=lower,
        tension_upper=upper,
        distributed=cable_count > dof_count,
        realisable=bool(realisable),
        closed_form=cable_count > dof_count and int(distribution_method) == DISTRIBUTION_CLOSED_FORM,
        binding_cable=int(binding_cable),
        binding_bound=BOUND_NAMES[int(binding_bound)],
        condition=jacobian_condition(kinematics.jacobian),
    )


def compiled_statics_name(distributed: bool) -> str:
    """The name the compiled statics of a kind of robot are recorded under once cached (`jit.compiled_code_is_cached`;
    `static_equilibrium` records them, whichever command ran it): "statics" for as many cables as DOFs,
    "statics-distributed" for more, with the tension distribution's code."""
    return "statics-distributed" if distributed else "statics"


def compile_the_distributed_rest_command() -> None:
    """Compile (or load) the torque command that `static_equilibrium` calls for a robot with more cables than
    DOFs, for the argument types it gives it (C-contiguous float64 arrays, whose sizes are not compile-time
    constants here, the controller's scalars and a distribution workspace): one signature for every robot size.
    A process compiling the kernel in the background does this first (compile_ahead.py), so that the command's
    statics, which come after the distribution's later stages, find it in the cache, and the kernel, which calls
    it with the same argument types, links it rather than compiling it again."""
    vector, matrix = np.empty(1), np.empty((1, 1))
    workspace = distribution_workspace(1, 0)
    arguments = (matrix, vector, vector, matrix, vector, vector, vector, vector, vector, vector, vector, True, 0.0, 0,
                 vector, workspace, vector, vector, vector, vector, vector, vector)
    redundant_torque_command_into.compile(tuple(numba.typeof(value) for value in arguments))


def statics_of(
    scenario: Scenario, pose: Sequence[float] | None = None, payload: float | None = None
) -> StaticEquilibrium:
    """`cablebot statics`: the tensions, torques and verdict at rest at `pose` (the class's n DOFs; default the
    scenario's start pose) carrying `payload` kg (default `payload.mass`), with the scenario's distribution; both
    checked by `checked_statics_inputs`."""
    return statics_at(scenario, *checked_statics_inputs(scenario, pose, payload))


def statics_at(scenario: Scenario, pose: np.ndarray, payload_kg: float) -> StaticEquilibrium:
    """`statics_of` for a pose (n,) and a payload [kg] that `checked_statics_inputs` gave."""
    options = EquilibriumOptions.of(scenario)
    return static_equilibrium(
        robot_arrays(scenario),
        pose,
        scenario.robot.platform.mass + payload_kg,
        min_tension=options.min_tension,
        distribution_method=options.distribution_method,
        tension_weights=options.tension_weights,
    )


def checked_statics_inputs(
    scenario: Scenario, pose: Sequence[float] | None, payload: float | None
) -> tuple[np.ndarray, float]:
    """The pose (n,) and the payload [kg] `statics_of` computes with: `pose` checked by `checked_pose` (None: the
    start pose), `payload` a finite mass of at least 0 kg (None: `payload.mass`). InputError naming `--pose` or
    `--payload`; `cablebot statics` calls it (then `statics_at`) before it announces a compile, so that a refusal is
    all it prints."""
    carried = scenario.payload.mass if payload is None else payload
    if not (np.isfinite(carried) and carried >= 0.0):
        raise InputError(f"--payload: expected a finite mass of at least 0 kg, found {carried}")
    if pose is None:
        return start_pose(scenario, reference_samples(scenario, np.zeros(1))), carried
    return checked_pose(scenario, pose), carried


def checked_pose(scenario: Scenario, pose: Sequence[float]) -> np.ndarray:
    """A pose given on the command line (`statics --pose`, `plot MAP --pose`) as an (n,) array, checked
    as the scenario's start pose is: one finite value per DOF of the robot class, inside the workspace (z within
    the frame, |pitch| below limits.max_pitch) and where the cables control every DOF (cond(S_j) within
    limits.max_condition). InputError naming `--pose` otherwise."""
    robot_class = scenario.robot_class
    if len(pose) != robot_class.dof_count:
        raise InputError(
            f"--pose: expected {robot_class.dof_count} values ({', '.join(robot_class.dof_names)}) for a "
            f"{scenario.robot.kind} robot, got {len(pose)}"
        )
    values = np.array(pose, dtype=float)
    for name, value in zip(robot_class.dof_names, values):
        if not np.isfinite(value):
            raise InputError(f"--pose: expected a finite number for {name}, found {value}")
    problem = workspace_problem(scenario, values)
    if problem is not None:
        raise InputError(f"--pose: {problem}")
    check_controllable_pose(scenario, robot_arrays(scenario), values, field="--pose", pose_name="this pose")
    return values
