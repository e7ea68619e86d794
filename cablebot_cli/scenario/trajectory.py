"""The trajectory section: a Table 1 circle, point-to-point regulation, or a path through waypoints."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Annotated, Literal, Union

from pydantic import Field, field_validator

from cablebot_cli.scenario.fields import FieldError, NonNegativeFloat, Point3, PositiveFloat, Pose, Section


class CircleTrajectory(Section):
    """Table 1: one turn of a circle, rest to rest, phase ϑ(t) accelerating then decelerating, angles at zero."""

    kind: Literal["circle"] = Field("circle", description="Selects the Table 1 circle.")
    center: Point3 = Field(
        (0.0, 0.0, 0.45),
        description="Centre of the circle in frame F (z down [R1]), m. With frame: z_up in the z-up frame, converted "
        "as (x, −y, H − z).",
    )
    radius: PositiveFloat = Field(0.05, description="Radius ρ of the circle, m.")
    duration: PositiveFloat = Field(8.0, description="Time for the full turn, s.")
    plane: Literal["xy", "xz"] = Field(
        "xy",
        description="Plane of the circle: xy = horizontal (x = ρ cos ϑ, y = ρ sin ϑ about the centre, Table 1); "
        "xz = vertical (x = ρ cos ϑ, z = ρ sin ϑ), the one a planar robot can follow.",
    )
    sense: Literal["positive", "negative"] = Field(
        "positive",
        description="Sense of the turn: positive = ϑ turns from +x towards +y (plane xy) or +z (plane xz); "
        "negative = the mirror image, y = −ρ sin ϑ (or z = −ρ sin ϑ) about the centre. With frame: z_up it is read "
        "in the z-up frame and flipped on conversion, so the robot follows the circle as drawn (docs/model.md "
        "§1.1).",
    )

    def _key_poses(self) -> Iterator[tuple[tuple[str, ...], tuple[float, ...]]]:
        # Zero angles throughout; a vertical circle reaches z ± ρ, a horizontal one stays at the centre's z.
        reach = self.radius if self.plane == "xz" else 0.0
        for offset in (-reach, reach):
            x, y, z = self.center
            yield ("center",), (x, y, z + offset, 0.0, 0.0, 0.0)


class SetPointTrajectory(Section):
    """Point-to-point regulation (docs/model.md §5): start at rest at `start`, constant reference `target`."""

    kind: Literal["set_point"] = Field("set_point", description="Selects point-to-point regulation.")
    start: Pose = Field(
        description="Initial pose X(0) in frame F (z down [R1]), one value per DOF of the robot class (spatial: "
        "x, y, z in m, ψ, θ, φ in rad). With frame: z_up in the z-up frame, converted as "
        "(x, −y, H − z, ψ, −θ, −φ)."
    )
    target: Pose = Field(
        description="Constant reference pose X_d in frame F, one value per DOF of the robot class. With "
        "frame: z_up in the z-up frame, converted as (x, −y, H − z, ψ, −θ, −φ)."
    )
    duration: PositiveFloat = Field(description="Simulated time, s (docs/model.md §5 uses 15 s).")

    def _key_poses(self) -> Iterator[tuple[tuple[str, ...], tuple[float, ...]]]:
        yield ("start",), self.start
        yield ("target",), self.target


class Waypoint(Section):
    """A pose the reference passes through at rest."""

    time: NonNegativeFloat = Field(description="Time at which the reference is at rest at `pose`, s.")
    pose: Pose = Field(
        description="Pose in frame F (z down [R1]), one value per DOF of the robot class (spatial: x, y, z in m, "
        "ψ, θ, φ in rad). With frame: z_up in the z-up frame, converted as (x, −y, H − z, ψ, −θ, −φ)."
    )


class WaypointTrajectory(Section):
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
            raise FieldError((0, "time"), f"expected the first waypoint at time 0 s, found {waypoints[0].time} s")
        for index in range(1, len(waypoints)):
            if waypoints[index].time <= waypoints[index - 1].time:
                raise FieldError(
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
