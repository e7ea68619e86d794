"""Running a sweep's tasks: what one task computes, how points are batched into tasks, and the Dask executor.

A task is one batch of points on one scenario: for `simulate`, points that differ only in `payload.mass`, run as
one batched kernel call (`run_payloads`, on one kernel thread: the parallelism is the Dask workers'); for
`dlcc`, one point and its search (`find_dlcc`). The task calls the same library functions as the `simulate` and
`dlcc` commands and returns, per point, its summary rows, status and message, so a row is what the command
would print. A point that raises is a row with status `error` and the message; the other tasks go on.

The executor is Dask distributed: a `LocalCluster` in this process, one worker with a thread per core, started
and stopped with the sweep, or an existing cluster by address (or scheduler file). Every point's result depends
only on its scenario (each batch element is integrated independently), so the table is the same on any executor.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

from cablebot_cli.errors import InputError
from cablebot_cli.interrupts import Interrupted, abandon_running_work
from cablebot_cli.outcome import Run
from cablebot_cli.scenario import Scenario
from cablebot_cli.studies.description import PAYLOAD_FIELD, Point, Sweep
from cablebot_cli.summary import SummaryRow

SIMULATION_RUN = "run"
"""The name of a simulate point's kept run (study file: `recordings/<point>/<name>`)."""
RUN_AT_CAPACITY, RUN_ABOVE_CAPACITY = "last_feasible", "first_infeasible"
"""The names of a dlcc point's kept runs: the heaviest feasible payload's and the first infeasible one's."""

if TYPE_CHECKING:
    from distributed import Client

STATUS_ERROR = "error"
"""Status of a point whose task raised (the message says what)."""

KERNEL_THREADS_PER_TASK = 1


@dataclass(frozen=True)
class Task:
    """One kernel call's worth of points: the validated scenario they share (the first point's; they differ at
    most in payload), each point's index and payload mass [kg], and whether to keep the recordings."""

    command: str
    scenario: Scenario
    indices: tuple[int, ...]
    payloads: tuple[float, ...]
    record: bool


@dataclass
class PointResult:
    """One finished point: its row's status, message, wall time [s] (its share of the task's), summary rows
    (as the command's summary table), and the full runs it keeps (name → Run; empty unless kept)."""

    index: int
    status: str
    message: str
    wall_time: float
    summary: list[SummaryRow]
    runs: dict[str, Run] = field(default_factory=dict)


def plan_tasks(sweep: Sweep, pending: Sequence[Point]) -> list[Task]:
    """Batch the pending points into tasks of at most `batch_size` points, in point order.

    `simulate` points share a task when their varied fields other than `payload.mass` are equal and they keep
    (or drop) their recordings alike; `dlcc` points run one per task (a search already batches its payloads).
    """
    description = sweep.description
    groups: dict[tuple, list[Point]] = {}
    for point in pending:
        if description.command == "simulate":
            key = (
                tuple((name, repr(value)) for name, value in point.values.items() if name != PAYLOAD_FIELD),
                sweep.kept(point.index),
            )
        else:
            key = (point.index,)
        groups.setdefault(key, []).append(point)
    tasks = []
    for members in groups.values():
        for first in range(0, len(members), description.batch_size):
            chunk = members[first : first + description.batch_size]
            tasks.append(
                Task(
                    command=description.command,
                    scenario=chunk[0].scenario,
                    indices=tuple(point.index for point in chunk),
                    payloads=tuple(float(point.scenario.payload.mass) for point in chunk),
                    record=sweep.kept(chunk[0].index),
                )
            )
    return tasks


def run_task(task: Task) -> list[PointResult]:
    """Compute one task (on a worker): the rows of its points, or `error` rows when it raises."""
    started = time.perf_counter()
    try:
        results = _simulate_batch(task) if task.command == "simulate" else [_dlcc_point(task)]
    except Exception as error:  # a failing point is a row; the sweep goes on
        message = str(error) if isinstance(error, InputError) else f"{type(error).__name__}: {error}"
        results = [PointResult(index, STATUS_ERROR, message, 0.0, []) for index in task.indices]
    share = (time.perf_counter() - started) / len(task.indices)
    for result in results:
        result.wall_time = share
    return results


def _simulate_batch(task: Task) -> list[PointResult]:
    """The `simulate` rows of a batch of payloads on one scenario, in one kernel call."""
    from cablebot_cli.simulator import prepare, run_payloads
    from cablebot_cli.summary import describe_event, simulation_summary
    from cablebot_cli.outcome import STATUS_COMPLETED

    scenario = task.scenario
    runs = run_payloads(prepare(scenario), task.payloads, record=task.record, threads=KERNEL_THREADS_PER_TASK)
    results = []
    for index, run in zip(task.indices, runs):
        status = run.monitors.status
        results.append(
            PointResult(
                index=index,
                status=status,
                message="" if status == STATUS_COMPLETED else describe_event(run.monitors),
                wall_time=0.0,
                summary=simulation_summary(run, position_error_bound=scenario.limits.position_error),
                runs={SIMULATION_RUN: run} if task.record else {},
            )
        )
    return results


