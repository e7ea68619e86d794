"""The scenario file: a pydantic schema of the YAML, and the loader that turns a file into a `Scenario`.

A `Scenario` is frozen, fully validated and in SI units; it is the only thing that crosses from input to
computation. Poses are X = (x, y, z [m], ψ, θ, φ [rad]) in frame F of docs/model.md §1.1: origin at
the base centroid, z pointing DOWN from the base plane [R1], so the floor lies at z = robot.frame_height.

Typing is strict: a number must be written as a number (not "0.5", not true), NaN and ±inf are rejected,
an int is accepted where a float is expected, and unknown keys are errors. Defaults live here, once.

Every failure of `load_scenario` is a `ScenarioError` whose message is one short paragraph: the file, the line
(or the `--set` override responsible), the dotted field path, what was expected and what was found.

This module must stay light: it is imported by `cablebot validate`, which must not load numba, scipy or h5py.
"""

from __future__ import annotations

import copy
import difflib
import hashlib
import math
import os
import re
import sys
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated, Any, ClassVar, Literal, Union

import numpy as np
import yaml
from pydantic import (
    AllowInfNan,
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Discriminator,
    Field,
    Strict,
    StrictBool,
    StrictStr,
    Tag,
    ValidationError,
    field_validator,
    model_validator,
)

from cablebot_cli.errors import InputError
from cablebot_cli.files import NumberFriendlyYamlLoader
from cablebot_cli.presets import ROBOT_PRESETS
from cablebot_cli.robot.classes import ROBOT_CLASSES, SPATIAL_DOF_NAMES, RobotClass

MAX_CABLES = 64
"""Most cables (and motors) a robot may have."""
MAX_DOFS = len(SPATIAL_DOF_NAMES)
"""Most DOFs a robot class has (a spatial platform: x, y, z, roll ψ, pitch θ, yaw φ)."""

_GEOMETRY_TOLERANCE_M = 1e-9
"""Points closer than this (m) to a line, or to each other, count as on it / the same point."""


class ScenarioError(InputError):
    """A scenario file that cannot be read or does not satisfy the schema (exit code 2)."""


# ----------------------------------------------------------------------------------------------------------
# Field types
# ----------------------------------------------------------------------------------------------------------

FiniteFloat = Annotated[float, Strict(), AllowInfNan(False)]
"""A finite float; an int is accepted, a string or a bool is not."""
PositiveFloat = Annotated[FiniteFloat, Field(gt=0)]
NonNegativeFloat = Annotated[FiniteFloat, Field(ge=0)]
PositiveInt = Annotated[int, Strict(), Field(ge=1)]


def _exact_count(count: int, noun: str) -> BeforeValidator:
    """Reject a list whose length is not `count`, saying so in the user's terms ("exactly 6 cables, got 5").

    It runs before pydantic's own length check, whose message ("Tuple should have at least 6 items after
    validation") names neither the thing counted nor the exact number wanted.
    """

    def check_count(value: Any) -> Any:
        if isinstance(value, (list, tuple)) and len(value) != count:
            raise ValueError(f"expected exactly {count} {noun}, got {len(value)}")
        return value

    return BeforeValidator(check_count)


def _fixed_list(element: Any, count: int, noun: str) -> Any:
    """A list of exactly `count` elements, held as a tuple so that a frozen model is truly immutable."""
    return Annotated[tuple[element, ...], Field(min_length=count, max_length=count), _exact_count(count, noun)]


def _sized_list(element: Any, most: int, noun: str) -> Any:
    """A list of 1 to `most` elements whose exact count depends on the robot (its class's DOFs, its cables);
    `Scenario` checks the count, so that the message can say which robot wants how many."""

    def check_count(value: Any) -> Any:
        if isinstance(value, (list, tuple)) and not 1 <= len(value) <= most:
            raise ValueError(f"expected 1 to {most} {noun}, got {len(value)}")
        return value

    return Annotated[tuple[element, ...], Field(min_length=1, max_length=most), BeforeValidator(check_count)]


Point3 = _fixed_list(FiniteFloat, 3, "coordinates (x, y, z)")
"""A point (x, y, z), m."""
Pose = _sized_list(FiniteFloat, MAX_DOFS, "values (one per DOF of the robot class)")
"""X in frame F (z down [R1]): the robot class's DOFs (x, y, z [m], ψ, θ, φ [rad] for a spatial robot); also
used for the velocity Ẋ (m/s, rad/s)."""

_ONE_FOR_ALL = "one_for_all"
_ONE_EACH = "one_each"
_ONE_OR_SIX_TAGS = frozenset({_ONE_FOR_ALL, _ONE_EACH})


def _one_or_six_tag(value: Any) -> str:
    """Which branch of a `_one_or_each` union a raw value is meant for: a list is one value each."""
    return _ONE_EACH if isinstance(value, (list, tuple)) else _ONE_FOR_ALL


def _one_or_each(element: Any, most: int, noun: str) -> Any:
    """One `element` shared by every DOF (or motor), or a list with one each (its count checked by `Scenario`).

    The union is tagged by shape, so a bad value gets one error from the branch it was meant for instead
    of one error per branch.
    """
    one_each = _sized_list(element, most, noun)
    return Annotated[
        Union[Annotated[element, Tag(_ONE_FOR_ALL)], Annotated[one_each, Tag(_ONE_EACH)]],
        Discriminator(_one_or_six_tag),
    ]


_PER_DOF_NOUN = "values (one per DOF of the robot class)"
PerDof = _one_or_each(FiniteFloat, MAX_DOFS, _PER_DOF_NOUN)
"""A finite float for every DOF, or a list with one per DOF of the robot class (x, y, z, roll, pitch, yaw for a
spatial robot)."""
PositivePerDof = _one_or_each(PositiveFloat, MAX_DOFS, _PER_DOF_NOUN)
NonNegativePerDof = _one_or_each(NonNegativeFloat, MAX_DOFS, _PER_DOF_NOUN)
_PER_MOTOR_NOUN = "values (one per motor, in cable order)"
PerMotor = _one_or_each(FiniteFloat, MAX_CABLES, _PER_MOTOR_NOUN)
"""A finite float for every motor, or a list with one per motor in cable order."""
PositivePerMotor = _one_or_each(PositiveFloat, MAX_CABLES, _PER_MOTOR_NOUN)
PrincipalInertia = _fixed_list(PositiveFloat, 3, "principal inertias (Ixx, Iyy, Izz)")
"""(Ixx, Iyy, Izz), kg·m²."""


