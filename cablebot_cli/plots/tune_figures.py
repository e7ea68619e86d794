"""Figures of a tune file (`cablebot plot RESULT.tune.h5`): the search's convergence and the DLCC over the
searched parameters.

* `convergence`: every evaluation's DLCC [kg] in the order the search asked for it, the best so far, and the
  start gains' DLCC;
* `dlcc_over_parameters`: the DLCC against each searched parameter (one panel each, on its search scale),
  coloured by the binding constraint, the start and the best marked; with two or more parameters a last panel
  shows the first two as a plane coloured by the DLCC.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from cablebot_cli.errors import InputError
from cablebot_cli.files import StrPath
from cablebot_cli.output_set import OutputSet, refuse_file_as_directory
from cablebot_cli.plots.canvas import FORMATS, add_figure_legend, new_figure, require_matplotlib, save_figure
from cablebot_cli.results import ResultFile
from cablebot_cli.studies.tune_file import best_so_far, read_tune_file

if TYPE_CHECKING:
    from matplotlib.figure import Figure

_PANEL_SIZE_IN = (4.2, 3.4)


def _footer(path: Path, tune: dict[str, Any]) -> ResultFile:
    """A stand-in result for the shared footer (scenario = the tune name, status = the DLCC found)."""
    attributes = tune["attrs"]
    status = f"DLCC {attributes['start_dlcc']:.3f} -> {attributes['best_dlcc']:.3f} kg"
    return ResultFile(path, {"kind": "tune", "scenario_name": attributes["tune_name"], "status": status}, {}, {}, {})


def figure_convergence(path: Path, tune: dict[str, Any]) -> Figure:
    """DLCC [kg] of each evaluation and the best so far, against the evaluation number."""
    evaluations = tune["evaluations"]
    dlcc = np.asarray(evaluations["DLCC"], dtype=float)
    figure = new_figure(_footer(path, tune), "Tuning: DLCC of each evaluation and best so far", size_in=(7.5, 4.2))
    axes = figure.add_subplot()
    number = np.asarray(evaluations["evaluation"])
    dots = axes.scatter(number, dlcc, s=12, color="0.55", label="evaluation")
    (best,) = axes.step(number, best_so_far(dlcc), where="post", color="C0", label="best so far")
    start = axes.axhline(tune["attrs"]["start_dlcc"], color="C3", linestyle="--", label="start gains")
    axes.set_xlabel("evaluation (in the order the search asked)")
    axes.set_ylabel("DLCC [kg]")
    axes.grid(True, alpha=0.3)
    add_figure_legend(figure, [dots, best, start])
    return figure


def figure_dlcc_over_parameters(path: Path, tune: dict[str, Any]) -> Figure:
    """DLCC [kg] against each searched parameter, coloured by binding constraint; the plane of the first two."""
    evaluations, parameters = tune["evaluations"], tune["parameters"]
    names = [str(name) for name in parameters["name"]]
    scales = [str(scale) for scale in parameters["scale"]]
    dlcc = np.asarray(evaluations["DLCC"], dtype=float)
    binding = np.asarray(evaluations["binding constraint"]).astype(str)
    kinds = sorted(set(binding))
    panels = len(names) + (1 if len(names) >= 2 else 0)
    figure = new_figure(_footer(path, tune), "Tuning: DLCC over the searched parameters",
                        size_in=(_PANEL_SIZE_IN[0] * panels, _PANEL_SIZE_IN[1] + 0.8))
    grid = figure.subplots(1, panels, squeeze=False)[0]
    handles = []
    for number, (name, scale) in enumerate(zip(names, scales)):
        axes = grid[number]
        values = np.asarray(evaluations[name], dtype=float)
        for colour, kind in enumerate(kinds):
            chosen = binding == kind
            dots = axes.scatter(values[chosen], dlcc[chosen], s=12, color=f"C{colour}", label=f"bound by {kind}")
            if number == 0:
                handles.append(dots)
        start = axes.scatter([parameters["start"][number]], [tune["attrs"]["start_dlcc"]], marker="s", s=50,
                             facecolors="none", edgecolors="k", label="start")
        best = axes.scatter([parameters["best"][number]], [tune["attrs"]["best_dlcc"]], marker="*", s=120,
                            color="gold", edgecolors="k", label="best")
        if number == 0:
            handles += [start, best]
        axes.set_xscale(scale)
        axes.set_xlabel(name)
        axes.set_ylabel("DLCC [kg]")
        axes.grid(True, alpha=0.3)
    if len(names) >= 2:
        axes = grid[-1]
        first, second = (np.asarray(evaluations[name], dtype=float) for name in names[:2])
        plane = axes.scatter(first, second, c=dlcc, s=14, cmap="viridis")
        axes.scatter([parameters["best"][0]], [parameters["best"][1]], marker="*", s=120, color="gold", edgecolors="k")
        axes.set_xscale(scales[0])
        axes.set_yscale(scales[1])
        axes.set_xlabel(names[0])
        axes.set_ylabel(names[1])
        figure.colorbar(plane, ax=axes, label="DLCC [kg]")
    add_figure_legend(figure, handles)
    return figure


_VIEWS = {"convergence": figure_convergence, "dlcc_over_parameters": figure_dlcc_over_parameters}


def plot_tune(path: StrPath, output_dir: StrPath | None = None, *, fmt: str = "png", force: bool = False) -> list[Path]:
    """Write the tune file's figures into `output_dir` (default `<stem>_plots/` beside it) as `<view>.<fmt>`,
    as one output set; returns the paths. InputError for an unknown format, no matplotlib, a file that is not a
    tune file, or existing figures without `force`."""
    from cablebot_cli.plots import default_plot_directory

    if fmt not in FORMATS:
        raise InputError(f"unknown figure format {fmt!r}; expected one of {', '.join(FORMATS)}")
    require_matplotlib()
    source = Path(path)
    tune = read_tune_file(source)
    directory = Path(output_dir) if output_dir is not None else default_plot_directory(source)
    refuse_file_as_directory(directory, "the figures")
    targets = [directory / f"{name}.{fmt}" for name in _VIEWS]
    with OutputSet(directory, expected=targets, force=force) as output:
        for target, make in zip(targets, _VIEWS.values()):
            save_figure(make(source, tune), output.staged(target), fmt)
    return targets
