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
    CABLE_LABELS,
    COMMANDED_TORQUE_LABEL,
    MOTOR_LABELS,
    REFERENCE_STYLE,
    ROTATION_DOFS,
    TIME_LABEL,
    TORQUE_LABEL,
    TRANSLATION_DOFS,
    color_of,
    draw_columns,
    draw_error_bound,
    draw_event_time,
    draw_position_error,
    draw_torque_in_envelope,
    legend_outside,
    torque_legend_handles,
)
from cablebot_cli.plots.sources import error_bound, position_error_norm, recorded_run, run_description
from cablebot_cli.results import ResultFile
from cablebot_cli.summary import describe_event

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

_CUBE_MARGIN = 1.1  # the path's bounding cube, enlarged so the curve does not touch the box


def figure_path(result: ResultFile, group: str = "") -> Figure:
    """The platform's path against the reference: in 3-D (z axis pointing down, as in frame F), in the x–y plane,
    and x, y, z over time."""
    run, recording = recorded_run(result, group)
    figure = new_figure(result, f"Path of the platform CoM against the reference, {run_description(group, run)}",
                        size_in=(13.0, 5.0))
    # The 3-D panel's z label sticks out of its axes box, where constrained layout does not see it: widen the gaps.
    figure.get_layout_engine().set(wspace=0.08)
    grid = figure.add_gridspec(1, 3, width_ratios=(1.15, 1.0, 1.1))
    _draw_path_in_space(figure.add_subplot(grid[0], projection="3d"), recording)
    plane_axes = figure.add_subplot(grid[1])
    _draw_path_in_plane(plane_axes, recording)
    _draw_position_history(figure.add_subplot(grid[2]), recording)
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


def _draw_path_in_plane(axes: Axes, recording: Recording) -> None:
    _draw_path_and_reference(axes, recording.pose[:, :2], recording.reference_pose[:, :2])
    axes.set_aspect("equal", adjustable="datalim")
    axes.set_xlabel("x [m]")
    axes.set_ylabel("y [m]")
    # With z pointing down, x to the right and y up on the page is the view from below.
    axes.set_title("x–y plane, seen from below")


def _draw_position_history(axes: Axes, recording: Recording) -> None:
    for dof, name in enumerate(TRANSLATION_DOFS):
        axes.plot(recording.time, recording.pose[:, dof], color=color_of(dof), linewidth=1.5, label=name)
        axes.plot(recording.time, recording.reference_pose[:, dof], color=color_of(dof), linestyle="--",
                  linewidth=1.0, label="_nolegend_")
    axes.plot([], [], color="0.4", linestyle="--", linewidth=1.0, label="reference (dashed)")
    axes.set_xlabel(TIME_LABEL)
    axes.set_ylabel("position [m] (z down)")
    axes.set_title("x, y, z over time")
    legend_outside(axes)


def figure_errors(result: ResultFile, group: str = "") -> Figure:
    """The tracking error e = X − X_d: ‖e_xyz‖ against the scenario's bound E, then each DOF's error."""
    run, recording = recorded_run(result, group)
    figure = new_figure(result, f"Tracking error e = X − X_d, {run_description(group, run)}", size_in=(10.0, 7.5))
    norm_axes, translation_axes, rotation_axes = figure.subplots(3, 1, sharex=True)
    draw_position_error(norm_axes, recording.time, position_error_norm(recording), label="‖e_xyz‖", color="black")
    bound = error_bound(result)
    if bound is not None:
        draw_error_bound(norm_axes, bound, float(recording.time[-1]))
    if run.monitors.status == "error_bound":
        draw_event_time(norm_axes, run.monitors.event_time, describe_event(run.monitors))
    norm_axes.set_title("position error norm (log scale)")
    legend_outside(norm_axes)
    draw_columns(translation_axes, recording.time, recording.error[:, :3], TRANSLATION_DOFS)
    translation_axes.set_ylabel("error [m]")
    legend_outside(translation_axes)
    draw_columns(rotation_axes, recording.time, recording.error[:, 3:], ROTATION_DOFS, first_color=3)
    rotation_axes.set_ylabel("error [rad]")
    rotation_axes.set_xlabel(TIME_LABEL)
    legend_outside(rotation_axes)
    return figure


