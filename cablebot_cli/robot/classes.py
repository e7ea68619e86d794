"""Robot classes: which of the six rigid-body coordinates a robot has, and what its geometry must satisfy.

Every class is the spatial model restricted to a subset of the coordinates X = (x, y, z, ψ, θ, φ) of frame F
(z down from the base plane). The restriction is exact because each class's geometry produces no force or moment
along the coordinates it drops: cables that meet at the centre of mass exert no moment (`point_mass`,
`planar_point`), and cables in the vertical x–z plane exert no force along y and no moment about x or z
(`planar`, `planar_point`). So a class's kinematics and dynamics are those of the spatial model evaluated with
the missing coordinates at zero, keeping the rows and columns of the coordinates it has (docs/model.md,
"Robot classes").

This module is light (no numpy): the scenario schema imports it.
"""

from __future__ import annotations

from dataclasses import dataclass

SPATIAL_DOF_NAMES: tuple[str, ...] = ("x", "y", "z", "roll", "pitch", "yaw")
"""The six coordinates of the spatial model, in the order of X."""

SPATIAL_DOF_UNITS: tuple[str, ...] = ("m", "m", "m", "rad", "rad", "rad")

Z_COORDINATE = 2
"""Index of z in X: every class has it (gravity acts along +z)."""
PITCH_COORDINATE = 4
"""Index of the pitch θ in X; |θ| → 90° is the singularity of the Euler-angle coordinates."""


@dataclass(frozen=True)
class RobotClass:
    """A robot class: the coordinates it keeps (indices into X) and the geometry it requires."""

    name: str
    coordinates: tuple[int, ...]
    """Indices into X = (x, y, z, ψ, θ, φ) of the class's DOFs, in order."""
    point_attachments: bool
    """Every cable attaches at the centre of mass (b_i = 0): no rotational DOF."""
    planar: bool
    """Every point lies in the vertical plane y = 0 of frame F, and the platform only pitches about y."""
    description: str

    @property
    def dof_count(self) -> int:
        """n, the number of DOFs."""
        return len(self.coordinates)

    @property
    def dof_names(self) -> tuple[str, ...]:
        return tuple(SPATIAL_DOF_NAMES[index] for index in self.coordinates)

    @property
    def dof_units(self) -> tuple[str, ...]:
        return tuple(SPATIAL_DOF_UNITS[index] for index in self.coordinates)

    @property
    def translational_count(self) -> int:
        """How many of the DOFs are positions; they come first, the angles after them."""
        return sum(1 for index in self.coordinates if index < 3)

    @property
    def z_slot(self) -> int:
        """Position of z in the class's DOF vector."""
        return self.coordinates.index(Z_COORDINATE)

    @property
    def pitch_slot(self) -> int:
        """Position of the pitch in the class's DOF vector, −1 when the class has none."""
        return self.coordinates.index(PITCH_COORDINATE) if PITCH_COORDINATE in self.coordinates else -1


ROBOT_CLASSES: dict[str, RobotClass] = {
    robot_class.name: robot_class
    for robot_class in (
        RobotClass(
            "spatial",
            (0, 1, 2, 3, 4, 5),
            point_attachments=False,
            planar=False,
            description="a rigid platform in space: x, y, z, roll, pitch, yaw (at least 6 cables)",
        ),
        RobotClass(
            "point_mass",
            (0, 1, 2),
            point_attachments=True,
            planar=False,
            description="a point mass in space: x, y, z; every cable attaches at the centre of mass (at least 3 cables)",
        ),
        RobotClass(
            "planar",
            (0, 2, 4),
            point_attachments=False,
            planar=True,
            description="a rigid platform in the vertical x-z plane: x, z, pitch (at least 3 cables)",
        ),
        RobotClass(
            "planar_point",
            (0, 2),
            point_attachments=True,
            planar=True,
            description="a point mass in the vertical x-z plane: x, z (at least 2 cables)",
        ),
    )
}
"""The robot classes by scenario name (`robot.kind`)."""