def broadcast(value: float | Sequence[float], count: int) -> tuple[float, ...]:
    """The `count` per-DOF (or per-motor) values of a `PerDof`/`PerMotor` field: a scalar is repeated."""
    if isinstance(value, (int, float)):
        return (float(value),) * count
    if len(value) != count:
        raise ValueError(f"expected a number or {count} numbers, got {len(value)}")
    return tuple(float(item) for item in value)


# ----------------------------------------------------------------------------------------------------------
# Models
# ----------------------------------------------------------------------------------------------------------


class _FieldError(ValueError):
    """A validation failure located at `path` below the model being validated.

    Pydantic locates an error raised in a model validator at the model itself; the loader appends `path`
    so that the message names (and finds the line of) the offending field.
    """

    def __init__(self, path: tuple[str | int, ...], message: str) -> None:
        super().__init__(message)
        self.path = path


class _Section(BaseModel):
    """Base of every scenario model: frozen, and strict about unknown keys."""

    # `extra="forbid"` puts `additionalProperties: false` in the JSON Schema; the validator below gives
    # the friendlier message (closest valid key) for the same mistake.
    model_config = ConfigDict(extra="forbid", frozen=True)

    @model_validator(mode="before")
    @classmethod
    def _reject_unknown_keys(cls, data: Any) -> Any:
        if isinstance(data, Mapping):
            for key in data:
                if key not in cls.model_fields:
                    raise _FieldError((key,), _unknown_key_message(key, list(cls.model_fields)))
        return data


def _unknown_key_message(key: object, valid_keys: list[str]) -> str:
    close = difflib.get_close_matches(str(key), valid_keys, n=1)
    suggestion = f"; did you mean {close[0]!r}?" if close else ";"
    return f"unknown key {key!r}{suggestion} valid keys here: {', '.join(valid_keys)}"


class Cable(_Section):
    """One cable: where it leaves the base and where it attaches to the platform."""

    base_point: Point3 = Field(
        description="Exit point A_i of the cable on the base, in frame F (z down from the base plane [R1]), m."
    )
    platform_point: Point3 = Field(
        description="Attachment point b_i on the platform, in the body frame relative to the centre of mass, m."
    )


class Platform(_Section):
    """The moving platform (end-effector) without payload."""

    mass: PositiveFloat = Field(description="Platform mass m, kg.")
    inertia: PrincipalInertia | None = Field(
        None,
        description="Principal inertia (Ixx, Iyy, Izz) about the centre of mass in the body frame, kg·m² [R5]; "
        "required for the classes that rotate (spatial, planar: only Iyy enters), unused by point masses.",
    )


class Motor(_Section):
    """A motor and its cable drum (Eq. 2, Eq. 21–22)."""

    stall_torque: PositiveFloat = Field(
        description="Stall torque T_s = k1 of the torque–speed line τ_u = k1 − k2·β̇, N·m [R6]."
    )
    no_load_speed: PositiveFloat = Field(
        description="No-load speed ω_nl, rad/s; the torque–speed slope is k2 = stall_torque/no_load_speed, "
        "N·m·s/rad [R6]."
    )
    drum_radius: PositiveFloat = Field(description="Radius r of the drum the cable winds on, m.")
    rotor_inertia: NonNegativeFloat = Field(description="Inertia J of rotor and drum about the motor axis, kg·m².")
    viscous_friction: NonNegativeFloat = Field(
        1e-4, description="Viscous friction c at the motor shaft, N·m·s/rad [A2] (the paper gives no value)."
    )
    cap_at_stall: StrictBool = Field(
        False,
        description="[R6] Clip the torque envelope to ±stall_torque (a current-limited driver). When false, the "
        "literal linear line is used, which exceeds the stall torque while the motor is back-driven.",
    )


CableList = _sized_list(Cable, MAX_CABLES, "cables")
MotorSpec = _one_or_each(Motor, MAX_CABLES, "motors (one per cable, in cable order)")
"""One motor shared by all cables, or one per cable in cable order."""


class Robot(_Section):
    """Geometry, platform and motors of the cable robot."""

    kind: Literal["spatial", "point_mass", "planar", "planar_point"] = Field(
        "spatial",
        description="Robot class: spatial = a platform with x, y, z, roll, pitch, yaw (at least 6 cables); "
        "point_mass = x, y, z, every platform_point at the centre of mass (at least 3 cables); planar = x, z, "
        "pitch in the vertical plane y = 0 (at least 3 cables); planar_point = x, z, a point mass in that plane "
        "(at least 2 cables). Poses, velocities, gains and per-DOF limits list the class's DOFs in this order.",
    )
    frame_height: PositiveFloat = Field(
        1.2, description="Frame height H, m: the floor lies at z = H in frame F (z down from the base plane [R1])."
    )
    gravity: PositiveFloat = Field(9.81, description="Gravitational acceleration g₀, along +z of frame F, m/s².")
    cables: CableList = Field(
        description="The cables in motor order, each with its base exit point and platform attachment point, m; "
        "at least as many as the robot class has DOFs."
    )
    platform: Platform = Field(description="The moving platform without payload.")
    motors: MotorSpec = Field(
        description="Motor and drum parameters: one mapping shared by all cables, or a list with one per cable in "
        "cable order."
    )

    @property
    def robot_class(self) -> RobotClass:
        return ROBOT_CLASSES[self.kind]

    @property
    def cable_count(self) -> int:
        """m, the number of cables (and motors)."""
        return len(self.cables)

    @property
    def motor_list(self) -> tuple[Motor, ...]:
        """The motors in cable order (a shared entry repeated)."""
        return self.motors if isinstance(self.motors, tuple) else (self.motors,) * self.cable_count

    @model_validator(mode="after")
    def _check_class_geometry(self) -> Robot:
        robot_class = self.robot_class
        if self.cable_count < robot_class.dof_count:
            raise _FieldError(
                ("cables",),
                f"expected at least {robot_class.dof_count} cables for a {self.kind} robot "
                f"({', '.join(robot_class.dof_names)}), got {self.cable_count}",
            )
        if self.platform.inertia is None and not robot_class.point_attachments:
            raise _FieldError(
                ("platform", "inertia"),
                f"required field is missing: a {self.kind} robot rotates, so its platform needs (Ixx, Iyy, Izz)",
            )
        if isinstance(self.motors, tuple) and len(self.motors) != self.cable_count:
            raise _FieldError(
                ("motors",),
                f"expected one motor shared by all cables or exactly {self.cable_count} (one per cable), "
                f"got {len(self.motors)}",
            )
        for index, cable in enumerate(self.cables):
            if robot_class.point_attachments and any(abs(value) > _GEOMETRY_TOLERANCE_M for value in cable.platform_point):
                raise _FieldError(
                    ("cables", index, "platform_point"),
                    f"expected [0, 0, 0] for a {self.kind} robot (every cable attaches at the centre of mass), "
                    f"found {list(cable.platform_point)}",
                )
            for point_name in ("base_point", "platform_point") if robot_class.planar else ():
                point = getattr(cable, point_name)
                if abs(point[1]) > _GEOMETRY_TOLERANCE_M:
                    raise _FieldError(
                        ("cables", index, point_name),
                        f"expected y = 0 for a {self.kind} robot (every point in the vertical x-z plane), "
                        f"found y = {point[1]} m",
                    )
        return self

    @model_validator(mode="after")
    def _check_anchors_span_planes(self) -> Robot:
        # Anchors on one line leave a rotation about that line uncontrolled: S_j is singular everywhere. Only a
        # spatial platform rotates about every axis; the other classes' start-pose rank check covers them.
        if self.kind != "spatial":
            return self
        for point_name in ("base_point", "platform_point"):
            rank = _affine_rank([getattr(cable, point_name) for cable in self.cables])
            if rank < 2:
                shape = "all at one point" if rank == 0 else "all on one line"
                raise _FieldError(
                    ("cables",),
                    f"degenerate geometry: expected the {point_name} entries to span a plane, found them {shape}",
                )
        return self

    @model_validator(mode="after")
    def _check_cables_distinct(self) -> Robot:
        for later in range(len(self.cables)):
            for earlier in range(later):
                if _same_cable(self.cables[earlier], self.cables[later]):
                    raise _FieldError(
                        ("cables", later),
                        f"degenerate geometry: cables[{earlier}] and cables[{later}] share both their base_point "
                        "and their platform_point",
                    )
        return self


