"""Pictures of a study file (`cablebot plot STUDY.h5`): its figures against the sweep, and its kept runs.

* a one-axis grid: `against_<field>` — every summary figure that varies, against the axis, one panel each;
* a two-axis grid: `heatmaps` — every varying figure as a heatmap over the two axes;
* Monte Carlo (and grids of more axes): `histograms` — every varying figure's histogram over the points that did
  not diverge, and `violations` — the probability of each status and of ‖e‖ > E (when the table has the error and
  its bound), with 95 % Wilson intervals;
* two to nine kept runs: `kept_path`, `kept_error_norm` and `kept_torques`, the overlay figures of `cablebot
  compare` with every point's run (a dlcc point's at its capacity), one colour and legend entry per point;
* every kept recording: `point<N>_<run>_path`, `_errors` and `_torques`, the simulation views of `cablebot plot`.

Panels are drawn generically from the table: any number of motors, cables and figures.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from cablebot_cli.errors import InputError
from cablebot_cli.files import StrPath
from cablebot_cli.interrupts import raise_if_interrupted
from cablebot_cli.outcome import DIVERGENCE_STATUSES
from cablebot_cli.output_set import OutputSet, refuse_file_as_directory
from cablebot_cli.plots import default_plot_directory
from cablebot_cli.plots.canvas import FORMATS, new_figure, require_matplotlib, save_figure
from cablebot_cli.plots.overlay_figures import OVERLAY_VIEWS, RUN_COLORS, RunOverlay
from cablebot_cli.plots.run_figures import figure_errors, figure_path, figure_torques
from cablebot_cli.plots.sources import recorded_run
from cablebot_cli.results import ResultFile
from cablebot_cli.studies.description import SweepDescription
from cablebot_cli.studies.executor import RUN_AT_CAPACITY, SIMULATION_RUN
from cablebot_cli.studies.study_file import Column, KeptRun, read_columns, read_kept_runs

if TYPE_CHECKING:
    from matplotlib.figure import Figure

_PANEL_SIZE_IN = (3.3, 2.6)
_PANELS_PER_ROW = 4
_MAX_ERROR = "max position error"
_ERROR_BOUND = "position error bound"
_WILSON_Z = 1.959963984540054  # the standard normal's 97.5 % quantile: 95 % two-sided


def plot_study(
    path: StrPath, output_dir: StrPath | None = None, *, fmt: str = "png", force: bool = False
) -> list[Path]:
    """Write every figure of the study file at `path` into `output_dir` (default `<stem>_plots/` beside it)
    as `<view>.<fmt>`; returns the paths. InputError for an unknown format, no matplotlib, or existing figures
    without `force`. The figures appear together or not at all (`cablebot_cli.output_set`)."""
    if fmt not in FORMATS:
        raise InputError(f"unknown figure format {fmt!r}; expected one of {', '.join(FORMATS)}")
    require_matplotlib()
    columns, attributes = read_columns(path)
    description = SweepDescription.model_validate_json(attributes["sweep_json"])
    footer = ResultFile(Path(path), {"kind": "study", "scenario_name": description.name,
                                     "status": f"{len(columns[0].values)} points"}, {}, {}, {})
    makers: dict[str, Callable[[], Figure]] = {}
    figures = _varying_figures(columns)
    groups = description.axis_groups()
    if description.is_grid and len(groups) == 1:
        axis = next(column for column in columns if column.name == groups[0][0].field)
        makers[f"against_{axis.name}"] = lambda: _figure_against_axis(footer, axis, figures)
    elif description.is_grid and len(groups) == 2:
        makers["heatmaps"] = lambda: _figure_heatmaps(footer, description, columns, figures)
    else:
        statuses = next(column for column in columns if column.name == "status").values
        makers["histograms"] = lambda: _figure_histograms(footer, figures, statuses)
        makers["violations"] = lambda: _figure_violations(footer, columns)
    labels = _point_labels(columns)
    kept = read_kept_runs(path, [f"{description.name} {label}" for label in labels])
    makers.update(_overlay_views(Path(path), description.name, kept, labels))
    makers.update(_recording_views(kept))
    directory = Path(output_dir) if output_dir is not None else default_plot_directory(path)
    refuse_file_as_directory(directory, "the figures")
    targets = [directory / f"{name}.{fmt}" for name in makers]
    with OutputSet(directory, expected=targets, force=force) as output:
        for target, make in zip(targets, makers.values()):
            save_figure(make(), output.staged(target), fmt)
            raise_if_interrupted()
    return targets


ROUND_OFF = 1e-9
"""Relative spread below which a figure's values count as equal: points that differ in their last bits only
(a path that does not depend on the swept field, integrated again) would draw a flat line as if it varied."""


def _varying_figures(columns: list[Column]) -> list[Column]:
    """The numeric summary figures whose values are finite somewhere and differ by more than round-off."""
    varying = []
    for column in columns:
        if column.role != "figure" or column.values.dtype.kind not in "fb":
            continue
        values = column.values.astype(float)
        finite = values[np.isfinite(values)]
        if finite.size and finite.max() - finite.min() > ROUND_OFF * np.max(np.abs(finite)):
            varying.append(column)
    return varying


def _label(column: Column) -> str:
    return f"{column.name} [{column.unit}]" if column.unit else column.name


def _panel_grid(footer: ResultFile, title: str, count: int) -> tuple[Figure, list]:
    rows = max(1, math.ceil(count / _PANELS_PER_ROW))
    across = min(max(count, 1), _PANELS_PER_ROW)
    width_in, height_in = _PANEL_SIZE_IN[0] * across, _PANEL_SIZE_IN[1] * rows + 1.4
    figure = new_figure(footer, title, size_in=(width_in, height_in))
    # Fixed margins instead of constrained layout: with dozens of panels its solve took longer than the drawing.
    figure.set_layout_engine("none")
    grid = figure.add_gridspec(rows, across, left=0.75 / width_in, right=1 - 0.25 / width_in,
                               bottom=0.85 / height_in, top=1 - 0.9 / height_in, wspace=0.45, hspace=0.65)
    axes = [figure.add_subplot(grid[number // across, number % across]) for number in range(count)]
    return figure, axes


def _figure_against_axis(footer: ResultFile, axis: Column, figures: list[Column]) -> Figure:
    figure, panels = _panel_grid(footer, f"Summary figures against {axis.name}", len(figures))
    order = np.argsort(axis.values, kind="stable")
    for panels_axes, column in zip(panels, figures):
        panels_axes.plot(axis.values[order], column.values.astype(float)[order], marker="o", markersize=3)
        # Tick labels that read as values: matplotlib's offset ("1e-6 + 8.656e-1") crowds the title and has to be
        # added in the head to every tick.
        panels_axes.ticklabel_format(axis="y", useOffset=False)
        panels_axes.set_title(_label(column), fontsize="small")
        panels_axes.set_xlabel(axis.name, fontsize="small")
        panels_axes.tick_params(labelsize="x-small")
        panels_axes.grid(True, alpha=0.3)
    return figure


def _figure_heatmaps(footer: ResultFile, description: SweepDescription, columns: list[Column], figures: list[Column]) -> Figure:
    (rows_axis, *_), (columns_axis, *_) = description.axis_groups()
    shape = description.grid_shape()
    figure, panels = _panel_grid(footer, f"Summary figures over {rows_axis.field} × {columns_axis.field}", len(figures))
    row_values, column_values = rows_axis.points(), columns_axis.points()
    for panel, column in zip(panels, figures):
        image = panel.imshow(column.values.astype(float).reshape(shape), origin="lower", aspect="auto")
        figure.colorbar(image, ax=panel)
        panel.set_title(_label(column), fontsize="small")
        panel.set_xticks(range(len(column_values)), [f"{value:.3g}" if isinstance(value, float) else str(value) for value in column_values], fontsize="x-small", rotation=90)
        panel.set_yticks(range(len(row_values)), [f"{value:.3g}" if isinstance(value, float) else str(value) for value in row_values], fontsize="x-small")
        panel.set_xlabel(columns_axis.field, fontsize="small")
        panel.set_ylabel(rows_axis.field, fontsize="small")
    return figure


def _diverged(statuses: np.ndarray) -> np.ndarray:
    """Which points' runs diverged (bool, one per point)."""
    return np.isin(statuses, sorted(DIVERGENCE_STATUSES))


