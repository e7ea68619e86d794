"""Regression runs (`cablebot check`): re-run scenarios and compare their summary figures with committed baselines.

A baseline is one YAML file per scenario, `<baseline dir>/<scenario file stem>.yaml`, written by
`update_baselines` (`cablebot check --update`) and meant to be read and diffed by people:

    simulate:
      status: {value: completed, unit: ''}
      max position error: {value: 1.2038863132617716e-07, unit: m, rel: 1.0e-06, abs: 1.0e-09}
    dlcc:
      DLCC: {value: 2.918, unit: kg, rel: 1.0e-06, abs: 1.0e-08}

Top-level keys are the commands whose figures the scenario has (`simulate` always; `dlcc` when the scenario
has a `dlcc:` section). Each figure holds its `value`, its `unit`, and for a number its tolerance: it holds
when |now − value| ≤ max(abs, rel·|value|) (either key may be omitted, meaning 0). A figure without a
tolerance — text, a flag, a count — must be equal; NaN equals NaN. `UNCOMPARED_FIGURES` (`wall time`) are
neither written nor compared.

Default tolerances (`default_tolerance`): the same machine gives bitwise-identical figures, but another CPU of
the same kind may round differently, so a float gets `rel: 1e-6` with an absolute floor of 1e-8 of a typical
magnitude of its unit on the ICaSbot (`ABSOLUTE_FLOORS`: 1e-9 m for errors near zero, 1e-6 N for tensions …).
`update_baselines` keeps the tolerances a baseline already has: a person may have edited them.

Scenarios run in parallel worker processes (`jobs`); reports are always in scenario order.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from multiprocessing import get_context
from pathlib import Path
from typing import Any, Literal

import yaml

from cablebot_cli.errors import InputError
from cablebot_cli.files import atomic_write_text
from cablebot_cli.summary import SummaryRow
from cablebot_cli.scenario import Scenario, load_scenario, read_yaml_document

DEFAULT_SCENARIO_DIRECTORY = Path("scenarios")

COMMANDS: tuple[str, ...] = ("simulate", "dlcc")
"""The commands whose figures a baseline holds, in file order."""

UNCOMPARED_FIGURES = frozenset({"wall time"})
"""Figures that are not reproducible by nature: never written to a baseline, never compared."""

DEFAULT_RELATIVE_TOLERANCE = 1e-6
ABSOLUTE_FLOORS: dict[str, float] = {
    "m": 1e-9,  # typical 0.1 m
    "rad": 1e-9,  # typical 0.1 rad
    "s": 1e-8,  # typical 1 s
    "N": 1e-6,  # typical 100 N
    "N m": 1e-8,  # typical 1 N m
    "kg": 1e-8,  # typical 1 kg
    "": 1e-8,  # dimensionless, typical 1
}
"""Absolute tolerance floor per unit: 1e-8 of a typical magnitude of that unit on the ICaSbot."""
DEFAULT_ABSOLUTE_FLOOR = ABSOLUTE_FLOORS[""]
"""The floor of a unit not in `ABSOLUTE_FLOORS`."""

Value = float | int | str | bool
Verdict = Literal["ok", "REGRESSED", "new", "missing"]


# ---------------------------------------------------------------------------------------------------
# Baselines: what they hold, how they compare
# ---------------------------------------------------------------------------------------------------


def _is_number(value: object) -> bool:
    """Whether `value` is an int or a float (a bool is not a number here)."""
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _both_nan(first: Value, second: Value) -> bool:
    return _is_number(first) and _is_number(second) and math.isnan(first) and math.isnan(second)


def _equal(first: Value, second: Value) -> bool:
    """Exact equality: numbers by value (NaN equals NaN), text and flags by type and value."""
    if _is_number(first) and _is_number(second):
        return first == second or _both_nan(first, second)
    return type(first) is type(second) and first == second


@dataclass(frozen=True)
class Tolerance:
    """How far a number may move: |now − baseline| ≤ max(absolute, relative·|baseline|)."""

    absolute: float = 0.0
    relative: float = 0.0

    def allows(self, baseline: float, now: float) -> bool:
        """Whether `now` is within tolerance of `baseline`; a non-finite value (NaN, ±inf) must be equal."""
        if now == baseline or _both_nan(baseline, now):
            return True
        if not (math.isfinite(baseline) and math.isfinite(now)):
            return False
        return abs(now - baseline) <= max(self.absolute, self.relative * abs(baseline))

    def describe(self) -> str:
        """"rel 1e-06, abs 1e-09", "abs 0.001" …: the keys a baseline file gives."""
        parts = [f"rel {self.relative:g}"] if self.relative else []
        parts += [f"abs {self.absolute:g}"] if self.absolute else []
        return ", ".join(parts) or "exact"


@dataclass(frozen=True)
class BaselineFigure:
    """One figure of a baseline: its value, its unit, and its tolerance (None: must be equal)."""

    value: Value
    unit: str
    tolerance: Tolerance | None

    def holds(self, value: Value, unit: str) -> bool:
        """Whether a figure computed now matches this one: the same unit, and the value within tolerance."""
        if unit != self.unit:
            return False
        if self.tolerance is not None and _is_number(self.value) and _is_number(value):
            return self.tolerance.allows(self.value, value)
        return _equal(self.value, value)

    def same_as(self, other: BaselineFigure) -> bool:
        """Whether `other` has the same unit and exactly the same value (tolerances aside)."""
        return self.unit == other.unit and _equal(self.value, other.value)


Baseline = dict[str, dict[str, BaselineFigure]]
"""A scenario's baseline: command → figure name → figure, in file order."""


