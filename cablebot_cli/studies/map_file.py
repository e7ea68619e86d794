"""The map file: the figures of a workspace map as HDF5 arrays on their grid, and its reader.

Layout (`kind` "map", `layout_version` 1; every dataset has `units` and `description` attributes; G is the grid
shape, one dimension per axis in the map file's order; k payloads, m cables):

* `<axis>` (e.g. `x`, `y`, `z` or `roll`, `pitch`, `yaw`), `payload` (k,) [kg], `cable_number` (m,): HDF5
  dimension scales, attached to every array's axes, so xarray opens the file with labelled dimensions;
* `capacity` G [kg]: the static capacity (NaN where not even a weightless platform can be held);
* `condition` G: cond(S_j);
* `feasible` (k, *G) 0/1, `tension` (k, *G, m) [N], `binding_cable` (k, *G) (1-based, 0 none): the scenario's
  tension distribution at rest for each payload;
* `summary` attributes: the summary table (`<quantity>`, `<quantity>.unit`);
* root attributes: `cablebot_version`, `created_utc`, `kind`, `layout_version`, `map_name`, `map_text` (the map
  file as written), `map_json` (its validated description), `scenario_name`, `scenario_yaml` (the resolved base
  scenario), `scenario_sha256`, `frame`, `status`, `axes` (the axis names in order), `fixed_pose`, `dof_names`,
  and the software versions.

`<stem>.summary.csv` and `<stem>.summary.md` beside it hold the summary table; the three form one output set.
"""

from __future__ import annotations

from dataclasses import dataclass
from datetime import datetime, timezone
from pathlib import Path
from typing import Any

import h5py
import numpy as np

from cablebot_cli import __version__
from cablebot_cli.errors import InputError
from cablebot_cli.files import StrPath
from cablebot_cli.output_set import OutputSet
from cablebot_cli.provenance import software_versions
from cablebot_cli.results import FRAME_DESCRIPTION, file_kind, write_summary_group
from cablebot_cli.results.layout import CABLE_SCALE, UNIT_SUFFIX
from cablebot_cli.studies.maps import MAP_SUFFIX, MapResult, WorkspaceMap
from cablebot_cli.summary import SummaryRow, summary_table_paths, write_summary_tables

MAP_KIND = "map"
MAP_LAYOUT_VERSION = 1
_PAYLOAD_SCALE = "payload"


def map_outputs(map_path: Path) -> list[Path]:
    """The files `cablebot workspace` writes: the map file and its two summary tables."""
    return [map_path, *summary_table_paths(map_path)]


def write_map(target: Path, workspace_map: WorkspaceMap, result: MapResult, summary: list[SummaryRow],
              output: OutputSet) -> None:
    """Stage the map file of `result` and its summary tables into `output` (committed by its owner)."""
    staged = output.staged(target)
    scenario = workspace_map.scenario
    units = "rad" if workspace_map.angular else "m"
    with h5py.File(staged, "w", track_order=True) as file:
        attributes = {
            "cablebot_version": __version__,
            "created_utc": datetime.now(timezone.utc).isoformat(timespec="seconds"),
            "kind": MAP_KIND,
            "layout_version": np.int64(MAP_LAYOUT_VERSION),
            "map_name": workspace_map.description.name,
            "map_text": workspace_map.text,
            "map_json": workspace_map.description.model_dump_json(),
            "scenario_name": scenario.name,
            "scenario_yaml": scenario.to_yaml(),
            "scenario_sha256": scenario.sha256(),
            "frame": FRAME_DESCRIPTION,
            "status": "completed",
            "axes": list(workspace_map.axis_names),
            "fixed_pose": workspace_map.fixed_pose,
            "dof_names": list(scenario.robot_class.dof_names),
            **software_versions(),
        }
        file.attrs.update(attributes)
        grid_scales = []
        for name, values in zip(workspace_map.axis_names, workspace_map.axis_values):
            grid_scales.append(_scale(file, name, values, units, f"grid axis: the DOF {name} of the pose [{units}]"))
        payload_scale = _scale(file, _PAYLOAD_SCALE, result.payloads, "kg",
                               "the payloads of the feasibility and tension arrays")
        cable_count = result.tension.shape[-1]
        cable_scale = _scale(file, CABLE_SCALE, np.arange(1, cable_count + 1), "1", "cable (= motor) number")
        if result.capacity is not None:
            _array(file, "capacity", result.capacity, grid_scales, "kg",
                   "static capacity: the largest payload held at rest with every tension in [T_lower, T_upper]; "
                   "NaN where not even a weightless platform can be held, < 0 where the empty platform cannot")
        if result.condition is not None:
            _array(file, "condition", result.condition, grid_scales, "1",
                   "cond(S_j), as the closed loop's monitor defines it")
        per_payload = [payload_scale, *grid_scales]
        _array(file, "feasible", result.feasible.astype(np.int8), per_payload, "1",
               "1 where the scenario's tension distribution at rest holds the payload within the tension bounds")
        _array(file, "tension", result.tension, [*per_payload, cable_scale], "N",
               "the tensions of the scenario's distribution at rest")
        _array(file, "binding_cable", result.binding_cable, per_payload, "1",
               "1-based cable that makes the pose infeasible at that payload, 0 where feasible")
        write_summary_group(file, summary)
    write_summary_tables(staged, summary, force=True)


