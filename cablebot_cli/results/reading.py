"""Reading result files: `read_result` checks that a file is a cablebot result of this layout version and reads
it fully into a `ResultFile`, which rebuilds the runs and summary rows it holds.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import h5py
import numpy as np

from cablebot_cli import __version__
from cablebot_cli.errors import InputError
from cablebot_cli.files import StrPath, refuse_unless_regular_file
from cablebot_cli.outcome import Monitors, Recording, Run
from cablebot_cli.reprs import fields_repr
from cablebot_cli.results.layout import (
    DLCC_FIRST_INFEASIBLE,
    DLCC_LAST_FEASIBLE,
    DOF_SCALE,
    LAYOUT_VERSION,
    MONITOR_SPECS,
    PAYLOAD_MASS_PATH,
    RECORDING_SPECS,
    RESULT_KINDS,
    UNIT_SUFFIX,
)
from cablebot_cli.summary import SummaryRow, summary_table_paths


def file_kind(path: StrPath) -> str | None:
    """The `kind` attribute at the root of the HDF5 file `path` ("simulation" or "dlcc" for a result, "study",
    "tune", "map"), or None when `path` is no file, not HDF5 or too damaged to open: its reader then says what
    is wrong with it."""
    source = Path(path)
    # os.path.isfile, unlike Path.is_file, says False for a path it cannot even ask about (a name too long).
    if not os.path.isfile(source) or not h5py.is_hdf5(source):
        return None
    try:
        with h5py.File(source, "r") as file:
            kind = file.attrs.get("kind")
    except OSError:
        return None
    return kind if isinstance(kind, str) else None


def _python_scalar(value: Any) -> Any:
    """numpy scalars (from attributes) as the matching Python scalar; other values unchanged."""
    return value.item() if isinstance(value, np.generic) else value


_DIMENSION_SCALE_ATTRIBUTES = frozenset({"DIMENSION_LIST", "REFERENCE_LIST", "CLASS", "NAME"})
"""The attributes with which HDF5 records dimension scales (object references): bookkeeping, not content."""


def _read_attributes(attributes: h5py.AttributeManager) -> dict[str, Any]:
    """All attributes of an HDF5 object but the dimension-scale bookkeeping, in stored order, with numpy scalars
    as Python scalars."""
    return {
        name: _python_scalar(value) for name, value in attributes.items() if name not in _DIMENSION_SCALE_ATTRIBUTES
    }


def _read_dataset(dataset: h5py.Dataset) -> np.ndarray:
    """A dataset's full content as an array; strings decoded to a numpy str array (0-d for scalars)."""
    if h5py.check_string_dtype(dataset.dtype) is not None:
        return np.asarray(dataset.asstr()[()])
    return np.asarray(dataset[()])


def _join(group: str, name: str) -> str:
    """Path of `name` inside `group` in the reader's dictionaries ("" is the root; no leading slash)."""
    group = group.strip("/")
    return f"{group}/{name}" if group else name