def default_tolerance(value: Value, unit: str) -> Tolerance | None:
    """The tolerance `--update` gives a new figure: rel 1e-6 and the unit's absolute floor for a float;
    None (must be equal) for text, flags and counts."""
    if not isinstance(value, float):
        return None
    return Tolerance(absolute=ABSOLUTE_FLOORS.get(unit, DEFAULT_ABSOLUTE_FLOOR), relative=DEFAULT_RELATIVE_TOLERANCE)


def baseline_path(scenario_path: Path, baseline_dir: Path) -> Path:
    """Where the baseline of a scenario file lives: `<baseline_dir>/<scenario file stem>.yaml`."""
    return baseline_dir / f"{scenario_path.stem}.yaml"


# ---------------------------------------------------------------------------------------------------
# Baseline files: read (with one clear message per problem) and write (atomically)
# ---------------------------------------------------------------------------------------------------


_FIGURE_KEYS = frozenset({"value", "unit", "abs", "rel"})


def _describe_found(value: object) -> str:
    """`'loose' (a str)`: what a baseline file holds where something else was expected."""
    return f"{value!r} (a {type(value).__name__})"


def _parse_tolerance_bound(entry: Mapping[str, Any], key: str, where: str) -> float:
    """The `abs` or `rel` of a figure entry (0 when absent); raises ValueError unless a number ≥ 0."""
    bound = entry.get(key, 0.0)
    if not _is_number(bound) or not bound >= 0:
        raise ValueError(f"{where}.{key}: expected a number >= 0, found {_describe_found(bound)}")
    return float(bound)


def _parse_figure(entry: object, where: str) -> BaselineFigure:
    """One `{value, unit, abs, rel}` entry; raises ValueError naming `where` and what is wrong."""
    if not isinstance(entry, dict):
        raise ValueError(f"{where}: expected a mapping with keys value and unit, found {_describe_found(entry)}")
    unknown = sorted(str(key) for key in entry if key not in _FIGURE_KEYS)
    if unknown:
        raise ValueError(f"{where}: unknown key {unknown[0]!r}; expected value, unit, abs, rel")
    for key in ("value", "unit"):
        if key not in entry:
            raise ValueError(f"{where}: missing key {key!r}")
    value, unit = entry["value"], entry["unit"]
    if not isinstance(value, (int, float, str, bool)):
        raise ValueError(f"{where}.value: expected a number, text or true/false, found {_describe_found(value)}")
    if not isinstance(unit, str):
        raise ValueError(f"{where}.unit: expected text ('' for none), found {_describe_found(unit)}")
    if "abs" not in entry and "rel" not in entry:
        return BaselineFigure(value, unit, None)
    if not _is_number(value):
        raise ValueError(f"{where}: a tolerance (abs, rel) needs a number value, found {_describe_found(value)}")
    tolerance = Tolerance(_parse_tolerance_bound(entry, "abs", where), _parse_tolerance_bound(entry, "rel", where))
    return BaselineFigure(value, unit, tolerance)


