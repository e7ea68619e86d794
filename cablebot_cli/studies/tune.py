"""`cablebot tune`: the controller gains that maximise the DLCC, by differential evolution on the sweep's executor.

Data flows one way: the tune file is read and checked (`tune_description`); scipy's `differential_evolution`
proposes whole generations (`updating='deferred'`), which `GenerationEvaluator` runs as Dask tasks on the
executor of `cablebot sweep` (`executor.dask_client`), one `find_dlcc` per parameter vector on one kernel thread;
every finished evaluation is appended to the evaluation record as it arrives (`tune_file.EvaluationRecord`);
at the end the tune file (HDF5), its CSV and the best scenario are written as one output set.

Why differential evolution: the DLCC over the gains is piecewise smooth with kinks where the binding constraint
changes (torque at t = 0, the final hold, the error bound), and flat on plateaus (a static limit every gain shares),
so gradients are useless; DE is derivative-free, global, needs no surrogate, evaluates a whole generation in
parallel, and is deterministic for a seed (scipy's generator, `updating='deferred'`). It is already a dependency.

Resume: the search is a deterministic function of the seed and of the costs, so `--resume` replays it from the
start and serves each vector already in the record (keyed by its exact bits) from the record instead of
recomputing it: the path, and hence the answer, is identical to an uninterrupted run.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from cablebot_cli.budget import check_fits
from cablebot_cli.errors import InputError
from cablebot_cli.files import refuse_unless_resumable
from cablebot_cli.studies.tune_description import Secondary, Tuning
from cablebot_cli.writer_lock import study_outputs

if TYPE_CHECKING:
    from distributed import Client

ProgressCallback = Callable[[int, int, str], None]
"""progress(finished_evaluations, planned_evaluations, description)."""

DEFAULT_TUNE_DIRECTORY = Path("results")
TUNE_SUFFIX = ".tune.h5"
STATUS_ERROR = "error"
"""Outcome of an evaluation whose scenario cannot run (e.g. gains with no real Eq. 20 mapping)."""


@dataclass(frozen=True)
class Evaluation:
    """One evaluated parameter vector: its field values, the DLCC [kg] (0 when none: infeasible at the lightest
    payload, or an error), the search's outcome, the binding constraint (kind, 0-based motor/cable/DOF or −1,
    time [s]), the secondary figure [m] (NaN without one), the cost the optimiser minimised, the message (the
    error, or the search's warnings) and the wall time [s] of the evaluation on its worker."""

    key: str
    values: tuple[float, ...]
    dlcc: float
    outcome: str
    binding: str
    binding_index: int
    binding_time: float
    secondary: float
    cost: float
    message: str
    wall_time: float


def vector_key(coordinates: Iterable[float]) -> str:
    """The exact bits of an optimiser vector, as text: the record's key."""
    return ",".join(float(value).hex() for value in coordinates)


def evaluate(
    base_yaml: str, overrides: Sequence[str], values: tuple[float, ...], key: str, secondary: Secondary | None
) -> Evaluation:
    """One evaluation (on a worker): the base scenario with the overrides, validated, and its DLCC search on one
    kernel thread. A scenario the model refuses is an evaluation with DLCC 0 and the message, never a crash."""
    from cablebot_cli.dlcc import find_dlcc
    from cablebot_cli.scenario import Scenario
    from cablebot_cli.simulator import prepare, run_payloads

    started = time.perf_counter()
    try:
        scenario = Scenario.from_yaml(base_yaml, "the tuned scenario", overrides)
        result = find_dlcc(scenario, threads=1)
        dlcc = result.capacity if math.isfinite(result.capacity) else 0.0
        binding = result.binding
        figure = math.nan
        cost = -dlcc
        if secondary is not None:
            run = run_payloads(prepare(scenario), [secondary.payload], record=False, threads=1)[0]
            figure = getattr(run.monitors, secondary.figure)
            cost += secondary.weight * figure
        return Evaluation(
            key=key,
            values=values,
            dlcc=float(dlcc),
            outcome=result.outcome,
            binding="none" if binding is None else binding.constraint,
            binding_index=-1 if binding is None else int(binding.index),
            binding_time=math.nan if binding is None else float(binding.time),
            secondary=float(figure),
            cost=float(cost),
            message="; ".join(result.warnings),
            wall_time=time.perf_counter() - started,
        )
    except Exception as error:  # an evaluation that cannot run is a result (DLCC 0), the search goes on
        message = str(error) if isinstance(error, InputError) else f"{type(error).__name__}: {error}"
        return Evaluation(key, values, 0.0, STATUS_ERROR, "none", -1, math.nan, math.nan, 0.0, message,
                          time.perf_counter() - started)


class GenerationEvaluator:
    """The map-like callable `differential_evolution` gets as `workers`: it evaluates a generation's vectors as
    Dask tasks (vectors already known are served from the record) and returns their costs in order.

    `requested` lists every distinct evaluation in the order the search asked for it, with its generation (−1 for
    the start gains), so the table does not depend on which task finished first.
    """

    def __init__(self, tuning: Tuning, client: Client, known: dict[str, Evaluation],
                 record: Callable[[list[Evaluation]], None], progress: ProgressCallback, planned: int) -> None:
        self.tuning = tuning
        self.client = client
        self.known = known
        self.record = record
        self.progress = progress
        self.planned = planned
        self.requested: list[tuple[int, Evaluation]] = []
        self.generation = -1
        self._seen: set[str] = set()

    def best(self) -> Evaluation:
        """The evaluation of least cost so far (the first one asked for among equals)."""
        return min((evaluation for _, evaluation in self.requested), key=lambda evaluation: evaluation.cost)

    def evaluate_start(self) -> Evaluation:
        """The start gains exactly as the base scenario has them (generation −1)."""
        self.evaluate([START_KEY], [self.tuning.start])
        return self.known[START_KEY]

    def __call__(self, function: Callable, population: Iterable[np.ndarray]) -> list[float]:
        vectors = [np.asarray(vector, dtype=float) for vector in population]
        keys = [vector_key(vector) for vector in vectors]
        return self.evaluate(keys, [self.tuning.values_of(vector) for vector in vectors])

    def evaluate(self, keys: list[str], values: list[tuple[float, ...]]) -> list[float]:
        """The costs of one generation: its missing vectors computed on the cluster, each recorded on arrival."""
        from distributed import as_completed

        missing = {key: value for key, value in zip(keys, values) if key not in self.known}
        secondary = self.tuning.description.objective.secondary
        futures = [
            self.client.submit(evaluate, self.tuning.base_yaml, self.tuning.overrides(value), value, key, secondary,
                               pure=False, retries=3)
            for key, value in missing.items()
        ]
        try:
            self._report_progress(keys)
            for future in as_completed(futures):
                evaluation = future.result()
                self.known[evaluation.key] = evaluation
                self.record([evaluation])
                self._report_progress(keys)
        finally:
            self.client.cancel(futures)
        for key in keys:
            if key not in self._seen:
                self._seen.add(key)
                self.requested.append((self.generation, self.known[key]))
        self.generation += 1
        return [self.known[key].cost for key in keys]

    def _report_progress(self, generation_keys: list[str]) -> None:
        finished = self._seen | {key for key in generation_keys if key in self.known}
        best = max(self.known[key].dlcc for key in finished) if finished else math.nan
        self.progress(len(finished), self.planned, f"tune: best DLCC {best:.3f} kg")


START_KEY = "start"
"""Record key of the start gains (evaluated from the base scenario's own values, not an optimiser vector)."""


@dataclass(frozen=True)
class TuneResult:
    """The search's outcome: every distinct evaluation with its generation (in the order asked), the start's and
    the best's evaluations, why it stopped, and the evaluations computed now and served from the record."""

    evaluations: list[tuple[int, Evaluation]]
    start: Evaluation
    best: Evaluation
    stop_reason: str
    computed: int
    reused: int
    wall_seconds: float


@dataclass(frozen=True)
class TuneReport:
    """What `run_tune` did: the result and the files it wrote."""

    result: TuneResult
    tune_path: Path
    csv_path: Path
    best_scenario_path: Path


def default_tune_path(tuning: Tuning) -> Path:
    return DEFAULT_TUNE_DIRECTORY / f"{tuning.description.name}{TUNE_SUFFIX}"


def run_tune(
    tuning: Tuning,
    output: Path | None = None,
    *,
    scheduler: str | None = None,
    workers: int | None = None,
    resume: bool = False,
    force: bool = False,
    progress: ProgressCallback | None = None,
) -> TuneReport:
    """Search the gains, then write the tune file `output` (default `results/<name>.tune.h5`), its CSV and the
    best scenario `<stem>.best.yaml`.

    Raises InputError before computing anything when an output exists (without `force`), or when the record of
    an interrupted search exists and neither `resume` nor `force` is given. On an interruption every finished
    evaluation stays in the record for `resume`.
    """
    from cablebot_cli.studies.tune_file import EvaluationRecord, best_scenario_path, csv_path, record_path, write_tune

    target = Path(output) if output is not None else default_tune_path(tuning)
    record_file = record_path(target)
    outputs = [target, csv_path(target), best_scenario_path(target)]
    check_fits(tuning.base, "dlcc", str(tuning.path))  # the gains it varies do not change a search's size
    inputs = [tuning.path, tuning.path.parent / tuning.description.base]
    with study_outputs(outputs, record_file, inputs=inputs, command="tune", what="tune"):
        refuse_unless_resumable(
            outputs, record_file, resume=resume, force=force,
            discard_progress=record_file.unlink, file_noun="tune", run_noun="search",
            progress_holds="the evaluations of an interrupted search", resuming_does="continue it",
        )
        record = EvaluationRecord(record_file, tuning.fingerprint())
        known = record.read() if resume else {}
        result = search(tuning, known, record.append, scheduler=scheduler, workers=workers, progress=progress)
        write_tune(target, tuning, result, force=True)
        record.remove()
    return TuneReport(result, target, csv_path(target), best_scenario_path(target))


def search(
    tuning: Tuning,
    known: dict[str, Evaluation],
    record: Callable[[list[Evaluation]], None],
    *,
    scheduler: str | None = None,
    workers: int | None = None,
    progress: ProgressCallback | None = None,
) -> TuneResult:
    """Run the seeded differential evolution from the start gains; `known` evaluations are served, not recomputed."""
    from scipy.optimize import differential_evolution

    from cablebot_cli.studies.executor import dask_client

    started = time.perf_counter()
    description = tuning.description
    reused_before = dict(known)
    planned = 1 + description.population_size() * (description.max_generations() + 1)
    report = progress or (lambda done, total, text: None)
    stop = {"reason": "evaluation budget"}

    def out_of_time(intermediate_result: object) -> bool:
        wall_time = description.budget.wall_time
        if wall_time is not None and time.perf_counter() - started > wall_time:
            stop["reason"] = "wall time"
            return True
        return False

    with dask_client(scheduler, workers) as client:
        evaluator = GenerationEvaluator(tuning, client, known, record, report, planned)
        start = evaluator.evaluate_start()
        optimum = differential_evolution(
            _unused_objective,
            [parameter.search_bounds() for parameter in tuning.parameters],
            strategy="best1bin",
            maxiter=description.max_generations(),
            popsize=description.optimizer.popsize,
            tol=description.optimizer.tol,
            mutation=description.optimizer.mutation,
            recombination=description.optimizer.recombination,
            rng=np.random.default_rng(description.seed),
            callback=out_of_time,
            polish=False,
            init="latinhypercube",
            updating="deferred",
            workers=evaluator,
            x0=tuning.start_coordinates(),
        )
    if optimum.success and stop["reason"] == "evaluation budget":
        stop["reason"] = "converged (population costs within tol)"
    evaluations = evaluator.requested
    best = evaluator.best()
    reused = sum(1 for _, evaluation in evaluations if evaluation.key in reused_before)
    return TuneResult(
        evaluations=evaluations,
        start=start,
        best=best,
        stop_reason=stop["reason"],
        computed=len(evaluations) - reused,
        reused=reused,
        wall_seconds=time.perf_counter() - started,
    )


def _unused_objective(coordinates: np.ndarray) -> float:
    """Placeholder `func` of differential_evolution: the `workers` callable computes the costs itself (on Dask)."""
    raise AssertionError("the costs are computed by GenerationEvaluator")