@dataclass(frozen=True, repr=False)
class ResultFile:
    """A cablebot result file read fully into memory.

    `attrs`: root attributes (Python scalars and str). `datasets`: every dataset by its path without a
    leading slash (e.g. "motor/torque", "monitors/status"), with its exact stored dtype and values;
    string datasets are numpy str arrays. `dataset_attrs`: each dataset's attributes (units, description,
    columns). `group_attrs`: each group's attributes by path ("" is the root, "summary" the summary).
    """

    path: Path
    attrs: dict[str, Any]
    datasets: dict[str, np.ndarray]
    dataset_attrs: dict[str, dict[str, Any]]
    group_attrs: dict[str, dict[str, Any]]

    @property
    def kind(self) -> str:
        """"simulation" or "dlcc"."""
        return self.attrs["kind"]

    def __repr__(self) -> str:
        """The file, its kind, scenario and status and how much it holds, without the attributes' text (the
        scenario YAML alone runs to thousands of characters) or the datasets."""
        return fields_repr(type(self).__name__, {
            "path": str(self.path),
            "kind": self.attrs.get("kind"),
            "scenario_name": self.attrs.get("scenario_name"),
            "status": self.attrs.get("status"),
            "dataset_count": len(self.datasets),
            "group_count": len(self.group_attrs),
        })

    def _require(self, path: str) -> np.ndarray:
        """The dataset at `path`, or InputError when the file has none there."""
        try:
            return self.datasets[path]
        except KeyError:
            raise InputError(f"{self.path}: missing dataset '{path}'; is this group a run?") from None

    def _field_value(self, path: str) -> Any:
        """A stored container field: a Python scalar for a 0-d dataset, else the array."""
        values = self._require(path)
        return _python_scalar(values[()]) if values.ndim == 0 else values

    def _monitors(self, group: str) -> Monitors:
        """The Monitors stored under `group/monitors/`, with the DOF names of the group's `dof` scale."""
        fields = {spec.field: self._field_value(_join(group, spec.path)) for spec in MONITOR_SPECS}
        return Monitors(**fields, dof_names=tuple(str(name) for name in self._require(_join(group, DOF_SCALE))))

    def _recording(self, group: str) -> Recording | None:
        """The Recording stored in `group`, or None when the run was written without one."""
        if _join(group, "time") not in self.datasets:
            return None
        return Recording(**{spec.field: self._require(_join(group, spec.path)) for spec in RECORDING_SPECS})

    def run(self, group: str = "") -> Run:
        """Rebuild the `Run` stored in `group`: "" for a simulation file, `DLCC_LAST_FEASIBLE` or
        `DLCC_FIRST_INFEASIBLE` for a DLCC file."""
        if self.kind == "dlcc" and _join(group, PAYLOAD_MASS_PATH) not in self.datasets:
            raise InputError(self._no_dlcc_run(group))
        payload_mass = float(self._require(_join(group, PAYLOAD_MASS_PATH)))
        return Run(payload_mass=payload_mass, monitors=self._monitors(group), recording=self._recording(group))

    def _no_dlcc_run(self, group: str) -> str:
        """Why this DLCC file holds no run in `group`, and where its runs are."""
        if group in (DLCC_LAST_FEASIBLE, DLCC_FIRST_INFEASIBLE):
            return (
                f"{self.path}: the DLCC file holds no run in '{group}': its search (outcome "
                f"{self.attrs.get('status')!r}) tried no payload on that side of the capacity"
            )
        return (
            f"{self.path} is a DLCC file: '{group or '/'}' holds no run; its runs are under '{DLCC_LAST_FEASIBLE}' "
            f"(the run at the capacity) and '{DLCC_FIRST_INFEASIBLE}' (the infeasible payload that bounds it); read "
            f"one with run(\"{DLCC_LAST_FEASIBLE}\")"
        )

    def summary(self, group: str = "") -> list[SummaryRow]:
        """The summary rows stored in `group/summary/`, in table order."""
        try:
            attributes = self.group_attrs[_join(group, "summary")]
        except KeyError:
            raise InputError(f"{self.path}: no summary group in '{group or '/'}'") from None
        return [
            SummaryRow(name, value, attributes[name + UNIT_SUFFIX])
            for name, value in attributes.items()
            if not name.endswith(UNIT_SUFFIX)
        ]


def _other_file_readers(path: Path) -> dict[str, str]:
    """What reads each of the other HDF5 files cablebot writes (study, tune, map), by their `kind` attribute."""
    # Imported here: the modules that write those files import this package.
    from cablebot_cli.studies import map_file, study_file, tune_file

    return {
        study_file.STUDY_KIND: f"cablebot_cli.read_study(path) reads its table, as does "
                               f"{study_file.csv_path(path).name} beside it",
        tune_file.TUNE_KIND: f"cablebot_cli.studies.tune_file.read_tune_file(path) reads it, and "
                             f"{tune_file.csv_path(path).name} beside it holds its evaluations",
        map_file.MAP_KIND: f"cablebot_cli.studies.map_file.read_map_file(path) reads it, and "
                           f"{summary_table_paths(path)[0].name} beside it holds its summary",
    }


