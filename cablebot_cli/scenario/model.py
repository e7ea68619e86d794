"""The top-level `Scenario`: its sections, the checks across them, its YAML echo and the JSON Schema.

A `Scenario` is frozen, fully validated and in SI units; it is the only thing that crosses from input to
computation. Poses are X = (x, y, z [m], ψ, θ, φ [rad]) in frame F of docs/model.md §1.1: origin at
the base centroid, z pointing DOWN from the base plane [R1], so the floor lies at z = robot.frame_height.
Data written with `frame: z_up` is validated in that frame and converted to F as part of its validation
(frames.py), so every `Scenario` holds F values and says `frame: z_down`.
"""

from __future__ import annotations

import hashlib
from collections.abc import Iterator, Sequence
from typing import Annotated, Any

import yaml
from pydantic import Field, ModelWrapValidatorHandler, StrictStr, ValidationError, ValidationInfo, model_validator

from cablebot_cli.presets import ROBOT_PRESETS
from cablebot_cli.robot.classes import RobotClass
from cablebot_cli.scenario.controller import Controller
from cablebot_cli.scenario.disturbance import Disturbance, NoDisturbance
from cablebot_cli.scenario.fields import MAX_DOFS, FieldError, Section
from cablebot_cli.scenario.frames import GIVEN_IN_FRAME_F, InputFrame, scenario_data_in_frame_f, z_up_rule
from cablebot_cli.scenario.messages import validation_message
from cablebot_cli.scenario.origins import DataPath, Origins
from cablebot_cli.scenario.robot import Motor, Payload, Robot
from cablebot_cli.scenario.simulation import Dlcc, Limits, Simulation
from cablebot_cli.scenario.trajectory import Trajectory


