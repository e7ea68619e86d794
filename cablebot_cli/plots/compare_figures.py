"""Overlay figures of `cablebot compare`: several runs of one robot on one trajectory, in one picture each.

`path`: the translational DOFs against each other (x–y, or x–z for a planar robot) with the first file's
reference; `error_norm`: the translational error norm over time; `torques`: each motor's commanded torque of every
run inside the first run's torque–speed envelope. Every line is labelled with its file's label, so the legend
names the scenarios (and tests can find the lines).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from cablebot_cli.compare import Comparison
from cablebot_cli.errors import InputError
from cablebot_cli.plots.canvas import DOTS_PER_INCH, FOOTER_HEIGHT_IN, add_figure_legend, require_matplotlib
from cablebot_cli.plots.panels import REFERENCE_STYLE, TIME_LABEL, TORQUE_LABEL
from cablebot_cli.outcome import Recording

if TYPE_CHECKING:
    from matplotlib.figure import Figure

_RUN_COLORS: tuple[str, ...] = ("tab:blue", "tab:orange", "tab:green", "tab:purple", "tab:brown", "tab:cyan",
                                "tab:pink", "tab:olive", "tab:gray")
"""One colour per compared run (red is kept for limits, as in the other figures)."""
_ENVELOPE_ALPHA = 0.15


def _recordings(comparison: Comparison) -> list[Recording]:
    """The recording of every compared file (InputError for a file without one, such as a DLCC file)."""
    recordings = []
    for result in comparison.results:
        run = result.run()
        if run.recording is None:
            raise InputError(f"{result.path}: holds no recorded run to overlay (a simulation file is needed)")
        recordings.append(run.recording)
    return recordings


def _new_figure(comparison: Comparison, title: str, size_in: tuple[float, float]) -> Figure:
    """A titled figure whose footer lists the compared files."""
    require_matplotlib()
    from matplotlib.figure import Figure

    figure = Figure(figsize=size_in, dpi=DOTS_PER_INCH, layout="constrained")
    figure.suptitle(title)
    files = " · ".join(result.path.name for result in comparison.results)
    figure.text(0.01, 0.5 * FOOTER_HEIGHT_IN / size_in[1], f"compare: {files}", fontsize="small", color="0.35",
                va="center")
    return figure


def _translational(comparison: Comparison) -> list[int]:
    names = comparison.results[0].run().monitors.dof_names
    return [index for index, name in enumerate(names) if name in ("x", "y", "z")]


def figure_compare_path(comparison: Comparison) -> Figure:
    """The path of every run in the plane of its first two translational DOFs (x–y, or x–z with z down), with the
    first file's reference dashed."""
    recordings = _recordings(comparison)
    names = comparison.results[0].run().monitors.dof_names
    horizontal, vertical = _translational(comparison)[:2]
    figure = _new_figure(comparison, "Paths of the compared runs", (7.0, 6.0))
    axes = figure.add_subplot()
    reference = recordings[0].reference_pose
    axes.plot(reference[:, horizontal], reference[:, vertical], **REFERENCE_STYLE, label="reference")
    for index, (label, recording) in enumerate(zip(comparison.labels, recordings)):
        axes.plot(recording.pose[:, horizontal], recording.pose[:, vertical], color=_RUN_COLORS[index % 9],
                  linewidth=1.3, label=label)
    axes.set_xlabel(f"{names[horizontal]} [m]")
    axes.set_ylabel(f"{names[vertical]} [m]" + (", down" if names[vertical] == "z" else ""))
    if names[vertical] == "z":
        axes.invert_yaxis()  # frame F has z down: down on the page is down in the room
    axes.set_aspect("equal", adjustable="datalim")
    add_figure_legend(figure, axes.get_legend_handles_labels()[0])
    return figure


def figure_compare_error_norm(comparison: Comparison) -> Figure:
    """‖e‖ over the translational DOFs against time for every run (log scale)."""
    recordings = _recordings(comparison)
    translational = _translational(comparison)
    names = comparison.results[0].run().monitors.dof_names
    norm_label = "‖e_" + "".join(names[index] for index in translational) + "‖ [m]"
    figure = _new_figure(comparison, "Position error of the compared runs", (9.0, 4.5))
    axes = figure.add_subplot()
    for index, (label, recording) in enumerate(zip(comparison.labels, recordings)):
        norm = np.linalg.norm(recording.error[:, translational], axis=1)
        axes.plot(recording.time, norm, color=_RUN_COLORS[index % 9], linewidth=1.2, label=label)
    axes.set_yscale("log")
    axes.set_xlabel(TIME_LABEL)
    axes.set_ylabel(norm_label)
    add_figure_legend(figure, axes.get_legend_handles_labels()[0])
    return figure


def figure_compare_torques(comparison: Comparison) -> Figure:
    """Each motor's commanded torque in every run, inside the first run's torque–speed envelope (a band)."""
    recordings = _recordings(comparison)
    motor_count = recordings[0].motor_torque.shape[1]
    columns = 2 if motor_count <= 4 else 3 if motor_count <= 9 else 4
    rows = -(-motor_count // columns)
    figure = _new_figure(comparison, "Motor torques of the compared runs", (4.2 * columns, 2.6 * rows + 1.0))
    grid = figure.subplots(rows, columns, sharex=True, squeeze=False)
    for motor in range(motor_count):
        axes = grid[motor // columns][motor % columns]
        first = recordings[0]
        axes.fill_between(first.time, first.torque_lower[:, motor], first.torque_upper[:, motor], color="0.5",
                          alpha=_ENVELOPE_ALPHA, linewidth=0, label=f"envelope ({comparison.labels[0]})",
                          rasterized=True)
        for index, (label, recording) in enumerate(zip(comparison.labels, recordings)):
            axes.plot(recording.time, recording.motor_torque[:, motor], color=_RUN_COLORS[index % 9],
                      linewidth=1.0, label=label)
        axes.set_title(f"motor {motor + 1}", fontsize="medium")
        axes.set_ylabel(TORQUE_LABEL)
    for extra in range(motor_count, rows * columns):
        grid[extra // columns][extra % columns].set_visible(False)
    for axes in grid[-1]:
        axes.set_xlabel(TIME_LABEL)
    add_figure_legend(figure, grid[0][0].get_legend_handles_labels()[0])
    return figure


COMPARE_VIEWS = {
    "compare_path": figure_compare_path,
    "compare_error_norm": figure_compare_error_norm,
    "compare_torques": figure_compare_torques,
}
"""The overlay figures of `cablebot compare`, by file stem."""
