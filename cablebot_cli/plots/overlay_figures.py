"""Overlay figures: several runs in one picture each — the runs of `cablebot compare`, or the kept runs of a
study (`studies.figures`).

Each run is drawn with its own robot class's DOFs, found by name, so that `compare --force` can set robots of
different classes side by side. `path`: the two translational DOFs, of those every run has, along which the runs
move the most (x–y for the circle, x–z for a move down or a planar robot), with the first run's reference;
`error_norm`: each run's error norm over its own translational DOFs against time; `torques`: each motor's
commanded torque of every run that has the motor, inside the torque–speed envelope of the first run that has it.
Every line is labelled with its run's label, so the legend names the runs (and tests can find the lines).
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from cablebot_cli.compare import Comparison
from cablebot_cli.errors import InputError
from cablebot_cli.outcome import Recording, Run
from cablebot_cli.plots.canvas import DOTS_PER_INCH, FOOTER_HEIGHT_IN, add_figure_legend, require_matplotlib
from cablebot_cli.plots.panels import REFERENCE_STYLE, TIME_LABEL, TORQUE_LABEL
from cablebot_cli.plots.sources import dof_groups, has_recording, position_error_norm, recorded_run
from cablebot_cli.results import DLCC_LAST_FEASIBLE, ResultFile

if TYPE_CHECKING:
    from matplotlib.figure import Figure

RUN_COLORS: tuple[str, ...] = ("tab:blue", "tab:orange", "tab:green", "tab:purple", "tab:brown", "tab:cyan",
                               "tab:pink", "tab:olive", "tab:gray")
"""The colours of the overlaid runs, in turn (red is kept for limits, as in the other figures): more runs than
colours repeat them."""
_ENVELOPE_ALPHA = 0.15


@dataclass(frozen=True)
class RunOverlay:
    """Runs to draw together: each one's legend label and recorded run, what they are ("compared", "kept") for
    the titles, and the footer that says where they come from."""

    labels: tuple[str, ...]
    runs: tuple[tuple[Run, Recording], ...]
    noun: str
    footer: str


def _compared_group(result: ResultFile) -> str:
    """The group of the run a file's column of the table describes: the root of a simulation file, the run at the
    capacity of a DLCC file."""
    return DLCC_LAST_FEASIBLE if result.kind == "dlcc" else ""


def comparison_overlay(comparison: Comparison) -> RunOverlay:
    """The compared run of every file of `comparison` — a DLCC file takes part with its run at the capacity
    (`dlcc/last_feasible`), the run whose figures its table's "at capacity" rows hold. InputError for a file
    without a recorded run."""
    runs = []
    for result in comparison.results:
        group = _compared_group(result)
        if not has_recording(result, group):
            missing = (
                f"the DLCC search (outcome {result.attrs.get('status')!r}) stored no recorded run at the capacity "
                f"('{group}')" if group else "its run has no recorded time series"
            )
            raise InputError(
                f"{result.path}: {missing}, so there is nothing of it to overlay; leave out -o to compare the tables "
                "alone, or pass files with a recorded run (a simulation file, or a DLCC file whose search found a "
                "feasible payload)"
            )
        runs.append(recorded_run(result, group))
    files = " · ".join(
        f"{result.path.name} ({group})" if (group := _compared_group(result)) else result.path.name
        for result in comparison.results
    )
    return RunOverlay(comparison.labels, tuple(runs), "compared", f"compare: {files}")


def _new_figure(overlay: RunOverlay, title: str, size_in: tuple[float, float]) -> Figure:
    """A titled figure with the overlay's footer."""
    require_matplotlib()
    from matplotlib.figure import Figure

    figure = Figure(figsize=size_in, dpi=DOTS_PER_INCH, layout="constrained")
    figure.suptitle(title)
    figure.text(0.01, 0.5 * FOOTER_HEIGHT_IN / size_in[1], overlay.footer, fontsize="small", color="0.35",
                va="center")
    return figure


def _column(run: Run, name: str) -> int:
    """The column of the DOF `name` in the run's per-DOF arrays."""
    return run.monitors.dof_names.index(name)


def _travel(runs: Sequence[tuple[Run, Recording]], name: str) -> float:
    """How far the runs move along the DOF `name`, m: the largest range of a run's pose or reference in it."""
    return max(
        float(np.ptp(series[:, _column(run, name)])) if series.size else 0.0
        for run, recording in runs for series in (recording.pose, recording.reference_pose)
    )


def path_plane(runs: Sequence[tuple[Run, Recording]]) -> tuple[str, str]:
    """The two translational DOFs, of those every run has, along which the runs travel the most, in the order of
    X (x–y for the circle, x–z for a move down or a planar robot); x–y when none travels farther than another."""
    translational = [dof_groups(run).translational for run, _ in runs]
    shared = [name for name in translational[0] if all(name in names for names in translational[1:])]
    farthest = sorted(shared, key=lambda name: -_travel(runs, name))[:2]  # a stable sort: ties keep X's order
    return tuple(name for name in shared if name in farthest)


