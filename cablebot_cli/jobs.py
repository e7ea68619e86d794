"""The batch jobs behind the CLI commands, callable from a notebook too: scenario in, result files out.

Each job runs the `preflight` checks, then the library on a validated `Scenario`, writes its HDF5 file, summary
tables and (when asked) figures as one output set, and returns what it wrote. Long computations run through
`run_interruptibly`, so that SIGINT and SIGTERM end them promptly. Output paths default to `results/<scenario name>.h5` (simulation) and
`results/<scenario name>.dlcc.h5` (DLCC) under the current directory.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from typing import TYPE_CHECKING


from cablebot_cli.controllers.design import design_gains
from cablebot_cli.dlcc import ProgressCallback, find_dlcc
from cablebot_cli.outcome import DlccResult, Run
from cablebot_cli.provenance import software_versions
from cablebot_cli.interrupts import run_interruptibly
from cablebot_cli.output_set import OutputSet
from cablebot_cli.preflight import preflight
from cablebot_cli.results import write_dlcc, write_simulation
from cablebot_cli.scenario import Scenario
from cablebot_cli.simulator import prepare, robot_arrays, run_payloads
from cablebot_cli.statics import EquilibriumOptions
from cablebot_cli.summary import SummaryRow, dlcc_summary, simulation_summary, summary_table_paths

if TYPE_CHECKING:
    from cablebot_cli.studies.maps import ProgressCallback as MapProgress
    from cablebot_cli.studies.maps import WorkspaceMap

DEFAULT_RESULTS_DIRECTORY = Path("results")
DLCC_SUFFIX = ".dlcc.h5"


@dataclass(frozen=True)
class SimulationJob:
    """What `simulate_to_file` produced."""

    run: Run
    summary: list[SummaryRow]
    result_path: Path
    table_paths: tuple[Path, Path]
    figures: list[Path] = field(default_factory=list)


def _provenance(scenario: Scenario) -> dict:
    """What every result file records of where it came from: the resolved scenario and the software versions, and
    for an open loop the controller whose torques it replays (they are its `motor/torque`)."""
    extra = software_versions()
    if scenario.controller.law == "open_loop":
        extra["feedforward"] = (
            f"open loop: motor/torque replays the torques of the {scenario.controller.open_loop_law} law on the "
            "nominal plant (the platform without payload, no disturbance), stage by stage"
        )
    return {
        "scenario_name": scenario.name,
        "scenario_yaml": scenario.to_yaml(),
        "scenario_sha256": scenario.sha256(),
        "extra_root_attrs": extra,
    }


def default_output_path(scenario: Scenario, suffix: str = ".h5") -> Path:
    return DEFAULT_RESULTS_DIRECTORY / f"{scenario.name}{suffix}"


def simulation_figures(scenario: Scenario) -> list[SummaryRow]:
    """The summary figures of `cablebot simulate` for `scenario`, computed without writing any file."""
    (run,) = run_payloads(prepare(scenario), [scenario.payload.mass], record=False)
    return simulation_summary(run, position_error_bound=scenario.limits.position_error)


def _planned_outputs(result_path: Path, kind: str, plot: bool) -> list[Path]:
    """The files a job will write, known before it runs: the HDF5 file, its tables and, with `plot`, the
    figures the kind can have (the figures of a DLCC file depend on its content; all of them are checked)."""
    planned = [result_path, *summary_table_paths(result_path)]
    if plot:
        from cablebot_cli.plots import default_plot_directory, possible_views, require_matplotlib

        require_matplotlib()  # refuse before the computation, not after it
        directory = default_plot_directory(result_path)
        planned += [directory / f"{view}.png" for view in possible_views(kind)]
    return planned


def _stage_figures(output: OutputSet, result_path: Path) -> list[Path]:
    """Draw the figures of the staged result file into the staged `<stem>_plots/`; return their targets."""
    from cablebot_cli.plots import default_plot_directory, plot_result

    staged_result = output.staged(result_path)
    directory = default_plot_directory(result_path)
    staged = plot_result(staged_result, default_plot_directory(staged_result), force=True)
    return [directory / path.name for path in staged]


def simulate_to_file(
    scenario: Scenario,
    output: Path | None = None,
    *,
    force: bool = False,
    plot: bool = False,
    compress: bool = False,
    source: str | None = None,
    progress: ProgressCallback | None = None,
) -> SimulationJob:
    """Run `cablebot simulate`: one closed-loop run with the scenario's payload, written as one output set (the
    HDF5 file, its summary tables and, with `plot`, its figures; `cablebot_cli.output_set`), its time series
    gzip-compressed with `compress`.

    Refuses (InputError) before any computation what `preflight` refuses, and an output that exists when
    `force` is False. `source` names the scenario in messages (default: its name). `progress(steps_done,
    steps_in_all, "simulate (steps)")` follows the integration.
    """
    preflight(scenario, "simulate", source or scenario.name)
    result_path = Path(output) if output is not None else default_output_path(scenario)
    table_paths = summary_table_paths(result_path)
    with OutputSet(result_path.parent, expected=_planned_outputs(result_path, "simulation", plot), force=force) as files:
        prepared = run_interruptibly(lambda: prepare(scenario))
        on_progress = None if progress is None else lambda done, in_all: progress(done, in_all, "simulate (steps)")
        (run,) = run_interruptibly(
            lambda: run_payloads(prepared, [scenario.payload.mass], record=True, on_progress=on_progress)
        )
        summary = simulation_summary(run, position_error_bound=scenario.limits.position_error)
        write_simulation(
            result_path,
            run,
            gains=prepared.gains,
            summary_rows=summary,
            status=run.monitors.status,
            output_set=files,
            compress=compress,
            **_provenance(scenario),
        )
        figures = _stage_figures(files, result_path) if plot else []
    return SimulationJob(run=run, summary=summary, result_path=result_path, table_paths=table_paths, figures=figures)


@dataclass(frozen=True)
class DlccJob:
    """What `dlcc_to_file` produced."""

    result: DlccResult
    summary: list[SummaryRow]
    result_path: Path
    table_paths: tuple[Path, Path]
    figures: list[Path] = field(default_factory=list)


def dlcc_figures(scenario: Scenario) -> list[SummaryRow]:
    """The summary figures of `cablebot dlcc` for `scenario`, computed without writing any file."""
    return dlcc_summary(find_dlcc(scenario), position_error_bound=scenario.limits.position_error)


def dlcc_to_file(
    scenario: Scenario,
    output: Path | None = None,
    *,
    force: bool = False,
    progress: ProgressCallback | None = None,
    plot: bool = False,
    compress: bool = False,
    source: str | None = None,
) -> DlccJob:
    """Run `cablebot dlcc`: the DLCC search of the scenario's `dlcc` section, written as one output set like
    `simulate_to_file` (with the same up-front refusals)."""
    preflight(scenario, "dlcc", source or scenario.name)
    result_path = Path(output) if output is not None else default_output_path(scenario, DLCC_SUFFIX)
    table_paths = summary_table_paths(result_path)
    with OutputSet(result_path.parent, expected=_planned_outputs(result_path, "dlcc", plot), force=force) as files:
        result = run_interruptibly(lambda: find_dlcc(scenario, progress=progress))
        summary = dlcc_summary(result, position_error_bound=scenario.limits.position_error)
        write_dlcc(
            result_path,
            result,
            gains=design_gains(scenario.controller, scenario.robot_class),
            summary_rows=summary,
            dof_names=scenario.robot_class.dof_names,
            cable_count=scenario.robot.cable_count,
            output_set=files,
            compress=compress,
            **_provenance(scenario),
        )
        figures = _stage_figures(files, result_path) if plot else []
    return DlccJob(result=result, summary=summary, result_path=result_path, table_paths=table_paths, figures=figures)


@dataclass(frozen=True)
class WorkspaceJob:
    """What `workspace_to_file` produced."""

    summary: list[SummaryRow]
    map_path: Path
    table_paths: tuple[Path, Path]


def workspace_to_file(
    workspace_map: WorkspaceMap,
    output: Path | None = None,
    *,
    force: bool = False,
    scheduler: str | None = None,
    progress: MapProgress | None = None,
) -> WorkspaceJob:
    """Run `cablebot workspace`: compute the map and write the map file and its summary tables as one output
    set (refusing an existing output without `force` before any computation)."""
    from cablebot_cli.studies.map_file import default_map_path, map_outputs, write_map
    from cablebot_cli.studies.maps import compute_map, map_summary

    map_path = Path(output) if output is not None else default_map_path(workspace_map)
    with OutputSet(map_path.parent, expected=map_outputs(map_path), force=force) as files:
        result = run_interruptibly(lambda: compute_map(workspace_map, scheduler=scheduler, progress=progress))
        summary = map_summary(workspace_map, result)
        write_map(map_path, workspace_map, result, summary, files)
    return WorkspaceJob(summary=summary, map_path=map_path, table_paths=summary_table_paths(map_path))


def static_capacity_of(scenario: Scenario, pose: np.ndarray) -> float:
    """The static capacity [kg] of the scenario's robot at rest at `pose` (n,) (NaN when nothing can be held)."""
    from cablebot_cli.capacity import static_capacity

    (capacity,) = static_capacity(
        robot_arrays(scenario), np.array([pose], dtype=float), scenario.robot.platform.mass,
        min_tension=EquilibriumOptions.of(scenario).min_tension,
    )
    return float(capacity)
