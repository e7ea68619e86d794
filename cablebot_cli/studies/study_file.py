"""The study file: the HDF5 table of a sweep, its CSV twin, the partial results it is built from, and its readers.

While a sweep runs, finished points go to small part files in a hidden directory beside the output,
`.<name>.parts/part-NNNNN.h5`, each written to a temporary name and renamed when complete: a point is either
fully on disk or not at all, whatever interrupts the sweep (Ctrl-C, a killed process), and `--resume` reads
them back to compute only the missing points. When every point is done the study file is assembled from them
(atomically, like every result file) and the parts are removed.

Study file layout (`kind` "study", `layout_version` 1):

* root attributes: `cablebot_version`, `created_utc`, `kind`, `layout_version`, `study_name`, `command`,
  `point_count`, `sweep_text` (the sweep file as written), `sweep_json` (its validated description),
  `sweep_sha256`, `scenario_yaml` (the resolved base scenario, fixed `set` applied), and software versions;
* `table/<column>`: one dataset of shape (points,) per column, in table order, with attributes `name` (the
  exact column name; a '/' in it is stored as '∕' in the dataset name), `units` and `role` (`point`,
  `parameter` or `figure`). Columns: `point` (0-based index), each varied field (its path), `status`,
  `message`, `point wall time` [s], then every summary figure of the command (`cablebot simulate` /
  `cablebot dlcc` summary rows) in order of first appearance. A figure a point does not have (e.g. `event`
  for a run without one) is NaN, or "" for text;
* `recordings/<point>/<run>`: the kept runs, each in the layout of a simulation file (`run` for simulate,
  `last_feasible` and `first_infeasible` for dlcc); `recordings/<point>` has the point's resolved scenario as
  its attribute `scenario_yaml`.

`<stem>.csv` beside it holds the same table, with `name [unit]` headers and exact (round-tripping) values.
"""

from __future__ import annotations

import csv
import io
import json
import math
import shutil
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from datetime import datetime, timezone
from pathlib import Path
from typing import TYPE_CHECKING, Any

import h5py
import numpy as np

from cablebot_cli import __version__
from cablebot_cli.errors import InputError, missing_extra
from cablebot_cli.files import StrPath, atomic_write_text, refuse_unless_regular_file
from cablebot_cli.provenance import software_versions
from cablebot_cli.results import ResultFile, atomic_h5_file, file_kind, read_run_group, write_run_group
from cablebot_cli.studies.description import Sweep, SweepDescription
from cablebot_cli.studies.executor import PointResult

if TYPE_CHECKING:
    import pandas
    import xarray

STUDY_KIND = "study"
STUDY_LAYOUT_VERSION = 1
SAMPLE_DIMENSION = "sample"
"""The Dataset dimension of a sweep's random samples (`read_study(..., as_dataset=True)`)."""
POINT_COLUMNS = ("status", "message", "point wall time")
"""The columns every row has besides its index and parameters."""
_PART_GLOB = "part-*.h5"
_PART_ROWS = "rows_json"
"""The part file's attribute holding its points: [[index, status, message, wall time, [[quantity, value, unit],
…]], …]."""


def csv_path(study_path: StrPath) -> Path:
    """`<stem>.csv` beside the study file."""
    path = Path(study_path)
    return path.with_name(f"{path.stem}.csv")


def parts_directory(study_path: StrPath) -> Path:
    """The hidden directory beside the study file that holds its finished points while the sweep runs."""
    path = Path(study_path)
    return path.with_name(f".{path.name}.parts")


def is_study_file(path: StrPath) -> bool:
    """Whether `path` is an HDF5 file of kind "study"."""
    return file_kind(path) == STUDY_KIND


# ---------------------------------------------------------------------------------------------------
# Parts: finished points on disk while the sweep runs
# ---------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class FinishedPoint:
    """A finished point as read back from a part file: status, message, wall time [s], summary rows."""

    index: int
    status: str
    message: str
    wall_time: float
    summary: list[tuple[str, Any, str]]  # (quantity, value, unit)
    part: Path
    has_runs: bool


