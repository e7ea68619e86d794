"""`cablebot compare`: the summary figures of several result files side by side, with their differences.

The files must describe the same robot and the same trajectory (their resolved scenarios' `robot` and
`trajectory` sections are equal), so that the numbers compare like with like: two controllers, two payloads, a
disturbance or not. Anything else is refused unless forced. This module reads files and builds the table; the
overlay figures are in `plots.overlay_figures`.
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import yaml

from cablebot_cli.errors import InputError
from cablebot_cli.results import ResultFile, read_result
from cablebot_cli.summary import SummaryRow

if TYPE_CHECKING:
    from cablebot_cli.plots.overlay_figures import RunOverlay

SAME_SECTIONS: tuple[str, ...] = ("robot", "trajectory")
"""Scenario sections that must agree between compared files (unless forced)."""


@dataclass(frozen=True)
class ComparisonRow:
    """One summary figure across the files: its values (None where a file lacks it) and the differences of
    each value from the first file's (None where either is not a number)."""

    quantity: str
    unit: str
    values: tuple[float | str | bool | None, ...]
    differences: tuple[float | None, ...]


@dataclass(frozen=True)
class Comparison:
    """The compared files (in the order given), their labels (scenario names, made unique) and the table."""

    results: tuple[ResultFile, ...]
    labels: tuple[str, ...]
    rows: tuple[ComparisonRow, ...]


def load_comparison(paths: Sequence[Path], *, force: bool = False) -> Comparison:
    """Read two or more result files and build their comparison table.

    Raises InputError for fewer than two files, an unreadable or foreign file, or files of different robots or
    trajectories (unless `force`).
    """
    if len(paths) < 2:
        raise InputError(f"compare: expected at least two result files, got {len(paths)}")
    results = tuple(read_result(path) for path in paths)
    if not force:
        _require_same_setup(results)
    labels = _unique_labels([str(result.attrs.get("scenario_name", result.path.stem)) for result in results])
    return Comparison(results, labels, tuple(_rows([result.summary() for result in results])))


def _scenario_section(result: ResultFile, section: str) -> object:
    try:
        return yaml.safe_load(result.attrs["scenario_yaml"]).get(section)
    except (KeyError, yaml.YAMLError, AttributeError):
        raise InputError(f"{result.path}: the file holds no readable scenario_yaml attribute") from None


def _require_same_setup(results: Sequence[ResultFile]) -> None:
    first = results[0]
    for section in SAME_SECTIONS:
        expected = _scenario_section(first, section)
        for other in results[1:]:
            if _scenario_section(other, section) != expected:
                raise InputError(
                    f"compare: {other.path} has another {section} than {first.path} (its scenario's `{section}` "
                    "section differs), so their figures do not compare like with like; pass --force to compare "
                    "them anyway"
                )


def _unique_labels(names: Sequence[str]) -> tuple[str, ...]:
    """Scenario names, with " (2)", " (3)" … added to repeats."""
    seen: dict[str, int] = {}
    labels = []
    for name in names:
        seen[name] = seen.get(name, 0) + 1
        labels.append(name if seen[name] == 1 else f"{name} ({seen[name]})")
    return tuple(labels)


def _is_number(value: object) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _rows(summaries: Sequence[Sequence[SummaryRow]]) -> list[ComparisonRow]:
    """Every quantity of any file, in the order it first appears."""
    order: dict[str, str] = {}
    by_file = []
    for summary in summaries:
        by_file.append({row.quantity: row for row in summary})
        for row in summary:
            order.setdefault(row.quantity, row.unit)
    rows = []
    for quantity, unit in order.items():
        values = tuple(rows_of[quantity].value if quantity in rows_of else None for rows_of in by_file)
        first = values[0]
        differences = tuple(
            float(value) - float(first) if _is_number(value) and _is_number(first) and math.isfinite(value)
            and math.isfinite(first) else None
            for value in values
        )
        rows.append(ComparisonRow(quantity, unit, values, differences))
    return rows


def _display(value: float | str | bool | None) -> str:
    if value is None:
        return "-"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)


def _header(comparison: Comparison) -> list[str]:
    differences = [f"{label} - {comparison.labels[0]}" for label in comparison.labels[1:]]
    return ["quantity", "unit", *comparison.labels, *differences]