def _dlcc_point(task: Task) -> PointResult:
    """The `dlcc` row of one point: its search's summary, outcome and warnings."""
    from cablebot_cli.dlcc import find_dlcc
    from cablebot_cli.summary import dlcc_summary

    scenario = task.scenario
    result = find_dlcc(scenario, threads=KERNEL_THREADS_PER_TASK)
    runs = {}
    if task.record:
        pair = ((RUN_AT_CAPACITY, result.last_feasible), (RUN_ABOVE_CAPACITY, result.first_infeasible))
        runs = {name: run for name, run in pair if run is not None}
    return PointResult(
        index=task.indices[0],
        status=result.outcome,
        message="; ".join(result.warnings),
        wall_time=0.0,
        summary=dlcc_summary(result, position_error_bound=scenario.limits.position_error),
        runs=runs,
    )


# ---------------------------------------------------------------------------------------------------
# Dask
# ---------------------------------------------------------------------------------------------------


@contextmanager
def dask_client(scheduler: str | None, workers: int | None) -> Iterator[Client]:
    """A Dask `Client`: on a `LocalCluster` of one worker in this process with `workers` threads (default one per
    core) that lives as long as the `with` block, or, with `scheduler`, on that existing cluster (an address such as
    tcp://10.0.0.5:8786, or the path of a scheduler file)."""
    from distributed import Client, LocalCluster

    if scheduler is not None:
        with _connected_client(scheduler) as client:
            yield client
        return
    from cablebot_cli.jit import available_cores

    # Threads in this process, not worker processes: the kernel releases the GIL, so threads run tasks on every
    # core, and they share this process's loaded kernel instead of each starting an interpreter and loading it
    # (about 2 s a worker, as long as a 256-run sweep takes on two cores).
    cluster = LocalCluster(
        n_workers=1,
        threads_per_worker=workers or available_cores(),
        processes=False,
        dashboard_address=None,
        # Its HTTP routes (health, metrics) still listen: on any free port, so two sweeps at once do not clash.
        scheduler_kwargs={"dashboard_address": "127.0.0.1:0"},
        silence_logs=logging.ERROR,
    )
    client = Client(cluster)
    interrupted = False
    try:
        yield client
    except Interrupted:
        # Closing would wait for the runs on the worker threads, minutes for a long point, and the command has
        # kept every finished one: it ends the process now (`abandon_running_work`).
        interrupted = True
        abandon_running_work()
        raise
    finally:
        if not interrupted:
            client.close()
            cluster.close()


SCHEDULER_CONNECT_TIMEOUT = "30s"


def _connected_client(scheduler: str) -> Client:
    """A `Client` of the running cluster at `scheduler` (an address, or a scheduler file), or InputError naming
    the option and what it expects when there is none there (a malformed address, no such file, no answer)."""
    from distributed import Client

    scheduler_file = Path(scheduler)
    if scheduler_file.suffix == ".json" and not scheduler_file.is_file():
        raise InputError(
            f"--scheduler: {scheduler}: no such scheduler file (`dask scheduler --scheduler-file` writes it)"
        )
    options = {"scheduler_file": str(scheduler_file)} if scheduler_file.is_file() else {"address": scheduler}
    try:
        return Client(**options, timeout=SCHEDULER_CONNECT_TIMEOUT)
    except (OSError, ValueError, TypeError, KeyError, AssertionError) as error:  # what distributed raises for each
        reason = str(error).strip() or type(error).__name__
        raise InputError(
            f"--scheduler: cannot connect to a Dask scheduler at {scheduler} ({reason}); expected the address of a "
            "running scheduler, such as tcp://10.0.0.5:8786 (what `dask scheduler` prints), or the path of its "
            "scheduler file"
        ) from None


def run_tasks(client: Client, tasks: Sequence[Task]) -> Iterator[list[PointResult]]:
    """Submit every task and yield each one's results as it finishes (in completion order).

    A task lost with its worker runs again on another; the results do not depend on where it ran. A task that
    cannot be computed at all (its workers keep dying, e.g. out of memory) gives `error` rows saying so.
    """
    from distributed import as_completed

    futures = client.map(run_task, tasks, pure=False, retries=3)
    task_of = dict(zip(futures, tasks))
    try:
        for future in as_completed(futures):
            try:
                yield future.result()
            except Exception as error:  # raised by Dask, not by the task (run_task returns its own failures)
                message = f"the task could not be computed on the cluster: {type(error).__name__}: {error}"
                yield [PointResult(index, STATUS_ERROR, message, 0.0, []) for index in task_of[future].indices]
    finally:
        client.cancel(futures)
