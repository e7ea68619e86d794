"""The `cablebot` command line: parse the arguments, call the library, print, exit.

A command is a few lines: load the scenario, call one library function, print its answer (what the commands
print and check around that call is in console.py). The exit codes are applied once, for every command, by
`_ExitCodeGroup`:

* 0 — success (a run that violates a constraint or diverges is a result, not an error);
* 2 — invalid input: an `InputError` (printed as `error: <message>`) or a usage error;
* 3 — `cablebot check`: a figure moved beyond its baseline tolerance;
* 1 — an unexpected internal failure (printed as `internal error: <type>: <message>`; `--debug` re-raises
  it to show the traceback);
* 130 / 143 — interrupted by SIGINT / SIGTERM (printed as `interrupted by SIGINT; ...`, saying whether the
  output set was written);
* 141 — the reader of standard output closed the pipe (`| head`): ended quietly, as a shell tool is.

Library modules are imported inside the commands, so that `cablebot --help` never loads numba, scipy, h5py or
python-control (`validate` loads the kernel module: it runs the same checks as `simulate`, `preflight`).
"""

from __future__ import annotations

import gc
import os
import sys
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer
from typer.core import TyperGroup

from cablebot_cli import __version__, console
from cablebot_cli.errors import InputError
from cablebot_cli.interrupts import Interrupted, abandoned_work, handling_interrupts

if TYPE_CHECKING:
    from cablebot_cli.jobs import DlccJob, SimulationJob
    from cablebot_cli.scenario import Scenario

    ProgressCallback = Callable[[int, int, str], None] | None

EXIT_INTERNAL_ERROR = 1
EXIT_INPUT_ERROR = 2
EXIT_REGRESSION = 3
EXIT_BROKEN_PIPE = 141
"""128 + SIGPIPE: what a shell reports for a tool whose reader closed the pipe."""


class _ExitCodeGroup(TyperGroup):
    """The command group, turning the exceptions of any command into the documented exit codes."""

    def invoke(self, ctx: typer.Context) -> Any:
        from cablebot_cli.output_set import commit_count

        commits_before = commit_count()
        try:
            with handling_interrupts():
                return super().invoke(ctx)
        except Interrupted as interruption:
            wrote = commit_count() > commits_before
            note = "the output set was written completely before it" if wrote else "no output written"
            typer.echo(f"interrupted by {interruption.signal.name}; {note}", err=True)
            raise typer.Exit(interruption.exit_code) from None
        except (typer.Exit, typer.Abort, typer.TyperException):
            raise  # normal exits and usage errors keep typer's handling and exit codes
        except InputError as error:
            typer.echo(f"error: {error}", err=True)
            raise typer.Exit(EXIT_INPUT_ERROR) from None
        except BrokenPipeError:
            # The reader of standard output left (`cablebot ... | head`): stop quietly, as a shell tool does, and
            # point the stream at /dev/null so that the interpreter's last flush does not fail again.
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
            raise typer.Exit(EXIT_BROKEN_PIPE) from None
        except Exception as error:
            if ctx.params.get("debug"):
                raise
            message = f"internal error: {type(error).__name__}: {error} (rerun with --debug for the traceback)"
            typer.echo(message, err=True)
            raise typer.Exit(EXIT_INTERNAL_ERROR) from None


app = typer.Typer(
    cls=_ExitCodeGroup,
    name="cablebot",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)