def _affine_rank(points: Sequence[Sequence[float]]) -> int:
    """Dimension of the affine hull of `points` (m): 0 = one point, 1 = a line, 2 = a plane, 3 = space."""
    offsets = np.asarray(points[1:], dtype=float) - np.asarray(points[0], dtype=float)
    return int(np.linalg.matrix_rank(offsets, tol=_GEOMETRY_TOLERANCE_M))


def _same_cable(first: Cable, second: Cable) -> bool:
    return math.dist(first.base_point, second.base_point) < _GEOMETRY_TOLERANCE_M and (
        math.dist(first.platform_point, second.platform_point) < _GEOMETRY_TOLERANCE_M
    )


class Payload(_Section):
    """The payload carried by the plant (the controller knows it only with model_mass = known_payload)."""

    mass: NonNegativeFloat = Field(0.0, description="Payload mass m_p, kg; the plant's mass is platform.mass + m_p.")
    inertia_scaling: StrictBool = Field(
        False,
        description="Scale the platform inertia by (m + m_p)/m. When false the payload is a point mass at the "
        "centre of mass and leaves the inertia unchanged.",
    )


class SlidingGains(_Section):
    """The sliding-mode gains given directly (Eq. 10; Table 2 has λ = 20, k = 200)."""

    design: Literal["sliding"] = Field("sliding", description="Selects gains given as sliding-mode λ and k.")
    sliding_slope: PositivePerDof = Field(
        description="Sliding-surface slope λ of s = ė + λe, 1/s; one value or one per DOF."
    )
    switching_gain: NonNegativePerDof = Field(
        description="Switching gain k of the term −k·σ(s), m/s² (x, y, z) or rad/s² (angles); one value or one "
        "per DOF."
    )


class LinearGains(_Section):
    """The gains of the linear law a = Ẍ_d − k_d ė − k_p e given directly (docs/model.md §4.2)."""

    design: Literal["linear"] = Field("linear", description="Selects gains given as stiffness k_p and damping k_d.")
    stiffness: PositivePerDof = Field(description="Stiffness k_p, 1/s²; one value or one per DOF.")
    damping: PositivePerDof = Field(description="Damping k_d, 1/s; one value or one per DOF.")


class LqrWeights(_Section):
    """Gains designed by LQR on the decoupled error double integrators (Eq. 14–17, [R9])."""

    design: Literal["lqr"] = Field("lqr", description="[R9] Selects gains designed by LQR from the weights below.")
    position_weight: PositivePerDof = Field(
        description="[R9] Weight q1 on the error e in Q = diag(q1, q2), 1/m² (rad⁻² for angles); one value or one "
        "per DOF."
    )
    velocity_weight: NonNegativePerDof = Field(
        description="[R9] Weight q2 on the error rate ė in Q = diag(q1, q2), s²/m² (s²/rad² for angles); one value "
        "or one per DOF."
    )
    input_weight: PositivePerDof = Field(
        description="[R9] Weight r on the virtual acceleration u = ë, s⁴/m² (s⁴/rad² for angles); one value or one "
        "per DOF."
    )


Gains = Annotated[Union[SlidingGains, LinearGains, LqrWeights], Field(discriminator="design")]