class PartWriter:
    """Writes batches of finished points as part files (one per `write`), numbered after the existing ones."""

    def __init__(self, directory: Path, fingerprint: str) -> None:
        self.directory = directory
        self.fingerprint = fingerprint
        # After the highest number on disk, not the count of parts: a run killed while it removed them leaves gaps.
        self._serial = max((_part_number(part) for part in directory.glob(_PART_GLOB)), default=0)

    def write(self, results: Sequence[PointResult]) -> None:
        if not results:
            return
        self._serial += 1
        target = self.directory / f"part-{self._serial:05d}.h5"
        with atomic_h5_file(target, force=False) as file:
            file.attrs["sweep_sha256"] = self.fingerprint
            # The rows as one JSON attribute, not attributes per point: an HDF5 attribute costs ~0.1 ms, and with
            # one per figure (or four per point) the writes held the interpreter for a tenth of a sweep's time on
            # a running cluster. JSON keeps floats exact (repr), booleans and NaN.
            file.attrs[_PART_ROWS] = json.dumps(
                [
                    [result.index, result.status, result.message, result.wall_time,
                     [[row.quantity, row.value, row.unit] for row in result.summary]]
                    for result in results
                ]
            )
            for result in results:
                for name, run in result.runs.items():
                    write_run_group(file.create_group(f"points/{result.index}/runs/{name}", track_order=True), run)


def _part_number(part: Path) -> int:
    """NNNNN of `part-NNNNN.h5` (0 for a name that is not a number: never written by cablebot)."""
    digits = part.stem.removeprefix("part-")
    return int(digits) if digits.isdigit() else 0


def read_parts(directory: Path, fingerprint: str) -> dict[int, FinishedPoint]:
    """Every finished point in the part files of `directory`; InputError when they belong to another sweep, were
    written by another version of cablebot, or one cannot be read."""
    finished: dict[int, FinishedPoint] = {}
    for part in sorted(directory.glob(_PART_GLOB)):
        with _open_part(part) as file:
            if file.attrs.get("sweep_sha256") != fingerprint:
                raise InputError(
                    f"{directory}: these partial results come from a different sweep (its file or base scenario "
                    "changed); pass --force to start again"
                )
            if _PART_ROWS not in file.attrs:
                raise InputError(
                    f"{part}: partial results in a layout this version of cablebot does not read (written by "
                    "another version); pass --force to start again"
                )
            for index, status, message, wall_time, summary in json.loads(file.attrs[_PART_ROWS]):
                finished[index] = FinishedPoint(
                    index=index,
                    status=status,
                    message=message,
                    wall_time=wall_time,
                    summary=[tuple(row) for row in summary],
                    part=part,
                    has_runs=f"points/{index}/runs" in file,
                )
    return finished


def _open_part(part: Path) -> h5py.File:
    """A part file open for reading. cablebot writes each whole, by a rename, so one that does not open was damaged
    on disk (or by hand): its points are lost, the others can still be resumed."""
    try:
        return h5py.File(part, "r")
    except OSError as error:
        raise InputError(
            f"{part}: a file of partial results is damaged and cannot be read ({error}); delete it to compute its "
            "points again with --resume, or pass --force to start the sweep again"
        ) from None


def _python_scalar(value: Any) -> Any:
    return value.item() if isinstance(value, np.generic) else value


# ---------------------------------------------------------------------------------------------------
# The table
# ---------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Column:
    """One column of the table: its name, unit, role (point, parameter, figure) and values (one per point)."""

    name: str
    unit: str
    role: str
    values: np.ndarray


def table_columns(sweep: Sweep, finished: dict[int, FinishedPoint]) -> list[Column]:
    """The table of a sweep whose every point is finished, in point order."""
    points = [finished[point.index] for point in sweep.points]
    columns = [Column("point", "", "point", np.arange(len(points), dtype=np.int64))]
    for name in sweep.description.varied_fields():
        columns.append(Column(name, "", "parameter", _typed([point.values[name] for point in sweep.points])))
    columns.append(Column("status", "", "point", _typed([point.status for point in points])))
    columns.append(Column("message", "", "point", _typed([point.message for point in points])))
    columns.append(Column("point wall time", "s", "point", _typed([point.wall_time for point in points])))
    figures: dict[str, str] = {}
    for point in points:
        for quantity, _, unit in point.summary:
            if quantity not in POINT_COLUMNS:
                figures.setdefault(quantity, unit)
    by_point = [{quantity: value for quantity, value, _ in point.summary} for point in points]
    for quantity, unit in figures.items():
        columns.append(Column(quantity, unit, "figure", _typed([values.get(quantity) for values in by_point])))
    return columns


