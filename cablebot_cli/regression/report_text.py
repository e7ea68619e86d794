"""The reports as text: a progress line per scenario, the check's table and failures, and what `--update` did."""

from __future__ import annotations

import math
from collections.abc import Sequence

from cablebot_cli.regression.baseline_file import BaselineFigure, Value, equal, is_number
from cablebot_cli.regression.checking import CheckReport, FigureChange, FigureCheck, ScenarioFigures, UpdateReport
from cablebot_cli.summary import SummaryRow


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
    both_numbers = is_number(old.value) and is_number(new.value)
    if both_numbers and not math.isnan(new.value - old.value):
        return f"{new.value - old.value:+.3g}"
    return "-" if equal(old.value, new.value) else "differs"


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