class Controller(_Section):
    """The control law, its switching function, the model it is built on, and its gains."""

    law: Literal["smc", "lqr", "open_loop"] = Field(
        "smc",
        description="smc: the sliding-mode law of Eq. 12; lqr: feedback linearisation, the linear law "
        "a = Ẍ_d − k_d ė − k_p e with the same computed-torque map (docs/model.md §4.2; the SMC equals it inside its "
        "boundary layer), used for point-to-point control and as the paper's comparison controller; open_loop: "
        "no feedback, the torques that the `open_loop_law` commands on the nominal plant (model mass, no "
        "disturbance) replayed on the true plant (docs/model.md §11).",
    )
    open_loop_law: Literal["smc", "lqr"] = Field(
        "smc",
        description="With law: open_loop, the closed-loop law whose torque history on the nominal plant is "
        "replayed; unused otherwise.",
    )
    switching: Literal["sat", "paper", "sign"] = Field(
        "sat",
        description="[R8] Switching function σ(s): sat = clip(s/Φ, −1, 1) (continuous); paper = the literal Eq. 19 "
        "(discontinuous, results depend on the time step); sign = pure sign (chatters, needs a time step ≤ 2e-4 s).",
    )
    boundary_layer: PositiveFloat = Field(
        10.0, description="[R8] Boundary-layer width Φ of the sat switching function, m/s (rad/s for angles)."
    )
    model_mass: Literal["nominal", "known_payload"] = Field(
        "nominal",
        description="Mass m̂ in the controller's model: nominal = the platform only; known_payload = platform plus "
        "payload (then tracking is exact without disturbance).",
    )
    gains: Gains = Field(description="The gains, selected by `design`: sliding, linear or lqr.")

    @property
    def feedback_law(self) -> str:
        """The law that computes the torques: `law`, or for an open loop the law whose torques it replays."""
        return self.open_loop_law if self.law == "open_loop" else self.law

    @model_validator(mode="after")
    def _check_open_loop_model(self) -> Controller:
        if self.law == "open_loop" and self.model_mass != "nominal":
            raise _FieldError(
                ("model_mass",),
                "expected 'nominal' with law: open_loop (its torques come from the nominal plant; with the payload "
                "known the open loop would be the closed loop)",
            )
        return self
    distribution: Literal["quadratic", "closed_form"] = Field(
        "quadratic",
        description="[R11] Tension distribution for robots with more cables than DOFs: quadratic = the bounded "
        "minimum of Σ w_i T_i² (exact); closed_form = Pott's closed-form method (fast, may leave the bounds near "
        "the workspace edge). Bounds: limits.min_tension and each motor's torque-speed envelope. Unused when the "
        "robot has as many cables as DOFs.",
    )
    tension_weights: PositivePerMotor = Field(
        1.0, description="Weights w_i of the quadratic distribution's Σ w_i T_i² (no unit); one value or one per cable."
    )


class CircleTrajectory(_Section):
    """Table 1: one turn of a circle, rest to rest, phase ϑ(t) accelerating then decelerating, angles at zero."""

    kind: Literal["circle"] = Field("circle", description="Selects the Table 1 circle.")
    center: Point3 = Field((0.0, 0.0, 0.45), description="Centre of the circle in frame F (z down [R1]), m.")
    radius: PositiveFloat = Field(0.05, description="Radius ρ of the circle, m.")
    duration: PositiveFloat = Field(8.0, description="Time for the full turn, s.")
    plane: Literal["xy", "xz"] = Field(
        "xy",
        description="Plane of the circle: xy = horizontal (x = ρ cos ϑ, y = ρ sin ϑ about the centre, Table 1); "
        "xz = vertical (x = ρ cos ϑ, z = ρ sin ϑ), the one a planar robot can follow.",
    )

    def _key_poses(self) -> Iterator[tuple[tuple[str, ...], tuple[float, ...]]]:
        # Zero angles throughout; a vertical circle reaches z ± ρ, a horizontal one stays at the centre's z.
        reach = self.radius if self.plane == "xz" else 0.0
        for offset in (-reach, reach):
            x, y, z = self.center
            yield ("center",), (x, y, z + offset, 0.0, 0.0, 0.0)


class SetPointTrajectory(_Section):
    """Point-to-point regulation (docs/model.md §5): start at rest at `start`, constant reference `target`."""

    kind: Literal["set_point"] = Field("set_point", description="Selects point-to-point regulation.")
    start: Pose = Field(
        description="Initial pose X(0) in frame F (z down [R1]), one value per DOF of the robot class (spatial: "
        "x, y, z in m, ψ, θ, φ in rad)."
    )
    target: Pose = Field(description="Constant reference pose X_d in frame F, one value per DOF of the robot class.")
    duration: PositiveFloat = Field(description="Simulated time, s (docs/model.md §5 uses 15 s).")

    def _key_poses(self) -> Iterator[tuple[tuple[str, ...], tuple[float, ...]]]:
        yield ("start",), self.start
        yield ("target",), self.target


class Waypoint(_Section):
    """A pose the reference passes through at rest."""

    time: NonNegativeFloat = Field(description="Time at which the reference is at rest at `pose`, s.")
    pose: Pose = Field(
        description="Pose in frame F (z down [R1]), one value per DOF of the robot class (spatial: x, y, z in m, "
        "ψ, θ, φ in rad)."
    )


class WaypointTrajectory(_Section):
    """Rest-to-rest quintic segments between successive waypoints."""

    kind: Literal["waypoints"] = Field("waypoints", description="Selects a path through waypoints.")
    waypoints: Annotated[tuple[Waypoint, ...], Field(min_length=2)] = Field(
        description="At least two waypoints; the first at time 0 s, times strictly increasing."
    )

    @property
    def duration(self) -> float:
        """Time of the last waypoint, s."""
        return self.waypoints[-1].time

    @field_validator("waypoints")
    @classmethod
    def _check_times(cls, waypoints: tuple[Waypoint, ...]) -> tuple[Waypoint, ...]:
        if waypoints[0].time != 0.0:
            raise _FieldError((0, "time"), f"expected the first waypoint at time 0 s, found {waypoints[0].time} s")
        for index in range(1, len(waypoints)):
            if waypoints[index].time <= waypoints[index - 1].time:
                raise _FieldError(
                    (index, "time"),
                    f"expected waypoint times strictly increasing, found {waypoints[index].time} s after "
                    f"{waypoints[index - 1].time} s",
                )
        return waypoints

    def _key_poses(self) -> Iterator[tuple[tuple[str | int, ...], tuple[float, ...]]]:
        # Each rest-to-rest quintic is monotone in every DOF, so the waypoints bound the whole reference.
        for index, waypoint in enumerate(self.waypoints):
            yield ("waypoints", index, "pose"), waypoint.pose


Trajectory = Annotated[
    Union[CircleTrajectory, SetPointTrajectory, WaypointTrajectory], Field(discriminator="kind")
]


class NoDisturbance(_Section):
    """No disturbance."""

    kind: Literal["none"] = Field("none", description="Selects no disturbance.")


class MotorTorqueDisturbance(_Section):
    """Eq. 23: d_i = A_i sin(ω_i t + φ_i) added to each motor's commanded torque."""

    kind: Literal["motor_torque"] = Field("motor_torque", description="Selects a sinusoidal torque on each motor.")
    per_motor_fields: ClassVar[tuple[str, ...]] = ("amplitude", "frequency", "phase")
    amplitude: PerMotor = Field(0.5, description="Amplitude A_i, N·m; one value or one per motor.")
    frequency: PerMotor = Field(5.0, description="Angular frequency ω_i, rad/s; one value or one per motor.")
    phase: PerMotor = Field(0.0, description="Phase φ_i, rad; one value or one per motor.")


