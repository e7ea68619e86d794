"""Figures of one recorded run, like the paper's Figs. 5–8 and 12–14: path, errors, torques, tensions, speeds,
sliding surfaces.

Each `figure_*` function takes a read result file and the group of the run ("" for a simulation file, or e.g.
"dlcc/first_infeasible" inside a DLCC file) and returns a new matplotlib Figure. Quantities are in frame F of
docs/model.md §1.1 (origin at the base centroid, z down) and SI units.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from cablebot_cli.outcome import Recording
from cablebot_cli.plots.canvas import add_figure_legend, new_figure
from cablebot_cli.plots.panels import (
    APPLIED_TORQUE_COLOR,
    APPLIED_TORQUE_LABEL,
    COMMANDED_TORQUE_LABEL,
    REFERENCE_STYLE,
    TIME_LABEL,
    TORQUE_LABEL,
    cable_labels,
    color_of,
    dof_series_indices,
    draw_columns,
    draw_error_bound,
    draw_event_time,
    draw_position_error,
    draw_torque_in_envelope,
    legend_outside,
    motor_label,
    motor_labels,
    torque_legend_handles,
)
from cablebot_cli.plots.sources import (
    DofGroups,
    dof_groups,
    error_bound,
    position_error_norm,
    recorded_run,
    run_description,
)
from cablebot_cli.results import ResultFile
from cablebot_cli.summary import describe_event

if TYPE_CHECKING:
    from collections.abc import Sequence

    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

_CUBE_MARGIN = 1.1  # the path's bounding cube, enlarged so the curve does not touch the box
_PANEL_ROW_HEIGHT_IN = 2.3  # height of one row of motor panels in the torque figure
_TORQUE_FIGURE_MARGINS_IN = 1.1  # title, x labels, legend row and footer around the motor panels
_DOF_ROW_HEIGHT_IN = 2.3  # height of one row of a stack of per-DOF panels


def figure_path(result: ResultFile, group: str = "") -> Figure:
    """The platform's path against the reference. A robot with x, y and z: in 3-D (z axis pointing down, as in
    frame F), in the x–y plane, and x, y, z over time. A planar robot (x and z): in the x–z plane, z down, and x, z
    over time."""
    run, recording = recorded_run(result, group)
    dofs = dof_groups(run)
    title = f"Path of the platform CoM against the reference, {run_description(group, run)}"
    if "y" in dofs.translational:
        return _path_in_space_figure(result, title, recording, dofs)
    return _path_in_vertical_plane_figure(result, title, recording, dofs)


def _path_in_space_figure(result: ResultFile, title: str, recording: Recording, dofs: DofGroups) -> Figure:
    """3-D view, x–y view and positions over time, side by side."""
    figure = new_figure(result, title, size_in=(13.0, 5.0))
    # The 3-D panel's z label sticks out of its axes box, where constrained layout does not see it: widen the gaps.
    figure.get_layout_engine().set(wspace=0.08)
    grid = figure.add_gridspec(1, 3, width_ratios=(1.15, 1.0, 1.1))
    _draw_path_in_space(figure.add_subplot(grid[0], projection="3d"), recording)
    plane_axes = figure.add_subplot(grid[1])
    _draw_path_in_plane(plane_axes, recording, dofs, ("x", "y"))
    _draw_position_history(figure.add_subplot(grid[2]), recording, dofs)
    add_figure_legend(figure, plane_axes.get_legend_handles_labels()[0])
    return figure


def _path_in_vertical_plane_figure(result: ResultFile, title: str, recording: Recording, dofs: DofGroups) -> Figure:
    """x–z view (the plane the robot moves in) and positions over time, side by side."""
    figure = new_figure(result, title, size_in=(11.0, 5.0))
    plane_axes, history_axes = figure.subplots(1, 2, width_ratios=(1.0, 1.1))
    _draw_path_in_plane(plane_axes, recording, dofs, ("x", "z"))
    _draw_position_history(history_axes, recording, dofs)
    add_figure_legend(figure, plane_axes.get_legend_handles_labels()[0])
    return figure


def _cube_limits(points_m: np.ndarray) -> list[tuple[float, float]]:
    """(low, high) per axis of a cube around `points_m` (N, 3): equal scales, so a circle looks round and a
    2 cm sag is not blown up to the height of the box."""
    low, high = points_m.min(axis=0), points_m.max(axis=0)
    centre = 0.5 * (low + high)
    half_side = 0.5 * _CUBE_MARGIN * max(float(np.max(high - low)), 1e-6)
    return [(float(middle - half_side), float(middle + half_side)) for middle in centre]


def _draw_path_and_reference(axes: Axes, position: np.ndarray, reference: np.ndarray) -> None:
    """The path and the reference in 2-D or 3-D (`position`, `reference`: (N, 2) or (N, 3) in m), with the
    start of the path and the end of the reference (a set point's reference is that one point) marked."""
    axes.plot(*position.T, color=color_of(0), linewidth=1.5, label="platform CoM")
    axes.plot(*reference.T, **REFERENCE_STYLE, label="reference")
    axes.plot(*position[0], marker="o", color=color_of(0), linestyle="none", label="start")
    axes.plot(*reference[-1], marker="x", markersize=8, color="black", linestyle="none", label="end of the reference")


def _draw_path_in_space(axes: Axes, recording: Recording) -> None:
    """x, y, z (the first three DOFs) in a cube, z down."""
    from matplotlib.ticker import MaxNLocator

    position, reference = recording.pose[:, :3], recording.reference_pose[:, :3]
    _draw_path_and_reference(axes, position, reference)
    x_limits, y_limits, z_limits = _cube_limits(np.vstack([position, reference]))
    axes.set_xlim(*x_limits)
    axes.set_ylim(*y_limits)
    axes.set_zlim(*z_limits)
    axes.invert_zaxis()  # frame F has z down from the base plane: down on the page is down in the room
    axes.set_box_aspect((1.0, 1.0, 1.0))
    for axis in (axes.xaxis, axes.yaxis, axes.zaxis):
        axis.set_major_locator(MaxNLocator(nbins=4))  # the default count crowds the labels of a small 3-D box
    axes.tick_params(labelsize="small")
    axes.set_xlabel("x [m]")
    axes.set_ylabel("y [m]")
    axes.set_zlabel("z [m], down")
    axes.set_title("in space (frame F, z down)")


def _draw_path_in_plane(axes: Axes, recording: Recording, dofs: DofGroups, plane: tuple[str, str]) -> None:
    """The path in the plane of two translational DOFs, `plane` = (horizontal, vertical) on the page: ("x", "y")
    seen from below, or ("x", "z") with z pointing down the page."""
    columns = [dofs.translational.index(name) for name in plane]
    _draw_path_and_reference(axes, recording.pose[:, columns], recording.reference_pose[:, columns])
    axes.set_aspect("equal", adjustable="datalim")
    axes.set_xlabel(f"{plane[0]} [m]")
    if plane[1] == "z":
        axes.invert_yaxis()  # frame F has z down from the base plane: down on the page is down in the room
        axes.set_ylabel("z [m], down")
        axes.set_title("x–z plane (z down)")
    else:
        axes.set_ylabel(f"{plane[1]} [m]")
        # With z pointing down, x to the right and y up on the page is the view from below.
        axes.set_title("x–y plane, seen from below")


def _draw_position_history(axes: Axes, recording: Recording, dofs: DofGroups) -> None:
    """Every translational DOF (solid) and its reference (dashed) over time."""
    for dof, (name, series) in enumerate(zip(dofs.translational, dof_series_indices(dofs.translational))):
        axes.plot(recording.time, recording.pose[:, dof], color=color_of(series), linewidth=1.5, label=name)
        axes.plot(recording.time, recording.reference_pose[:, dof], color=color_of(series), linestyle="--",
                  linewidth=1.0, label="_nolegend_")
    axes.plot([], [], color="0.4", linestyle="--", linewidth=1.0, label="reference (dashed)")
    axes.set_xlabel(TIME_LABEL)
    axes.set_ylabel("position [m] (z down)")
    axes.set_title(f"{', '.join(dofs.translational)} over time")
    legend_outside(axes)


def _per_dof_panels(
    axes_stack: Sequence[Axes], time_s: np.ndarray, values: np.ndarray, dofs: DofGroups, units: tuple[str, str],
    quantity: str,
) -> None:
    """Draw `values` (N, n) on a stack of panels: the translational DOFs on the first, in `units[0]`, the angles
    (when the class has any) on the second, in `units[1]`; the y labels read "`quantity` [unit]"."""
    groups = [(dofs.translational, dofs.translation_columns, units[0])]
    if dofs.rotational:
        groups.append((dofs.rotational, dofs.rotation_columns, units[1]))
    for axes, (names, columns, unit) in zip(axes_stack, groups):
        draw_columns(axes, time_s, values[:, columns], names, dof_series_indices(names))
        axes.set_ylabel(f"{quantity} [{unit}]")
        legend_outside(axes)


def _dof_panel_count(dofs: DofGroups) -> int:
    """1 (positions only) or 2 (positions and angles): how many per-DOF panels a class needs."""
    return 2 if dofs.rotational else 1


def figure_errors(result: ResultFile, group: str = "") -> Figure:
    """The tracking error e = X − X_d: ‖e_xyz‖ (over the translational DOFs) against the scenario's bound E, then
    each DOF's error, positions and angles apart (no angle panel for a class without angles)."""
    run, recording = recorded_run(result, group)
    dofs = dof_groups(run)
    rows = 1 + _dof_panel_count(dofs)
    figure = new_figure(result, f"Tracking error e = X − X_d, {run_description(group, run)}",
                        size_in=(10.0, 0.6 + _DOF_ROW_HEIGHT_IN * rows))
    norm_axes, *dof_axes = figure.subplots(rows, 1, sharex=True)
    symbol = dofs.error_norm_symbol
    draw_position_error(norm_axes, recording.time, position_error_norm(recording, dofs), symbol=symbol,
                        label=symbol, color="black")
    bound = error_bound(result)
    if bound is not None:
        draw_error_bound(norm_axes, bound, float(recording.time[-1]))
    if run.monitors.status == "error_bound":
        draw_event_time(norm_axes, run.monitors.event_time, describe_event(run.monitors))
    norm_axes.set_title("position error norm (log scale)")
    legend_outside(norm_axes)
    _per_dof_panels(dof_axes, recording.time, recording.error, dofs, ("m", "rad"), "error")
    dof_axes[-1].set_xlabel(TIME_LABEL)
    return figure


def motor_grid_shape(motor_count: int) -> tuple[int, int]:
    """(rows, columns) of the torque figure's panels for m = `motor_count` motors: one row up to 3, two columns
    up to 6, four columns beyond."""
    columns = motor_count if motor_count <= 3 else 2 if motor_count <= 6 else 4
    return -(-motor_count // columns), columns


def figure_torques(result: ResultFile, group: str = "") -> Figure:
    """Every motor's commanded torque τ_c inside its torque–speed envelope [τ_l, τ_u] (a band), one panel per
    motor (m panels in a grid), with the share of the envelope each motor used at its peak; the applied torque
    τ_c + d too when a disturbance acts."""
    run, recording = recorded_run(result, group)
    motor_count = recording.motor_torque.shape[1]
    rows, columns = motor_grid_shape(motor_count)
    figure = new_figure(result, f"Motor torques in their torque–speed envelopes, {run_description(group, run)}",
                        size_in=(11.0 if columns <= 3 else 14.0,
                                 _TORQUE_FIGURE_MARGINS_IN + _PANEL_ROW_HEIGHT_IN * rows))
    disturbed = not np.array_equal(recording.motor_torque_applied, recording.motor_torque)
    for motor, axes in enumerate(_motor_panels(figure, motor_count, rows, columns)):
        _draw_motor_torque(axes, recording, motor, float(run.monitors.max_torque_ratio[motor]), disturbed)
    # One legend for all panels: each panel's title names its motor, and a legend inside would hide curves.
    add_figure_legend(figure, torque_legend_handles(disturbed=disturbed))
    return figure


def _motor_panels(figure: Figure, motor_count: int, rows: int, columns: int) -> list[Axes]:
    """`motor_count` axes filling a rows × columns grid row by row, sharing both axes; the bottom panel of each
    column carries the time label and ticks (the last row may be short), the first column the torque label."""
    grid = figure.add_gridspec(rows, columns)
    panels: list[Axes] = []
    for motor in range(motor_count):
        row, column = divmod(motor, columns)
        first = panels[0] if panels else None
        axes = figure.add_subplot(grid[row, column], sharex=first, sharey=first)
        if motor + columns < motor_count:
            axes.tick_params(labelbottom=False)
        else:
            axes.set_xlabel(TIME_LABEL)
        if column == 0:
            axes.set_ylabel(TORQUE_LABEL)
        else:
            axes.tick_params(labelleft=False)
        panels.append(axes)
    return panels


def _draw_motor_torque(axes: Axes, recording: Recording, motor: int, peak_usage: float, disturbed: bool) -> None:
    label = motor_label(motor)
    if disturbed:
        axes.plot(recording.time, recording.motor_torque_applied[:, motor], color=APPLIED_TORQUE_COLOR,
                  linewidth=0.7, label=f"{label} {APPLIED_TORQUE_LABEL}")
    draw_torque_in_envelope(axes, recording, motor, label=f"{label} {COMMANDED_TORQUE_LABEL}", color=color_of(motor))
    axes.set_title(f"{label}: peak {peak_usage:.0%} of the envelope", fontsize="medium")


def figure_tensions(result: ResultFile, group: str = "") -> Figure:
    """Cable tensions T (one line per cable, m in all) against zero (a negative tension is a slack cable:
    reported, never clipped)."""
    run, recording = recorded_run(result, group)
    figure = new_figure(result, f"Cable tensions, {run_description(group, run)}", size_in=(10.0, 4.5))
    axes = figure.subplots()
    draw_columns(axes, recording.time, recording.cable_tension, cable_labels(recording.cable_tension.shape[1]))
    axes.axhline(0.0, color="black", linewidth=1.0, label="T = 0 (slack below)")
    if run.monitors.slack:
        draw_event_time(axes, run.monitors.first_slack_time, f"first slack, t = {run.monitors.first_slack_time:.3g} s")
    axes.set_xlabel(TIME_LABEL)
    axes.set_ylabel("tension T [N]")
    legend_outside(axes)
    return figure


def figure_speeds(result: ResultFile, group: str = "") -> Figure:
    """Motor speeds β̇ (one line per motor, m in all; positive when the drum winds the cable in)."""
    run, recording = recorded_run(result, group)
    figure = new_figure(result, f"Motor speeds, {run_description(group, run)}", size_in=(10.0, 4.5))
    axes = figure.subplots()
    draw_columns(axes, recording.time, recording.motor_speed, motor_labels(recording.motor_speed.shape[1]))
    axes.axhline(0.0, color="0.6", linewidth=0.6)
    axes.set_xlabel(TIME_LABEL)
    axes.set_ylabel("speed β̇ [rad/s], winding > 0")
    legend_outside(axes)
    return figure


def figure_sliding_surfaces(result: ResultFile, group: str = "") -> Figure:
    """The sliding surfaces s = ė + λe of every DOF (Eq. 5): translations in m/s, rotations (when the class has
    any) in rad/s."""
    run, recording = recorded_run(result, group)
    dofs = dof_groups(run)
    rows = _dof_panel_count(dofs)
    figure = new_figure(result, f"Sliding surfaces s = ė + λe, {run_description(group, run)}",
                        size_in=(10.0, 1.4 + _DOF_ROW_HEIGHT_IN * rows))
    dof_axes = figure.subplots(rows, 1, sharex=True, squeeze=False)[:, 0]
    _per_dof_panels(dof_axes, recording.time, recording.sliding_surface, dofs, ("m/s", "rad/s"), "s")
    dof_axes[-1].set_xlabel(TIME_LABEL)
    return figure