def _typed(values: Sequence[Any]) -> np.ndarray:
    """A column's values as one array: bool, float64 (None → NaN), str (None → "") or, for anything else
    (lists, mixed types), JSON text."""
    present = [value for value in values if value is not None]
    if present and all(isinstance(value, (bool, np.bool_)) for value in present):
        if len(present) == len(values):
            return np.array(values, dtype=bool)
        return np.array([math.nan if value is None else float(value) for value in values])
    if all(isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, bool) for value in present):
        return np.array([math.nan if value is None else float(value) for value in values], dtype=float)
    if all(isinstance(value, str) for value in present):
        return np.array(["" if value is None else value for value in values], dtype=object)
    return np.array(["" if value is None else json.dumps(value) for value in values], dtype=object)


def write_study(target: Path, sweep: Sweep, finished: dict[int, FinishedPoint], *, force: bool) -> list[Column]:
    """Assemble the study file and its CSV from the finished points (atomically); returns the table."""
    columns = table_columns(sweep, finished)
    with atomic_h5_file(target, force=force) as file:
        attributes = {
            "cablebot_version": __version__,
            "created_utc": datetime.now(timezone.utc).isoformat(timespec="seconds"),
            "kind": STUDY_KIND,
            "layout_version": np.int64(STUDY_LAYOUT_VERSION),
            "study_name": sweep.description.name,
            "command": sweep.description.command,
            "point_count": np.int64(len(sweep.points)),
            "sweep_text": sweep.text,
            "sweep_json": sweep.description.model_dump_json(),
            "sweep_sha256": sweep.fingerprint(),
            "scenario_yaml": sweep.base_yaml,
            **software_versions(),
        }
        for name, value in attributes.items():
            file.attrs[name] = value
        table = file.create_group("table", track_order=True)
        for column in columns:
            values = column.values
            dataset = table.create_dataset(
                column.name.replace("/", "\u2215"),
                data=values.astype(h5py.string_dtype()) if values.dtype == object else values,
            )
            dataset.attrs["name"] = column.name
            dataset.attrs["units"] = column.unit
            dataset.attrs["role"] = column.role
        recordings = file.create_group("recordings", track_order=True)
        for point in sorted(finished.values(), key=lambda point: point.index):
            if point.has_runs:
                with h5py.File(point.part, "r") as part:
                    part.copy(part[f"points/{point.index}/runs"], recordings, name=str(point.index))
                recordings[str(point.index)].attrs["scenario_yaml"] = sweep.points[point.index].scenario.to_yaml()
    atomic_write_text(csv_path(target), _csv_text(columns))
    return columns


def _csv_text(columns: Sequence[Column]) -> str:
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow([f"{column.name} [{column.unit}]" if column.unit else column.name for column in columns])
    for row in zip(*(column.values for column in columns)):
        writer.writerow([_exact(value) for value in row])
    return buffer.getvalue()


def _exact(value: Any) -> str:
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, (float, np.floating)):
        return repr(float(value))
    return str(value)


def remove_parts(directory: Path) -> None:
    shutil.rmtree(directory, ignore_errors=True)


# ---------------------------------------------------------------------------------------------------
# Readers
# ---------------------------------------------------------------------------------------------------


def _open_study(path: StrPath) -> h5py.File:
    source = Path(path)
    refuse_unless_regular_file(source, "study file")
    if not h5py.is_hdf5(source):
        raise InputError(f"{source} is not an HDF5 file")
    file = h5py.File(source, "r")
    kind = file.attrs.get("kind")
    if kind != STUDY_KIND or file.attrs.get("layout_version") != STUDY_LAYOUT_VERSION:
        file.close()
        if kind != STUDY_KIND and isinstance(kind, str) and kind:
            raise InputError(
                f"{source} is a cablebot {kind} file, not a study (`cablebot sweep` writes those); "
                "`cablebot export` and `cablebot plot` read it"
            )
        raise InputError(f"{source} is not a cablebot study file of layout_version {STUDY_LAYOUT_VERSION}")
    return file


