"""Overlay figures of `cablebot compare`: several runs of one robot on one trajectory, in one picture each.

Each run is drawn with its own robot class's DOFs, found by name, so that `--force` can set robots of different
classes side by side. `path`: the two translational DOFs every run has against each other (x–y, or x–z when a
planar robot is among them) with the first file's reference; `error_norm`: each run's error norm over its own
translational DOFs against time; `torques`: each motor's commanded torque of every run that has the motor, inside
the torque–speed envelope of the first run that has it. Every line is labelled with its file's label, so the
legend names the scenarios (and tests can find the lines). A DLCC file takes part with its run at the capacity
(`dlcc/last_feasible`), the run whose figures its table's "at capacity" rows hold.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from cablebot_cli.compare import Comparison
from cablebot_cli.errors import InputError
from cablebot_cli.outcome import Recording, Run
from cablebot_cli.plots.canvas import DOTS_PER_INCH, FOOTER_HEIGHT_IN, add_figure_legend, require_matplotlib
from cablebot_cli.plots.panels import REFERENCE_STYLE, TIME_LABEL, TORQUE_LABEL
from cablebot_cli.plots.sources import dof_groups, has_recording, position_error_norm, recorded_run
from cablebot_cli.results import DLCC_LAST_FEASIBLE, ResultFile

if TYPE_CHECKING:
    from matplotlib.figure import Figure

_RUN_COLORS: tuple[str, ...] = ("tab:blue", "tab:orange", "tab:green", "tab:purple", "tab:brown", "tab:cyan",
                                "tab:pink", "tab:olive", "tab:gray")
"""One colour per compared run (red is kept for limits, as in the other figures)."""
_ENVELOPE_ALPHA = 0.15


def _compared_group(result: ResultFile) -> str:
    """The group of the run a file's column of the table describes: the root of a simulation file, the run at the
    capacity of a DLCC file."""
    return DLCC_LAST_FEASIBLE if result.kind == "dlcc" else ""


def _recorded_runs(comparison: Comparison) -> list[tuple[Run, Recording]]:
    """The compared run of every file and its recording (InputError for a file without one)."""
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
    return runs


def _new_figure(comparison: Comparison, title: str, size_in: tuple[float, float]) -> Figure:
    """A titled figure whose footer lists the compared files."""
    require_matplotlib()
    from matplotlib.figure import Figure

    figure = Figure(figsize=size_in, dpi=DOTS_PER_INCH, layout="constrained")
    figure.suptitle(title)
    files = " · ".join(
        f"{result.path.name} ({group})" if (group := _compared_group(result)) else result.path.name
        for result in comparison.results
    )
    figure.text(0.01, 0.5 * FOOTER_HEIGHT_IN / size_in[1], f"compare: {files}", fontsize="small", color="0.35",
                va="center")
    return figure


def _shared_plane(runs: list[tuple[Run, Recording]]) -> tuple[str, str]:
    """The first two translational DOFs that every run has: x–y, or x–z (every class has both) when one lacks y."""
    translational = [dof_groups(run).translational for run, _ in runs]
    shared = [name for name in translational[0] if all(name in names for names in translational[1:])]
    return shared[0], shared[1]


def _column(run: Run, name: str) -> int:
    """The column of the DOF `name` in the run's per-DOF arrays."""
    return run.monitors.dof_names.index(name)


def figure_compare_path(comparison: Comparison) -> Figure:
    """The path of every run in the plane of the first two translational DOFs all runs have (x–y, or x–z with z
    down), with the first file's reference dashed."""
    runs = _recorded_runs(comparison)
    horizontal, vertical = _shared_plane(runs)
    figure = _new_figure(comparison, "Paths of the compared runs", (7.0, 6.0))
    axes = figure.add_subplot()
    first_run, first = runs[0]
    axes.plot(first.reference_pose[:, _column(first_run, horizontal)],
              first.reference_pose[:, _column(first_run, vertical)], **REFERENCE_STYLE, label="reference")
    for index, (label, (run, recording)) in enumerate(zip(comparison.labels, runs)):
        axes.plot(recording.pose[:, _column(run, horizontal)], recording.pose[:, _column(run, vertical)],
                  color=_RUN_COLORS[index % 9], linewidth=1.3, label=label)
    axes.set_xlabel(f"{horizontal} [m]")
    axes.set_ylabel(f"{vertical} [m]" + (", down" if vertical == "z" else ""))
    if vertical == "z":
        axes.invert_yaxis()  # frame F has z down: down on the page is down in the room
    axes.set_aspect("equal", adjustable="datalim")
    add_figure_legend(figure, axes.get_legend_handles_labels()[0])
    return figure


def figure_compare_error_norm(comparison: Comparison) -> Figure:
    """‖e‖ over each run's own translational DOFs against time for every run (log scale)."""
    runs = _recorded_runs(comparison)
    figure = _new_figure(comparison, "Position error of the compared runs", (9.0, 4.5))
    axes = figure.add_subplot()
    for index, (label, (run, recording)) in enumerate(zip(comparison.labels, runs)):
        axes.plot(recording.time, position_error_norm(recording, dof_groups(run)), color=_RUN_COLORS[index % 9],
                  linewidth=1.2, label=label)
    axes.set_yscale("log")
    axes.set_xlabel(TIME_LABEL)
    symbols = dict.fromkeys(dof_groups(run).error_norm_symbol for run, _ in runs)  # runs of one class share theirs
    axes.set_ylabel(", ".join(symbols) + " [m]")
    add_figure_legend(figure, axes.get_legend_handles_labels()[0])
    return figure


def _motor_count(recording: Recording) -> int:
    """m, the number of motors of the recorded robot."""
    return recording.motor_torque.shape[1]


def figure_compare_torques(comparison: Comparison) -> Figure:
    """Each motor's commanded torque in every run that has the motor, inside the torque–speed envelope (a band) of
    the first run that has it."""
    recordings = [recording for _, recording in _recorded_runs(comparison)]
    motor_count = max(map(_motor_count, recordings))
    columns = 2 if motor_count <= 4 else 3 if motor_count <= 9 else 4
    rows = -(-motor_count // columns)
    figure = _new_figure(comparison, "Motor torques of the compared runs", (4.2 * columns, 2.6 * rows + 1.0))
    grid = figure.subplots(rows, columns, sharex=True, squeeze=False)
    for motor in range(motor_count):
        axes = grid[motor // columns][motor % columns]
        having = [(index, label, recording)
                  for index, (label, recording) in enumerate(zip(comparison.labels, recordings))
                  if motor < _motor_count(recording)]
        _, envelope_label, envelope = having[0]
        axes.fill_between(envelope.time, envelope.torque_lower[:, motor], envelope.torque_upper[:, motor], color="0.5",
                          alpha=_ENVELOPE_ALPHA, linewidth=0, label=f"envelope ({envelope_label})", rasterized=True)
        for index, label, recording in having:
            axes.plot(recording.time, recording.motor_torque[:, motor], color=_RUN_COLORS[index % 9],
                      linewidth=1.0, label=label)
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


COMPARE_VIEWS = {
    "compare_path": figure_compare_path,
    "compare_error_norm": figure_compare_error_norm,
    "compare_torques": figure_compare_torques,
}
"""The overlay figures of `cablebot compare`, by file stem."""
