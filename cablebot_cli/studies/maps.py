"""Workspace maps: the map file (a base scenario and its `workspace` section), its grid of poses, and the run.

A map file names a base scenario, like a sweep file, and says which poses to visit and what to compute there:

    name: icasbot_capacity            # map name: results/<name>.map.h5 by default
    description: free text
    base: ../scenarios/icasbot_p2p.yaml   # relative to the map file
    set: {payload.mass: 0.0}          # fixed overrides of the base, as --set (optional)
    workspace:
      axes:                           # 1 to 3 of the class's DOFs, all positions or all angles; C order, last fastest
        x: {linspace: [-0.3, 0.3, 25]}    # [start, stop, count]
        y: {range: [-0.3, 0.3, 0.025]}    # [start, stop, step], stop included when on the grid
        z: {values: [0.1, 0.45, 1.1]}
      pose: [0, 0, 0.45, 0, 0, 0]     # the DOFs the axes do not vary (default: the scenario's start pose)
      payloads: [0.0, 2.0, 5.0]       # static feasibility and tensions for these payloads [kg] (default none)
      capacity: true                  # the static capacity (capacity.py), default true
      condition: true                 # cond(S_j), default true
      chunk_size: 500                 # poses per block-diagonal LP task

Per pose: the static capacity (the largest payload the motors hold at rest, a linear program), cond(S_j) as the
monitors define it, and for each payload the scenario's own tension distribution at rest (`statics`): the
tensions, whether they lie within their bounds, and the cable whose bound the distribution could not meet. The
capacity LPs go in chunks to the executor (in this process, or a Dask cluster with `--scheduler`); the
Jacobians and the statics are computed here, with the compiled kinematics.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import numpy as np
from pydantic import Field, StrictStr, model_validator

from cablebot_cli.errors import InputError
from cablebot_cli.input_kinds import MAP, other_kind_message
from cablebot_cli.scenario import Scenario, load_scenario
from cablebot_cli.scenario.fields import FieldError, Section, exact_count
from cablebot_cli.scenario.origins import Origins
from cablebot_cli.studies.description import SPACING_DIGITS, FieldPath, Spacing, override_text
from cablebot_cli.studies.description_files import read_description_file, validate_description
from cablebot_cli.summary import SummaryRow

if TYPE_CHECKING:
    from cablebot_cli.kernel_arrays import RobotArrays

MAP_SUFFIX = ".map.h5"
DEFAULT_MAP_DIRECTORY = Path("results")
MAX_MAP_POINTS = 2_000_000
"""Most poses in one map (its arrays, one payload's tensions included, stay below a few hundred MB)."""

ProgressCallback = Callable[[int, int, str], None]
"""progress(done, total, description)."""
Steps = Annotated[tuple[float, float, float], exact_count(3, "values [start, stop, step]")]
"""[start, stop, step] of an axis given by its step."""


class MapAxis(Section):
    """One axis of the grid: its values, given as a list, a count or a step."""

    values: list[float] | None = Field(None, min_length=1, description="The values [m or rad].")
    linspace: Spacing | None = Field(None, description="[start, stop, count], evenly spaced.")
    range: Steps | None = Field(
        None, description="[start, stop, step]: start, start + step, ... up to stop (included when on the grid)."
    )

    @model_validator(mode="after")
    def _one_spacing(self) -> MapAxis:
        given = [name for name in ("values", "linspace", "range") if getattr(self, name) is not None]
        if len(given) != 1:
            raise ValueError(f"give exactly one of values, linspace, range (found {', '.join(given) or 'none'})")
        if self.linspace is not None and self.linspace[2] < 1:
            raise FieldError(("linspace",), "the count must be at least 1")
        if self.range is not None:
            start, stop, step = self.range
            if not step > 0 or stop < start:
                raise FieldError(("range",), "expected [start, stop, step] with step > 0 and stop >= start")
        if not np.all(np.isfinite(self.points())):
            raise ValueError("the values must be finite numbers")
        if self.points().size > MAX_MAP_POINTS:
            raise ValueError(f"more than {MAX_MAP_POINTS} values")
        return self

    def points(self) -> np.ndarray:
        """The axis values in order [m or rad]."""
        if self.values is not None:
            return np.array(self.values, dtype=float)
        if self.linspace is not None:
            start, stop, count = self.linspace
            spaced = np.linspace(start, stop, count)
        else:
            start, stop, step = self.range
            # The tolerance keeps a stop that lies on the grid despite rounding (0.1 + 10 × 0.1 = 1.1).
            spaced = start + step * np.arange(math.floor((stop - start) / step + 1e-9) + 1)
        # Rounded as a sweep's spacings are, so that the grid holds the values a user would type (0.3, not
        # 0.30000000000000004) and `sel(x=0.3)` finds them.
        return np.array([float(f"{value:.{SPACING_DIGITS}g}") for value in spaced])


class WorkspaceSection(Section):
    """The `workspace` section of a map file (see the module docstring)."""

    axes: dict[str, MapAxis] = Field(min_length=1, max_length=3, description="DOF name → its values.")
    pose: list[Annotated[float, Field(allow_inf_nan=False)]] | None = Field(
        None, description="The fixed DOFs (one value per DOF of the class) [m, rad]."
    )
    payloads: list[Annotated[float, Field(ge=0.0, allow_inf_nan=False)]] = Field(
        default_factory=list, description="Payloads [kg] at which static feasibility and the tensions are mapped."
    )
    capacity: bool = Field(True, description="Map the static capacity [kg].")
    condition: bool = Field(True, description="Map cond(S_j).")
    # 500 is capacity.DEFAULT_CHUNK_POSES, spelled out so that reading a map file does not load the physics.
    chunk_size: int = Field(500, ge=1, le=100_000, description="Poses per capacity LP task.")

    @model_validator(mode="after")
    def _payloads_and_output(self) -> WorkspaceSection:
        if len(set(self.payloads)) != len(self.payloads):
            raise FieldError(("payloads",), "a payload is listed twice")
        if not (self.capacity or self.condition or self.payloads):
            raise ValueError("nothing to compute: set capacity or condition true, or list payloads")
        return self


class MapDescription(Section):
    """The map file (see the module docstring)."""

    name: StrictStr = Field(pattern=r"^[A-Za-z0-9_.-]+$")
    description: StrictStr = ""
    base: StrictStr = Field(description="Base scenario file, relative to the map file.")
    set: dict[FieldPath, Any] = Field(default_factory=dict, description="Fixed overrides of the base scenario.")
    workspace: WorkspaceSection


@dataclass(frozen=True)
class WorkspaceMap:
    """A map file read and checked against its scenario: the grid (axis names and values), the fixed pose."""

    path: Path
    text: str  # the map file as written (stored in the map file)
    description: MapDescription
    scenario: Scenario  # the base scenario with the map's fixed `set` applied
    axis_names: tuple[str, ...]  # DOF names of the axes, in grid order
    axis_values: tuple[np.ndarray, ...]  # each (k_a,) [m or rad]
    fixed_pose: np.ndarray  # (n,) the DOFs the axes do not vary [m, rad]

    @property
    def grid_shape(self) -> tuple[int, ...]:
        return tuple(values.size for values in self.axis_values)

    @property
    def point_count(self) -> int:
        return math.prod(self.grid_shape)

    @property
    def angular(self) -> bool:
        """The axes are angles (a grid of orientations at a fixed position) rather than positions."""
        return self.axis_names[0] in ("roll", "pitch", "yaw")

    def poses(self) -> np.ndarray:
        """Every pose of the grid (P, n) in C order of the axes (last fastest), frame F [m, rad]."""
        dof_names = self.scenario.robot_class.dof_names
        poses = np.tile(self.fixed_pose, (self.point_count, 1))
        for name, values in zip(self.axis_names, np.meshgrid(*self.axis_values, indexing="ij")):
            poses[:, dof_names.index(name)] = values.ravel()
        return poses


def read_map(path: str | Path) -> WorkspaceMap:
    """Read a map file, load its base scenario and check the grid against the robot; InputError naming the file
    and the field on any problem."""
    source = Path(path)
    map_file = read_description_file(source, "map file")
    if not isinstance(map_file.data, dict):
        raise InputError(f"{source}: expected a mapping with name, base and workspace")
    if (other_kind := other_kind_message(map_file.data, str(source), MAP)) is not None:
        raise InputError(other_kind)
    description = validate_description(MapDescription, map_file)
    fixed = [override_text(field, value) for field, value in description.set.items()]
    try:
        scenario = load_scenario((source.parent / description.base).resolve(), fixed)
    except InputError as error:
        raise InputError(f"{map_file.origins.describe(('base',))}: base scenario: {error}") from None
    section = description.workspace
    origins = map_file.origins
    axis_names, fixed_pose = _check_axes(origins, section, scenario), _fixed_pose(origins, section, scenario)
    workspace_map = WorkspaceMap(
        path=source,
        text=map_file.text,
        description=description,
        scenario=scenario,
        axis_names=axis_names,
        axis_values=tuple(section.axes[name].points() for name in axis_names),
        fixed_pose=fixed_pose,
    )
    if workspace_map.point_count > MAX_MAP_POINTS:
        raise InputError(
            f"{origins.field(('workspace', 'axes'))}: {workspace_map.point_count} poses; at most "
            f"{MAX_MAP_POINTS}"
        )
    return workspace_map


def _check_axes(origins: Origins, section: WorkspaceSection, scenario: Scenario) -> tuple[str, ...]:
    """The axis names, checked: DOFs of the robot class, all positions or all angles, z inside the frame (an
    error names the line of the map file, `origins`)."""
    robot_class = scenario.robot_class
    for name in section.axes:
        if name not in robot_class.dof_names:
            raise InputError(
                f"{origins.field(('workspace', 'axes', name))}: not a DOF of a {scenario.robot.kind} robot; expected "
                f"one of {', '.join(robot_class.dof_names)}"
            )
    positions = [name for name in section.axes if robot_class.dof_names.index(name) < robot_class.translational_count]
    if positions and len(positions) != len(section.axes):
        raise InputError(
            f"{origins.field(('workspace', 'axes'))}: a map varies positions at a fixed orientation or orientations "
            f"at a fixed position; found both ({', '.join(section.axes)})"
        )
    if "z" in section.axes:
        z_values = section.axes["z"].points()
        height = scenario.robot.frame_height
        if not np.all((z_values > 0.0) & (z_values < height)):
            raise InputError(
                f"{origins.field(('workspace', 'axes', 'z'))}: every z must lie inside the frame, 0 < z < "
                f"{height:g} m (z is down from the base plane); found {z_values.min():g} to {z_values.max():g} m"
            )
    return tuple(section.axes)


def _fixed_pose(origins: Origins, section: WorkspaceSection, scenario: Scenario) -> np.ndarray:
    """The pose of the DOFs the axes do not vary: `workspace.pose`, or the scenario's start pose (an error names
    the line of the map file, `origins`)."""
    from cablebot_cli.simulator import reference_samples, start_pose

    robot_class = scenario.robot_class
    if section.pose is None:
        return start_pose(scenario, reference_samples(scenario, np.zeros(1)))
    if len(section.pose) != robot_class.dof_count:
        raise InputError(
            f"{origins.field(('workspace', 'pose'))}: expected {robot_class.dof_count} values "
            f"({', '.join(robot_class.dof_names)}) for a {scenario.robot.kind} robot, got {len(section.pose)}"
        )
    pose = np.array(section.pose, dtype=float)
    z = pose[robot_class.z_slot]
    if "z" not in section.axes and not 0.0 < z < scenario.robot.frame_height:
        raise InputError(f"{origins.field(('workspace', 'pose'))}: z = {z:g} m is outside the "
                         f"frame (0 < z < {scenario.robot.frame_height:g} m)")
    return pose


# ---------------------------------------------------------------------------------------------------
# Running a map
# ---------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class MapResult:
    """The figures of every pose of a map, on its grid G = grid_shape (k payloads, m cables; NaN where not
    computed). Poses are in C order of the axes, as `WorkspaceMap.poses`."""

    capacity: np.ndarray | None  # G, static capacity [kg]; NaN where no payload ≥ −m can be held
    condition: np.ndarray | None  # G, cond(S_j)
    payloads: np.ndarray  # (k,) [kg]
    feasible: np.ndarray  # (k, *G) bool: the distribution's tensions at rest lie within their bounds
    tension: np.ndarray  # (k, *G, m) [N], the tensions of the scenario's distribution at rest
    binding_cable: np.ndarray  # (k, *G) int, 1-based cable that makes the pose infeasible (`limiting_cable`), 0 none
    wall_seconds: float


def compute_map(
    workspace_map: WorkspaceMap, *, scheduler: str | None = None, progress: ProgressCallback | None = None
) -> MapResult:
    """Compute every figure the map's `workspace` section asks for, at every pose of its grid.

    The capacity LPs run in chunks of `chunk_size` poses: in this process, or with `scheduler` (a Dask address
    or scheduler file) on that cluster; the result does not depend on where they ran.
    """
    from cablebot_cli.capacity import jacobian_conditions, jacobians
    from cablebot_cli.simulator import robot_arrays

    started = time.perf_counter()
    section, scenario = workspace_map.description.workspace, workspace_map.scenario
    shape, poses = workspace_map.grid_shape, workspace_map.poses()
    robot = robot_arrays(scenario)
    jacobian_stack = jacobians(robot, poses)
    capacity = _capacities(workspace_map, robot, jacobian_stack, scheduler, progress) if section.capacity else None
    condition = jacobian_conditions(jacobian_stack).reshape(shape) if section.condition else None
    feasible, tension, binding = _statics(workspace_map, robot, poses, progress)
    return MapResult(
        capacity=None if capacity is None else capacity.reshape(shape),
        condition=condition,
        payloads=np.array(section.payloads, dtype=float),
        feasible=feasible.reshape((len(section.payloads), *shape)),
        tension=tension.reshape((len(section.payloads), *shape, robot.base_points.shape[0])),
        binding_cable=binding.reshape((len(section.payloads), *shape)),
        wall_seconds=time.perf_counter() - started,
    )


def _capacities(workspace_map: WorkspaceMap, robot: RobotArrays, jacobian_stack: np.ndarray, scheduler: str | None,
                progress: ProgressCallback | None) -> np.ndarray:
    """The static capacity (P,) [kg] of every pose, chunk by chunk, in this process or on a Dask cluster."""
    from cablebot_cli.capacity import capacity_of_jacobians, tension_bounds
    from cablebot_cli.statics import EquilibriumOptions

    lower, upper = tension_bounds(robot, EquilibriumOptions.of(workspace_map.scenario).min_tension)
    constants = (robot.z_slot, robot.gravity, workspace_map.scenario.robot.platform.mass, lower, upper)
    chunk = workspace_map.description.workspace.chunk_size
    chunks = [jacobian_stack[start : start + chunk] for start in range(0, len(jacobian_stack), chunk)]
    total = len(jacobian_stack)
    if scheduler is None:
        results, done = [], 0
        for block in chunks:
            results.append(capacity_of_jacobians(block, *constants))
            done += len(block)
            if progress is not None:
                progress(done, total, "capacity")
        return np.concatenate(results)
    from cablebot_cli.studies.executor import dask_client

    with dask_client(scheduler, None) as client:
        futures = client.map(lambda block: capacity_of_jacobians(block, *constants), chunks, pure=False, retries=3)
        results = client.gather(futures)
    return np.concatenate(results)


def _statics(workspace_map: WorkspaceMap, robot: RobotArrays, poses: np.ndarray,
             progress: ProgressCallback | None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Feasibility (k, P), tensions (k, P, m) [N] and 1-based binding cable (k, P) at rest for each payload,
    from the scenario's own torque command at rest (`statics.static_equilibrium`, what `cablebot statics` prints)."""
    from cablebot_cli.statics import EquilibriumOptions, static_equilibrium

    scenario = workspace_map.scenario
    payloads = workspace_map.description.workspace.payloads
    options = EquilibriumOptions.of(scenario)
    cable_count = robot.base_points.shape[0]
    feasible = np.zeros((len(payloads), len(poses)), dtype=bool)
    tension = np.empty((len(payloads), len(poses), cable_count))
    binding = np.zeros((len(payloads), len(poses)), dtype=np.int64)
    for which, payload in enumerate(payloads):
        for index, pose in enumerate(poses):
            equilibrium = static_equilibrium(
                robot, pose, scenario.robot.platform.mass + payload, min_tension=options.min_tension,
                distribution_method=options.distribution_method, tension_weights=options.tension_weights,
            )
            feasible[which, index] = equilibrium.feasible
            tension[which, index] = equilibrium.tension
            binding[which, index] = equilibrium.limiting_cable + 1
        if progress is not None:
            progress(which + 1, len(payloads), f"statics at {payload:g} kg")
    return feasible, tension, binding


def cell_measure(workspace_map: WorkspaceMap) -> tuple[float, str]:
    """The length, area or volume one grid point stands for (the product of the axes' spacings, an axis of one
    value counting 1) and its unit (m, m^2, m^3, or rad^k for orientations)."""
    measure, dimensions = 1.0, 0
    for values in workspace_map.axis_values:
        if values.size > 1:
            measure *= float(np.mean(np.diff(values)))
            dimensions += 1
    base = "rad" if workspace_map.angular else "m"
    return measure, ("" if dimensions == 0 else base if dimensions == 1 else f"{base}^{dimensions}")


def _measure_name(workspace_map: WorkspaceMap) -> str:
    dimensions = sum(1 for values in workspace_map.axis_values if values.size > 1)
    return {0: "feasible points", 1: "feasible length", 2: "feasible area"}.get(dimensions, "feasible volume")


def map_summary(workspace_map: WorkspaceMap, result: MapResult) -> list[SummaryRow]:
    """The map's summary table: its size, the feasible measure at each payload (points × cell measure), and the
    largest capacity and where."""
    measure, unit = cell_measure(workspace_map)
    name = _measure_name(workspace_map)
    rows = [
        SummaryRow("poses", float(workspace_map.point_count), ""),
        SummaryRow("grid", " x ".join(f"{axis} {values.size}" for axis, values in zip(workspace_map.axis_names,
                                                                                    workspace_map.axis_values)), ""),
    ]
    for payload, feasible in zip(result.payloads, result.feasible):
        count = int(np.count_nonzero(feasible))
        rows.append(SummaryRow(f"feasible poses at {payload:g} kg", float(count), ""))
        rows.append(SummaryRow(f"{name} at {payload:g} kg", count * measure, unit))
    if result.capacity is not None:
        capacity = result.capacity
        holdable = np.isfinite(capacity)
        rows.append(SummaryRow("poses where nothing can be held", float(np.count_nonzero(~holdable)), ""))
        rows.append(SummaryRow("poses where the empty platform cannot be held",
                               float(np.count_nonzero(holdable & (np.where(holdable, capacity, 0.0) < 0.0))), ""))
        if holdable.any():
            best = np.unravel_index(int(np.nanargmax(capacity)), capacity.shape)
            where = ", ".join(f"{axis} = {values[at]:.6g}" for axis, values, at in
                              zip(workspace_map.axis_names, workspace_map.axis_values, best))
            rows.append(SummaryRow("largest static capacity", float(capacity[best]), "kg"))
            rows.append(SummaryRow("largest static capacity at", where, "m" if not workspace_map.angular else "rad"))
            rows.append(SummaryRow("smallest static capacity", float(np.nanmin(capacity)), "kg"))
    if result.condition is not None:
        rows.append(SummaryRow("largest cond(S_j)", float(np.max(result.condition)), ""))
    rows.append(SummaryRow("wall time", result.wall_seconds, "s"))
    return rows