# Options shared by several commands.
ScenarioArgument = Annotated[
    Path, typer.Argument(metavar="SCENARIO", help="Scenario YAML file.", show_default=False)
]
OverridesOption = Annotated[
    list[str] | None,
    typer.Option(
        "--set",
        metavar="PATH=VALUE",
        help="Override one scenario field, e.g. --set payload.mass=2 or --set robot.cables.0.base_point=[0,0.7,0]. "
        "VALUE is YAML. Repeatable.",
        show_default=False,
    ),
]
ForceOption = Annotated[bool, typer.Option("--force", help="Overwrite the output file if it exists.")]
OutputOption = Annotated[
    Path | None,
    typer.Option("--output", "-o", help="Result file (default: results/<scenario name>.h5).", show_default=False),
]
QuietOption = Annotated[bool, typer.Option("--quiet", "-q", help="Print nothing but errors.")]
SchedulerOption = Annotated[
    str | None,
    typer.Option("--scheduler", metavar="ADDRESS",
                 help="Run on this Dask cluster (tcp://host:port or a scheduler file) instead of a local one.",
                 show_default=False),
]
WorkersOption = Annotated[
    int | None,
    typer.Option("--workers", "-n", min=1, help="Threads of the local cluster, in this process (default: one per core).",
                 show_default=False),
]
PlotOption = Annotated[
    bool, typer.Option("--plot", help="Also write the figures beside the result (<stem>_plots/, needs matplotlib).")
]
CompressOption = Annotated[
    bool,
    typer.Option("--compress", help="gzip the recorded time series: files a third to three quarters smaller, "
                                    "written 7-12 ms per MB slower."),
]


def _print_version(value: bool) -> None:
    if value:
        typer.echo(f"cablebot {__version__}")
        raise typer.Exit()


@app.callback()
def _global_options(
    debug: Annotated[bool, typer.Option("--debug", help="Show the traceback of an internal error.")] = False,
    version: Annotated[
        bool, typer.Option("--version", callback=_print_version, is_eager=True, help="Print the version and exit.")
    ] = False,
) -> None:
    """Closed-loop sliding-mode simulation and Dynamic Load Carrying Capacity of cable-suspended robots.

    Exit codes: 0 success, 2 invalid input, 3 regression (check), 1 internal error, 130 SIGINT, 143 SIGTERM
    (sweep: --resume continues).
    """
    # `debug` is read from the context by _ExitCodeGroup when a command fails.


@app.command()
def validate(scenario_file: ScenarioArgument, overrides: OverridesOption = None) -> None:
    """Check a scenario file as `simulate` (and `dlcc`, with a dlcc section) would; print warnings and a summary."""
    scenario = console.read_scenario(scenario_file, overrides, quiet=False)
    commands = ("simulate", "dlcc") if scenario.dlcc is not None else ("simulate",)
    reports = [console.run_preflight(scenario, command, scenario_file, quiet=True) for command in commands]
    for warning in dict.fromkeys(warning for report in reports for warning in report.warnings):
        typer.echo(f"warning: {scenario_file}: {warning}", err=True)
    typer.echo(f"ok: {scenario_file} ({console.scenario_summary(scenario)})")
    for command, report in zip(commands, reports):
        typer.echo(f"  {command}: {report.work.describe()}")
    console.note_first_compile(scenario)


@app.command()
def schema(
    output: Annotated[
        Path | None,
        typer.Option("--output", "-o", help="Write the schema to this file instead of stdout.", show_default=False),
    ] = None,
    force: ForceOption = False,
) -> None:
    """Print the JSON Schema of the scenario file (for editors and linters)."""
    import json

    from cablebot_cli.scenario import scenario_json_schema

    text = json.dumps(scenario_json_schema(), indent=2, ensure_ascii=False) + "\n"
    if output is None:
        typer.echo(text, nl=False)
        return
    console.write_text(output, text, force)
    typer.echo(f"wrote {output}")


@app.command()
def export(
    result_file: Annotated[
        Path, typer.Argument(metavar="RESULT", help="Result file (.h5) of simulate or dlcc, or a study file (its kept runs).",
                             show_default=False)
    ],
    csv_dir: Annotated[
        Path, typer.Option("--csv", metavar="DIR", help="Directory for the CSV files (created).", show_default=False)
    ],
    force: Annotated[bool, typer.Option("--force", help="Overwrite existing CSV files.")] = False,
    quiet: QuietOption = False,
) -> None:
    """Write the time series of a result file (or a study's kept runs) as CSV: one wide table per run, with names
    and units in the header."""
    from cablebot_cli.export import export_csv

    paths = export_csv(result_file, csv_dir, force=force)
    if not quiet:
        typer.echo("wrote " + ", ".join(str(path) for path in paths))