def _parse_baseline(document: object) -> Baseline:
    """The baseline a loaded YAML document describes; raises ValueError saying what is wrong and where."""
    if not isinstance(document, dict):
        expected = f"a mapping of command ({', '.join(COMMANDS)}) to figures"
        raise ValueError(f"expected {expected}, found {_describe_found(document)}")
    baseline: Baseline = {}
    for command, figures in document.items():
        if command not in COMMANDS:
            raise ValueError(f"unknown command {command!r}; expected {' or '.join(COMMANDS)}")
        if not isinstance(figures, dict):
            found = _describe_found(figures)
            raise ValueError(f"{command}: expected a mapping of figure name to figure, found {found}")
        baseline[command] = {}
        for name, entry in figures.items():
            if not isinstance(name, str):
                raise ValueError(f"{command}: expected text figure names, found {_describe_found(name)}")
            baseline[command][name] = _parse_figure(entry, f"{command}.{name}")
    return baseline


def read_baseline(path: Path) -> Baseline:
    """Read a baseline file; raises InputError naming the file and what is wrong with it."""
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as error:
        raise InputError(f"{path}: cannot read the baseline: {error.strerror}") from None
    except UnicodeDecodeError as error:
        raise InputError(f"{path}: malformed baseline, expected UTF-8 text, found an undecodable byte at offset "
                         f"{error.start}") from None
    try:
        document = read_yaml_document(text, str(path))
    except InputError as error:
        where, _, problem = str(error).partition(": ")
        raise InputError(f"{where}: malformed baseline, {problem}") from None
    try:
        return _parse_baseline(document)
    except ValueError as error:
        raise InputError(f"{path}: malformed baseline: {error}") from None


_BASELINE_HEADER = """\
# `cablebot check` baseline of scenario file {stem}.yaml, written by `cablebot check --update`.
# A number holds when |now - value| <= max(abs, rel * |value|); a figure without abs/rel must be equal.
# --update rewrites the values and units and keeps the tolerances: edit them here to loosen or tighten a figure.
"""


def _figure_entry(figure: BaselineFigure) -> dict[str, Value]:
    entry: dict[str, Value] = {"value": figure.value, "unit": figure.unit}
    if figure.tolerance is not None:
        entry.update(rel=figure.tolerance.relative, abs=figure.tolerance.absolute)
    return entry


def baseline_text(baseline: Baseline, stem: str) -> str:
    """The YAML text of a baseline: a header comment, then one line per figure, commands in `COMMANDS` order."""
    document = {
        command: {name: _figure_entry(figure) for name, figure in baseline[command].items()}
        for command in COMMANDS
        if command in baseline
    }
    body = yaml.safe_dump(document, sort_keys=False, default_flow_style=None, width=math.inf, allow_unicode=True)
    return _BASELINE_HEADER.format(stem=stem) + body


def write_baseline(path: Path, baseline: Baseline) -> None:
    """Write a baseline file atomically: a temporary file beside it, renamed onto it."""
    atomic_write_text(path, baseline_text(baseline, path.stem))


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
            f"create it with `cablebot check --update {path}`"
        )
    if missing:
        raise InputError(
            f"no baseline in {baseline_dir} for {len(missing)} scenarios: {', '.join(str(path) for path in missing)} "
            f"(expected <scenario file stem>.yaml); create them with `cablebot check --update SCENARIO ...`"
        )
    return {path: read_baseline(baseline_path(path, baseline_dir)) for path in scenario_paths}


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
    if previous is not None and _is_number(previous.value) == _is_number(value):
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


# ---------------------------------------------------------------------------------------------------
# Reports as text
# ---------------------------------------------------------------------------------------------------


def format_progress(figures: ScenarioFigures, finished: int, total: int) -> str:
    """`[2/3] icasbot_p2p: simulate, dlcc in 1.1 s`: one scenario's figures are computed (a progress line)."""
    return f"[{finished}/{total}] {figures.stem}: {', '.join(figures.commands)} in {figures.seconds:.1f} s"


