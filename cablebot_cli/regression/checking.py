"""The runs: the summary figures of scenarios computed in parallel worker processes, then checked against their
baselines (`check_scenarios`) or written as their new baselines (`update_baselines`).
"""

from __future__ import annotations

import shlex
import time
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from multiprocessing import get_context
from pathlib import Path
from typing import Literal

from cablebot_cli.errors import InputError
from cablebot_cli.regression.baseline_file import (
    COMMANDS,
    Baseline,
    BaselineFigure,
    Tolerance,
    Value,
    baseline_path,
    default_tolerance,
    is_number,
    read_baseline,
    write_baseline,
)
from cablebot_cli.scenario import Scenario, load_scenario
from cablebot_cli.summary import SummaryRow

DEFAULT_SCENARIO_DIRECTORY = Path("scenarios")
DEFAULT_BASELINE_DIRECTORY = Path("results/reference")
"""Where `cablebot check` reads and writes the baselines without `--baseline`."""

UNCOMPARED_FIGURES = frozenset({"wall time"})
"""Figures that are not reproducible by nature: never written to a baseline, never compared."""

Verdict = Literal["ok", "REGRESSED", "new", "missing"]


# ---------------------------------------------------------------------------------------------------
# Computing the figures of scenarios, in parallel
# ---------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class ScenarioFigures:
    """The summary figures computed now for one scenario file, per command, and the seconds they took."""

    path: Path
    commands: dict[str, list[SummaryRow]]
    seconds: float

    @property
    def stem(self) -> str:
        """The scenario file's stem: the name of the scenario in reports and of its baseline file."""
        return self.path.stem


ProgressCallback = Callable[[ScenarioFigures, int, int], None]
"""Called as each scenario finishes, with its figures, how many have finished, and how many there are."""


def _compute_figures(path: Path, scenario: Scenario) -> ScenarioFigures:
    """Run `scenario` as `simulate` and, when it has a `dlcc:` section, as `dlcc` (a worker's job)."""
    from cablebot_cli import jobs  # the simulation stack (numba); looked up at call time

    start = time.perf_counter()
    commands = {"simulate": jobs.simulation_figures(scenario)}
    if scenario.dlcc is not None:
        commands["dlcc"] = jobs.dlcc_figures(scenario)
    return ScenarioFigures(path, commands, time.perf_counter() - start)


def compute_figures(
    scenarios: Mapping[Path, Scenario], *, jobs: int, on_progress: ProgressCallback | None = None
) -> list[ScenarioFigures]:
    """The figures of every scenario, in the mapping's order, computed by `jobs` worker processes (in this
    process when `jobs` is 1). `on_progress` is called as each scenario finishes."""
    finished: list[ScenarioFigures] = []

    def record(figures: ScenarioFigures) -> None:
        finished.append(figures)
        if on_progress is not None:
            on_progress(figures, len(finished), len(scenarios))

    if jobs == 1 or len(scenarios) <= 1:
        for path, scenario in scenarios.items():
            record(_compute_figures(path, scenario))
    else:
        # spawn, not fork: the parent may hold the simulator's threads, which a forked child would inherit broken
        with ProcessPoolExecutor(max_workers=min(jobs, len(scenarios)), mp_context=get_context("spawn")) as pool:
            futures: list[Future[ScenarioFigures]] = [
                pool.submit(_compute_figures, path, scenario) for path, scenario in scenarios.items()
            ]
            try:
                for future in as_completed(futures):
                    record(future.result())
            except BaseException:
                pool.shutdown(cancel_futures=True)  # one scenario failed: do not start the others
                raise
    by_path = {figures.path: figures for figures in finished}
    return [by_path[path] for path in scenarios]


# ---------------------------------------------------------------------------------------------------
# Which scenarios, which baselines
# ---------------------------------------------------------------------------------------------------


def shipped_scenarios(directory: Path = DEFAULT_SCENARIO_DIRECTORY) -> list[Path]:
    """Every `*.yaml` scenario file in `directory`, sorted; InputError when there is none."""
    paths = sorted(directory.glob("*.yaml"))
    if not paths:
        raise InputError(f"{directory}: no scenario files (*.yaml); run from the repository root or name the scenarios")
    return paths


def _load_scenarios(paths: Sequence[Path]) -> dict[Path, Scenario]:
    """Validate every scenario file before any run starts, sorted by file stem (the baseline's name)."""
    ordered = sorted(paths, key=lambda path: (path.stem, str(path)))
    for first, second in zip(ordered, ordered[1:]):
        if first.stem == second.stem:
            raise InputError(f"{first} and {second} would share the baseline {first.stem}.yaml; rename one of them")
    scenarios = {path: load_scenario(path) for path in ordered}
    for path, scenario in scenarios.items():
        _preflight_both(path, scenario)
    return scenarios