@app.command()
def simulate(
    scenario_file: ScenarioArgument,
    output: OutputOption = None,
    force: ForceOption = False,
    overrides: OverridesOption = None,
    quiet: QuietOption = False,
    plot: PlotOption = False,
    compress: CompressOption = False,
) -> None:
    """Run the closed loop of a scenario and write the HDF5 result and its summary tables."""
    from cablebot_cli.jobs import simulate_to_file

    def run(scenario: Scenario, progress: ProgressCallback) -> SimulationJob:
        return simulate_to_file(
            scenario, output, force=force, plot=plot, compress=compress, source=str(scenario_file), progress=progress
        )

    _run_scenario_job("simulate", scenario_file, overrides, quiet, plot, run, progress_label="simulate (steps)")


@app.command()
def gains(scenario_file: ScenarioArgument, overrides: OverridesOption = None) -> None:
    """Print the controller gains of every DOF: k_p, k_d, the SMC λ and k (Eq. 20) and the closed-loop poles."""
    from cablebot_cli.controllers.design import design_gains
    from cablebot_cli.gain_table import format_gain_table

    scenario = console.read_scenario(scenario_file, overrides, quiet=False)
    try:
        gain_set = design_gains(scenario.controller, scenario.robot_class)
    except InputError as error:
        field = "" if str(error).startswith("controller.") else "controller.gains: "
        raise InputError(f"{scenario_file}: {field}{error}") from None
    typer.echo(format_gain_table(gain_set, scenario))


@app.command()
def dlcc(
    scenario_file: ScenarioArgument,
    output: Annotated[
        Path | None,
        typer.Option("--output", "-o", help="Result file (default: results/<scenario name>.dlcc.h5).", show_default=False),
    ] = None,
    force: ForceOption = False,
    overrides: OverridesOption = None,
    quiet: QuietOption = False,
    plot: PlotOption = False,
    compress: CompressOption = False,
) -> None:
    """Search the Dynamic Load Carrying Capacity of a scenario (its `dlcc` section) and write the result."""
    from cablebot_cli.jobs import dlcc_to_file

    def run(scenario: Scenario, progress: ProgressCallback) -> DlccJob:
        return dlcc_to_file(
            scenario, output, force=force, progress=progress, plot=plot, compress=compress, source=str(scenario_file)
        )

    _run_scenario_job("dlcc", scenario_file, overrides, quiet, plot, run, progress_label="DLCC search")


@app.command()
def statics(
    scenario_file: ScenarioArgument,
    pose: Annotated[
        str | None,
        typer.Option("--pose", help="Pose at rest in frame F (z down, also for a frame: z_up file), one value per "
                     "DOF of the robot class, e.g. '0, 0, 0.45, 0, 0, 0' (default: the scenario's start pose).",
                     show_default=False),
    ] = None,
    payload: Annotated[
        float | None,
        typer.Option("--payload", help="Payload mass in kg (default: the scenario's payload.mass).", show_default=False),
    ] = None,
    overrides: OverridesOption = None,
) -> None:
    """Print the tensions, motor torques and verdict that hold the robot at rest at one pose."""
    from cablebot_cli.jobs import static_capacity_of
    from cablebot_cli.statics import checked_statics_inputs, statics_at
    from cablebot_cli.summary import format_table, statics_summary

    scenario = console.read_scenario(scenario_file, overrides, quiet=False)
    at_pose, carried = checked_statics_inputs(scenario, None if pose is None else console.parse_pose(pose), payload)
    console.announce_statics_compile(scenario, quiet=False)
    equilibrium = statics_at(scenario, at_pose, carried)
    capacity = static_capacity_of(scenario, equilibrium.pose)
    typer.echo(format_table(statics_summary(equilibrium, scenario.robot_class.dof_names, capacity)))


