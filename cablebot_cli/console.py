"""What the commands say and read around their library call: the scenario's notes, the preflight's warnings, the
compile notice, the progress bar, the job's report, the line that ends an interrupted study, and the arguments
typer cannot check on its own (`--pose`, `--workers` with `--scheduler`).

Library modules are imported inside the functions, as in `cli.py`, so that importing this module for
`cablebot --help` loads none of numba, scipy, h5py or python-control.
"""

from __future__ import annotations

import re
import shlex
import signal
import sys
from collections.abc import Callable, Iterable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING

import typer

from cablebot_cli.errors import InputError
from cablebot_cli.interrupts import EXIT_CODES, Interrupted

if TYPE_CHECKING:
    from cablebot_cli.jobs import DlccJob, SimulationJob
    from cablebot_cli.preflight import PreflightReport
    from cablebot_cli.scenario import Scenario


def read_scenario(scenario_file: Path, overrides: list[str] | None, quiet: bool) -> Scenario:
    """The validated scenario of a file; unless `quiet`, one `note:` line on stderr when it was converted from
    `frame: z_up`."""
    from cablebot_cli.scenario import load_scenario

    # Positional arguments only, as the tests' stand-ins for load_scenario take them.
    return load_scenario(scenario_file, overrides or (), None if quiet else _print_note)


def _print_note(line: str) -> None:
    typer.echo(f"note: {line}", err=True)


def run_preflight(scenario: Scenario, command: str, scenario_file: Path, quiet: bool) -> PreflightReport:
    """Run the checks of `command` before any work; print its warnings, and its size when it is long."""
    from cablebot_cli.budget import LONG_RUN_S
    from cablebot_cli.preflight import preflight

    report = preflight(scenario, command, str(scenario_file))
    if not quiet:
        for warning in report.warnings:
            typer.echo(f"warning: {scenario_file}: {warning}", err=True)
        if report.work.seconds > LONG_RUN_S:
            typer.echo(f"{command}: {report.work.describe()} (estimated)", err=True)
    return report


def scenario_summary(scenario: Scenario) -> str:
    """`scenario 'icasbot_circle', circle, smc/sat, 8.0 s`: what `validate` found."""
    controller = scenario.controller
    law = f"{controller.law}/{controller.switching}" if controller.law == "smc" else controller.law
    summary = f"scenario {scenario.name!r}, {scenario.trajectory.kind}, {law}, {scenario.duration} s"
    if scenario.dlcc is not None:
        summary += f", DLCC search: {scenario.dlcc.method}"
    return summary


def write_text(path: Path, text: str, force: bool) -> None:
    """Write `text` to `path` (UTF-8) as a one-file output set, refusing to replace an existing file unless
    `force` (and a directory in any case)."""
    from cablebot_cli.files import refuse_overlong_names
    from cablebot_cli.output_set import OutputSet

    refuse_overlong_names(path, "output")
    if path.is_dir():
        raise InputError(f"{path}: is a directory; expected an output file name")
    if path.exists() and not force:
        raise InputError(f"{path}: already exists; pass --force to overwrite it")
    with OutputSet(path.parent, expected=[path], force=force) as output:
        output.staged(path).write_text(text, encoding="utf-8")


def report_job(job: SimulationJob | DlccJob, quiet: bool) -> None:
    """Print a job's summary table and the files it wrote."""
    from cablebot_cli.summary import format_table

    if quiet:
        return
    typer.echo(format_table(job.summary))
    typer.echo(f"wrote {job.result_path}, {job.table_paths[0]}, {job.table_paths[1]}")
    if job.figures:
        typer.echo(f"wrote {len(job.figures)} figures in {job.figures[0].parent}")


_COMPILE_SECONDS = "10 to 40 s"
"""How long numba takes to compile one robot size's kernel on a 2-core machine (benchmarks/simulate.py)."""
_COMPILE_NOTICE = (
    "compiling {what} (first run after an install or an edit of the physics; "
    f"{_COMPILE_SECONDS}, cached for later runs)..."
)


def _compile_notice(what: str) -> str:
    return _COMPILE_NOTICE.format(what=what)


def announce_compile(quiet: bool) -> None:
    """Say why the first run of a robot size takes a while, just before compiled code that is not cached compiles:
    the kernel (numba compiles it once per size of robot, then caches it) or the tension distribution it calls."""
    from cablebot_cli.jit import notify_before_compiling

    if not quiet:
        notify_before_compiling(lambda what: typer.echo(_compile_notice(what), err=True))


def compile_kernel_ahead(scenario: Scenario, quiet: bool) -> None:
    """`announce_compile`, and where a second core allows, the kernel compiled in the background while the
    checks run (compile_ahead.py): then the notice comes now, as the compile starts."""
    from cablebot_cli.compile_ahead import compile_ahead
    from cablebot_cli.jit import KERNEL_DESCRIPTION

    if not compile_ahead(scenario):
        announce_compile(quiet)
    elif not quiet:
        typer.echo(_compile_notice(KERNEL_DESCRIPTION), err=True)


_STATICS_NOTICE = (
    "compiling the statics{of_kind} (first run after an install or an edit of the physics; {seconds}, cached for "
    "later runs)..."
)


