"""`cablebot export RESULT.h5 --csv DIR`: the time series of a result file as CSV tables.

One wide table per run: a simulation file gives `<stem>.csv`; a DLCC file gives `history.csv` (one row per
trial), `last_feasible.csv` and `first_infeasible.csv` (the recorded runs either side of the capacity) and, for
`exact`, `profile.csv`; a study file gives `point<N>_<run>.csv` for every run it kept (its table is the CSV
beside it already). The header names each column with its unit, `pose x [m]`, `motor/torque motor 1 [N m]`,
and an index column that counts from 0 says so, `binding_motor (0-based)` (the printed tables number motors from
1); numbers are written with `repr` precision, so they read back exactly. The tables are one output set: they
appear together or not at all, and existing ones are replaced only with `force`.
"""

from __future__ import annotations

import csv
import io
import re
from pathlib import Path

import numpy as np

from cablebot_cli.errors import InputError
from cablebot_cli.files import StrPath
from cablebot_cli.output_set import OutputSet, refuse_file_as_directory
from cablebot_cli.results import DLCC_FIRST_INFEASIBLE, DLCC_LAST_FEASIBLE, ResultFile, file_kind, read_result
from cablebot_cli.results.layout import ZERO_BASED

_UNIT_OF_NAMES = re.compile(r"(?P<unit>[^,()]+?) \((?P<names>[^()]*)\)")
"""One part of a per-DOF dataset's units, "m (x, y, z)": results.writing states a unit for each kind of DOF present,
"m (x, z), rad (pitch)" for a planar robot, "m (x, y, z), rad (roll, pitch, yaw)" for a spatial one."""


def _column_units(units: str, column: str) -> str:
    """The unit of one column: that of the part of `units` that names it, else `units` whole."""
    for part in _UNIT_OF_NAMES.finditer(units):
        if column in (name.strip() for name in part["names"].split(",")):
            return part["unit"].strip()
    return units


def _header(name: str, units: str, description: str = "") -> str:
    """`name [units]`; an index column (no unit) says when it counts from 0, as its dataset's description does,
    since the printed tables number motors and cables from 1."""
    if units and units != "n/a":
        return f"{name} [{units}]"
    return f"{name} ({ZERO_BASED})" if description.startswith(ZERO_BASED) else name


def _table(result: ResultFile, paths: list[str], strip: str) -> str:
    """CSV text of the datasets at `paths` (each (N,) or (N, k)) side by side; `strip` is the group prefix."""
    header: list[str] = []
    columns: list[np.ndarray] = []
    for path in paths:
        values = result.datasets[path]
        attributes = result.dataset_attrs.get(path, {})
        units = str(attributes.get("units", ""))
        name = path[len(strip):] if path.startswith(strip) else path
        if values.ndim == 1:
            header.append(_header(name, units, str(attributes.get("description", ""))))
            columns.append(values)
            continue
        names = [part.strip() for part in str(attributes.get("columns", "")).split(",")]
        if len(names) != values.shape[1]:
            names = [str(index + 1) for index in range(values.shape[1])]
        for index, column in enumerate(names):
            header.append(_header(f"{name} {column}", _column_units(units, column)))
            columns.append(values[:, index])
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(header)
    for row in zip(*columns):
        writer.writerow([repr(value.item()) if isinstance(value, np.generic) and value.dtype.kind == "f" else
                         (value.item() if isinstance(value, np.generic) else value) for value in row])
    return buffer.getvalue()


_NOT_TIME_SERIES = ("monitors/", "controller/", "dlcc/", "payload_mass")


def _run_series(result: ResultFile, group: str) -> list[str]:
    """Paths of the time series of the run in `group` ("" for the file root), `time` first."""
    prefix = f"{group}/" if group else ""
    time_path = f"{prefix}time"
    length = result.datasets[time_path].shape[0]
    candidates = {
        path: values for path, values in result.datasets.items()
        if path.startswith(prefix) and path != time_path and not path[len(prefix):].startswith(_NOT_TIME_SERIES)
    }
    # Every (N, k) dataset of a run is a time series; a 1-D one of another length is an axis (`dof`, `cable_number`).
    for path, values in candidates.items():
        if values.ndim == 2 and values.shape[0] != length:
            raise InputError(
                f"{result.path}: dataset '{path}' has {values.shape[0]} rows where the run has {length} samples; "
                "is this a complete cablebot result?"
            )
    series = [path for path, values in candidates.items() if values.ndim in (1, 2) and values.shape[0] == length]
    return [time_path, *series]


def _tables(result: ResultFile) -> dict[str, str]:
    """File name → CSV text of every table a result file gives."""
    if result.kind == "simulation":
        if "time" not in result.datasets:
            raise InputError(f"{result.path}: the run has no recorded time series to export")
        result.run("")  # refuses a run whose datasets are missing or misshapen, as `plot` does, not to drop columns
        return {f"{result.path.stem}.csv": _table(result, _run_series(result, ""), "")}
    tables: dict[str, str] = {}
    history = [path for path in result.datasets if path.startswith("dlcc/history/")]
    if not history:
        raise InputError(f"{result.path}: missing datasets 'dlcc/history/*'; is this a complete DLCC result?")
    tables["history.csv"] = _table(result, history, "dlcc/history/")
    for group in (DLCC_LAST_FEASIBLE, DLCC_FIRST_INFEASIBLE):
        if f"{group}/time" in result.datasets:
            result.run(group)
            tables[f"{group.rsplit('/', 1)[1]}.csv"] = _table(result, _run_series(result, group), f"{group}/")
    profile = [path for path in result.datasets if path.startswith("dlcc/profile/")]
    if profile:
        tables["profile.csv"] = _table(result, profile, "dlcc/profile/")
    return tables


def _study_tables(study_path: StrPath) -> dict[str, str]:
    """File name → CSV text of every run a study file kept."""
    from cablebot_cli.studies.study_file import csv_path, read_kept_runs

    kept = read_kept_runs(study_path)
    if not kept:
        raise InputError(
            f"{study_path} is a cablebot study file (kind 'study') that kept no runs, so it has no time series to "
            f"export: cablebot_cli.read_study(path) reads its table, as does {csv_path(study_path).name} beside it; "
            "a sweep's `keep_recordings` keeps runs"
        )
    return {f"point{run.point}_{run.name}.csv": _table(run.result, _run_series(run.result, ""), "") for run in kept}


def export_csv(result_path: StrPath, directory: StrPath, *, force: bool = False) -> list[Path]:
    """Write the CSV tables of the result or study file at `result_path` into `directory`; return their paths.

    Raises InputError for a file that is not a cablebot result or study, one that lacks the time series, an
    existing table without `force`, or a directory that cannot be written.
    """
    from cablebot_cli.studies.study_file import STUDY_KIND

    is_study = file_kind(result_path) == STUDY_KIND
    try:
        tables = _study_tables(result_path) if is_study else _tables(read_result(result_path))
    except (KeyError, IndexError, ValueError, OSError, RuntimeError) as error:  # h5py's errors of a damaged file
        raise InputError(f"{result_path}: malformed result file, cannot export it ({type(error).__name__}: {error})") from None
    target_directory = Path(directory)
    refuse_file_as_directory(target_directory, "the CSV files")
    targets = [target_directory / name for name in tables]
    with OutputSet(target_directory, expected=targets, force=force) as output:
        for target, text in zip(targets, tables.values()):
            output.staged(target).write_text(text, encoding="utf-8", newline="")
    return targets