def figure_overlay_path(overlay: RunOverlay) -> Figure:
    """The path of every run in its plane of most travel (`path_plane`; z down when it is one of the two), with
    the first run's reference dashed."""
    runs = overlay.runs
    horizontal, vertical = path_plane(runs)
    figure = _new_figure(overlay, f"Paths of the {overlay.noun} runs", (7.0, 6.0))
    axes = figure.add_subplot()
    first_run, first = runs[0]
    axes.plot(first.reference_pose[:, _column(first_run, horizontal)],
              first.reference_pose[:, _column(first_run, vertical)], **REFERENCE_STYLE, label="reference")
    for color, label, (run, recording) in zip(itertools.cycle(RUN_COLORS), overlay.labels, runs):
        axes.plot(recording.pose[:, _column(run, horizontal)], recording.pose[:, _column(run, vertical)],
                  color=color, linewidth=1.3, label=label)
    axes.set_xlabel(f"{horizontal} [m]")
    axes.set_ylabel(f"{vertical} [m]" + (", down" if vertical == "z" else ""))
    if vertical == "z":
        axes.invert_yaxis()  # frame F has z down: down on the page is down in the room
    axes.set_aspect("equal", adjustable="datalim")
    add_figure_legend(figure, axes.get_legend_handles_labels()[0])
    return figure


def figure_overlay_error_norm(overlay: RunOverlay) -> Figure:
    """‖e‖ over each run's own translational DOFs against time for every run (log scale)."""
    runs = overlay.runs
    figure = _new_figure(overlay, f"Position error of the {overlay.noun} runs", (9.0, 4.5))
    axes = figure.add_subplot()
    for color, label, (run, recording) in zip(itertools.cycle(RUN_COLORS), overlay.labels, runs):
        axes.plot(recording.time, position_error_norm(recording, dof_groups(run)), color=color, linewidth=1.2,
                  label=label)
    axes.set_yscale("log")
    axes.set_xlabel(TIME_LABEL)
    symbols = dict.fromkeys(dof_groups(run).error_norm_symbol for run, _ in runs)  # runs of one class share theirs
    axes.set_ylabel(", ".join(symbols) + " [m]")
    add_figure_legend(figure, axes.get_legend_handles_labels()[0])
    return figure


def _motor_count(recording: Recording) -> int:
    """m, the number of motors of the recorded robot."""
    return recording.motor_torque.shape[1]


def figure_overlay_torques(overlay: RunOverlay) -> Figure:
    """Each motor's commanded torque in every run that has the motor, inside the torque–speed envelope (a band) of
    the first run that has it."""
    recordings = [recording for _, recording in overlay.runs]
    motor_count = max(map(_motor_count, recordings))
    columns = 2 if motor_count <= 4 else 3 if motor_count <= 9 else 4
    rows = -(-motor_count // columns)
    figure = _new_figure(overlay, f"Motor torques of the {overlay.noun} runs", (4.2 * columns, 2.6 * rows + 1.0))
    grid = figure.subplots(rows, columns, sharex=True, squeeze=False)
    for motor in range(motor_count):
        axes = grid[motor // columns][motor % columns]
        having = [(color, label, recording)
                  for color, label, recording in zip(itertools.cycle(RUN_COLORS), overlay.labels, recordings)
                  if motor < _motor_count(recording)]
        _, envelope_label, envelope = having[0]
        axes.fill_between(envelope.time, envelope.torque_lower[:, motor], envelope.torque_upper[:, motor], color="0.5",
                          alpha=_ENVELOPE_ALPHA, linewidth=0, label=f"envelope ({envelope_label})", rasterized=True)
        for color, label, recording in having:
            axes.plot(recording.time, recording.motor_torque[:, motor], color=color, linewidth=1.0, label=label)
        axes.set_title(f"motor {motor + 1}", fontsize="medium")
        axes.set_ylabel(TORQUE_LABEL)
    for extra in range(motor_count, rows * columns):
        grid[extra // columns][extra % columns].set_visible(False)
    for axes in grid[-1]:
        axes.set_xlabel(TIME_LABEL)
    # Every run has motor 1, but a later motor's envelope may be another run's: the legend gathers all panels.
    legend = {}
    for axes in figure.axes:
        for handle, label in zip(*axes.get_legend_handles_labels()):
            legend.setdefault(label, handle)
    add_figure_legend(figure, list(legend.values()))
    return figure


OVERLAY_VIEWS = {
    "path": figure_overlay_path,
    "error_norm": figure_overlay_error_norm,
    "torques": figure_overlay_torques,
}
"""The overlay figures by view name: `compare_<view>` of `cablebot compare`, `kept_<view>` of a study."""
