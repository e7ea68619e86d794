"""Warnings for scenarios that are valid but probably not what their author meant.

Each warning names the field and says what to check; none changes the exit code. They catch values in the
wrong unit (millimetres for metres, degrees for radians), anchors given in a z-up frame, a start far from the
cables, and a `sign` switching function with a time step too coarse for it.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence

from cablebot_cli.scenario import Scenario

MAX_PLAUSIBLE_LENGTH_M = 50.0
"""Lengths beyond this (m) are more likely millimetres than a cable robot."""
MAX_PLAUSIBLE_ANGLE_RAD = 2.0 * math.pi
"""Angles beyond a full turn (rad) are more likely degrees."""
SIGN_SWITCHING_MAX_STEP_S = 2e-4
"""Largest time step at which `sign` switching is usable (docs/model.md §4.1 [R8])."""
_DOF_ANGLES = ((3, "roll ψ"), (4, "pitch θ"), (5, "yaw φ"))


def _poses(scenario: Scenario) -> Iterator[tuple[str, Sequence[float]]]:
    """Every pose the scenario gives, by its dotted field path, as the full X (x, y, z, ψ, θ, φ): a robot class's
    pose with the coordinates it lacks at zero."""
    coordinates = scenario.robot_class.coordinates

    def full(pose: Sequence[float]) -> tuple[float, ...]:
        values = [0.0] * 6
        for value, coordinate in zip(pose, coordinates):
            values[coordinate] = value
        return tuple(values)

    trajectory = scenario.trajectory
    if trajectory.kind == "set_point":
        yield "trajectory.start", full(trajectory.start)
        yield "trajectory.target", full(trajectory.target)
    elif trajectory.kind == "waypoints":
        for index, waypoint in enumerate(trajectory.waypoints):
            yield f"trajectory.waypoints[{index}].pose", full(waypoint.pose)
    else:
        yield "trajectory.center", (*trajectory.center, 0.0, 0.0, 0.0)
    if scenario.simulation.initial_pose is not None:
        yield "simulation.initial_pose", full(scenario.simulation.initial_pose)


def _length_warnings(scenario: Scenario) -> Iterator[str]:
    robot = scenario.robot
    if robot.frame_height > MAX_PLAUSIBLE_LENGTH_M:
        yield (
            f"robot.frame_height: {robot.frame_height:g} m is implausibly tall for a cable robot; lengths are in "
            "metres (a height in millimetres?)"
        )
    for index, cable in enumerate(robot.cables):
        for name in ("base_point", "platform_point"):
            point = getattr(cable, name)
            if max(abs(coordinate) for coordinate in point) > MAX_PLAUSIBLE_LENGTH_M:
                yield (
                    f"robot.cables[{index}].{name}: {list(point)} has a coordinate beyond {MAX_PLAUSIBLE_LENGTH_M:g} m; "
                    "lengths are in metres (millimetres?)"
                )
                return  # one warning for the geometry is enough
    for field, pose in _poses(scenario):
        if max(abs(coordinate) for coordinate in pose[:3]) > MAX_PLAUSIBLE_LENGTH_M:
            yield f"{field}: position {list(pose[:3])} lies beyond {MAX_PLAUSIBLE_LENGTH_M:g} m; lengths are in metres"


def _angle_warnings(scenario: Scenario) -> Iterator[str]:
    for field, pose in _poses(scenario):
        for index, name in _DOF_ANGLES:
            if len(pose) > index and abs(pose[index]) > MAX_PLAUSIBLE_ANGLE_RAD:
                yield f"{field}: {name} = {pose[index]:g} rad is more than a full turn; angles are in radians (degrees?)"


def _frame_warnings(scenario: Scenario) -> Iterator[str]:
    """Anchors below the platform: in frame F z points down, so exit points usually sit at z ≈ 0, above it."""
    start_z = min(pose[2] for _, pose in _poses(scenario))
    below = [index + 1 for index, cable in enumerate(scenario.robot.cables) if cable.base_point[2] >= start_z]
    if below:
        yield (
            f"robot.cables: the base_point of cable(s) {', '.join(map(str, below))} lies at or below the platform "
            f"(z ≥ {start_z:g} m in frame F, where z points down from the base plane): those cables would push, not "
            "pull. Check that the anchors are not given in a z-up frame (a z-up file needs frame: z_up, docs/model.md "
            "§1.1)"
        )


def _workspace_warnings(scenario: Scenario) -> Iterator[str]:
    """A position horizontally outside every anchor (beyond the farthest exit point) cannot be held by cables."""
    reach = max(math.hypot(cable.base_point[0], cable.base_point[1]) for cable in scenario.robot.cables)
    for field, pose in _poses(scenario):
        if math.hypot(pose[0], pose[1]) > reach:
            yield (
                f"{field}: the position ({pose[0]:g}, {pose[1]:g}) m lies horizontally outside every cable exit point "
                f"(farthest {reach:.3g} m from the origin), where cables cannot hold the platform; check the pose "
                "and the frame (origin at the base centroid, docs/model.md §1.1)"
            )


def _step_warnings(scenario: Scenario) -> Iterator[str]:
    controller, time_step = scenario.controller, scenario.simulation.time_step
    if controller.feedback_law == "smc" and controller.switching == "sign" and time_step > SIGN_SWITCHING_MAX_STEP_S:
        yield (
            f"simulation.time_step: {time_step:g} s is too large for switching: sign, which needs a time step of at "
            f"most {SIGN_SWITCHING_MAX_STEP_S:g} s (it chatters, and the results depend on the step); use a smaller "
            "time_step or switching: sat"
        )


def plausibility_warnings(scenario: Scenario) -> list[str]:
    """Every warning for `scenario`, each `field: what looks wrong; what to check`."""
    checks = (_length_warnings, _angle_warnings, _frame_warnings, _workspace_warnings, _step_warnings)
    return [warning for check in checks for warning in check(scenario)]
