"""The summary table of a run or a DLCC search: its rows, its terminal, CSV and Markdown forms.

Rows are built from the monitors alone (no recording needed) and name motors and cables 1-based, for people.
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from cablebot_cli.files import StrPath, atomic_write_text, refuse_overwrite
from cablebot_cli.outcome import STATUS_COMPLETED, DlccResult, Monitors, Run, Trial
from cablebot_cli.robot.classes import SPATIAL_DOF_NAMES, SPATIAL_DOF_UNITS

if TYPE_CHECKING:
    from cablebot_cli.statics import StaticEquilibrium

_TORQUE_UNITS = "N m"


@dataclass(frozen=True)
class SummaryRow:
    """One line of the summary table: a readable quantity name, its value, and its unit ("" if none)."""

    quantity: str
    value: float | str | bool
    unit: str


@dataclass(frozen=True)
class _EventValue:
    """How the offending value of an event of one status is named and in which unit it is."""

    quantity: str
    unit: str


_EVENT_VALUES: dict[str, _EventValue] = {
    "torque_limit": _EventValue("event torque / envelope", ""),
    "error_bound": _EventValue("event position error", "m"),
    "min_tension": _EventValue("event tension", "N"),
    "tension_infeasible": _EventValue("event distributed tension", "N"),
    "left_workspace": _EventValue("event z", "m"),
    "ill_conditioned": _EventValue("event cond(S_j)", ""),
    "orientation_singular": _EventValue("event |pitch|", "rad"),
}
"""Status → meaning of `Monitors.event_value`; statuses not listed (non_finite) carry no value."""


def event_value_unit(status: str) -> str | None:
    """Unit of `Monitors.event_value` for a run of this status ("" when dimensionless), None when it has none."""
    event_value = _EVENT_VALUES.get(status)
    return None if event_value is None else event_value.unit


def _event_target(status: str, index: int, dof_names: Sequence[str], bound: str = "") -> str:
    """Human name of what an event happened on ("motor 2", "cable 5", "DOF z", "cable 3 (motor_upper bound)"),
    "" when none.

    `index` is the 0-based `Monitors.event_index` (a DOF index into `dof_names`); the name uses 1-based motor
    and cable numbers.
    """
    if index < 0:
        return ""
    if status == "torque_limit":
        return f"motor {index + 1}"
    if status == "min_tension":
        return f"cable {index + 1}"
    if status == "tension_infeasible":
        return f"cable {index + 1} ({bound} bound)" if bound else f"cable {index + 1}"
    if status == "error_bound":
        return f"DOF {dof_names[index]}"
    return ""


def describe_event(monitors: Monitors) -> str:
    """One line saying what stopped or violated the run, e.g. "torque_limit on motor 2 at t = 1.903 s"."""
    target = _event_target(monitors.status, monitors.event_index, monitors.dof_names, monitors.event_bound)
    where = f" on {target}" if target else ""
    when = f" at t = {monitors.event_time:.6g} s" if math.isfinite(monitors.event_time) else ""
    return f"{monitors.status}{where}{when}"


def _status_rows(monitors: Monitors) -> list[SummaryRow]:
    """Status, whether the run stopped early, its end time [s], and the event when there was one."""
    rows = [
        SummaryRow("status", monitors.status, ""),
        SummaryRow("stopped before end time", bool(monitors.stopped), ""),
        SummaryRow("end time", float(monitors.end_time), "s"),
    ]
    if monitors.status == STATUS_COMPLETED:
        return rows
    rows.append(SummaryRow("event", describe_event(monitors), ""))
    event_value = _EVENT_VALUES.get(monitors.status)
    if event_value is not None and math.isfinite(monitors.event_value):
        rows.append(SummaryRow(event_value.quantity, float(monitors.event_value), event_value.unit))
    return rows


def _error_rows(monitors: Monitors, position_error_bound: float | None) -> list[SummaryRow]:
    """Tracking error figures: max (and when), final and RMS position error [m], max orientation error [rad]."""
    rows = [
        SummaryRow("max position error", float(monitors.max_position_error), "m"),
        SummaryRow("time of max position error", float(monitors.max_position_error_time), "s"),
        SummaryRow("final position error", float(monitors.final_position_error), "m"),
        SummaryRow("max orientation error", float(monitors.max_orientation_error), "rad"),
        SummaryRow("RMS position error", float(monitors.rms_position_error), "m"),
    ]
    if position_error_bound is not None:
        rows.append(SummaryRow("position error bound", float(position_error_bound), "m"))
    return rows


def _motor_rows(monitors: Monitors) -> list[SummaryRow]:
    """Peak ratio of commanded torque to its torque–speed envelope, per motor (1-based), dimensionless."""
    return [
        SummaryRow(f"motor {motor + 1} peak torque / envelope", float(ratio), "")
        for motor, ratio in enumerate(monitors.max_torque_ratio)
    ]


def _cable_rows(monitors: Monitors) -> list[SummaryRow]:
    """Min and max tension [N] per cable (1-based), then the slack flag and the first slack time [s]."""
    rows: list[SummaryRow] = []
    for cable, (lowest, highest) in enumerate(zip(monitors.min_tension, monitors.max_tension)):
        rows.append(SummaryRow(f"cable {cable + 1} min tension", float(lowest), "N"))
        rows.append(SummaryRow(f"cable {cable + 1} max tension", float(highest), "N"))
    rows.append(SummaryRow("slack (any tension < 0)", bool(monitors.slack), ""))
    if monitors.slack:
        rows.append(SummaryRow("first slack time", float(monitors.first_slack_time), "s"))
    return rows


def simulation_summary(run: Run, *, position_error_bound: float | None) -> list[SummaryRow]:
    """The summary table of one simulation run, from its monitors alone.

    Parameters
    ----------
    run : the run; its recording is not needed.
    position_error_bound : the error bound E [m] of the scenario, or None when it has none.

    Returns
    -------
    Rows in display order: status (and the event when the run stopped or violated a constraint), tracking
    errors, per-motor peak torque ratios, per-cable tension range, slack, and max cond(S_j).
    """
    monitors = run.monitors
    return [
        *_status_rows(monitors),
        *_error_rows(monitors, position_error_bound),
        *_motor_rows(monitors),
        *_cable_rows(monitors),
        SummaryRow("max cond(S_j)", float(monitors.max_condition), ""),
    ]


def _display_value(value: float | str | bool) -> str:
    """A value as people read it: floats to 6 significant digits, booleans as yes/no."""
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return f"{value:.6g}"
    return value


def _exact_value(value: float | str | bool) -> str:
    """A value as the CSV stores it: floats with every digit (repr round-trips), booleans as true/false."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return value