def _cells(comparison: Comparison) -> list[list[str]]:
    return [
        [row.quantity, row.unit, *map(_display, row.values), *map(_display, row.differences[1:])]
        for row in comparison.rows
    ]


def format_comparison(comparison: Comparison) -> str:
    """The table as aligned text: one row per figure, one column per file, then the differences from the first."""
    lines = [_header(comparison), *_cells(comparison)]
    widths = [max(len(line[column]) for line in lines) for column in range(len(lines[0]))]
    text = ["  ".join(cell.ljust(width) for cell, width in zip(line, widths)).rstrip() for line in lines]
    text.insert(1, "  ".join("-" * width for width in widths))
    return "\n".join(text)


def comparison_csv(comparison: Comparison) -> str:
    """The table as CSV, numbers written exactly (repr), blank where a file lacks a figure."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(_header(comparison))
    for row in comparison.rows:
        exact = ["" if value is None else repr(value) if isinstance(value, float) else str(value) for value in row.values]
        differences = ["" if value is None else repr(value) for value in row.differences[1:]]
        writer.writerow([row.quantity, row.unit, *exact, *differences])
    return buffer.getvalue()


def comparison_markdown(comparison: Comparison) -> str:
    """The table as Markdown, with the compared files listed above it."""
    files = "\n".join(f"- {label}: `{result.path.name}`" for label, result in zip(comparison.labels, comparison.results))
    header = _header(comparison)
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(cells) + " |" for cells in _cells(comparison)]
    return f"# cablebot comparison\n\n{files}\n\n" + "\n".join(lines) + "\n"


@dataclass(frozen=True)
class ComparisonOutput:
    """Where `write_comparison` writes (checked by `check_comparison_output`) and the runs its figures overlay."""

    directory: Path
    fmt: str  # figure format: png, svg or pdf
    overlay: RunOverlay

    @property
    def tables(self) -> list[Path]:
        return [self.directory / "compare.csv", self.directory / "compare.md"]

    @property
    def figures(self) -> list[Path]:
        from cablebot_cli.plots.overlay_figures import OVERLAY_VIEWS

        return [self.directory / f"compare_{view}.{self.fmt}" for view in OVERLAY_VIEWS]


def check_comparison_output(comparison: Comparison, directory: Path, *, fmt: str = "png",
                            force: bool = False) -> ComparisonOutput:
    """Refuse (InputError) an output `write_comparison` cannot write, writing nothing: an unknown figure format,
    no matplotlib, a directory that is a file, an existing target unless `force`, or a file without a recorded
    run to overlay. `cablebot compare` checks before it prints its table."""
    from cablebot_cli.files import refuse_overwrite
    from cablebot_cli.output_set import refuse_file_as_directory
    from cablebot_cli.plots.canvas import FORMATS, require_matplotlib
    from cablebot_cli.plots.overlay_figures import comparison_overlay

    if fmt not in FORMATS:
        raise InputError(f"unknown figure format {fmt!r}; expected one of {', '.join(FORMATS)}")
    require_matplotlib()
    refuse_file_as_directory(directory, "the comparison")
    overlay = comparison_overlay(comparison)  # refuses a file without a recorded run
    output = ComparisonOutput(directory, fmt, overlay)
    refuse_overwrite([*output.tables, *output.figures], force=force)
    return output


def write_comparison(comparison: Comparison, output: ComparisonOutput) -> list[Path]:
    """Write `compare.csv`, `compare.md` and the overlay figures (`plots.overlay_figures`) where `output` (from
    `check_comparison_output`) says. Returns the paths."""
    from cablebot_cli.files import atomic_write_text
    from cablebot_cli.plots.canvas import save_figure
    from cablebot_cli.plots.overlay_figures import OVERLAY_VIEWS

    made = [make(output.overlay) for make in OVERLAY_VIEWS.values()]  # drawn before anything is written
    output.directory.mkdir(parents=True, exist_ok=True)
    csv_path, markdown_path = output.tables
    atomic_write_text(csv_path, comparison_csv(comparison))
    atomic_write_text(markdown_path, comparison_markdown(comparison))
    for figure, target in zip(made, output.figures):
        save_figure(figure, target, output.fmt)
    return [*output.tables, *output.figures]