class Scenario(Section):
    """A complete, validated scenario: what to simulate and which constraints to check."""

    name: Annotated[StrictStr, Field(pattern=r"^[A-Za-z0-9_.-]+$")] = Field(
        description="Scenario name (letters, digits, '_', '.', '-'), used in output file names."
    )
    description: StrictStr = Field("", description="Free text describing the scenario.")
    frame: InputFrame = Field(
        "z_down",
        description="Frame of every point, pose, velocity and signed per-DOF value in this file: z_down = frame F "
        "(origin at the base centroid, z down, floor at z = robot.frame_height H); z_up = origin on the floor below "
        "the base centroid, z up, converted to F on load: " + z_up_rule() + ". "
        "A robot preset is in F already and is not converted (docs/model.md §1.1). The loaded scenario and its "
        "echo are in F (frame: z_down).",
    )
    robot: Robot = Field(description="The robot: a preset name (e.g. icasbot) or an explicit mapping.")
    payload: Payload = Field(Payload(), description="The payload carried by the plant.")
    controller: Controller = Field(description="The controller.")
    trajectory: Trajectory = Field(description="The reference trajectory, selected by `kind`.")
    disturbance: Disturbance = Field(NoDisturbance(), description="The disturbance, selected by `kind`.")
    simulation: Simulation = Field(Simulation(), description="Integration settings.")
    limits: Limits = Field(Limits(), description="Constraints and divergence bounds.")
    dlcc: Dlcc | None = Field(None, description="Settings of a DLCC payload search; null = no search requested.")

    @property
    def duration(self) -> float:
        """Simulated time, s: simulation.duration, or else the trajectory's duration."""
        return self.trajectory.duration if self.simulation.duration is None else self.simulation.duration

    def to_yaml(self) -> str:
        """The fully resolved scenario (presets expanded, every default filled) as YAML `load_scenario` accepts."""
        return yaml.dump(
            self.model_dump(mode="json"), Dumper=_ScenarioDumper, sort_keys=False, allow_unicode=True, width=120
        )

    def sha256(self) -> str:
        """Hex SHA-256 digest of `to_yaml()`: equal digests mean equal resolved scenarios."""
        return hashlib.sha256(self.to_yaml().encode("utf-8")).hexdigest()

    @classmethod
    def from_yaml(cls, text: str, source: str = "<string>", overrides: Sequence[str] = ()) -> Scenario:
        """Validate scenario YAML text (e.g. a result file's `scenario_yaml`); `source` names it in errors."""
        # Imported here: the loader builds a `Scenario`, so it imports this module.
        from cablebot_cli.scenario.loader import scenario_from_text

        return scenario_from_text(text, source, overrides)

    @property
    def robot_class(self) -> RobotClass:
        return self.robot.robot_class

    @model_validator(mode="after")
    def _check_class_sizes(self) -> Scenario:
        """Every per-DOF list has the class's n entries and every per-motor list the robot's m."""
        robot_class = self.robot.robot_class
        dof_wanted = (robot_class.dof_count, f"one per DOF of a {self.robot.kind} robot: {', '.join(robot_class.dof_names)}")
        motor_wanted = (self.robot.cable_count, "one per cable, in cable order")
        for path, value, (count, meaning) in self._sized_values(dof_wanted, motor_wanted):
            if isinstance(value, tuple) and len(value) != count:
                raise FieldError(path, f"expected {count} values ({meaning}), got {len(value)}")
        if self.trajectory.kind == "circle":
            if robot_class.planar and self.trajectory.plane != "xz":
                raise FieldError(
                    ("trajectory", "plane"),
                    f"expected 'xz' for a {self.robot.kind} robot (it moves in the vertical x-z plane), found "
                    f"{self.trajectory.plane!r}",
                )
            if robot_class.planar and self.trajectory.center[1] != 0.0:
                raise FieldError(
                    ("trajectory", "center"),
                    f"expected y = 0 for a {self.robot.kind} robot, found y = {self.trajectory.center[1]} m",
                )
        return self

    def _sized_values(self, per_dof: tuple, per_motor: tuple) -> Iterator[tuple[tuple, Any, tuple]]:
        """(path, value, wanted) of every field whose count depends on the robot."""
        gains = self.controller.gains
        for name in type(gains).model_fields:
            if name != "design":
                yield ("controller", "gains", name), getattr(gains, name), per_dof
        yield ("controller", "tension_weights"), self.controller.tension_weights, per_motor
        if self.trajectory.kind != "circle":
            for path, pose in self.trajectory._key_poses():
                yield ("trajectory", *path), pose, per_dof
        for name in ("initial_pose", "initial_velocity"):
            yield ("simulation", name), getattr(self.simulation, name), per_dof
        yield ("limits", "dof_error"), self.limits.dof_error, per_dof
        disturbance = self.disturbance
        for name in getattr(disturbance, "per_dof_fields", ()):
            yield ("disturbance", name), getattr(disturbance, name), per_dof
        for name in getattr(disturbance, "per_motor_fields", ()):
            yield ("disturbance", name), getattr(disturbance, name), per_motor

    @model_validator(mode="after")
    def _check_workspace(self) -> Scenario:
        coordinates = self.robot.robot_class.coordinates
        poses = [(("trajectory", *path), pose) for path, pose in self.trajectory._key_poses()]
        if self.trajectory.kind != "circle":
            poses = [(path, _full_pose(pose, coordinates)) for path, pose in poses]
        if self.simulation.initial_pose is not None:
            poses.append((("simulation", "initial_pose"), _full_pose(self.simulation.initial_pose, coordinates)))
        for path, pose in poses:
            problem = _workspace_problem(pose, self.robot.frame_height, self.limits.max_pitch)
            on_circle = path == ("trajectory", "center") and pose[2] != self.trajectory.center[2]
            if problem and on_circle:
                # The pose is the circle's top or bottom, not the centre the user wrote.
                trajectory = self.trajectory
                problem = f"on the circle about this centre (radius {trajectory.radius:g} m, plane {trajectory.plane}), {problem}"
            if problem:
                raise FieldError(path, problem)
        return self

    @model_validator(mode="after")
    def _check_error_window_inside_the_run(self) -> Scenario:
        # A window that opens after the run ends bounds nothing: the run would report a max error of 0 m.
        limits = self.limits
        if limits.error_window == "all" and limits.error_window_start >= self.duration:
            raise FieldError(
                ("limits", "error_window_start"),
                f"expected a time before the run ends ({self.duration:g} s), found {limits.error_window_start:g} s: "
                "the error bounds would apply to no step",
            )
        return self

    @model_validator(mode="after")
    def _check_min_tension_below_stall(self) -> Scenario:
        # Above a motor's stall tension no tension lies within that cable's bounds: the statics cannot hold any
        # pose and the closed loop diverges, so the scenario is refused rather than run.
        min_tension = self.limits.min_tension
        if min_tension is None:
            return self
        motors = self.robot.motor_list
        weakest = min(motors, key=lambda motor: motor.stall_torque / motor.drum_radius)
        stall_tension_n = weakest.stall_torque / weakest.drum_radius
        if min_tension > stall_tension_n:
            which = "the shared motor" if isinstance(self.robot.motors, Motor) else f"motor {motors.index(weakest) + 1}"
            raise FieldError(
                ("limits", "min_tension"),
                f"expected at most {stall_tension_n:.6g} N, the stall tension of {which} (stall_torque / "
                f"drum_radius = {weakest.stall_torque:g} N·m / {weakest.drum_radius:g} m, the largest tension it "
                f"holds at rest), found {min_tension:g} N",
            )
        return self

    @model_validator(mode="wrap")
    @classmethod
    def _convert_to_frame_f(
        cls, data: Any, handler: ModelWrapValidatorHandler[Scenario], info: ValidationInfo
    ) -> Scenario:
        # Defined last, so that it wraps every other check: they run in the file's frame first (see frames.py).
        scenario = handler(data)
        if scenario.frame == "z_down":
            return scenario
        given_in_frame_f = (info.context or {}).get(GIVEN_IN_FRAME_F, _nothing_given_in_frame_f)
        converted = scenario_data_in_frame_f(scenario, given_in_frame_f)
        try:
            return cls.model_validate(converted)
        except ValidationError as error:
            # Only rounding can fail here (every check holds in both frames): a value within 1 ulp of a bound.
            problem = validation_message(error, converted, Origins("in frame F", {}))
            rule = z_up_rule(scenario.robot.frame_height)
            raise FieldError(("frame",), f"the values converted from z_up ({rule}) fail a check {problem}") from None


