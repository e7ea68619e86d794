"""`cablebot sweep`: run every point of a sweep on Dask, stream the finished points to disk, write the study.

Data flows one way: the sweep file is read and every point validated (`description`), the pending points are
batched into tasks and run on the executor (`executor`), each batch of finished points is written as it
arrives (`study_file` parts), and when none is missing the study file is assembled. `--resume` skips the points
already on disk; nothing is overwritten without `--force`.
"""

from __future__ import annotations

import time
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from cablebot_cli.budget import check_fits
from cablebot_cli.files import refuse_unless_resumable
from cablebot_cli.studies.description import Sweep
from cablebot_cli.studies.executor import PointResult, dask_client, plan_tasks, run_tasks
from cablebot_cli.studies.study_file import (
    PartWriter,
    csv_path,
    parts_directory,
    read_parts,
    remove_parts,
    write_study,
)
from cablebot_cli.writer_lock import study_outputs

DEFAULT_STUDY_DIRECTORY = Path("results")
STUDY_SUFFIX = ".study.h5"
FLUSH_SECONDS = 0.5
"""Finished points are written at least this often (a kill loses at most this much work)."""

ProgressCallback = Callable[[int, int, str], None]
"""progress(finished_points, total_points, description)."""


@dataclass(frozen=True)
class SweepReport:
    """What `run_sweep` did: the files it wrote, points computed now and reused from an interrupted run, the
    count of each status, and the wall time [s]."""

    study_path: Path
    csv_path: Path
    computed: int
    reused: int
    statuses: dict[str, int]
    wall_seconds: float


def default_study_path(sweep: Sweep) -> Path:
    return DEFAULT_STUDY_DIRECTORY / f"{sweep.description.name}{STUDY_SUFFIX}"


def run_sweep(
    sweep: Sweep,
    output: Path | None = None,
    *,
    scheduler: str | None = None,
    workers: int | None = None,
    resume: bool = False,
    force: bool = False,
    progress: ProgressCallback | None = None,
) -> SweepReport:
    """Run the sweep's pending points on Dask (a LocalCluster of `workers` threads in this process, or the cluster at
    `scheduler`) and write the study file `output` (default `results/<name>.study.h5`) and its CSV.

    Raises InputError before computing anything when an output exists (without `force`), or when partial results
    of an interrupted run exist and neither `resume` nor `force` is given. On an interruption the points finished
    so far stay on disk for `resume`.
    """
    started = time.perf_counter()
    target = Path(output) if output is not None else default_study_path(sweep)
    parts = parts_directory(target)
    fingerprint = sweep.fingerprint()
    refuse_points_that_do_not_fit(sweep)
    inputs = [sweep.path, sweep.path.parent / sweep.description.base]
    with study_outputs([target, csv_path(target)], parts, inputs=inputs, command="sweep", what="study"):
        refuse_unless_resumable(
            [target, csv_path(target)], parts, resume=resume, force=force,
            discard_progress=lambda: remove_parts(parts), file_noun="study", run_noun="study",
            progress_holds="partial results of an interrupted sweep", resuming_does="compute only the missing points",
        )
        finished = read_parts(parts, fingerprint) if parts.exists() else {}
        reused = len(finished)
        pending = [point for point in sweep.points if point.index not in finished]
        report = progress or (lambda done, total, description: None)
        report(reused, len(sweep.points), sweep.description.name)
        if pending:
            _compute(sweep, pending, PartWriter(parts, fingerprint), scheduler, workers, report, reused)
            finished = read_parts(parts, fingerprint)
        write_study(target, sweep, finished, force=True)
        remove_parts(parts)
    return SweepReport(
        study_path=target,
        csv_path=csv_path(target),
        computed=len(pending),
        reused=reused,
        statuses=dict(Counter(point.status for point in finished.values())),
        wall_seconds=time.perf_counter() - started,
    )


def refuse_points_that_do_not_fit(sweep: Sweep) -> None:
    """InputError, as `cablebot simulate` or `dlcc` gives it (`budget.check_fits`: the field and what would fit),
    for the first point whose run would not fit in this machine's memory. Points of one size are checked once:
    a large study costs a set lookup per point."""
    checked: set[tuple] = set()
    for point in sweep.points:
        scenario = point.scenario
        size = (
            scenario.duration, scenario.simulation.time_step, scenario.simulation.record_every,
            scenario.robot_class.dof_count, scenario.robot.cable_count, repr(scenario.dlcc),
        )
        if size not in checked:
            check_fits(scenario, sweep.description.command, f"{sweep.path}: point {point.index}")
            checked.add(size)


def _compute(
    sweep: Sweep,
    pending: list,
    writer: PartWriter,
    scheduler: str | None,
    workers: int | None,
    report: ProgressCallback,
    done: int,
) -> None:
    """Run the pending points' tasks, writing finished points at least every FLUSH_SECONDS and on the way out
    (also when interrupted)."""
    total = len(sweep.points)
    buffer: list[PointResult] = []
    last_flush = time.monotonic()
    with dask_client(scheduler, workers) as client:
        try:
            for results in run_tasks(client, plan_tasks(sweep, pending)):
                buffer.extend(results)
                done += len(results)
                if time.monotonic() - last_flush >= FLUSH_SECONDS:
                    writer.write(buffer)
                    buffer, last_flush = [], time.monotonic()
                report(done, total, sweep.description.name)
        finally:
            writer.write(buffer)