@app.command()
def check(
    scenario_files: Annotated[
        list[Path] | None,
        typer.Argument(metavar="SCENARIO", help="Scenario YAML files (default: every scenarios/*.yaml).",
                       show_default=False),
    ] = None,
    baseline: Annotated[
        Path | None,
        typer.Option("--baseline", help="Directory of the baseline files (default: results/reference).",
                     show_default=False),
    ] = None,
    update: Annotated[
        bool, typer.Option("--update", help="Rewrite the baselines with the figures now, keeping their tolerances.")
    ] = False,
    jobs: Annotated[
        int | None,
        typer.Option("--jobs", "-j", min=1, help="Scenarios run in parallel (default: the number of cores).",
                     show_default=False),
    ] = None,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="No progress lines on stderr.")] = False,
) -> None:
    """Re-run scenarios and check their summary figures against the baselines; exit 3 when any moved."""
    from cablebot_cli import regression
    from cablebot_cli.jit import available_cores

    paths = scenario_files or regression.shipped_scenarios()
    baseline = regression.DEFAULT_BASELINE_DIRECTORY if baseline is None else baseline
    options = {
        "jobs": jobs or available_cores(),
        "every_scenario": not scenario_files,
        "on_progress": None if quiet else lambda *progress: typer.echo(regression.format_progress(*progress), err=True),
    }
    console.announce_compile_in_workers(quiet, paths)
    if update:
        typer.echo(regression.format_update_report(regression.update_baselines(paths, baseline, **options)))
        return
    report = regression.check_scenarios(paths, baseline, **options)
    typer.echo(regression.format_check_report(report))
    if not report.passed:
        raise typer.Exit(EXIT_REGRESSION)


@app.command()
def sweep(
    sweep_file: Annotated[
        Path, typer.Argument(metavar="FILE", help="Sweep file (YAML naming a base scenario).", show_default=False)
    ],
    output: Annotated[
        Path | None,
        typer.Option("--output", "-o", help="Study file (default: results/<sweep name>.study.h5).", show_default=False),
    ] = None,
    scheduler: SchedulerOption = None,
    workers: WorkersOption = None,
    resume: Annotated[
        bool, typer.Option("--resume", help="Continue an interrupted sweep: compute only the missing points.")
    ] = False,
    force: ForceOption = False,
    quiet: QuietOption = False,
) -> None:
    """Run a study: every point of a grid or Monte Carlo sweep as simulate or dlcc, on Dask; one table out."""
    from cablebot_cli.studies.description import read_sweep
    from cablebot_cli.studies.sweep import run_sweep

    console.refuse_workers_with_scheduler(scheduler, workers)
    study = read_sweep(sweep_file)
    _collect_garbage_from_here()
    console.announce_compile(quiet)
    with console.keeping_finished("points", "sweep", sweep_file, output), console.progress_bar(quiet, "sweep") as progress:
        report = run_sweep(study, output, scheduler=scheduler, workers=workers, resume=resume, force=force,
                           progress=progress)
    if not quiet:
        statuses = ", ".join(f"{count} {status}" for status, count in sorted(report.statuses.items()))
        typer.echo(f"{len(study.points)} points ({report.computed} computed, {report.reused} resumed) in "
                   f"{report.wall_seconds:.1f} s: {statuses}")
        typer.echo(f"wrote {report.study_path}, {report.csv_path}")


@app.command()
def tune(
    tune_file: Annotated[
        Path, typer.Argument(metavar="FILE", help="Tune file (YAML naming a base scenario with a dlcc section).",
                             show_default=False)
    ],
    output: Annotated[
        Path | None,
        typer.Option("--output", "-o", help="Tune file (default: results/<tune name>.tune.h5).", show_default=False),
    ] = None,
    scheduler: SchedulerOption = None,
    workers: WorkersOption = None,
    resume: Annotated[
        bool, typer.Option("--resume", help="Continue an interrupted search: recorded evaluations are not repeated.")
    ] = False,
    force: ForceOption = False,
    quiet: QuietOption = False,
) -> None:
    """Search the controller gains that maximise the DLCC (differential evolution on Dask); write every
    evaluation, the best gains and a ready scenario with them."""
    from cablebot_cli.studies.tune import run_tune
    from cablebot_cli.studies.tune_description import read_tune

    console.refuse_workers_with_scheduler(scheduler, workers)
    tuning = read_tune(tune_file)
    _collect_garbage_from_here()
    console.announce_compile(quiet)
    with console.keeping_finished("evaluations", "tune", tune_file, output), console.progress_bar(quiet, "tune") as progress:
        report = run_tune(tuning, output, scheduler=scheduler, workers=workers, resume=resume, force=force,
                          progress=progress)
    if not quiet:
        result = report.result
        gains = ", ".join(f"{parameter.label} = {value:.6g}" for parameter, value in zip(tuning.parameters, result.best.values))
        typer.echo(f"{len(result.evaluations)} evaluations ({result.computed} computed, {result.reused} resumed) in "
                   f"{result.wall_seconds:.1f} s; stopped: {result.stop_reason}")
        typer.echo(f"DLCC: start {result.start.dlcc:.4f} kg -> best {result.best.dlcc:.4f} kg "
                   f"(binding: {result.best.binding}); best gains: {gains}")
        typer.echo(f"wrote {report.tune_path}, {report.csv_path}, {report.best_scenario_path}")