def _figure_histograms(footer: ResultFile, figures: list[Column], statuses: np.ndarray) -> Figure:
    """One histogram per figure that varies over the points that did not diverge: a diverged run's figures are
    those of a platform leaving its workspace (tensions of hundreds of newtons) and would stretch every panel's
    range. The title says how many are left out; the violations figure counts them."""
    drawn = ~_diverged(statuses)
    left_out = int(np.sum(~drawn))
    title = "Histograms of the summary figures"
    if left_out:
        title += f" ({left_out} diverged point{'s' if left_out > 1 else ''} left out)"
    figures = _varying_figures(
        [Column(column.name, column.unit, column.role, column.values[drawn]) for column in figures]
    )
    figure, panels = _panel_grid(footer, title, len(figures))
    for panel, column in zip(panels, figures):
        values = column.values.astype(float)
        panel.hist(values[np.isfinite(values)], bins=30)
        panel.ticklabel_format(axis="x", useOffset=False)  # as in `_figure_against_axis`
        panel.set_title(_label(column), fontsize="small")
        panel.tick_params(labelsize="x-small")
    return figure


def violation_probabilities(columns: list[Column]) -> dict[str, tuple[float, float, float]]:
    """The share of points of each status, and of points whose max position error exceeds the bound E (or that
    diverged), as {label: (probability, low, high)} with 95 % Wilson score intervals."""
    by_name = {column.name: column for column in columns}
    statuses = by_name["status"].values
    count = statuses.size
    events = {f"status {status}": int(np.sum(statuses == status)) for status in sorted(set(statuses))}
    if _MAX_ERROR in by_name and _ERROR_BOUND in by_name:
        exceeded = by_name[_MAX_ERROR].values.astype(float) > by_name[_ERROR_BOUND].values.astype(float)
        diverged = _diverged(statuses)
        events["‖e‖ > E (or diverged)"] = int(np.sum(exceeded | diverged))
    return {label: (hits / count, *_wilson(hits, count)) for label, hits in events.items()}


