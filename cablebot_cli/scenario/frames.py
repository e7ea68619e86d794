"""The input frame of a scenario file: with `frame: z_up` every frame-dependent value is converted to frame F.

Frame F (docs/model.md §1.1): origin at the base centroid, z down, the floor at z = H = `robot.frame_height`.
Frame U of `frame: z_up`: origin on the floor below the base centroid, x as in F, z up, right-handed. The map U → F
is the rotation Rx(π) about x and the floor offset H along z:

* a point of the base, a position and a circle's centre: (x, y, z) → (x, −y, H − z);
* a point in the platform's body frame (`platform_point`), which is turned the same way: (x, y, z) → (x, −y, −z);
* angles: R_F = Rx(π)·R_U·Rx(π), and Rx(π) turns Rz(a) into Rz(−a), Ry(b) into Ry(−b) and leaves Rx(c), so
  (ψ, θ, φ) → (ψ, −θ, −φ);
* velocities and signed per-DOF quantities (the acceleration disturbance's amplitude): (x, −y, −z, ψ, −θ, −φ)
  with no offset, for the DOFs the robot class has;
* a circle's `sense` is flipped: mirroring y (or z) reverses the turn, so the robot follows the circle as drawn;
* magnitudes do not change: gains, weights, bounds, tolerances, inertias, masses, H and g.

Why the conversion works on the validated model (a wrap validator of `Scenario` calls it) and not on the raw
mapping: validation first runs in the file's frame, so every message names the field and quotes the value as the
file has it — and every check made there holds in both frames (0 < z < H, |θ| < max_pitch, y = 0 of a planar
robot, the rank and distinctness of the anchors are invariant under the map). Only a validated model knows the
robot class's DOFs and the counts of its per-DOF lists. The converted values are then validated again as frame F,
and because this is part of validating a `Scenario`, no `Scenario` ever holds z-up values, however it is built.

A robot preset is defined in F and is not converted, except the components that a `--set` override wrote after
the preset was expanded; the loader says which through the validation context key `GIVEN_IN_FRAME_F`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any, Literal

from cablebot_cli.robot.classes import Z_COORDINATE
from cablebot_cli.scenario.fields import broadcast
from cablebot_cli.scenario.origins import DataPath

if TYPE_CHECKING:
    from cablebot_cli.scenario.model import Scenario

InputFrame = Literal["z_down", "z_up"]
"""The frame a scenario file is written in: z_down = frame F itself, z_up = frame U."""

GIVEN_IN_FRAME_F = "given_in_frame_f"
"""Validation-context key: a predicate on data paths, true for a value already in F (a robot preset's)."""

_SIGNS_U_TO_F = (1.0, -1.0, -1.0, 1.0, -1.0, -1.0)
"""Sign of each coordinate of X = (x, y, z, ψ, θ, φ) under the map U → F."""
_FLIPPED_SENSE = {"positive": "negative", "negative": "positive"}


def z_up_rule(frame_height_m: float | None = None) -> str:
    """The map U → F in one line, with the frame height in m (or the symbol H when None)."""
    height = "H" if frame_height_m is None else f"{frame_height_m:g}"
    return (
        f"base points, positions and the circle centre (x, −y, {height} − z), platform points (x, −y, −z), "
        "angles (ψ, −θ, −φ), velocities and the acceleration amplitude (x, −y, −z, ψ, −θ, −φ), "
        "circle sense flipped"
    )


def scenario_data_in_frame_f(scenario: Scenario, given_in_frame_f: Callable[[DataPath], bool]) -> dict[str, Any]:
    """The data of a scenario validated in frame U, converted to frame F and marked `frame: z_down`.

    `given_in_frame_f(path)` is true for a value (a robot preset's point coordinate) that is already in F.
    """
    data = scenario.model_dump(mode="json")
    height_m = scenario.robot.frame_height
    coordinates = scenario.robot_class.coordinates
    for index, cable in enumerate(data["robot"]["cables"]):
        for name, offset_m in (("base_point", height_m), ("platform_point", 0.0)):
            path = ("robot", "cables", index, name)
            cable[name] = [
                value if given_in_frame_f((*path, axis)) else _to_f(value, axis, offset_m)
                for axis, value in enumerate(cable[name])
            ]
    trajectory = data["trajectory"]
    if trajectory["kind"] == "circle":
        trajectory["center"] = _point_to_f(trajectory["center"], height_m)
        trajectory["sense"] = _FLIPPED_SENSE[trajectory["sense"]]
    elif trajectory["kind"] == "set_point":
        trajectory["start"] = _pose_to_f(trajectory["start"], coordinates, height_m)
        trajectory["target"] = _pose_to_f(trajectory["target"], coordinates, height_m)
    else:
        for waypoint in trajectory["waypoints"]:
            waypoint["pose"] = _pose_to_f(waypoint["pose"], coordinates, height_m)
    disturbance = data["disturbance"]
    if disturbance["kind"] == "acceleration":
        amplitude = broadcast(disturbance["amplitude"], len(coordinates))
        disturbance["amplitude"] = _pose_to_f(amplitude, coordinates, 0.0)
    simulation = data["simulation"]
    if simulation["initial_pose"] is not None:
        simulation["initial_pose"] = _pose_to_f(simulation["initial_pose"], coordinates, height_m)
    if simulation["initial_velocity"] is not None:
        simulation["initial_velocity"] = _pose_to_f(simulation["initial_velocity"], coordinates, 0.0)
    data["frame"] = "z_down"
    return data


def _to_f(value: float, coordinate: int, z_offset_m: float) -> float:
    """Coordinate `coordinate` (0..5) of X of a U value, in F; `z_offset_m` is H for a position and 0 for a body
    point, a velocity or an acceleration."""
    offset = z_offset_m if coordinate == Z_COORDINATE else 0.0
    # offset + (−1)·0.0 is +0.0, so a zero stays a plain zero in the echo instead of −0.0.
    return offset + _SIGNS_U_TO_F[coordinate] * value


def _point_to_f(point: Sequence[float], z_offset_m: float) -> list[float]:
    """A point (x, y, z), m, in F."""
    return [_to_f(value, axis, z_offset_m) for axis, value in enumerate(point)]


def _pose_to_f(values: Sequence[float], coordinates: Sequence[int], z_offset_m: float) -> list[float]:
    """A class's per-DOF values (n,) in F; `coordinates` are the class's indices into X."""
    return [_to_f(value, coordinate, z_offset_m) for value, coordinate in zip(values, coordinates)]