def _nothing_given_in_frame_f(path: DataPath) -> bool:
    """Without a loader's context every value of a z_up scenario is in U."""
    return False


class _ScenarioDumper(yaml.SafeDumper):
    """SafeDumper that writes lists of numbers on one line (`[0.0, 0.0, 0.45]`) and mappings as blocks."""


def _represent_list(dumper: yaml.SafeDumper, items: list) -> yaml.Node:
    of_scalars = not any(isinstance(item, (list, dict)) for item in items)
    return dumper.represent_sequence("tag:yaml.org,2002:seq", items, flow_style=of_scalars)


_ScenarioDumper.add_representer(list, _represent_list)


def _full_pose(pose: Sequence[float], coordinates: Sequence[int]) -> tuple[float, ...]:
    """The full X (6,) of a class's pose, the coordinates it lacks at zero."""
    full = [0.0] * MAX_DOFS
    for value, coordinate in zip(pose, coordinates):
        full[coordinate] = value
    return tuple(full)


def workspace_problem(scenario: Scenario, pose: Sequence[float]) -> str | None:
    """Why `pose` (the robot class's DOFs, frame F) lies outside the scenario's workspace, or None when it lies
    inside: the check of the scenario's own poses, for a pose given elsewhere (`statics --pose`)."""
    full_pose = _full_pose(pose, scenario.robot.robot_class.coordinates)
    return _workspace_problem(full_pose, scenario.robot.frame_height, scenario.limits.max_pitch)


def _workspace_problem(pose: Sequence[float], frame_height_m: float, max_pitch_rad: float) -> str | None:
    """Why `pose` (frame F, z down) lies outside the workspace, or None when it lies inside."""
    z_m, pitch_rad = pose[2], pose[4]
    if not 0.0 < z_m < frame_height_m:
        return f"z = {z_m:.6g} m is outside the workspace (0 < z < {frame_height_m:g} m)"
    if abs(pitch_rad) >= max_pitch_rad:
        return (
            f"pitch θ = {pitch_rad:.6g} rad is outside the workspace (|θ| < limits.max_pitch = {max_pitch_rad:.4g} rad)"
        )
    return None


def scenario_json_schema() -> dict:
    """JSON Schema (draft 2020-12) of the scenario file, with every field's description and unit.

    The `robot` section also accepts a preset name, which the loader expands before validation.
    """
    schema = Scenario.model_json_schema()
    robot = schema["properties"]["robot"]
    explicit_robot = {key: value for key, value in robot.items() if key != "description"}
    preset_name = {"type": "string", "enum": sorted(ROBOT_PRESETS), "description": "Name of a robot preset."}
    schema["properties"]["robot"] = {"description": robot["description"], "anyOf": [explicit_robot, preset_name]}
    return {"$schema": "https://json-schema.org/draft/2020-12/schema", **schema}