def _parse_exact_value(text: str) -> float | str | bool:
    """Inverse of `_exact_value`: true/false → bool, a number → float, anything else stays text."""
    if text in ("true", "false"):
        return text == "true"
    try:
        return float(text)
    except ValueError:
        return text


def format_table(rows: Sequence[SummaryRow]) -> str:
    """The summary as aligned terminal text: a header line, a rule, then one `quantity value unit` line each."""
    lines = [("quantity", "value", "unit")] + [
        (row.quantity, _display_value(row.value), row.unit) for row in rows
    ]
    quantity_width = max(len(quantity) for quantity, _, _ in lines)
    value_width = max(len(value) for _, value, _ in lines)
    text_lines = [
        f"{quantity:<{quantity_width}}  {value:<{value_width}}  {unit}".rstrip()
        for quantity, value, unit in lines
    ]
    text_lines.insert(1, f"{'-' * quantity_width}  {'-' * value_width}  ----")
    return "\n".join(text_lines)


def _summary_csv_text(rows: Sequence[SummaryRow]) -> str:
    """CSV text with header `quantity,value,unit` and exact (round-tripping) values."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(("quantity", "value", "unit"))
    writer.writerows((row.quantity, _exact_value(row.value), row.unit) for row in rows)
    return buffer.getvalue()


def _markdown_cell(text: str) -> str:
    """Text made safe for a Markdown table cell (pipes escaped)."""
    return text.replace("|", "\\|")


def _summary_markdown_text(title: str, rows: Sequence[SummaryRow]) -> str:
    """A Markdown document: a `# title` line, a blank line, then a pipe table quantity | value | unit."""
    lines = [f"# {title}", "", "| quantity | value | unit |", "|---|---|---|"]
    lines += [
        f"| {_markdown_cell(row.quantity)} | {_markdown_cell(_display_value(row.value))} "
        f"| {_markdown_cell(row.unit)} |"
        for row in rows
    ]
    return "\n".join(lines) + "\n"


def summary_table_paths(h5_path: StrPath) -> tuple[Path, Path]:
    """The CSV and Markdown summary paths beside an HDF5 file: `<stem>.summary.csv`, `<stem>.summary.md`."""
    path = Path(h5_path)
    return path.with_name(f"{path.stem}.summary.csv"), path.with_name(f"{path.stem}.summary.md")


def write_summary_tables(
    h5_path: StrPath, rows: Sequence[SummaryRow], *, force: bool
) -> tuple[Path, Path]:
    """Write the summary as CSV and Markdown beside `h5_path`, each atomically (temporary file + rename).

    Raises InputError, before writing anything, if either table exists and `force` is False.
    Returns the (CSV, Markdown) paths.
    """
    csv_path, markdown_path = summary_table_paths(h5_path)
    refuse_overwrite([csv_path, markdown_path], force=force)
    title = f"cablebot summary: {Path(h5_path).name}"
    atomic_write_text(csv_path, _summary_csv_text(rows))
    atomic_write_text(markdown_path, _summary_markdown_text(title, rows))
    return csv_path, markdown_path


def read_summary_csv(path: StrPath) -> list[SummaryRow]:
    """Read a `<stem>.summary.csv` back into rows (floats, booleans and text as they were written)."""
    with open(path, newline="", encoding="utf-8") as handle:
        return [
            SummaryRow(record["quantity"], _parse_exact_value(record["value"]), record["unit"])
            for record in csv.DictReader(handle)
        ]



def describe_trial(trial: Trial, dof_names: Sequence[str]) -> str:
    """"torque_limit on motor 2 at t = 1.903 s" for an infeasible trial, "feasible" otherwise."""
    if trial.feasible:
        return "feasible"
    target = _event_target(trial.constraint, trial.index, dof_names, trial.bound)
    where = f" on {target}" if target else ""
    when = f" at t = {trial.time:.6g} s" if math.isfinite(trial.time) else ""
    return f"{trial.constraint}{where}{when}"


def dlcc_summary(result: DlccResult, *, position_error_bound: float | None) -> list[SummaryRow]:
    """The summary table of a DLCC search: capacity, binding constraint, the margins of every
    constraint at the capacity (from the run there), and the search cost."""
    rows = [
        SummaryRow("DLCC", float(result.capacity), "kg"),
        SummaryRow("outcome", result.outcome, ""),
        SummaryRow("method", result.method, ""),
        SummaryRow("tolerance", float(result.tolerance), "kg"),
        SummaryRow("payload range searched", f"{result.payload_min:g} to {result.payload_max:g}", "kg"),
    ]
    if result.binding is not None:
        rows += [
            SummaryRow("binding constraint", describe_trial(result.binding, result.dof_names), ""),
            SummaryRow("binding payload", float(result.binding.payload_mass), "kg"),
        ]
    rows.append(SummaryRow("feasibility monotone in payload", bool(result.monotone), ""))
    if result.last_feasible is not None:
        monitors = result.last_feasible.monitors
        rows += [
            SummaryRow(f"at capacity: motor {motor + 1} peak torque / envelope", float(ratio), "")
            for motor, ratio in enumerate(monitors.max_torque_ratio)
        ]
        rows.append(SummaryRow("at capacity: min torque margin", float(np.min(monitors.min_torque_margin)), _TORQUE_UNITS))
        rows.append(SummaryRow("at capacity: max position error", float(monitors.max_position_error), "m"))
        if position_error_bound is not None:
            rows.append(SummaryRow("position error bound", float(position_error_bound), "m"))
            rows.append(SummaryRow("at capacity: error margin", float(position_error_bound - monitors.max_position_error), "m"))
        rows.append(SummaryRow("at capacity: min tension", float(np.min(monitors.min_tension)), "N"))
    rows += [
        SummaryRow("runs", float(result.runs), ""),
        SummaryRow("simulated time", float(result.simulated_seconds), "s"),
        SummaryRow("wall time", float(result.wall_seconds), "s"),
    ]
    rows += [SummaryRow(f"warning {number + 1}", text, "") for number, text in enumerate(result.warnings)]
    return rows


def statics_summary(
    equilibrium: StaticEquilibrium, dof_names: Sequence[str], capacity: float | None = None
) -> list[SummaryRow]:
    """The table of `cablebot statics`: the pose and mass, each cable's tension, bounds, torque and envelope use
    (1-based cable numbers), the verdict, and the static capacity [kg] at the pose when given (`capacity.py`)."""
    pose = ", ".join(f"{name} = {value:.6g}" for name, value in zip(dof_names, equilibrium.pose))
    units = {SPATIAL_DOF_UNITS[SPATIAL_DOF_NAMES.index(name)]: None for name in dof_names}
    rows = [
        SummaryRow("pose", pose, ", ".join(units)),
        SummaryRow("mass held (platform + payload)", equilibrium.total_mass, "kg"),
        SummaryRow("tensions from", "tension distribution" if equilibrium.distributed else "S_j^T T = -F", ""),
    ]
    for cable, (tension, torque, ratio) in enumerate(
        zip(equilibrium.tension, equilibrium.torque, equilibrium.torque_ratio)
    ):
        rows.append(SummaryRow(f"cable {cable + 1} tension", float(tension), "N"))
        rows.append(SummaryRow(f"motor {cable + 1} torque", float(torque), _TORQUE_UNITS))
        rows.append(SummaryRow(f"motor {cable + 1} torque / stall", float(ratio), ""))
    rows += [
        SummaryRow("tension bounds", f"{float(np.max(equilibrium.tension_lower)):g} to "
                   f"{float(np.min(equilibrium.tension_upper)):g}", "N"),
        SummaryRow("cond(S_j)", float(equilibrium.condition), ""),
        SummaryRow("verdict", statics_verdict(equilibrium), ""),
    ]
    if capacity is not None:
        rows.append(SummaryRow("static capacity (largest payload held at rest)", float(capacity), "kg"))
    return rows


def statics_verdict(equilibrium: StaticEquilibrium) -> str:
    """"holds: …" or "cannot hold: …" with the cable or motor at fault: the cable furthest below its lower bound
    (and how many more are below theirs), else the motor furthest beyond its stall torque."""
    if equilibrium.feasible:
        return "holds: every tension within its bounds"
    if not equilibrium.realisable and equilibrium.binding_cable >= 0 and equilibrium.closed_form:
        return (f"cannot hold with the closed-form distribution: its tensions leave the bounds (cable "
                f"{equilibrium.binding_cable + 1}, {equilibrium.binding_bound} bound); the quadratic one finds "
                "tensions within them whenever any exist")
    if not equilibrium.realisable and equilibrium.binding_cable >= 0:
        return (f"cannot hold: no tensions within the bounds hold the weight (cable {equilibrium.binding_cable + 1}, "
                f"{equilibrium.binding_bound} bound)")
    shortfall = equilibrium.tension_lower - equilibrium.tension
    low = np.flatnonzero(shortfall > 0)
    if low.size:
        worst = int(low[np.argmax(shortfall[low])])
        tension = equilibrium.tension[worst]
        reason = "a cable cannot push" if tension < 0 else f"below its {equilibrium.tension_lower[worst]:g} N bound"
        others = f"; {low.size - 1} more below their bounds" if low.size > 1 else ""
        return f"cannot hold: cable {worst + 1} would need {tension:.6g} N ({reason}){others}"
    high = int(np.argmax(equilibrium.torque_ratio))
    return f"cannot hold: motor {high + 1} would need {equilibrium.torque_ratio[high]:.6g} x its stall torque"