class AccelerationDisturbance(_Section):
    """A sinusoidal acceleration A_j sin(ω_j t + φ_j) added to each DOF (docs/model.md §7 check 16)."""

    kind: Literal["acceleration"] = Field("acceleration", description="Selects a sinusoidal acceleration per DOF.")
    per_dof_fields: ClassVar[tuple[str, ...]] = ("amplitude", "frequency", "phase")
    amplitude: PerDof = Field(
        0.5, description="Amplitude A_j, m/s² (x, y, z) or rad/s² (angles); one value or one per DOF."
    )
    frequency: PerDof = Field(5.0, description="Angular frequency ω_j, rad/s; one value or one per DOF.")
    phase: PerDof = Field(0.0, description="Phase φ_j, rad; one value or one per DOF.")


Disturbance = Annotated[
    Union[NoDisturbance, MotorTorqueDisturbance, AccelerationDisturbance], Field(discriminator="kind")
]


class Simulation(_Section):
    """Fixed-step RK4 integration settings."""

    time_step: Annotated[PositiveFloat, Field(le=0.05)] = Field(1e-3, description="RK4 time step, s (at most 0.05 s).")
    duration: PositiveFloat | None = Field(None, description="Simulated time, s; null = the trajectory's duration.")
    initial_pose: Pose | None = Field(
        None,
        description="Initial pose X(0) in frame F (z down [R1]), one value per DOF of the robot class (spatial: "
        "x, y, z in m, ψ, θ, φ in rad); null = the reference at t = 0 (set_point: its start).",
    )
    initial_velocity: Pose | None = Field(
        None,
        description="Initial velocity Ẋ(0), one value per DOF of the robot class (spatial: ẋ, ẏ, ż in m/s, "
        "ψ̇, θ̇, φ̇ in rad/s); null = at rest.",
    )
    record_every: PositiveInt = Field(1, description="Keep every n-th integration step in the result file (count).")


class Limits(_Section):
    """Constraints checked at every step, and the bounds beyond which a run counts as diverged."""

    position_error: PositiveFloat | None = Field(
        None,
        description="Error bound E on the Euclidean norm of the translational error, m; null = no error constraint.",
    )
    dof_error: PositivePerDof | None = Field(
        None, description="Bounds on |e_j| per DOF, m (x, y, z) or rad (angles); null = none."
    )
    error_window: Literal["all", "final"] = Field(
        "all",
        description="When the error bounds apply: all = from error_window_start to the end (tracking); "
        "final = at the final time only (point-to-point).",
    )
    error_window_start: NonNegativeFloat = Field(
        0.0, description="Start t_on of the error window, s (only with error_window = all)."
    )
    min_tension: FiniteFloat | None = Field(
        0.0,
        description="[R12] Minimum cable tension T_min, N: a tension below it is a constraint violation (a cable "
        "cannot push, so the default 0 makes every negative tension one); it is also the lower bound of the "
        "tension distribution. null = negative tensions are only reported as slack.",
    )
    max_condition: Annotated[FiniteFloat, Field(gt=1)] = Field(
        1e6, description="Condition number of the Jacobian S_j above which the run counts as diverged (no unit)."
    )
    max_pitch: Annotated[FiniteFloat, Field(gt=0, lt=math.pi / 2)] = Field(
        math.radians(80.0),
        description="Pitch |θ| at or beyond which the Euler coordinates count as singular, rad (docs/model.md §1.1; "
        "default 80°).",
    )

    @field_validator("position_error", mode="before")
    @classmethod
    def _explain_zero_bound(cls, value: Any) -> Any:
        # A bound of 0 is most likely an attempt to switch the constraint off; say how to do that.
        if type(value) in (int, float) and value == 0:
            raise ValueError(
                "expected an error bound greater than 0 m, found 0; omit position_error (or set it to null) "
                "for no error constraint"
            )
        return value

    @model_validator(mode="after")
    def _check_window(self) -> Limits:
        if self.error_window == "final" and self.error_window_start != 0.0:
            raise _FieldError(
                ("error_window_start",),
                f"expected 0 with error_window 'final' (a window start applies only to 'all'), "
                f"found {self.error_window_start} s",
            )
        return self


class Dlcc(_Section):
    """A Dynamic Load Carrying Capacity search over the payload mass (docs/model.md §6)."""

    method: Literal["grid", "linear", "bisect", "exact"] = Field(
        "grid",
        description="grid: batched grid refinement, first crossing; linear: the paper's search in steps; "
        "bisect: bisection (assumes monotone feasibility); exact: closed form (known payload, no disturbance).",
    )
    payload_min: NonNegativeFloat = Field(0.0, description="Lower end of the payload range searched, kg.")
    payload_max: PositiveFloat = Field(20.0, description="Upper end of the payload range searched, kg.")
    tolerance: PositiveFloat = Field(0.01, description="Width of the final payload bracket, kg.")
    batch_size: Annotated[int, Strict(), Field(ge=3)] = Field(
        8,
        description="Payloads integrated at once per grid round (count, at least 3). More points find the first "
        "crossing and non-monotone feasibility on a finer first grid; fewer cost less wall time per round "
        "(8 on two cores: 0.35 s for the circle DLCC against 0.73 s with 16).",
    )
    step: PositiveFloat | None = Field(
        None, description="Payload increment of the linear search, kg; null = the tolerance."
    )

    @property
    def linear_search_step(self) -> float:
        """Payload increment of the linear search, kg."""
        return self.tolerance if self.step is None else self.step

    @model_validator(mode="after")
    def _check_range(self) -> Dlcc:
        if self.payload_max <= self.payload_min:
            raise _FieldError(
                ("payload_max",),
                f"expected payload_max greater than payload_min = {self.payload_min} kg, found {self.payload_max} kg "
                "(the payload range is empty or inverted)",
            )
        return self