def read_columns(path: StrPath) -> tuple[list[Column], dict[str, Any]]:
    """The table's columns in order and the root attributes of a study file."""
    with _open_study(path) as file:
        attributes = {name: _python_scalar(value) for name, value in file.attrs.items()}
        columns = []
        for dataset in file["table"].values():
            values = dataset.asstr()[()] if h5py.check_string_dtype(dataset.dtype) else dataset[()]
            columns.append(
                Column(str(dataset.attrs["name"]), str(dataset.attrs["units"]), str(dataset.attrs["role"]), np.asarray(values))
            )
    return columns, attributes


@dataclass(frozen=True)
class KeptRun:
    """One kept run of a study file: its point, its name in `recordings/<point>/` (`executor.SIMULATION_RUN`, or
    `RUN_AT_CAPACITY` and `RUN_ABOVE_CAPACITY` for dlcc) and the run, read as a simulation result."""

    point: int
    name: str
    result: ResultFile


def read_kept_runs(path: StrPath, point_names: Sequence[str] | None = None) -> list[KeptRun]:
    """Every kept run of the study file at `path`, point by point, each a simulation `ResultFile` (with its
    point's resolved scenario) named "<point name> <run name>" (point names from `point_names`, by default
    "point <N>"). Empty when the study kept none."""
    kept = []
    with _open_study(path) as file:
        for point, runs in file.get("recordings", {}).items():
            point_name = f"point {point}" if point_names is None else point_names[int(point)]
            for run_name, group in runs.items():
                attributes = {"kind": "simulation", "scenario_name": f"{point_name} {run_name}",
                              "status": str(group["monitors/status"].asstr()[()]),
                              "scenario_yaml": str(runs.attrs["scenario_yaml"])}
                kept.append(KeptRun(int(point), run_name, read_run_group(Path(path), group, attributes)))
    return kept


def read_study(path: StrPath, *, as_dataset: bool = False) -> pandas.DataFrame | xarray.Dataset:
    """Read a study file's table.

    Returns a pandas DataFrame, one row per point (index `point`), one column per parameter, point column and
    summary figure, with `.attrs["units"]` (column → unit), `.attrs["roles"]` and `.attrs["sweep"]` (the
    validated sweep description as a dict). With `as_dataset=True` (needs xarray, the `studies` extra) an xarray
    Dataset with one dimension per grid axis (named by its first field; zipped fields are coordinates along it),
    then, when the sweep samples at random, a last dimension `sample` (its fields are coordinates along it: every
    grid point draws the same samples), and every other column as a variable with a `units` attribute.
    """
    columns, attributes = read_columns(path)
    description = SweepDescription.model_validate_json(attributes["sweep_json"])
    if as_dataset:
        return _dataset(path, columns, description)
    import pandas

    frame = pandas.DataFrame({column.name: column.values for column in columns}).set_index("point")
    frame.attrs["units"] = {column.name: column.unit for column in columns}
    frame.attrs["roles"] = {column.name: column.role for column in columns}
    frame.attrs["sweep"] = json.loads(attributes["sweep_json"])
    return frame


def _dataset(path: StrPath, columns: Iterable[Column], description: SweepDescription) -> xarray.Dataset:
    try:
        import xarray
    except ImportError:
        raise missing_extra("reading a study as an xarray Dataset needs xarray", "studies") from None
    groups = description.axis_groups()
    dimensions = [group[0].field for group in groups]
    shape = description.grid_shape()
    dimension_of = {axis.field: group[0].field for group in groups for axis in group}
    if description.random is not None:
        # Every grid point draws the same samples (point_values), so a random field varies along `sample` alone.
        dimensions.append(SAMPLE_DIMENSION)
        shape = (*shape, description.random.samples)
        dimension_of.update({field: SAMPLE_DIMENSION for field in description.random.fields})
    coordinates: dict[str, Any] = {}
    variables: dict[str, Any] = {}
    for column in columns:
        values = column.values.reshape(shape)
        if column.name in dimension_of:
            position = dimensions.index(dimension_of[column.name])
            along = np.moveaxis(values, position, 0)[(slice(None),) + (0,) * (len(shape) - 1)]
            coordinates[column.name] = (dimension_of[column.name], along)
        else:
            variables[column.name] = (tuple(dimensions), values, {"units": column.unit})
    return xarray.Dataset(variables, coords=coordinates, attrs={"study": description.name})