def _format_value(value: Value) -> str:
    """A figure's value for people: floats to 10 significant digits, flags as true/false."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return f"{value:.10g}"
    return str(value)


def _with_unit(figure: BaselineFigure | SummaryRow | None) -> str:
    """`0.0225 m`, or `-` for no figure."""
    if figure is None:
        return "-"
    return f"{_format_value(figure.value)} {figure.unit}".rstrip()


def _difference(old: BaselineFigure | SummaryRow | None, new: BaselineFigure | SummaryRow | None) -> str:
    """new − old for two numbers; "unit 'm' -> 'mm'" when the unit changed; "differs" or "-" otherwise."""
    if old is None or new is None:
        return "-"
    if new.unit != old.unit:
        return f"unit {old.unit!r} -> {new.unit!r}"
    both_numbers = _is_number(old.value) and _is_number(new.value)
    if both_numbers and not math.isnan(new.value - old.value):
        return f"{new.value - old.value:+.3g}"
    return "-" if _equal(old.value, new.value) else "differs"


def _tolerance(check: FigureCheck) -> str:
    """The baseline's tolerance of a checked figure as the table shows it."""
    if check.baseline is None:
        return "-"
    return "exact" if check.baseline.tolerance is None else check.baseline.tolerance.describe()


def _aligned(rows: Sequence[Sequence[str]]) -> list[str]:
    """Rows of cells as lines with left-aligned columns two spaces apart."""
    widths = [max(len(row[column]) for row in rows) for column in range(len(rows[0]))]
    return ["  ".join(cell.ljust(width) for cell, width in zip(row, widths)).rstrip() for row in rows]


_FAILURE_REASONS: dict[str, str] = {
    "REGRESSED": "moved beyond its tolerance",
    "new": "computed now but not in the baseline",
    "missing": "in the baseline but not computed now",
}


def _failure_line(check: FigureCheck) -> str:
    """`REGRESSED icasbot_circle simulate 'max position error': moved beyond its tolerance (…)`."""
    line = f"{check.verdict} {check.scenario} {check.command} {check.figure!r}: {_FAILURE_REASONS[check.verdict]}"
    if check.verdict == "REGRESSED":
        line += f" ({_with_unit(check.baseline)} -> {_with_unit(check.now)}, tolerance {_tolerance(check)})"
    return line


def format_check_report(report: CheckReport) -> str:
    """The check as text: one table row per figure, one line per failure, then `N passed, M failed`."""
    header = ("scenario", "command", "figure", "baseline", "now", "difference", "tolerance", "verdict")
    rows = [
        (check.scenario, check.command, check.figure, _with_unit(check.baseline), _with_unit(check.now),
         _difference(check.baseline, check.now), _tolerance(check), check.verdict)
        for check in report.checks
    ]
    failures = report.failures
    summary = f"{len(report.checks) - len(failures)} passed, {len(failures)} failed"
    return "\n".join([*_aligned([header, *rows]), "", *(_failure_line(check) for check in failures), summary])


def _figures(count: int) -> str:
    return f"{count} figure" if count == 1 else f"{count} figures"


def _change_line(change: FigureChange) -> str:
    """`  simulate 'max position error': 1.2e-07 m -> 1.3e-07 m (+1e-08, beyond tolerance)`."""
    old = "(new)" if change.old is None else _with_unit(change.old)
    new = "(removed)" if change.new is None else _with_unit(change.new)
    line = f"  {change.command} {change.figure!r}: {old} -> {new}"
    if change.old is None or change.new is None:
        return line
    held = "within" if change.old.holds(change.new.value, change.new.unit) else "beyond"
    return f"{line} ({_difference(change.old, change.new)}, {held} tolerance)"


def format_update_report(report: UpdateReport) -> str:
    """What `--update` did: per baseline file, created / updated with old -> new per figure, or unchanged."""
    lines = []
    for update in report.updates:
        if update.created:
            lines.append(f"{update.path}: created ({_figures(len(update.changes))})")
        elif update.changes:
            lines.append(f"{update.path}: {_figures(len(update.changes))} changed")
            lines += [_change_line(change) for change in update.changes]
        else:
            lines.append(f"{update.path}: unchanged")
    return "\n".join(lines)