def figure_torques(result: ResultFile, group: str = "") -> Figure:
    """Every motor's commanded torque τ_c inside its torque–speed envelope [τ_l, τ_u] (a band), one panel per
    motor, with the share of the envelope each motor used at its peak; the applied torque τ_c + d too when a
    disturbance acts."""
    run, recording = recorded_run(result, group)
    figure = new_figure(result, f"Motor torques in their torque–speed envelopes, {run_description(group, run)}",
                        size_in=(11.0, 8.0))
    grid = figure.subplots(3, 2, sharex=True, sharey=True)
    disturbed = not np.array_equal(recording.motor_torque_applied, recording.motor_torque)
    for motor, axes in enumerate(grid.flat):
        _draw_motor_torque(axes, recording, motor, float(run.monitors.max_torque_ratio[motor]), disturbed)
    for axes in grid[-1]:
        axes.set_xlabel(TIME_LABEL)
    for axes in grid[:, 0]:
        axes.set_ylabel(TORQUE_LABEL)
    # One legend for all six panels: each panel's title names its motor, and a legend inside would hide curves.
    add_figure_legend(figure, torque_legend_handles(disturbed=disturbed))
    return figure


def _draw_motor_torque(axes: Axes, recording: Recording, motor: int, peak_usage: float, disturbed: bool) -> None:
    if disturbed:
        axes.plot(recording.time, recording.motor_torque_applied[:, motor], color=APPLIED_TORQUE_COLOR,
                  linewidth=0.7, label=f"{MOTOR_LABELS[motor]} {APPLIED_TORQUE_LABEL}")
    draw_torque_in_envelope(
        axes,
        recording,
        motor,
        label=f"{MOTOR_LABELS[motor]} {COMMANDED_TORQUE_LABEL}",
        color=color_of(motor),
    )
    axes.set_title(f"{MOTOR_LABELS[motor]}: peak {peak_usage:.0%} of the envelope", fontsize="medium")


def figure_tensions(result: ResultFile, group: str = "") -> Figure:
    """Cable tensions T against zero (a negative tension is a slack cable: reported, never clipped)."""
    run, recording = recorded_run(result, group)
    figure = new_figure(result, f"Cable tensions, {run_description(group, run)}", size_in=(10.0, 4.5))
    axes = figure.subplots()
    draw_columns(axes, recording.time, recording.cable_tension, CABLE_LABELS)
    axes.axhline(0.0, color="black", linewidth=1.0, label="T = 0 (slack below)")
    if run.monitors.slack:
        draw_event_time(axes, run.monitors.first_slack_time, f"first slack, t = {run.monitors.first_slack_time:.3g} s")
    axes.set_xlabel(TIME_LABEL)
    axes.set_ylabel("tension T [N]")
    legend_outside(axes)
    return figure


def figure_speeds(result: ResultFile, group: str = "") -> Figure:
    """Motor speeds β̇ (positive when the drum winds the cable in)."""
    run, recording = recorded_run(result, group)
    figure = new_figure(result, f"Motor speeds, {run_description(group, run)}", size_in=(10.0, 4.5))
    axes = figure.subplots()
    draw_columns(axes, recording.time, recording.motor_speed, MOTOR_LABELS)
    axes.axhline(0.0, color="0.6", linewidth=0.6)
    axes.set_xlabel(TIME_LABEL)
    axes.set_ylabel("speed β̇ [rad/s], winding > 0")
    legend_outside(axes)
    return figure


def figure_sliding_surfaces(result: ResultFile, group: str = "") -> Figure:
    """The sliding surfaces s = ė + λe of every DOF (Eq. 5): translations in m/s, rotations in rad/s."""
    run, recording = recorded_run(result, group)
    figure = new_figure(result, f"Sliding surfaces s = ė + λe, {run_description(group, run)}", size_in=(10.0, 6.0))
    translation_axes, rotation_axes = figure.subplots(2, 1, sharex=True)
    draw_columns(translation_axes, recording.time, recording.sliding_surface[:, :3], TRANSLATION_DOFS)
    translation_axes.set_ylabel("s [m/s]")
    legend_outside(translation_axes)
    draw_columns(rotation_axes, recording.time, recording.sliding_surface[:, 3:], ROTATION_DOFS, first_color=3)
    rotation_axes.set_ylabel("s [rad/s]")
    rotation_axes.set_xlabel(TIME_LABEL)
    legend_outside(rotation_axes)
    return figure