def _preflight_both(path: Path, scenario: Scenario) -> None:
    """The checks `simulate` (and `dlcc`, with a dlcc section) make, before any worker starts."""
    from cablebot_cli.preflight import preflight

    preflight(scenario, "simulate", str(path))
    if scenario.dlcc is not None:
        preflight(scenario, "dlcc", str(path))


def _refuse_orphan_baselines(scenario_paths: Sequence[Path], baseline_dir: Path) -> None:
    """Raise InputError naming the baseline files in `baseline_dir` that belong to none of `scenario_paths`."""
    stems = {path.stem for path in scenario_paths}
    orphans = sorted(path for path in baseline_dir.glob("*.yaml") if path.stem not in stems)
    if orphans:
        names = ", ".join(str(path) for path in orphans)
        raise InputError(f"baseline with no scenario: {names}; restore the scenario file or delete the baseline")


def _read_baselines(scenario_paths: Sequence[Path], baseline_dir: Path) -> dict[Path, Baseline]:
    """The baseline of every scenario file; InputError naming each scenario that has none."""
    missing = [path for path in scenario_paths if not baseline_path(path, baseline_dir).is_file()]
    if len(missing) == 1:
        (path,) = missing
        raise InputError(
            f"no baseline for {path} (expected {baseline_path(path, baseline_dir)}); "
            f"create it with `{_update_command(baseline_dir, [str(path)])}`"
        )
    if missing:
        raise InputError(
            f"no baseline in {baseline_dir} for {len(missing)} scenarios: {', '.join(str(path) for path in missing)} "
            f"(expected <scenario file stem>.yaml); create them with "
            f"`{_update_command(baseline_dir, ['SCENARIO', '...'])}`"
        )
    return {path: read_baseline(baseline_path(path, baseline_dir)) for path in scenario_paths}


def _update_command(baseline_dir: Path, arguments: Sequence[str]) -> str:
    """The `cablebot check --update` that writes the baselines of `arguments` into `baseline_dir`: with
    `--baseline` unless it is the default, where the command would write them otherwise."""
    directory = [] if baseline_dir == DEFAULT_BASELINE_DIRECTORY else ["--baseline", str(baseline_dir)]
    return shlex.join(["cablebot", "check", "--update", *directory, *arguments])


# ---------------------------------------------------------------------------------------------------
# Check
# ---------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class FigureCheck:
    """One figure of one command of one scenario: its baseline, its value now, and the verdict."""

    scenario: str
    command: str
    figure: str
    baseline: BaselineFigure | None  # None: the figure is new
    now: SummaryRow | None  # None: the figure is missing now
    verdict: Verdict

    @property
    def failed(self) -> bool:
        return self.verdict != "ok"


@dataclass(frozen=True)
class CheckReport:
    """Every figure checked, in scenario, command and table order."""

    checks: list[FigureCheck]

    @property
    def failures(self) -> list[FigureCheck]:
        return [check for check in self.checks if check.failed]

    @property
    def passed(self) -> bool:
        return not self.failures


def _compared_rows(rows: Sequence[SummaryRow]) -> dict[str, SummaryRow]:
    """Figure name → row, without the `UNCOMPARED_FIGURES`; ValueError on a duplicate name."""
    compared: dict[str, SummaryRow] = {}
    for row in rows:
        if row.quantity in compared:
            raise ValueError(f"two summary figures are named {row.quantity!r}")
        if row.quantity not in UNCOMPARED_FIGURES:
            compared[row.quantity] = row
    return compared


def _check_figure(
    scenario: str, command: str, name: str, baseline: BaselineFigure | None, now: SummaryRow | None
) -> FigureCheck:
    """The verdict on one figure: new (no baseline), missing (not computed now), ok or REGRESSED."""
    if baseline is None:
        verdict: Verdict = "new"
    elif now is None:
        verdict = "missing"
    else:
        verdict = "ok" if baseline.holds(now.value, now.unit) else "REGRESSED"
    return FigureCheck(scenario, command, name, baseline, now, verdict)


def compare_figures(figures: ScenarioFigures, baseline: Baseline) -> list[FigureCheck]:
    """Check every figure computed now, and every figure of the baseline, of one scenario."""
    checks = []
    for command in COMMANDS:
        now = _compared_rows(figures.commands.get(command, []))
        expected = {
            name: figure for name, figure in baseline.get(command, {}).items() if name not in UNCOMPARED_FIGURES
        }
        names = [*now, *(name for name in expected if name not in now)]
        checks += [_check_figure(figures.stem, command, name, expected.get(name), now.get(name)) for name in names]
    return checks


