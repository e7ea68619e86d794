"""The baseline file: what a scenario's baseline holds and how a figure computed now compares with it, the
default tolerance of a new figure, and its YAML text, read (with one clear message per problem) and written
(atomically).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from cablebot_cli.errors import InputError
from cablebot_cli.files import atomic_write_text
from cablebot_cli.scenario import read_input_text, read_yaml_document

COMMANDS: tuple[str, ...] = ("simulate", "dlcc")
"""The commands whose figures a baseline holds, in file order."""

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


# ---------------------------------------------------------------------------------------------------
# Baselines: what they hold, how they compare
# ---------------------------------------------------------------------------------------------------


def is_number(value: object) -> bool:
    """Whether `value` is an int or a float (a bool is not a number here)."""
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _both_nan(first: Value, second: Value) -> bool:
    return is_number(first) and is_number(second) and math.isnan(first) and math.isnan(second)


def equal(first: Value, second: Value) -> bool:
    """Exact equality: numbers by value (NaN equals NaN), text and flags by type and value."""
    if is_number(first) and is_number(second):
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
        if self.tolerance is not None and is_number(self.value) and is_number(value):
            return self.tolerance.allows(self.value, value)
        return equal(self.value, value)

    def same_as(self, other: BaselineFigure) -> bool:
        """Whether `other` has the same unit and exactly the same value (tolerances aside)."""
        return self.unit == other.unit and equal(self.value, other.value)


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
    if not is_number(bound) or not bound >= 0:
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
    if not is_number(value):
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
    text = read_input_text(path, "baseline")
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