def _wilson(hits: int, count: int) -> tuple[float, float]:
    share = hits / count
    denominator = 1 + _WILSON_Z**2 / count
    centre = (share + _WILSON_Z**2 / (2 * count)) / denominator
    half = _WILSON_Z * math.sqrt(share * (1 - share) / count + _WILSON_Z**2 / (4 * count**2)) / denominator
    # The interval holds the share; at a share of 0 or 1 its end meets it, and round-off would put that end
    # ~1e-17 on the wrong side of it (a negative error bar).
    return min(share, max(0.0, centre - half)), max(share, min(1.0, centre + half))


def _figure_violations(footer: ResultFile, columns: list[Column]) -> Figure:
    probabilities = violation_probabilities(columns)
    figure = new_figure(footer, f"Probabilities over {columns[0].values.size} points (95 % Wilson intervals)",
                        size_in=(8.0, 1.2 + 0.45 * len(probabilities)))
    axes = figure.add_subplot()
    labels = list(probabilities)
    shares = np.array([probabilities[label][0] for label in labels])
    errors = np.array([[share - probabilities[label][1], probabilities[label][2] - share] for label, share in zip(labels, shares)]).T
    axes.barh(labels, shares, xerr=errors, color="tab:blue", capsize=3)
    for row, label in enumerate(labels):
        axes.text(probabilities[label][2], row, f"  {shares[row]:.1%}", va="center", fontsize="small")
    axes.set_xlim(0.0, 1.1)
    axes.set_xlabel("probability")
    axes.invert_yaxis()
    return figure


_RUN_VIEWS = {"path": figure_path, "errors": figure_errors, "torques": figure_torques}


def _point_labels(columns: list[Column]) -> list[str]:
    """"point 1 (controller.gains.position_weight.2 = 50)" for every point: what its footer says."""
    parameters = [column for column in columns if column.role == "parameter"]
    return [
        f"point {index} (" + ", ".join(f"{column.name} = {_short(column.values[index])}" for column in parameters) + ")"
        for index in range(columns[0].values.size)
    ]


def _short(value: Any) -> str:
    return f"{value:.4g}" if isinstance(value, (float, np.floating)) else str(value)


_OVERLAID_RUNS = (SIMULATION_RUN, RUN_AT_CAPACITY)
"""The kept run of a point that the overlays draw: a simulate point's run, or a dlcc point's run at its capacity
(the run its row's "at capacity" figures describe)."""


def _recording_views(kept: list[KeptRun]) -> dict[str, Callable[[], Figure]]:
    """The simulation views of every kept run."""
    return {
        f"point{run.point}_{run.name}_{view}": (lambda make=make, result=run.result: make(result))
        for run in kept for view, make in _RUN_VIEWS.items()
    }


def _overlay_views(
    path: Path, study_name: str, kept: list[KeptRun], labels: list[str]
) -> dict[str, Callable[[], Figure]]:
    """`kept_path`, `kept_error_norm` and `kept_torques`: the overlaid runs of every point (`_OVERLAID_RUNS`) in
    one picture each, when there are two to len(RUN_COLORS) of them, so that each has a colour of its own (the
    paper's Figs. 12–14 set the two gains' runs side by side like this); none for fewer or more."""
    overlaid = [run for run in kept if run.name in _OVERLAID_RUNS]
    if not 2 <= len(overlaid) <= len(RUN_COLORS):
        return {}
    at_capacity = " (each point's run at its capacity)" if overlaid[0].name == RUN_AT_CAPACITY else ""
    overlay = RunOverlay(
        labels=tuple(labels[run.point] for run in overlaid),
        runs=tuple(recorded_run(run.result) for run in overlaid),
        noun="kept",
        footer=f"study {study_name}: the kept runs of {path.name}{at_capacity}",
    )
    return {f"kept_{view}": (lambda make=make: make(overlay)) for view, make in OVERLAY_VIEWS.items()}