def check_scenarios(
    paths: Sequence[Path],
    baseline_dir: Path,
    *,
    jobs: int,
    every_scenario: bool = False,
    on_progress: ProgressCallback | None = None,
) -> CheckReport:
    """Re-run the scenario files `paths` and check their figures against their baselines in `baseline_dir`.

    `every_scenario`: `paths` are all the scenarios there are, so a baseline that belongs to none of them is an
    error too. Raises InputError, before any run, for an invalid scenario, a scenario with no baseline, a
    malformed baseline or (with `every_scenario`) a baseline with no scenario.
    """
    scenarios = _load_scenarios(paths)
    if every_scenario:
        _refuse_orphan_baselines(list(scenarios), baseline_dir)
    baselines = _read_baselines(list(scenarios), baseline_dir)
    checks: list[FigureCheck] = []
    for figures in compute_figures(scenarios, jobs=jobs, on_progress=on_progress):
        checks += compare_figures(figures, baselines[figures.path])
    return CheckReport(checks)


# ---------------------------------------------------------------------------------------------------
# Update
# ---------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class FigureChange:
    """A figure whose baseline `--update` changed: old is None for a new figure, new is None for a removed one."""

    command: str
    figure: str
    old: BaselineFigure | None
    new: BaselineFigure | None


@dataclass(frozen=True)
class BaselineUpdate:
    """What `--update` did to one scenario's baseline file."""

    scenario: str
    path: Path
    created: bool
    changes: list[FigureChange]


@dataclass(frozen=True)
class UpdateReport:
    """What `--update` did to every baseline file, in scenario order."""

    updates: list[BaselineUpdate]


def _kept_tolerance(previous: BaselineFigure | None, value: Value, unit: str) -> Tolerance | None:
    """The tolerance of a figure in the rewritten baseline: the one it had, unless the figure is new or changed
    between a number and text or a flag; then the default."""
    if previous is not None and is_number(previous.value) == is_number(value):
        return previous.tolerance
    return default_tolerance(value, unit)


def baseline_from_figures(figures: ScenarioFigures, previous: Baseline) -> Baseline:
    """The baseline of the figures computed now, keeping the tolerances of `previous` (empty for a new file)."""
    baseline: Baseline = {}
    for command, rows in figures.commands.items():
        earlier = previous.get(command, {})
        baseline[command] = {
            name: BaselineFigure(row.value, row.unit, _kept_tolerance(earlier.get(name), row.value, row.unit))
            for name, row in _compared_rows(rows).items()
        }
    return baseline


def baseline_changes(old: Baseline, new: Baseline) -> list[FigureChange]:
    """Every figure whose value or unit differs between two baselines, or that only one of them has."""
    changes = []
    for command in COMMANDS:
        before, after = old.get(command, {}), new.get(command, {})
        for name in [*after, *(name for name in before if name not in after)]:
            old_figure, new_figure = before.get(name), after.get(name)
            if old_figure is None or new_figure is None or not new_figure.same_as(old_figure):
                changes.append(FigureChange(command, name, old_figure, new_figure))
    return changes


def _update_baseline(figures: ScenarioFigures, path: Path, previous: Baseline | None) -> BaselineUpdate:
    """Write the baseline of one scenario to `path` when it is new (`previous` None) or its figures changed."""
    baseline = baseline_from_figures(figures, previous or {})
    changes = baseline_changes(previous or {}, baseline)
    if changes:
        write_baseline(path, baseline)
    return BaselineUpdate(figures.stem, path, previous is None, changes)


def update_baselines(
    paths: Sequence[Path],
    baseline_dir: Path,
    *,
    jobs: int,
    every_scenario: bool = False,
    on_progress: ProgressCallback | None = None,
) -> UpdateReport:
    """Re-run the scenario files `paths` and rewrite their baselines in `baseline_dir` with the figures now.

    Creates missing baselines; keeps the tolerances of existing ones; leaves a file whose figures did not change
    untouched. Raises InputError, before any run, for an invalid scenario, a malformed existing baseline (fix or
    delete it: its tolerances would be lost) or (with `every_scenario`) a baseline with no scenario.
    """
    scenarios = _load_scenarios(paths)
    if every_scenario:
        _refuse_orphan_baselines(list(scenarios), baseline_dir)
    targets = {path: baseline_path(path, baseline_dir) for path in scenarios}
    previous = {path: read_baseline(target) if target.is_file() else None for path, target in targets.items()}
    computed = compute_figures(scenarios, jobs=jobs, on_progress=on_progress)
    return UpdateReport(
        [_update_baseline(figures, targets[figures.path], previous[figures.path]) for figures in computed]
    )