@app.command()
def workspace(
    map_file: Annotated[
        Path, typer.Argument(metavar="FILE", help="Map file (YAML naming a base scenario, with a workspace section).",
                             show_default=False)
    ],
    output: Annotated[
        Path | None,
        typer.Option("--output", "-o", help="Map file to write (default: results/<map name>.map.h5).",
                     show_default=False),
    ] = None,
    scheduler: Annotated[
        str | None,
        typer.Option("--scheduler", metavar="ADDRESS",
                     help="Solve the capacity LPs on this Dask cluster (tcp://host:port or a scheduler file).",
                     show_default=False),
    ] = None,
    force: ForceOption = False,
    quiet: QuietOption = False,
) -> None:
    """Map the workspace: static capacity, static feasibility and tensions per payload, and cond(S_j) on a grid
    of poses; one HDF5 map file and its summary tables."""
    from cablebot_cli.jobs import workspace_to_file
    from cablebot_cli.studies.maps import read_map
    from cablebot_cli.summary import format_table

    workspace_map = read_map(map_file)
    _collect_garbage_from_here()
    console.announce_statics_compile(workspace_map.scenario, quiet)
    with console.progress_bar(quiet, "workspace") as progress:
        job = workspace_to_file(workspace_map, output, force=force, scheduler=scheduler, progress=progress)
    if not quiet:
        typer.echo(format_table(job.summary))
        typer.echo(f"wrote {job.map_path}, {job.table_paths[0]}, {job.table_paths[1]}")


@app.command()
def plot(
    result_file: Annotated[
        Path,
        typer.Argument(metavar="RESULT", help="File (.h5) of simulate, dlcc, sweep, tune or workspace.",
                       show_default=False),
    ],
    output_dir: Annotated[
        Path | None,
        typer.Option("--output", "-o", help="Directory for the figures (default: <stem>_plots/ beside the file).",
                     show_default=False),
    ] = None,
    fmt: Annotated[str, typer.Option("--format", help="Figure format: png, svg or pdf.")] = "png",
    force: Annotated[bool, typer.Option("--force", help="Overwrite existing figures.")] = False,
    pose: Annotated[
        str | None,
        typer.Option("--pose", help="Map files: the pose of the robot picture, one value per DOF (default: the "
                     "map's fixed pose).", show_default=False),
    ] = None,
    quiet: QuietOption = False,
) -> None:
    """Draw the figures of a result, study, tune or map file, one file per view (path, errors, torques, ...; a DLCC
    search's history; a study's figures against its axes, heatmaps, histograms; a tuning's convergence; a map's
    capacity, feasible region, conditioning and the robot)."""
    from cablebot_cli.studies.map_file import is_map_file
    from cablebot_cli.studies.study_file import is_study_file
    from cablebot_cli.studies.tune_file import is_tune_file

    _collect_garbage_from_here()  # matplotlib's figures hold reference cycles
    if is_map_file(result_file):
        from cablebot_cli.plots.map_figures import plot_map

        paths = plot_map(result_file, output_dir, fmt=fmt, force=force,
                         pose=None if pose is None else console.parse_pose(pose))
        if not quiet:
            typer.echo("wrote " + ", ".join(str(path) for path in paths))
        return
    if pose is not None:
        raise InputError("--pose: only a map file (cablebot workspace) has a robot picture")
    if is_study_file(result_file):
        from cablebot_cli.studies.figures import plot_study as plot_result
    elif is_tune_file(result_file):
        from cablebot_cli.plots.tune_figures import plot_tune as plot_result
    else:
        from cablebot_cli.plots import plot_result

    paths = plot_result(result_file, output_dir, fmt=fmt, force=force)
    if not quiet:
        typer.echo("wrote " + ", ".join(str(path) for path in paths))


