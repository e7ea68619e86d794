"""The batch jobs behind the CLI commands, callable from a notebook too: scenario in, result files out.

Each job runs the library on a validated `Scenario`, writes its HDF5 file and summary tables atomically, and
returns what it wrote. Output paths default to `results/<scenario name>.h5` (simulation) and
`results/<scenario name>.dlcc.h5` (DLCC) under the current directory.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from cablebot_cli.controllers.design import design_gains
from cablebot_cli.dlcc import ProgressCallback, find_dlcc
from cablebot_cli.outcome import DlccResult, Run
from cablebot_cli.provenance import software_versions
from cablebot_cli.files import refuse_overwrite
from cablebot_cli.results import write_dlcc, write_simulation
from cablebot_cli.scenario import Scenario
from cablebot_cli.errors import InputError
from cablebot_cli.robot.distribution import DISTRIBUTION_METHODS
from cablebot_cli.scenario import broadcast
from cablebot_cli.simulator import prepare, reference_samples, robot_arrays, run_payloads, start_pose
from cablebot_cli.statics import StaticEquilibrium, static_equilibrium
from cablebot_cli.summary import SummaryRow, dlcc_summary, simulation_summary, summary_table_paths

DEFAULT_RESULTS_DIRECTORY = Path("results")
DLCC_SUFFIX = ".dlcc.h5"


@dataclass(frozen=True)
class SimulationJob:
    """What `simulate_to_file` produced."""

    run: Run
    summary: list[SummaryRow]
    result_path: Path
    table_paths: tuple[Path, Path]


def _provenance(scenario: Scenario) -> dict:
    """What every result file records of where it came from: the resolved scenario and the software versions."""
    return {
        "scenario_name": scenario.name,
        "scenario_yaml": scenario.to_yaml(),
        "scenario_sha256": scenario.sha256(),
        "extra_root_attrs": software_versions(),
    }


def default_output_path(scenario: Scenario, suffix: str = ".h5") -> Path:
    return DEFAULT_RESULTS_DIRECTORY / f"{scenario.name}{suffix}"


def simulation_figures(scenario: Scenario) -> list[SummaryRow]:
    """The summary figures of `cablebot simulate` for `scenario`, computed without writing any file."""
    (run,) = run_payloads(prepare(scenario), [scenario.payload.mass], record=False)
    return simulation_summary(run, position_error_bound=scenario.limits.position_error)


def simulate_to_file(scenario: Scenario, output: Path | None = None, *, force: bool = False) -> SimulationJob:
    """Run `cablebot simulate`: one closed-loop run with the scenario's payload, written as DESIGN.md §3.3–3.4.

    Refuses (InputError) before any computation when an output exists and `force` is False.
    """
    result_path = Path(output) if output is not None else default_output_path(scenario)
    table_paths = summary_table_paths(result_path)
    refuse_overwrite([result_path, *table_paths], force=force)
    prepared = prepare(scenario)
    (run,) = run_payloads(prepared, [scenario.payload.mass], record=True)
    summary = simulation_summary(run, position_error_bound=scenario.limits.position_error)
    write_simulation(
        result_path,
        run,
        gains=prepared.gains,
        summary_rows=summary,
        status=run.monitors.status,
        force=force,
        **_provenance(scenario),
    )
    return SimulationJob(run=run, summary=summary, result_path=result_path, table_paths=table_paths)


@dataclass(frozen=True)
class DlccJob:
    """What `dlcc_to_file` produced."""

    result: DlccResult
    summary: list[SummaryRow]
    result_path: Path
    table_paths: tuple[Path, Path]


def dlcc_figures(scenario: Scenario) -> list[SummaryRow]:
    """The summary figures of `cablebot dlcc` for `scenario`, computed without writing any file."""
    return dlcc_summary(find_dlcc(scenario), position_error_bound=scenario.limits.position_error)


def dlcc_to_file(
    scenario: Scenario, output: Path | None = None, *, force: bool = False, progress: ProgressCallback | None = None
) -> DlccJob:
    """Run `cablebot dlcc`: the DLCC search of the scenario's `dlcc` section, written as DESIGN.md §3.3–3.4.

    Refuses (InputError) before any computation when an output exists and `force` is False.
    """
    result_path = Path(output) if output is not None else default_output_path(scenario, DLCC_SUFFIX)
    table_paths = summary_table_paths(result_path)
    refuse_overwrite([result_path, *table_paths], force=force)
    result = find_dlcc(scenario, progress=progress)
    summary = dlcc_summary(result, position_error_bound=scenario.limits.position_error)
    write_dlcc(
        result_path,
        result,
        gains=design_gains(scenario.controller, scenario.robot_class),
        summary_rows=summary,
        dof_names=scenario.robot_class.dof_names,
        cable_count=scenario.robot.cable_count,
        force=force,
        **_provenance(scenario),
    )
    return DlccJob(result=result, summary=summary, result_path=result_path, table_paths=table_paths)


def statics_of(scenario: Scenario, pose: tuple[float, ...] | None = None, payload: float | None = None) -> StaticEquilibrium:
    """`cablebot statics`: the tensions, torques and verdict at rest at `pose` (the class's n DOFs; default the
    scenario's start pose) carrying `payload` kg (default `payload.mass`), with the scenario's distribution."""
    robot_class = scenario.robot_class
    if pose is None:
        pose_values = start_pose(scenario, reference_samples(scenario, np.zeros(1)))
    else:
        if len(pose) != robot_class.dof_count:
            raise InputError(
                f"--pose: expected {robot_class.dof_count} values ({', '.join(robot_class.dof_names)}) for a "
                f"{scenario.robot.kind} robot, got {len(pose)}"
            )
        pose_values = np.array(pose, dtype=float)
    z = pose_values[robot_class.z_slot]
    if not 0.0 < z < scenario.robot.frame_height:
        raise InputError(f"--pose: z = {z:g} m is outside the workspace (0 < z < {scenario.robot.frame_height:g} m)")
    carried = scenario.payload.mass if payload is None else payload
    if not (np.isfinite(carried) and carried >= 0.0):
        raise InputError(f"--payload: expected a mass of at least 0 kg, found {carried}")
    controller, limits = scenario.controller, scenario.limits
    return static_equilibrium(
        robot_arrays(scenario),
        pose_values,
        scenario.robot.platform.mass + carried,
        min_tension=-np.inf if limits.min_tension is None else limits.min_tension,
        distribution_method=DISTRIBUTION_METHODS[controller.distribution],
        tension_weights=np.array(broadcast(controller.tension_weights, scenario.robot.cable_count)),
    )
