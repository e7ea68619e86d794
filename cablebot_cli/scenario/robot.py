"""The robot sections: cables, platform, motors, the robot and the checks of its geometry, and the payload."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Literal

import numpy as np
from pydantic import Field, StrictBool, model_validator

from cablebot_cli.robot.classes import ROBOT_CLASSES, RobotClass
from cablebot_cli.scenario.fields import (
    MAX_CABLES,
    FieldError,
    NonNegativeFloat,
    Point3,
    PositiveFloat,
    PrincipalInertia,
    Section,
    capped_list,
    one_or_each,
)

_GEOMETRY_TOLERANCE_M = 1e-9
"""Points closer than this (m) to a line, or to each other, count as on it / the same point."""


class Cable(Section):
    """One cable: where it leaves the base and where it attaches to the platform."""

    base_point: Point3 = Field(
        description="Exit point A_i of the cable on the base, in frame F (z down from the base plane [R1]), m. With "
        "frame: z_up in the z-up frame (floor at z = 0), converted as (x, −y, H − z); a preset's points are in F."
    )
    platform_point: Point3 = Field(
        description="Attachment point b_i on the platform, in the body frame relative to the centre of mass, m. With "
        "frame: z_up in a z-up body frame, converted as (x, −y, −z)."
    )


class Platform(Section):
    """The moving platform (end-effector) without payload."""

    mass: PositiveFloat = Field(description="Platform mass m, kg.")
    inertia: PrincipalInertia | None = Field(
        None,
        description="Principal inertia (Ixx, Iyy, Izz) about the centre of mass in the body frame, kg·m² [R5]; "
        "required for the classes that rotate (spatial, planar: only Iyy enters), unused by point masses.",
    )


class Motor(Section):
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


CableList = capped_list(Cable, MAX_CABLES, "cables")
"""The cables; `Robot` checks that there are at least as many as its class has DOFs."""
MotorSpec = one_or_each(Motor, MAX_CABLES, "motors (one per cable, in cable order)")
"""One motor shared by all cables, or one per cable in cable order."""


class Robot(Section):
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
            raise FieldError(
                ("cables",),
                f"expected at least {robot_class.dof_count} cables for a {self.kind} robot "
                f"({', '.join(robot_class.dof_names)}), got {self.cable_count}",
            )
        if self.platform.inertia is None and not robot_class.point_attachments:
            raise FieldError(
                ("platform", "inertia"),
                f"required field is missing: a {self.kind} robot rotates, so its platform needs (Ixx, Iyy, Izz)",
            )
        if isinstance(self.motors, tuple) and len(self.motors) != self.cable_count:
            raise FieldError(
                ("motors",),
                f"expected a list of exactly {self.cable_count} motors (one per cable, in cable order), got "
                f"{len(self.motors)}; one motor shared by all cables is written as a mapping, not a list",
            )
        for index, cable in enumerate(self.cables):
            if robot_class.point_attachments and any(abs(value) > _GEOMETRY_TOLERANCE_M for value in cable.platform_point):
                raise FieldError(
                    ("cables", index, "platform_point"),
                    f"expected [0, 0, 0] for a {self.kind} robot (every cable attaches at the centre of mass), "
                    f"found {list(cable.platform_point)}",
                )
            for point_name in ("base_point", "platform_point") if robot_class.planar else ():
                point = getattr(cable, point_name)
                if abs(point[1]) > _GEOMETRY_TOLERANCE_M:
                    raise FieldError(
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
                raise FieldError(
                    ("cables",),
                    f"degenerate geometry: expected the {point_name} entries to span a plane, found them {shape}",
                )
        return self

    @model_validator(mode="after")
    def _check_cables_distinct(self) -> Robot:
        for later in range(len(self.cables)):
            for earlier in range(later):
                if _same_cable(self.cables[earlier], self.cables[later]):
                    raise FieldError(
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


class Payload(Section):
    """The payload carried by the plant (the controller knows it only with model_mass = known_payload)."""

    mass: NonNegativeFloat = Field(0.0, description="Payload mass m_p, kg; the plant's mass is platform.mass + m_p.")
    inertia_scaling: StrictBool = Field(
        False,
        description="Scale the platform inertia by (m + m_p)/m. When false the payload is a point mass at the "
        "centre of mass and leaves the inertia unchanged.",
    )