def announce_statics_compile(scenario: Scenario, quiet: bool) -> None:
    """For `statics` and `workspace`: say why their first run takes a while (unless `quiet`), when the compiled
    statics of this kind of robot (as many cables as DOFs, or more, with the tension distribution's code) are not
    cached yet (`statics.compiled_statics_name`: any command that computed them, e.g. `simulate`'s start check,
    recorded them)."""
    from cablebot_cli.jit import compiled_code_is_cached
    from cablebot_cli.statics import compiled_statics_name

    distributed = scenario.robot.cable_count > scenario.robot_class.dof_count
    if not quiet and not compiled_code_is_cached(compiled_statics_name(distributed)):
        of_kind = " and the tension distribution" if distributed else ""
        typer.echo(_STATICS_NOTICE.format(of_kind=of_kind, seconds="15 to 30 s" if distributed else "3 to 10 s"),
                   err=True)


def announce_compile_in_workers(quiet: bool, paths: Iterable[Path]) -> None:
    """`announce_compile` for scenarios that run in worker processes (`check`), which cannot print it: up front,
    when the kernel of any of them is not cached. A file that does not load is left to the command to report."""
    from cablebot_cli.jit import KERNEL_DESCRIPTION
    from cablebot_cli.scenario import load_scenario

    if quiet:
        return
    for path in paths:
        try:
            scenario = load_scenario(path)
        except InputError:
            continue
        if not kernel_is_cached(scenario):
            typer.echo(_compile_notice(KERNEL_DESCRIPTION), err=True)
            return


def kernel_is_cached(scenario: Scenario) -> bool:
    """Whether the compiled kernel of the scenario's robot size is in the cache (else its first run compiles it)."""
    from cablebot_cli.jit import kernel_cache_is_warm, kernel_specialisation

    return kernel_cache_is_warm(kernel_specialisation(scenario.robot_class.dof_count, scenario.robot.cable_count))


def note_first_compile(scenario: Scenario) -> None:
    """For `validate`: one line saying that the scenario's first run will compile its kernel, when it will."""
    if not kernel_is_cached(scenario):
        typer.echo(f"  first run of this robot size: its kernel compiles first ({_COMPILE_SECONDS}, then cached)")


@contextmanager
def progress_bar(quiet: bool, title: str = "DLCC search") -> Iterator[Callable[[int, int, str], None] | None]:
    """A rich progress bar on stderr while a run or a search goes on, when stderr is a terminal and not `--quiet`."""
    if quiet or not sys.stderr.isatty():
        yield None
        return
    from rich.console import Console
    from rich.progress import (
        BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn,
    )

    columns = (TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
               TimeRemainingColumn())
    with Progress(*columns, console=Console(stderr=True), transient=True) as bar:
        task = bar.add_task(title, total=None)

        def advance(completed: int, expected: int, description: str) -> None:
            bar.update(task, completed=completed, total=expected, description=description)

        yield advance


@contextmanager
def keeping_finished(finished: str, command: str, input_file: Path, output: Path | None) -> Iterator[None]:
    """End an interrupted study with one line naming the signal, saying that its finished `finished` (points,
    evaluations) are kept and giving the command that finishes them (`cablebot COMMAND FILE [-o OUTPUT] --resume`:
    the output too, as the kept ones lie beside it), and the signal's exit code."""
    try:
        yield
    except (KeyboardInterrupt, Interrupted) as interruption:
        signal_name = interruption.signal.name if isinstance(interruption, Interrupted) else "SIGINT"
        again = ["cablebot", command, str(input_file), *(["-o", str(output)] if output is not None else []), "--resume"]
        typer.echo(f"interrupted by {signal_name}: the finished {finished} are kept; run again with: "
                   f"{shlex.join(again)}", err=True)
        code = interruption.exit_code if isinstance(interruption, Interrupted) else EXIT_CODES[signal.SIGINT]
        raise typer.Exit(code) from None


def refuse_workers_with_scheduler(scheduler: str | None, workers: int | None) -> None:
    """Raise InputError when both `--scheduler` and `--workers` are given: the latter sizes the local cluster."""
    if scheduler is not None and workers is not None:
        raise InputError("--workers sizes the local cluster; it cannot be combined with --scheduler")


_POSE_SEPARATOR = re.compile(r"\s*,\s*|\s+")
"""Between two values of `--pose`: a comma (spaces around it allowed), or spaces."""


def parse_pose(text: str) -> tuple[float, ...]:
    """The numbers of `--pose '0, 0, 0.45'` (commas or spaces, optional brackets); for `statics` and `plot` (a map
    file), which check them against the robot (`statics.checked_pose`).

    An empty entry (`0,,0.45`, a leading or trailing comma) is refused rather than skipped, and so is a digit
    separator (`0_1`, which Python's float reads as 1): either is a value the user did not mean to give."""
    values = []
    for position, entry in enumerate(_POSE_SEPARATOR.split(text.strip().strip("[]").strip()), start=1):
        value = _pose_number(entry)
        if value is None:
            found = repr(entry) if entry else "an empty entry"
            raise InputError(
                f"--pose: expected numbers separated by commas or spaces, found {found} (value {position}) in {text!r}"
            )
        values.append(value)
    return tuple(values)


def _pose_number(entry: str) -> float | None:
    """One value of `--pose`, or None when `entry` is not a plain number (empty, or with an underscore)."""
    if not entry or "_" in entry:
        return None
    try:
        return float(entry)
    except ValueError:
        return None