def _check_layout(path: Path, attributes: Mapping[str, Any]) -> None:
    """Raise InputError unless the root attributes mark a cablebot result of a layout this module reads.

    The kind comes first: study, tune and map files have layout versions of their own.
    """
    if "kind" not in attributes or "layout_version" not in attributes:
        raise InputError(
            f"{path} is an HDF5 file but not a cablebot result (no 'kind'/'layout_version' attribute)"
        )
    kind = attributes["kind"]
    if kind not in RESULT_KINDS:
        readers = _other_file_readers(path)
        if kind in readers:
            raise InputError(
                f"{path} is a cablebot {kind} file (kind {kind!r}), not a simulation or DLCC result: "
                f"{readers[kind]}; `cablebot plot` draws its figures"
            )
        raise InputError(f"{path} has unknown result kind {kind!r}; expected one of {RESULT_KINDS}")
    if attributes["layout_version"] != LAYOUT_VERSION:
        raise InputError(
            f"{path} has result layout_version {attributes['layout_version']!r}; "
            f"this cablebot {__version__} reads layout_version {LAYOUT_VERSION}"
        )


def read_result(path: StrPath) -> ResultFile:
    """Read a cablebot result file (any kind) fully into memory.

    Raises InputError for a missing file, a file that is not HDF5, an HDF5 file that is not a cablebot
    result (for a study, tune or map file, saying what reads it), or a layout_version other than
    `LAYOUT_VERSION`.
    """
    source = Path(path)
    refuse_unless_regular_file(source, "result file")
    if not h5py.is_hdf5(source):
        raise InputError(f"{source} is not an HDF5 file")
    try:
        return _read_result_file(source)
    except InputError:
        raise
    except (OSError, KeyError, ValueError, TypeError, RuntimeError) as error:
        # h5py reports a truncated or damaged file as one of these, from wherever the damage is first read.
        raise InputError(f"{source}: cannot read the result file (truncated or damaged HDF5?): {error}") from None


def _read_result_file(source: Path) -> ResultFile:
    """The body of `read_result`, letting h5py's errors through."""
    with h5py.File(source, "r") as file:
        root_attributes = _read_attributes(file.attrs)
        _check_layout(source, root_attributes)
        datasets, dataset_attrs, group_attrs = _read_group(file)
    return ResultFile(source, root_attributes, datasets, dataset_attrs, {"": root_attributes, **group_attrs})


def read_run_group(path: Path, group: h5py.Group, attributes: dict[str, Any]) -> ResultFile:
    """The run that `write_run_group` stored in `group` of the open file at `path` (e.g. a study's kept run), read
    fully into memory as a result file whose root attributes are `attributes`: paths relative to the group."""
    datasets, dataset_attrs, group_attrs = _read_group(group)
    return ResultFile(path, attributes, datasets, dataset_attrs, {"": attributes, **group_attrs})


def _read_group(group: h5py.Group) -> tuple[dict[str, np.ndarray], dict[str, dict[str, Any]], dict[str, dict[str, Any]]]:
    """Every dataset below `group` by its path relative to it, each dataset's attributes, and each subgroup's."""
    datasets: dict[str, np.ndarray] = {}
    dataset_attrs: dict[str, dict[str, Any]] = {}
    group_attrs: dict[str, dict[str, Any]] = {}

    def collect(name: str, item: h5py.Dataset | h5py.Group) -> None:
        """Store one object's content and attributes under its path (visititems callback)."""
        if isinstance(item, h5py.Dataset):
            datasets[name] = _read_dataset(item)
            dataset_attrs[name] = _read_attributes(item.attrs)
        else:
            group_attrs[name] = _read_attributes(item.attrs)

    group.visititems(collect)
    return datasets, dataset_attrs, group_attrs
