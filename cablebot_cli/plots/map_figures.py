"""Pictures of a workspace map (`cablebot plot MAP.h5`): capacity and conditioning on slices, the feasible region
at each payload, and the robot itself.

* `capacity`: the static capacity [kg] as a heatmap on slices of the grid (one panel per value of the slicing
  axis, z when the map varies it, else the last axis; a 2-axis map is one panel, a 1-axis map a curve);
* `feasible_region`: on the same slices, the boundary of the poses where the scenario's statics hold each
  requested payload, one colour per payload (drawn only when the map lists payloads);
* `condition`: cond(S_j) on the same slices, on a log scale;
* `robot`: the anchors, the cables and the platform at one pose (default: the map's fixed pose) in 3-D, z down
  as in frame F, with its x–y and x–z views.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from cablebot_cli.errors import InputError
from cablebot_cli.files import StrPath
from cablebot_cli.interrupts import raise_if_interrupted
from cablebot_cli.output_set import OutputSet, refuse_file_as_directory
from cablebot_cli.plots.canvas import FORMATS, new_figure, require_matplotlib, save_figure
from cablebot_cli.studies.map_file import MapFile, read_map_file

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from cablebot_cli.scenario import Scenario

MAX_SLICES = 6
"""Most slices drawn of a 3-axis map (evenly chosen along the slicing axis, both ends included)."""
_PANEL_SIZE_IN = (3.4, 3.0)
_PANELS_PER_ROW = 3
_MIN_WIDTH_IN = 6.0


def plot_map(path: StrPath, output_dir: StrPath | None = None, *, fmt: str = "png", force: bool = False,
             pose: Sequence[float] | None = None) -> list[Path]:
    """Write the figures of the map file at `path` into `output_dir` (default `<stem>_plots/` beside it) as
    `<view>.<fmt>`, as one output set; `pose` (the class's DOFs) is where the `robot` view shows the robot.
    Returns the paths. InputError for an unknown format, no matplotlib, a file that is not a map, a `pose` that
    `statics.checked_pose` refuses, or existing figures without `force`."""
    from cablebot_cli.plots import default_plot_directory

    if fmt not in FORMATS:
        raise InputError(f"unknown figure format {fmt!r}; expected one of {', '.join(FORMATS)}")
    require_matplotlib()
    stored = read_map_file(path)
    shown_pose = _shown_pose(stored, pose)
    makers: dict[str, Callable[[], Figure]] = {}
    if "capacity" in stored.arrays:
        makers["capacity"] = lambda: figure_capacity(stored)
    if stored.payloads.size:
        makers["feasible_region"] = lambda: figure_feasible_region(stored)
    if "condition" in stored.arrays:
        makers["condition"] = lambda: figure_condition(stored)
    makers["robot"] = lambda: figure_robot(stored, shown_pose)
    directory = Path(output_dir) if output_dir is not None else default_plot_directory(path)
    refuse_file_as_directory(directory, "the figures")
    targets = [directory / f"{name}.{fmt}" for name in makers]
    with OutputSet(directory, expected=targets, force=force) as output:
        for target, make in zip(targets, makers.values()):
            save_figure(make(), output.staged(target), fmt)
            raise_if_interrupted()
    return targets


def _shown_pose(stored: MapFile, pose: Sequence[float] | None) -> np.ndarray:
    """Where the `robot` view shows the robot: the map's fixed pose, or `pose` (`--pose`), checked against the
    map's scenario as `statics --pose` is (`statics.checked_pose`)."""
    from cablebot_cli.statics import checked_pose

    if pose is None:
        return np.array(stored.attrs["fixed_pose"], dtype=float)
    return checked_pose(_map_scenario(stored), pose)


def _map_scenario(stored: MapFile) -> Scenario:
    """The base scenario the map was computed with, as the file records it."""
    from cablebot_cli.scenario import Scenario

    return Scenario.from_yaml(stored.attrs["scenario_yaml"], f"{stored.path}: scenario_yaml")


def _slices(stored: MapFile) -> tuple[list[tuple[str, float, tuple]], tuple[str, ...]]:
    """The slices to draw: (label, value of the slicing axis, index into the grid) each, and the 2 (or 1) axes
    shown in a slice. A 3-axis map is sliced along z when it varies z, else along its last axis."""
    names = stored.axis_names
    if len(names) < 3:
        return [("", float("nan"), (Ellipsis,))], names
    slicing = names.index("z") if "z" in names else len(names) - 1
    values = stored.axis_values[slicing]
    chosen = np.unique(np.linspace(0, values.size - 1, min(MAX_SLICES, values.size)).round().astype(int))
    shown = tuple(name for name in names if name != names[slicing])
    slices = []
    for at in chosen:
        index = [slice(None)] * len(names)
        index[slicing] = at
        slices.append((f"{names[slicing]} = {values[at]:.4g}", float(values[at]), tuple(index)))
    return slices, shown


def _panels(stored: MapFile, title: str, count: int) -> tuple[Figure, list[Axes]]:
    columns = min(count, _PANELS_PER_ROW)
    rows = -(-count // columns)
    # At least wide enough for the title and the footer line.
    width = max(_PANEL_SIZE_IN[0] * columns, _MIN_WIDTH_IN)
    figure = new_figure(stored, title, size_in=(width, _PANEL_SIZE_IN[1] * rows + 0.6))
    return figure, [figure.add_subplot(rows, columns, number + 1) for number in range(count)]


def _axis_values(stored: MapFile, name: str) -> np.ndarray:
    return stored.axis_values[stored.axis_names.index(name)]


def _unit(stored: MapFile) -> str:
    return "rad" if stored.angular else "m"


def _draw_field(figure: Figure, panel: Axes, stored: MapFile, shown: tuple[str, ...], values: np.ndarray,
                label: str, *, log: bool = False, floor: float | None = None) -> None:
    """One slice of a figure: a heatmap over two axes (first axis across), or a curve over one."""
    from matplotlib.colors import LogNorm

    if len(shown) == 1:
        panel.plot(_axis_values(stored, shown[0]), values)
        panel.set_xlabel(f"{shown[0]} [{_unit(stored)}]")
        panel.set_ylabel(label)
        if log:
            panel.set_yscale("log")
        return
    across, up = _axis_values(stored, shown[0]), _axis_values(stored, shown[1])
    norm = LogNorm() if log and np.nanmin(values) > 0 else None
    image = panel.pcolormesh(across, up, values.T, shading="nearest", norm=norm, vmin=floor)
    figure.colorbar(image, ax=panel, label=label)
    _label_slice_axes(panel, stored, shown)


def _label_slice_axes(panel: Axes, stored: MapFile, shown: tuple[str, ...]) -> None:
    panel.set_xlabel(f"{shown[0]} [{_unit(stored)}]")
    panel.set_ylabel(f"{shown[1]} [{_unit(stored)}]")
    if shown[1] == "z":
        panel.invert_yaxis()  # z is down from the base plane: down on the page is down in the room
    panel.set_aspect("equal" if not stored.angular else "auto")


def figure_capacity(stored: MapFile) -> Figure:
    """The static capacity [kg] on slices of the map."""
    slices, shown = _slices(stored)
    figure, panels = _panels(stored, "Static capacity (largest payload held at rest)", len(slices))
    for panel, (title, _, index) in zip(panels, slices):
        # From 0 kg: the poses where not even the empty platform can be held share the darkest colour.
        _draw_field(figure, panel, stored, shown, stored.arrays["capacity"][index], "capacity [kg] (0: none)",
                    floor=0.0)
        panel.set_title(title, fontsize="small")
    return figure


def figure_condition(stored: MapFile) -> Figure:
    """cond(S_j) on slices of the map, log scale."""
    slices, shown = _slices(stored)
    figure, panels = _panels(stored, "Condition number of S_j", len(slices))
    for panel, (title, _, index) in zip(panels, slices):
        _draw_field(figure, panel, stored, shown, stored.arrays["condition"][index], "cond(S_j)", log=True)
        panel.set_title(title, fontsize="small")
    return figure


def figure_feasible_region(stored: MapFile) -> Figure:
    """The boundary of the statically feasible poses at each payload, on slices of the map."""
    from matplotlib.lines import Line2D

    from cablebot_cli.plots.canvas import add_figure_legend

    slices, shown = _slices(stored)
    figure, panels = _panels(stored, "Where the motors hold each payload at rest", len(slices))
    colours = [f"C{number % 10}" for number in range(stored.payloads.size)]
    feasible = stored.arrays["feasible"].astype(float)
    for panel, (title, _, index) in zip(panels, slices):
        for which, colour in enumerate(colours):
            region = feasible[which][index]
            if len(shown) == 1:
                panel.step(_axis_values(stored, shown[0]), region + 0.02 * which, where="mid", color=colour)
                panel.set_xlabel(f"{shown[0]} [{_unit(stored)}]")
                panel.set_yticks([0, 1], ["cannot hold", "holds"])
                continue
            across, up = _axis_values(stored, shown[0]), _axis_values(stored, shown[1])
            if 0.0 < region.mean() < 1.0 and min(region.shape) > 1:  # else no boundary inside the grid
                panel.contour(across, up, region.T, levels=[0.5], colors=[colour])
        if len(shown) == 2:
            panel.set_xlim(_axis_values(stored, shown[0])[[0, -1]])
            panel.set_ylim(_axis_values(stored, shown[1])[[0, -1]])
            _label_slice_axes(panel, stored, shown)
        panel.set_title(title, fontsize="small")
    handles = [Line2D([], [], color=colour, label=f"{payload:g} kg: holds inside")
               for colour, payload in zip(colours, stored.payloads)]
    add_figure_legend(figure, handles)
    return figure


def figure_robot(stored: MapFile, pose: np.ndarray) -> Figure:
    """The robot at `pose` (the class's DOFs): exit points, cables and platform, in 3-D and in two views."""
    from cablebot_cli.robot.kinematics import cable_kinematics
    from cablebot_cli.simulator import robot_arrays

    robot = robot_arrays(_map_scenario(stored))
    kinematics = cable_kinematics(pose, np.zeros_like(pose), robot.base_points, robot.platform_points,
                                  robot.coordinates)
    full_pose = np.zeros(6)
    full_pose[robot.coordinates] = pose
    attachments = full_pose[:3] + robot.platform_points @ kinematics.rotation.T  # (m,3) in F
    shown = ", ".join(f"{name} = {value:.3g}" for name, value in zip(stored.attrs["dof_names"], pose))
    figure = new_figure(stored, f"The robot at {shown}", size_in=(12.0, 4.4))
    space = figure.add_subplot(1, 3, 1, projection="3d")
    for anchor, attachment in zip(robot.base_points, attachments):
        space.plot(*np.stack([anchor, attachment]).T, color="0.45", linewidth=0.9)
    space.scatter(*robot.base_points.T, marker="^", color="C3", label="cable exit points")
    _draw_platform(space, attachments, full_pose[:3], three_d=True)
    space.set_xlabel("x [m]"), space.set_ylabel("y [m]"), space.set_zlabel("z [m]")
    space.invert_zaxis()  # frame F has z down from the base plane
    for number, (first, second) in enumerate(((0, 1), (0, 2))):
        panel = figure.add_subplot(1, 3, number + 2)
        for anchor, attachment in zip(robot.base_points, attachments):
            panel.plot([anchor[first], attachment[first]], [anchor[second], attachment[second]], color="0.45",
                       linewidth=0.9)
        panel.scatter(robot.base_points[:, first], robot.base_points[:, second], marker="^", color="C3")
        _draw_platform(panel, attachments[:, [first, second]], full_pose[[first, second]], three_d=False)
        panel.set_xlabel(f"{'xyz'[first]} [m]"), panel.set_ylabel(f"{'xyz'[second]} [m]")
        if second == 2:
            panel.invert_yaxis()
        panel.set_aspect("equal")
        panel.set_title("seen from above" if second == 1 else "seen from the side (−y)", fontsize="small")
    space.legend(fontsize="small", loc="upper left")
    return figure


def _draw_platform(panel: Axes, attachments: np.ndarray, centre: np.ndarray, *, three_d: bool) -> None:
    """The platform: its attachment points joined around the centre of mass, and the centre of mass."""
    relative = attachments - centre
    # Going round the centre by angle in the plane of the first two coordinates joins the points as an outline.
    order = np.argsort(np.arctan2(relative[:, 1], relative[:, 0]))
    outline = np.vstack([attachments[order], attachments[order[:1]]])
    panel.plot(*outline.T, color="C0", linewidth=1.6)
    if three_d:
        panel.scatter(*centre, color="C0", marker="o", label="platform (CoM)")
    else:
        panel.scatter(*centre, color="C0", marker="o")