class Scenario(_Section):
    """A complete, validated scenario: what to simulate and which constraints to check."""

    name: Annotated[StrictStr, Field(pattern=r"^[A-Za-z0-9_.-]+$")] = Field(
        description="Scenario name (letters, digits, '_', '.', '-'), used in output file names."
    )
    description: StrictStr = Field("", description="Free text describing the scenario.")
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
        return _scenario_from_text(text, source, overrides)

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
                raise _FieldError(path, f"expected {count} values ({meaning}), got {len(value)}")
        if self.trajectory.kind == "circle":
            if robot_class.planar and self.trajectory.plane != "xz":
                raise _FieldError(
                    ("trajectory", "plane"),
                    f"expected 'xz' for a {self.robot.kind} robot (it moves in the vertical x-z plane), found "
                    f"{self.trajectory.plane!r}",
                )
            if robot_class.planar and self.trajectory.center[1] != 0.0:
                raise _FieldError(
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
            if problem:
                raise _FieldError(path, problem)
        return self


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


def _workspace_problem(pose: Sequence[float], frame_height_m: float, max_pitch_rad: float) -> str | None:
    """Why `pose` (frame F, z down) lies outside the workspace, or None when it lies inside."""
    z_m, pitch_rad = pose[2], pose[4]
    if not 0.0 < z_m < frame_height_m:
        return f"z = {z_m} m is outside the workspace (0 < z < {frame_height_m:g} m)"
    if abs(pitch_rad) >= max_pitch_rad:
        return (
            f"pitch θ = {pitch_rad} rad is outside the workspace (|θ| < limits.max_pitch = {max_pitch_rad:.4g} rad)"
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


# ----------------------------------------------------------------------------------------------------------
# Loading
# ----------------------------------------------------------------------------------------------------------


def load_scenario(path: str | os.PathLike, overrides: Sequence[str] = ()) -> Scenario:
    """Read, resolve and validate a scenario file; raise `ScenarioError` on any problem.

    `overrides` are `path.to.field=VALUE` strings (`--set`), applied in order after a preset robot has been
    expanded, so they can change any field of it; VALUE is read as YAML (`2`, `[0, 0.7, 0]`, `null`).
    """
    source = Path(path)
    return _scenario_from_text(_read_text(source), str(source), overrides)


MAX_SCENARIO_BYTES = 1 << 20
"""Largest scenario file read, bytes (1 MiB; the shipped ones are about 2 kB)."""
MAX_YAML_NODES = 50_000
"""Most YAML nodes a document may expand to, counting every alias as a copy of what it names ("billion laughs")."""
MAX_YAML_DEPTH = 64
"""Deepest nesting of YAML collections a document may have."""
_CONTROL_CHARACTERS = re.compile(r"[\x00-\x08\x0b\x0c\x0e-\x1f\x7f-\x9f]")
"""Characters a scenario must not hold: C0 and C1 controls other than tab, line feed and carriage return."""


def _read_text(path: Path) -> str:
    try:
        size = path.stat().st_size
    except OSError:
        size = 0  # let the read below report the problem
    if size > MAX_SCENARIO_BYTES:
        raise ScenarioError(
            f"{path}: the file is {size} bytes; a scenario may have at most {MAX_SCENARIO_BYTES} bytes (1 MiB)"
        )
    try:
        return path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ScenarioError(f"{path}: no such file; expected a scenario YAML file") from None
    except IsADirectoryError:
        raise ScenarioError(f"{path}: is a directory; expected a scenario YAML file") from None
    except UnicodeDecodeError as error:
        raise ScenarioError(f"{path}: expected UTF-8 text, found an undecodable byte at offset {error.start}") from None
    except OSError as error:
        raise ScenarioError(f"{path}: cannot read the file: {error.strerror}") from None


def _scenario_from_text(text: str, source: str, overrides: Sequence[str]) -> Scenario:
    data, key_lines = _parse_yaml(text, source)
    if not isinstance(data, dict):
        raise ScenarioError(
            f"{source}: expected a mapping of sections (name, robot, controller, trajectory, ...) at the top level, "
            f"found {_describe_value(data)}"
        )
    origins = _Origins(source, key_lines)
    _expand_robot_preset(data, origins)
    for override in overrides:
        origins.overrides.append((_apply_override(data, override, source), override))
        _expand_robot_preset(data, origins)
    try:
        return Scenario.model_validate(data)
    except ValidationError as error:
        raise ScenarioError(_validation_message(error, data, origins)) from None


_DataPath = tuple[Union[str, int], ...]


def read_yaml_document(text: str, source: str) -> Any:
    """The data of one YAML document, refusing hostile text like a scenario file (ScenarioError naming
    `source`): for YAML that is not a scenario, such as a baseline or a result file's `scenario_yaml`."""
    return _parse_yaml(text, source)[0]


def _refuse_hostile_text(text: str, source: str) -> None:
    """Refuse text too long to be a scenario, or holding control characters (named with their line)."""
    if len(text) > MAX_SCENARIO_BYTES:
        raise ScenarioError(f"{source}: the text has {len(text)} characters; a scenario may have at most {MAX_SCENARIO_BYTES}")
    control = _CONTROL_CHARACTERS.search(text)
    if control is not None:
        line = text.count("\n", 0, control.start()) + 1
        column = control.start() - (text.rfind("\n", 0, control.start()) + 1) + 1
        raise ScenarioError(
            f"{source}:{line}: expected printable text, found the control character U+{ord(control.group()):04X} "
            f"at column {column}"
        )


_BRACKETS = re.compile(r"[\[\]{}\n#]")


def _refuse_deep_flow_nesting(text: str, source: str) -> None:
    """Refuse `[[[[...]]]]`-style nesting deeper than `MAX_YAML_DEPTH` before the parser sees it (PyYAML's
    scanner takes time quadratic in the flow depth). Brackets in comments are skipped; brackets inside quoted
    strings are counted, which errs towards refusing only absurd files."""
    depth, line, in_comment = 0, 1, False
    for match in _BRACKETS.finditer(text):
        character = match.group()
        if character == "\n":
            line, in_comment = line + 1, False
        elif in_comment:
            continue
        elif character == "#":
            in_comment = True
        elif character in "[{":
            depth += 1
            if depth > MAX_YAML_DEPTH:
                raise ScenarioError(f"{source}:{line}: invalid YAML: nested deeper than {MAX_YAML_DEPTH} levels")
        else:
            depth = max(0, depth - 1)


def _refuse_explosive_nodes(root: yaml.Node, source: str) -> None:
    """Refuse a document whose aliases expand it beyond `MAX_YAML_NODES` nodes, that nests deeper than
    `MAX_YAML_DEPTH`, or whose aliases refer to themselves; counted on the node graph, without expanding it."""
    expanded: dict[int, int] = {}

    def count(node: yaml.Node, depth: int, open_nodes: frozenset[int]) -> int:
        if id(node) in open_nodes:
            raise ScenarioError(f"{source}:{node.start_mark.line + 1}: invalid YAML: an alias refers to itself")
        if depth > MAX_YAML_DEPTH:
            raise ScenarioError(
                f"{source}:{node.start_mark.line + 1}: invalid YAML: nested deeper than {MAX_YAML_DEPTH} levels"
            )
        if id(node) in expanded:
            return expanded[id(node)]
        if isinstance(node, yaml.MappingNode):
            children = [child for pair in node.value for child in pair]
        elif isinstance(node, yaml.SequenceNode):
            children = list(node.value)
        else:
            children = []
        inner = open_nodes | {id(node)}
        total = 1 + sum(count(child, depth + 1, inner) for child in children)
        if total > MAX_YAML_NODES:
            raise ScenarioError(
                f"{source}:{node.start_mark.line + 1}: invalid YAML: the document expands to more than "
                f"{MAX_YAML_NODES} values (aliases repeating aliases?)"
            )
        expanded[id(node)] = total
        return total

    count(root, 0, frozenset())


def _parse_yaml(text: str, source: str) -> tuple[Any, dict[_DataPath, int]]:
    """The data of a YAML document, and the 1-based line of every mapping key and sequence item in it.

    Hostile documents are refused before they are built: see `_refuse_hostile_text` and
    `_refuse_explosive_nodes`."""
    _refuse_hostile_text(text, source)
    _refuse_deep_flow_nesting(text, source)
    loader = None
    recursion_limit = sys.getrecursionlimit()
    # The YAML composer recurses once per nesting level; a tight limit turns a 100 000-deep document into a
    # prompt RecursionError instead of seconds of recursion (the depth is then refused below).
    sys.setrecursionlimit(min(recursion_limit, _stack_depth() + _PARSER_STACK_HEADROOM))
    try:
        loader = NumberFriendlyYamlLoader(text)
        root = loader.get_single_node()
        if root is not None:
            _refuse_explosive_nodes(root, source)
        key_lines = _key_lines(root, source) if root is not None else {}
        data = loader.construct_document(root) if root is not None else None
    except yaml.MarkedYAMLError as error:
        mark = error.problem_mark or error.context_mark
        where = f"{source}:{mark.line + 1}" if mark else source
        raise ScenarioError(f"{where}: invalid YAML: {error.problem or error.context}") from None
    except yaml.YAMLError as error:
        raise ScenarioError(f"{source}: invalid YAML: {error}") from None
    except RecursionError:
        raise ScenarioError(f"{source}: invalid YAML: nested deeper than {MAX_YAML_DEPTH} levels") from None
    except ValueError as error:
        # A number PyYAML cannot convert, e.g. an integer of more than 4300 digits.
        raise ScenarioError(f"{source}: invalid YAML: {error}") from None
    finally:
        sys.setrecursionlimit(recursion_limit)
        if loader is not None:
            loader.dispose()
    return data, key_lines


_PARSER_STACK_HEADROOM = 1000
"""Stack frames the YAML parser may use beyond the caller's: ample for `MAX_YAML_DEPTH` levels."""


def _stack_depth() -> int:
    """Frames on the current thread's stack."""
    frame, depth = sys._getframe(), 0
    while frame is not None:
        frame, depth = frame.f_back, depth + 1
    return depth


def _key_lines(node: yaml.Node, source: str, path: _DataPath = (), open_nodes: frozenset = frozenset()) -> dict:
    """Line of each key and item below `node`, by data path; a key repeated in one mapping is an error."""
    lines: dict[_DataPath, int] = {}
    if id(node) in open_nodes:  # a recursive alias: its lines are already recorded
        return lines
    open_nodes = open_nodes | {id(node)}
    if isinstance(node, yaml.MappingNode):
        # A key that is itself a list or mapping has no field path; construction will reject it anyway.
        children = [
            (key.value, key.start_mark.line + 1, value) for key, value in node.value if isinstance(key, yaml.ScalarNode)
        ]
    elif isinstance(node, yaml.SequenceNode):
        children = [(index, item.start_mark.line + 1, item) for index, item in enumerate(node.value)]
    else:
        children = []
    for key, line, child in children:
        child_path = (*path, key)
        if child_path in lines:
            first_line = lines[child_path]
            raise ScenarioError(f"{source}:{line}: {_dotted(child_path)}: duplicate key (first at line {first_line})")
        lines[child_path] = line
        lines.update(_key_lines(child, source, child_path, open_nodes))
    return lines


@dataclass
class _Origins:
    """Where each part of the raw data came from: a line of the file, or a `--set` override."""

    source: str
    key_lines: dict[_DataPath, int]
    overrides: list[tuple[_DataPath, str]] = field(default_factory=list)

    def describe(self, path: _DataPath) -> str:
        """`file:line` for `path`, or `file (--set ...)` when an override wrote it."""
        for override_path, override in reversed(self.overrides):
            if path[: len(override_path)] == override_path:
                return f"{self.source} (--set {override})"
        prefixes = (path[:length] for length in range(len(path), 0, -1))
        line = next((self.key_lines[prefix] for prefix in prefixes if prefix in self.key_lines), None)
        where = self.source if line is None else f"{self.source}:{line}"
        below = [override for override_path, override in self.overrides if override_path[: len(path)] == path]
        return f"{where} (after --set {below[-1]})" if below else where


def _expand_robot_preset(data: dict, origins: _Origins) -> None:
    """Replace a preset name under `robot` by a copy of the preset's explicit mapping."""
    robot = data.get("robot")
    if not isinstance(robot, str):
        return
    if robot not in ROBOT_PRESETS:
        raise ScenarioError(
            f"{origins.describe(('robot',))}: robot: unknown robot preset {robot!r}; expected a mapping or one of: "
            f"{', '.join(sorted(ROBOT_PRESETS))}"
        )
    data["robot"] = copy.deepcopy(ROBOT_PRESETS[robot])


def _apply_override(data: dict, override: str, source: str) -> _DataPath:
    """Apply one `path.to.field=VALUE` override to `data` in place; return the data path it set."""
    keys, value = _parse_override(override, source)
    container: Any = data
    resolved: list[str | int] = []
    for position, key in enumerate(keys):
        if isinstance(container, list):
            step: str | int = _list_index(key, container, resolved, override, source)
        elif isinstance(container, dict):
            step = key
        else:
            raise ScenarioError(
                f"{source}: --set {override}: cannot set {key!r} inside {_dotted(tuple(resolved))}, which is "
                f"{_describe_value(container)}, not a mapping or a list"
            )
        resolved.append(step)
        if position == len(keys) - 1:
            container[step] = value
        else:
            # An absent (or null) section becomes a new mapping, so `--set dlcc.method=bisect` asks for a search.
            if isinstance(container, dict) and container.get(step) is None:
                container[step] = {}
            container = container[step]
    return tuple(resolved)


def _parse_override(override: str, source: str) -> tuple[list[str], Any]:
    """The dotted keys and the YAML value of `path.to.field=VALUE`."""
    path_text, separator, value_text = override.partition("=")
    keys = path_text.strip().split(".")
    if not separator or not all(keys):
        raise ScenarioError(
            f"{source}: --set {override}: expected PATH=VALUE with a dotted PATH, e.g. payload.mass=2.0"
        )
    try:
        value, _ = _parse_yaml(value_text, "")
    except ScenarioError as error:
        problem = str(error).split(": ", 1)[-1].removeprefix("invalid YAML: ")
        raise ScenarioError(f"{source}: --set {override}: expected a YAML value after '=': {problem}") from None
    return keys, value


def _list_index(key: str, items: list, path: list, override: str, source: str) -> int:
    if key.isdigit() and int(key) < len(items):
        return int(key)
    raise ScenarioError(
        f"{source}: --set {override}: expected an index 0..{len(items) - 1} into {_dotted(tuple(path))} "
        f"(a list of {len(items)} items), found {key!r}"
    )


# ----------------------------------------------------------------------------------------------------------
# Validation messages
# ----------------------------------------------------------------------------------------------------------

_DISCRIMINATOR_KEYS = ("kind", "design")
_COMPARISONS = frozenset({"greater_than", "greater_than_equal", "less_than", "less_than_equal"})
_MAPPING_TYPES = frozenset({"model_type", "model_attributes_type", "dict_type"})
_LIST_TYPES = frozenset({"tuple_type", "list_type"})
_MISSING = object()


def _validation_message(error: ValidationError, data: dict, origins: _Origins) -> str:
    """One paragraph for a failed validation: the first two problems, and how many more there are."""
    problems = [_problem(details, data, origins) for details in error.errors() if not _is_echo(details)]
    message = problems[0] if len(problems) == 1 else f"{problems[0]}; also {problems[1]}"
    if len(problems) > 2:
        message += f" (and {len(problems) - 2} more)"
    return message


def _is_echo(details: Mapping[str, Any]) -> bool:
    """Whether an error only echoes item errors reported beside it.

    A list whose length was right (`_exact_count` checked it) is "too short" after validation only because
    some of its items failed, and those failures are reported on their own.
    """
    if details["type"] != "too_short" or not isinstance(details.get("input"), (list, tuple)):
        return False
    return len(details["input"]) >= details["ctx"]["min_length"]


def _problem(details: Mapping[str, Any], data: dict, origins: _Origins) -> str:
    """`file:line: field.path: expected ..., found ...` for one pydantic error."""
    path = _data_path(details["loc"], data)
    cause = details.get("ctx", {}).get("error")
    if isinstance(cause, _FieldError):
        path = (*path, *cause.path)  # already a data path: it holds no union tags
    if details["type"] in ("union_tag_invalid", "union_tag_not_found"):
        path = (*path, details["ctx"]["discriminator"].strip("'"))
    field_name = _dotted(path) or "top level"
    return f"{origins.describe(path)}: {field_name}: {_expectation(details)}"


def _data_path(location: Sequence[str | int], data: Any) -> _DataPath:
    """The path in the raw data of a pydantic error location, without the union tags pydantic inserts.

    A tagged union adds its tag to the location: the value of `kind`/`design` for the trajectory, disturbance
    and gains sections, or one of the `_one_or_six` tags for a value that may be one or six.
    """
    path: list[str | int] = []
    node = data
    tag_skipped_here = False
    for step in location:
        if isinstance(node, dict):
            is_tag = (step in _ONE_OR_SIX_TAGS and step not in node) or any(
                node.get(key) == step for key in _DISCRIMINATOR_KEYS
            )
            if is_tag and not tag_skipped_here:
                tag_skipped_here = True
                continue
            node = node.get(step, _MISSING)
        elif step in _ONE_OR_SIX_TAGS:
            continue
        elif isinstance(node, list) and isinstance(step, int) and 0 <= step < len(node):
            node = node[step]
        else:
            node = _MISSING
        path.append(step)
        tag_skipped_here = False
    return tuple(path)


def _expectation(details: Mapping[str, Any]) -> str:
    """What a pydantic error expected and what it found, in the user's terms."""
    kind, context = details["type"], details.get("ctx", {})
    if kind == "missing":
        return "required field is missing"
    if kind == "union_tag_not_found":
        return "required field is missing (it selects the kind of section)"
    if kind == "value_error":
        return str(context["error"])
    if kind == "union_tag_invalid":
        return f"expected one of {context['expected_tags']}, found {context['tag']!r}"
    if kind == "too_short":
        return f"expected at least {context['min_length']} items, found {context['actual_length']}"
    return f"{_expected(kind, details['msg'], context)}, found {_describe_value(details.get('input'))}"


def _expected(kind: str, message: str, context: Mapping[str, Any]) -> str:
    """`expected ...` for a pydantic error of type `kind`, rephrasing its message ("Input should be ...")."""
    if kind in _MAPPING_TYPES:
        return "expected a mapping"
    if kind in _LIST_TYPES:
        return "expected a list"
    if kind == "string_pattern_mismatch":
        return f"expected a string matching {context['pattern']}"
    qualifier = "a number " if kind in _COMPARISONS else ""
    return f"expected {qualifier}{message.removeprefix('Input should be ')}"


def _describe_value(value: Any) -> str:
    """A short rendering of a raw YAML value for an error message."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return f"{str(value).lower()} (a boolean)"
    if isinstance(value, str):
        return f"{value!r} (a string)"
    if isinstance(value, int) and abs(value) >= 10**40:
        return f"an integer of {len(str(abs(value)))} digits (too large for a float)"
    if isinstance(value, (int, float)):
        return repr(value)
    if isinstance(value, list):
        return f"a list of {len(value)} item{'' if len(value) == 1 else 's'}"
    if isinstance(value, dict):
        return "a mapping"
    return repr(value)[:60]


def _dotted(path: _DataPath) -> str:
    """`robot.cables[0].base_point` for ('robot', 'cables', 0, 'base_point')."""
    text = ""
    for step in path:
        text += f"[{step}]" if isinstance(step, int) else (f".{step}" if text else str(step))
    return text