def _scale(file: h5py.File, name: str, values: np.ndarray, units: str, description: str) -> h5py.Dataset:
    dataset = file.create_dataset(name, data=values)
    dataset.make_scale(name)
    dataset.attrs["units"], dataset.attrs["description"] = units, description
    return dataset


def _array(file: h5py.File, name: str, values: np.ndarray, scales: list[h5py.Dataset], units: str,
           description: str) -> None:
    dataset = file.create_dataset(name, data=values, compression="gzip", compression_opts=4, shuffle=True)
    for axis, scale in enumerate(scales):
        dataset.dims[axis].attach_scale(scale)
    dataset.attrs["units"], dataset.attrs["description"] = units, description


@dataclass(frozen=True)
class MapFile:
    """A map file read back: its root attributes, grid and arrays (see the module docstring for the shapes)."""

    path: Path
    attrs: dict[str, Any]
    axis_names: tuple[str, ...]
    axis_values: tuple[np.ndarray, ...]
    payloads: np.ndarray
    arrays: dict[str, np.ndarray]  # capacity, condition (when mapped), feasible, tension, binding_cable
    summary: list[SummaryRow]

    @property
    def kind(self) -> str:
        return MAP_KIND

    @property
    def angular(self) -> bool:
        return self.axis_names[0] in ("roll", "pitch", "yaw")


def is_map_file(path: StrPath) -> bool:
    """Whether `path` is an HDF5 file of kind "map"."""
    return file_kind(path) == MAP_KIND


def read_map_file(path: StrPath) -> MapFile:
    """Read a map file; InputError when it is not a complete cablebot map of this layout."""
    source = Path(path)
    if not is_map_file(source):
        raise InputError(f"{source}: not a cablebot map file (expected an HDF5 file of kind 'map')")
    with h5py.File(source, "r") as file:
        attrs = {key: _plain(value) for key, value in file.attrs.items()}
        if attrs.get("layout_version") != MAP_LAYOUT_VERSION:
            raise InputError(f"{source}: map layout version {attrs.get('layout_version')}; this cablebot reads "
                             f"version {MAP_LAYOUT_VERSION}")
        try:
            axis_names = tuple(attrs["axes"])
            axis_values = tuple(file[name][()] for name in axis_names)
            arrays = {name: file[name][()] for name in ("capacity", "condition", "feasible", "tension",
                                                         "binding_cable") if name in file}
            payloads = file[_PAYLOAD_SCALE][()]
            summary_attributes = file["summary"].attrs
            summary = [
                SummaryRow(key, _plain(summary_attributes[key]), str(summary_attributes[key + UNIT_SUFFIX]))
                for key in summary_attributes if not key.endswith(UNIT_SUFFIX)
            ]
        except KeyError as error:
            raise InputError(f"{source}: incomplete map file: {error}") from None
    return MapFile(source, attrs, axis_names, axis_values, payloads, arrays, summary)


def default_map_path(workspace_map: WorkspaceMap) -> Path:
    from cablebot_cli.studies.maps import DEFAULT_MAP_DIRECTORY

    return DEFAULT_MAP_DIRECTORY / f"{workspace_map.description.name}{MAP_SUFFIX}"


def _plain(value: Any) -> Any:
    """numpy scalars and string arrays as Python values."""
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray) and value.dtype.kind in "OSU":
        return [item.decode() if isinstance(item, bytes) else str(item) for item in value]
    if isinstance(value, bytes):
        return value.decode()
    return value
