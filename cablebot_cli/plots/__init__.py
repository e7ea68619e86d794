"""Pictures of cablebot result files, like the paper's figures: `plot_result` writes one file per view.

A simulation file gives `path`, `errors`, `torques`, `tensions`, `speeds` and `sliding_surfaces`; a DLCC file
gives `search`, and, when the file holds them, `binding_torque`, `binding_error` (the recorded runs either side
of the capacity) and `capacity_profile` (the `exact` method's per-time capacity). Each view is also a function
that takes a `ResultFile` (from `cablebot_cli.results.read_result`) and returns a matplotlib Figure, e.g.
`figure_torques(read_result("results/icasbot_circle.h5"))`.

matplotlib (the `plot` extra) is imported only when a figure is made; without it these functions raise
InputError saying how to install it.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

from cablebot_cli.errors import InputError
from cablebot_cli.plots.canvas import FORMATS, require_matplotlib, save_figure
from cablebot_cli.plots.dlcc_figures import (
    figure_binding_error,
    figure_binding_torque,
    figure_capacity_profile,
    figure_dlcc_history,
)
from cablebot_cli.plots.run_figures import (
    figure_errors,
    figure_path,
    figure_sliding_surfaces,
    figure_speeds,
    figure_tensions,
    figure_torques,
)
from cablebot_cli.files import StrPath
from cablebot_cli.interrupts import raise_if_interrupted
from cablebot_cli.output_set import OutputSet, refuse_file_as_directory
from cablebot_cli.plots.sources import has_recording, recorded_run
from cablebot_cli.results import DLCC_FIRST_INFEASIBLE, DLCC_LAST_FEASIBLE, ResultFile, read_result

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = [
    "FORMATS",
    "default_plot_directory",
    "figure_binding_error",
    "figure_binding_torque",
    "figure_capacity_profile",
    "figure_dlcc_history",
    "figure_errors",
    "figure_path",
    "figure_sliding_surfaces",
    "figure_speeds",
    "figure_tensions",
    "figure_torques",
    "plot_result",
    "possible_views",
    "require_matplotlib",
    "views",
]

FigureMaker = Callable[[ResultFile], "Figure"]

_SIMULATION_VIEWS: dict[str, FigureMaker] = {
    "path": figure_path,
    "errors": figure_errors,
    "torques": figure_torques,
    "tensions": figure_tensions,
    "speeds": figure_speeds,
    "sliding_surfaces": figure_sliding_surfaces,
}


_DLCC_VIEWS = ("search", "binding_torque", "binding_error", "capacity_profile")


def possible_views(kind: str) -> tuple[str, ...]:
    """Every view a result file of this kind ("simulation" or "dlcc") can have, in display order."""
    return tuple(_SIMULATION_VIEWS) if kind == "simulation" else _DLCC_VIEWS


def _require_datasets(result: ResultFile) -> None:
    """InputError naming the first dataset a view needs that the file lacks, before any figure is drawn."""
    if result.kind == "simulation":
        recorded_run(result, "")
        return
    for name in ("payload_mass", "feasible", "constraint", "torque_ratio", "error_ratio"):
        if f"dlcc/history/{name}" not in result.datasets:
            raise InputError(f"{result.path}: missing dataset 'dlcc/history/{name}'; is this a complete DLCC result?")
    if "dlcc" not in result.group_attrs or "capacity" not in result.group_attrs["dlcc"]:
        raise InputError(f"{result.path}: the 'dlcc' group has no 'capacity' attribute; is this a complete DLCC result?")
    for group in (DLCC_LAST_FEASIBLE, DLCC_FIRST_INFEASIBLE):
        if f"{group}/payload_mass" in result.datasets:
            result.run(group)


def views(result: ResultFile) -> dict[str, FigureMaker]:
    """The figures a result file can show, by view name (the figure's file stem), in display order."""
    if result.kind == "simulation":
        return dict(_SIMULATION_VIEWS)
    dlcc_views: dict[str, FigureMaker] = {"search": figure_dlcc_history}
    if has_recording(result, DLCC_FIRST_INFEASIBLE):
        dlcc_views["binding_torque"] = figure_binding_torque
    if has_recording(result, DLCC_FIRST_INFEASIBLE) or has_recording(result, DLCC_LAST_FEASIBLE):
        dlcc_views["binding_error"] = figure_binding_error
    if "dlcc/profile/time" in result.datasets:
        dlcc_views["capacity_profile"] = figure_capacity_profile
    return dlcc_views


def default_plot_directory(result_path: StrPath) -> Path:
    """Where the figures of a result go by default: `<stem>_plots/` beside the file."""
    path = Path(result_path)
    return path.with_name(f"{path.stem}_plots")


def plot_result(
    path: StrPath, output_dir: StrPath | None = None, *, fmt: str = "png", force: bool = False
) -> list[Path]:
    """Write every figure of the result file at `path` into `output_dir` as `<view>.<fmt>`.

    Parameters
    ----------
    path : a cablebot result file (simulation or DLCC).
    output_dir : the directory for the figures, created if missing; default `<stem>_plots/` beside the file.
    fmt : "png", "svg" or "pdf".
    force : replace existing figures. Without it, InputError is raised before anything is drawn if any of
        the figures exists.

    Returns the paths written, in display order. Raises InputError for an unknown format, a missing
    matplotlib, a file that is not a cablebot result (or of another layout version, or lacking a dataset a view
    needs), or an existing figure. The figures appear together or not at all (`cablebot_cli.output_set`).
    """
    if fmt not in FORMATS:
        raise InputError(f"unknown figure format {fmt!r}; expected one of {', '.join(FORMATS)}")
    require_matplotlib()
    result = read_result(path)
    directory = Path(output_dir) if output_dir is not None else default_plot_directory(path)
    refuse_file_as_directory(directory, "the figures")
    _require_datasets(result)
    figure_makers = views(result)
    targets = [directory / f"{name}.{fmt}" for name in figure_makers]
    with OutputSet(directory, expected=targets, force=force) as output:
        for target, make_figure in zip(targets, figure_makers.values()):
            try:
                figure = make_figure(result)
            except (KeyError, IndexError, ValueError) as error:
                raise InputError(f"{path}: cannot draw the {target.stem} view: the file lacks or has malformed "
                                 f"data ({type(error).__name__}: {error})") from None
            save_figure(figure, output.staged(target), fmt)
            raise_if_interrupted()
    return targets