@app.command()
def compare(
    result_files: Annotated[
        list[Path], typer.Argument(metavar="RESULT", help="Two or more result files (.h5).", show_default=False)
    ],
    output_dir: Annotated[
        Path | None,
        typer.Option("--output", "-o", help="Also write compare.csv, compare.md and overlay figures here.",
                     show_default=False),
    ] = None,
    fmt: Annotated[str, typer.Option("--format", help="Figure format: png, svg or pdf.")] = "png",
    force: Annotated[
        bool, typer.Option("--force", help="Compare files of different robots or trajectories; overwrite outputs.")
    ] = False,
) -> None:
    """Print the summary figures of several result files side by side, with their differences from the first."""
    from cablebot_cli.compare import check_comparison_output, format_comparison, load_comparison, write_comparison

    comparison = load_comparison(result_files, force=force)
    output = None if output_dir is None else check_comparison_output(comparison, output_dir, fmt=fmt, force=force)
    typer.echo(format_comparison(comparison))
    if output is not None:
        _collect_garbage_from_here()  # matplotlib's figures hold reference cycles
        written = write_comparison(comparison, output)
        typer.echo("wrote " + ", ".join(str(path) for path in written))


def main() -> None:
    """Entry point of the `cablebot` console script and of `python -m cablebot_cli`.

    The cyclic garbage collector is paused for the command: its start-up (imports, numba's registries,
    validation, a first compile) allocates some 140 000 long-lived objects and little cyclic garbage (about
    1 400 objects for a whole `simulate` or `dlcc`). The collector's passes over them took 0.3 s of a 1.2 s warm
    `simulate` and 10–20 % of a first compile, and its last pass at exit 0.2 s more. What is alive at the end is
    frozen, so that the interpreter's last pass skips it, and the collector runs again for whatever follows.
    Commands that loop over many points or figures resume collection once their inputs are read
    (`_collect_garbage_from_here`).
    """
    gc.disable()
    try:
        _run_app()
    finally:
        gc.freeze()
        gc.enable()


def _run_scenario_job(
    command: str,
    scenario_file: Path,
    overrides: list[str] | None,
    quiet: bool,
    plot: bool,
    run: Callable[[Scenario, ProgressCallback], SimulationJob | DlccJob],
    progress_label: str,
) -> None:
    """`simulate` and `dlcc`: read the scenario, start the kernel's compile where it helps, run the command's
    checks, then `run(scenario, progress)` under a progress bar, and print what it did."""
    scenario = console.read_scenario(scenario_file, overrides, quiet)
    console.compile_kernel_ahead(scenario, quiet)
    console.run_preflight(scenario, command, scenario_file, quiet)
    if plot:
        _collect_garbage_from_here()  # matplotlib's figures hold reference cycles
    with console.progress_bar(quiet, progress_label) as progress:
        job = run(scenario, progress)
    console.report_job(job, quiet)


def _collect_garbage_from_here() -> None:
    """For a command whose work allocates without bound (a study's points, a map's poses, figures): resume the
    collector paused by `main`, over what is allocated from now on only (what exists is frozen). Nothing to do
    where it runs (a library caller, the tests)."""
    if not gc.isenabled():
        gc.freeze()
        gc.enable()


def _run_app() -> None:
    try:
        with handling_interrupts():  # from the start: a signal during the imports is an interruption too
            app(prog_name="cablebot")
    except SystemExit as exit:
        if abandoned_work():
            # An interrupted computation still runs in a worker thread, which the interpreter would wait
            # for at exit; the output set is already rolled back, so end the process now.
            from cablebot_cli.compile_ahead import stop_compiling_ahead

            stop_compiling_ahead()
            sys.stdout.flush()
            sys.stderr.flush()
            os._exit(exit.code if isinstance(exit.code, int) else EXIT_INTERNAL_ERROR)
        raise
    except Interrupted as interruption:
        typer.echo(f"interrupted by {interruption.signal.name}; no output written", err=True)
        sys.exit(interruption.exit_code)
