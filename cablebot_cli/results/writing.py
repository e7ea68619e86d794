"""Writing result files: a run into a group, the gains, the summary and the root attributes, and the simulation
and DLCC files, each with its summary tables as one output set.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from datetime import datetime, timezone
from pathlib import Path
from typing import Any, Protocol

import h5py
import numpy as np

from cablebot_cli import __version__
from cablebot_cli.files import StrPath
from cablebot_cli.interrupts import raise_if_interrupted
from cablebot_cli.outcome import DlccResult, Monitors, Recording, Run
from cablebot_cli.output_set import OutputSet
from cablebot_cli.results.layout import (
    ACCELERATION_UNITS,
    BINDING_INDEX_CONVENTION,
    CABLE_SCALE,
    DIMENSIONLESS,
    DLCC_FIRST_INFEASIBLE,
    DLCC_LAST_FEASIBLE,
    DOF_SCALE,
    FRAME_DESCRIPTION,
    LAYOUT_VERSION,
    MIXED_DOF_UNITS,
    MONITOR_SPECS,
    NOT_A_QUANTITY,
    PAYLOAD_MASS_PATH,
    RECORDING_SPECS,
    RESULT_KINDS,
    TIME_SCALE,
    TORQUE_UNITS,
    UNIT_SUFFIX,
    ZERO_BASED,
    DatasetSpec,
)
from cablebot_cli.robot.classes import SPATIAL_DOF_NAMES
from cablebot_cli.summary import SummaryRow, event_value_unit, summary_table_paths, write_summary_tables

_COMPRESSION = {"compression": "gzip", "compression_opts": 4, "shuffle": True}
"""The filters of a compressed time series (`compress=True`): gzip, the filter every HDF5 reader has, after
the byte shuffle that makes float64 columns compressible."""


# ---------------------------------------------------------------------------------------------------
# Safe output: refuse to overwrite, write to a temporary file, rename
# ---------------------------------------------------------------------------------------------------


@contextmanager
def atomic_h5_file(path: StrPath, *, force: bool) -> Iterator[h5py.File]:
    """Yield a new, writable HDF5 file that appears at `path` only when the `with` block succeeds.

    The file is written in a private staging directory beside the target and committed as an `OutputSet`
    (locked existence check and rename). If the block raises (or is interrupted), nothing is left behind and
    `path` is as it was. Groups and attributes keep their creation order.

    Raises InputError if `path` exists and `force` is False.
    """
    target = Path(path)
    with OutputSet(target.parent, expected=[target], force=force) as output:
        with h5py.File(output.staged(target), "w", track_order=True) as file:
            yield file
        raise_if_interrupted()


# ---------------------------------------------------------------------------------------------------
# Writing a run into a group
# ---------------------------------------------------------------------------------------------------


_ANGLE_NAMES = frozenset(SPATIAL_DOF_NAMES[3:])


def _dof_units(units: str, dof_names: Sequence[str]) -> str:
    """"m (x, y, z), rad (roll, pitch, yaw)" from "m, rad" and the DOF names (only the kinds present)."""
    position_unit, angle_unit = units.split(", ")
    positions = [name for name in dof_names if name not in _ANGLE_NAMES]
    angles = [name for name in dof_names if name in _ANGLE_NAMES]
    parts = [f"{position_unit} ({', '.join(positions)})"] if positions else []
    if angles:
        parts.append(f"{angle_unit} ({', '.join(angles)})")
    return ", ".join(parts)


def _columns(axis: str, count: int, dof_names: Sequence[str]) -> str:
    """`columns` attribute of an axis: DOF names, "motor 1, …" / "cable 1, …" (1-based) or "pole 1, pole 2"."""
    if axis == DOF_SCALE:
        return ", ".join(dof_names)
    noun = "cable" if axis == CABLE_SCALE else axis
    return ", ".join(f"{noun} {number + 1}" for number in range(count))


def _event_value_units(status: str) -> str:
    """Units of `Monitors.event_value` for a run of this status ("n/a" when it carries no value)."""
    unit = event_value_unit(status)
    if unit is None:
        return NOT_A_QUANTITY
    return unit or DIMENSIONLESS


def _describe(dataset: h5py.Dataset, *, units: str, description: str, columns: str | None) -> None:
    """Attach the `units`, `description` and (when given) `columns` attributes to a dataset."""
    dataset.attrs["units"] = units
    dataset.attrs["description"] = description
    if columns is not None:
        dataset.attrs["columns"] = columns


def _write_array(group: h5py.Group, path: str, values: np.ndarray, *, compress: bool) -> h5py.Dataset:
    """Create dataset `path` (intermediate groups as needed) holding `values` exactly as given."""
    options = _COMPRESSION if compress and values.size > 0 else {}
    return group.create_dataset(path, data=values, **options)


def _write_scalar(group: h5py.Group, path: str, value: Any) -> h5py.Dataset:
    """Create a 0-d dataset: a UTF-8 string for str, else the numpy scalar of `value` (bool, int, float)."""
    if isinstance(value, str):
        return group.create_dataset(path, data=value, dtype=h5py.string_dtype("utf-8"))
    return group.create_dataset(path, data=np.asarray(value))


def _write_spec(
    group: h5py.Group, spec: DatasetSpec, value: Any, *, units: str, compress: bool, dof_names: Sequence[str],
    scales: h5py.Group, time_axis: bool = False,
) -> None:
    """Write one container field as described by its spec, its axes attached to the dimension scales in
    `scales` (`time` on axis 0 when `time_axis`, the spec's DOF or cable scale on the last axis)."""
    if isinstance(value, np.ndarray):
        dataset = _write_array(group, spec.path, value, compress=compress)
        has_columns = spec.axis is not None and value.ndim > (1 if time_axis else 0)
        columns = _columns(spec.axis, value.shape[-1], dof_names) if has_columns else None
        if spec.axis == DOF_SCALE and units in MIXED_DOF_UNITS:
            units = _dof_units(units, dof_names)
        if time_axis and spec.path != TIME_SCALE:
            dataset.dims[0].attach_scale(scales[TIME_SCALE])
        if has_columns and spec.axis != "pole":
            dataset.dims[value.ndim - 1].attach_scale(scales[DOF_SCALE if spec.axis == DOF_SCALE else CABLE_SCALE])
    else:
        dataset = _write_scalar(group, spec.path, value)
        columns = None
    _describe(dataset, units=units, description=spec.description, columns=columns)


def _write_axis_scales(group: h5py.Group, dof_names: Sequence[str], cable_count: int) -> None:
    """`group/dof` (the DOF names) and `group/cable` (1…m) as HDF5 dimension scales."""
    dof = group.create_dataset(DOF_SCALE, data=np.array(dof_names, dtype=h5py.string_dtype("utf-8")))
    _describe(dof, units=NOT_A_QUANTITY, description="names of the robot class's DOFs, in the order of X", columns=None)
    dof.make_scale(DOF_SCALE)
    cable = group.create_dataset(CABLE_SCALE, data=np.arange(1, cable_count + 1, dtype=np.int64))
    _describe(cable, units=NOT_A_QUANTITY, description="cable numbers, 1-based; motor i drives cable i", columns=None)
    cable.make_scale(CABLE_SCALE)


def _write_monitors(group: h5py.Group, monitors: Monitors) -> None:
    """Write every Monitors field under `group/monitors/`."""
    for spec in MONITOR_SPECS:
        units = _event_value_units(monitors.status) if spec.field == "event_value" else spec.units
        _write_spec(group, spec, getattr(monitors, spec.field), units=units, compress=False,
                    dof_names=monitors.dof_names, scales=group)


def _write_recording(group: h5py.Group, recording: Recording, dof_names: Sequence[str], *, compress: bool) -> None:
    """Write every Recording time series into `group` at its layout path (gzip-compressed with `compress`)."""
    for spec in RECORDING_SPECS:
        values = np.asarray(getattr(recording, spec.field))
        _write_spec(group, spec, values, units=spec.units, compress=compress, dof_names=dof_names, scales=group,
                    time_axis=True)
        if spec.field == "time":
            group[TIME_SCALE].make_scale(TIME_SCALE)


def write_run_group(group: h5py.Group, run: Run, *, compress: bool = False) -> None:
    """Write one run into an (empty) HDF5 group: DOF and cable scales, payload mass, monitors and, when kept,
    its recording, whose time series are gzip-compressed with `compress`.

    Use the file itself for a simulation file, or a subgroup (e.g. `dlcc/last_feasible`) to store
    several runs in one file with the same layout. Arrays are stored exactly (same dtype and values).
    """
    _write_axis_scales(group, run.monitors.dof_names, run.monitors.min_tension.size)
    payload = _write_scalar(group, PAYLOAD_MASS_PATH, float(run.payload_mass))
    _describe(payload, units="kg", description="payload mass carried by the platform in this run",
              columns=None)
    _write_monitors(group, run.monitors)
    if run.recording is not None:
        _write_recording(group, run.recording, run.monitors.dof_names, compress=compress)


class GainsLike(Protocol):
    """What the writer needs of a gain set (duck-typed; see `cablebot_cli.controllers.lqr.GainSet`)."""

    stiffness: np.ndarray  # (n,) k_p, 1/s^2
    damping: np.ndarray  # (n,) k_d, 1/s
    sliding_slope: np.ndarray  # (n,) lambda, 1/s, NaN when not mapped
    switching_gain: np.ndarray  # (n,) k, m/s^2 or rad/s^2, NaN when not mapped
    poles: np.ndarray  # (n, 2) complex closed-loop poles per DOF, 1/s


_GAIN_SPECS: tuple[DatasetSpec, ...] = (
    DatasetSpec("stiffness", "stiffness", "1/s^2",
                 "LQR position gain k_p per DOF, a = Xdd_d - k_d de/dt - k_p e", DOF_SCALE),
    DatasetSpec("damping", "damping", "1/s", "LQR rate gain k_d per DOF", DOF_SCALE),
    DatasetSpec("sliding_slope", "sliding_slope", "1/s",
                 "SMC sliding-surface slope lambda per DOF (s = de/dt + lambda e); NaN when not mapped",
                 DOF_SCALE),
    DatasetSpec("switching_gain", "switching_gain", ACCELERATION_UNITS,
                 "SMC switching gain k per DOF; NaN when not mapped", DOF_SCALE),
    DatasetSpec("poles", "poles", "1/s",
                 "closed-loop poles of each DOF's error dynamics (one row per DOF); "
                 "complex128, stored as an HDF5 compound of float64 fields r (real) and i (imaginary)",
                 "pole"),
)


def write_gains_group(group: h5py.Group, gains: GainsLike, dof_names: Sequence[str]) -> None:
    """Write the controller gains into `group/controller/` (shapes (n,) per DOF, poles (n, 2) complex), their
    DOF axes on the `dof` scale of `group`."""
    controller = group.create_group("controller", track_order=True)
    for spec in _GAIN_SPECS:
        values = np.asarray(getattr(gains, spec.field))
        _write_spec(controller, spec, values, units=spec.units, compress=False, dof_names=dof_names, scales=group)
        if spec.axis == "pole":
            controller[spec.path].dims[0].attach_scale(group[DOF_SCALE])


def write_summary_group(group: h5py.Group, rows: Sequence[SummaryRow]) -> None:
    """Write the summary rows as attributes of `group/summary/`: `<quantity>` = value, `<quantity>.unit`."""
    summary = group.create_group("summary", track_order=True)
    for row in rows:
        summary.attrs[row.quantity] = row.value
        summary.attrs[row.quantity + UNIT_SUFFIX] = row.unit


_STANDARD_ROOT_ATTRIBUTES = frozenset(
    {"cablebot_version", "created_utc", "kind", "scenario_name", "scenario_yaml", "scenario_sha256",
     "frame", "status", "layout_version"}
)


def write_root_attributes(
    file: h5py.File,
    *,
    kind: str,
    scenario_name: str,
    scenario_yaml: str,
    scenario_sha256: str,
    status: str,
    extra_root_attrs: Mapping[str, str | float | int] | None = None,
) -> None:
    """Write the root attributes (README, Outputs) (plus `scenario_name`, `layout_version` and extras).

    `created_utc` is the current UTC time in ISO 8601. Raises ValueError if `kind` is unknown or an
    extra attribute would replace a standard one.
    """
    if kind not in RESULT_KINDS:
        raise ValueError(f"unknown result kind {kind!r}; expected one of {RESULT_KINDS}")
    extras = dict(extra_root_attrs or {})
    clashes = sorted(_STANDARD_ROOT_ATTRIBUTES.intersection(extras))
    if clashes:
        raise ValueError(f"extra root attributes would replace standard ones: {clashes}")
    file.attrs["cablebot_version"] = __version__
    file.attrs["created_utc"] = datetime.now(timezone.utc).isoformat(timespec="seconds")
    file.attrs["kind"] = kind
    file.attrs["scenario_name"] = scenario_name
    file.attrs["scenario_yaml"] = scenario_yaml
    file.attrs["scenario_sha256"] = scenario_sha256
    file.attrs["frame"] = FRAME_DESCRIPTION
    file.attrs["status"] = status
    file.attrs["layout_version"] = np.int64(LAYOUT_VERSION)
    for name, value in extras.items():
        file.attrs[name] = value


def write_simulation(
    path: StrPath,
    run: Run,
    *,
    scenario_name: str,
    scenario_yaml: str,
    scenario_sha256: str,
    gains: GainsLike,
    summary_rows: Sequence[SummaryRow],
    status: str,
    extra_root_attrs: Mapping[str, str | float | int] | None = None,
    force: bool = False,
    output_set: OutputSet | None = None,
    compress: bool = False,
) -> Path:
    """Write the result of `cablebot simulate`: the HDF5 file and its CSV and Markdown summary tables.

    Parameters
    ----------
    path : the HDF5 file to create; its parent directory is created if missing.
    run : the run; without a recording only payload mass, monitors, controller and summary are written.
    scenario_name, scenario_yaml, scenario_sha256 : the scenario's name, fully resolved YAML text and hash.
    gains : the controller gains (see `GainsLike`).
    summary_rows : the summary table (usually `simulation_summary(run, ...)`), stored in `summary/` and
        written beside the file as `<stem>.summary.csv` and `<stem>.summary.md`.
    status : the run's status, stored as the root attribute `status`.
    extra_root_attrs : further root attributes (e.g. library versions).
    force : replace existing outputs. Without it, InputError is raised before anything is written if
        the HDF5 file or either summary table exists.
    output_set : stage the files into this `OutputSet` (whose owner commits it, e.g. with figures); by
        default they form an output set of their own, committed before returning.
    compress : gzip the recorded time series (smaller files, slower writing; README, "Outputs").

    The files appear together or not at all (`cablebot_cli.output_set`); on failure nothing is left.
    Returns the HDF5 path.
    """
    return _write_result_file(
        Path(path),
        kind="simulation",
        status=status,
        write_body=lambda file: write_run_group(file, run, compress=compress),
        scenario_name=scenario_name,
        scenario_yaml=scenario_yaml,
        scenario_sha256=scenario_sha256,
        gains=gains,
        summary_rows=summary_rows,
        extra_root_attrs=extra_root_attrs,
        force=force,
        dof_names=run.monitors.dof_names,
        cable_count=run.monitors.min_tension.size,
        output_set=output_set,
    )


def _write_result_file(
    target: Path,
    *,
    kind: str,
    status: str,
    write_body: Callable[[h5py.File], None],
    scenario_name: str,
    scenario_yaml: str,
    scenario_sha256: str,
    gains: GainsLike,
    summary_rows: Sequence[SummaryRow],
    extra_root_attrs: Mapping[str, str | float | int] | None,
    force: bool,
    dof_names: Sequence[str],
    cable_count: int,
    output_set: OutputSet | None = None,
) -> Path:
    """The part every result file shares: the root attributes, the kind-specific body, the gains and the
    summary, and the summary tables beside it, written into `output_set` (committed by its owner) or, without
    one, into a new output set committed here (refusing existing outputs unless `force`)."""
    if output_set is None:
        with OutputSet(target.parent, expected=[target, *summary_table_paths(target)], force=force) as output:
            _write_result_file(
                target, kind=kind, status=status, write_body=write_body, scenario_name=scenario_name,
                scenario_yaml=scenario_yaml, scenario_sha256=scenario_sha256, gains=gains,
                summary_rows=summary_rows, extra_root_attrs=extra_root_attrs, force=force, output_set=output,
                dof_names=dof_names, cable_count=cable_count,
            )
        return target
    staged = output_set.staged(target)
    with h5py.File(staged, "w", track_order=True) as file:
        write_root_attributes(
            file,
            kind=kind,
            scenario_name=scenario_name,
            scenario_yaml=scenario_yaml,
            scenario_sha256=scenario_sha256,
            status=status,
            extra_root_attrs=extra_root_attrs,
        )
        write_body(file)
        if DOF_SCALE not in file:
            _write_axis_scales(file, dof_names, cable_count)
        write_gains_group(file, gains, dof_names)
        write_summary_group(file, summary_rows)
    raise_if_interrupted()
    write_summary_tables(staged, summary_rows, force=True)
    return target


# ---------------------------------------------------------------------------------------------------
# DLCC result (`dlcc/`)
# ---------------------------------------------------------------------------------------------------

_TRIAL_SPECS: tuple[tuple[str, str, str], ...] = (
    ("payload_mass", "kg", "payload mass tried"),
    ("feasible", NOT_A_QUANTITY, "whether every constraint held along the whole trajectory"),
    ("constraint", NOT_A_QUANTITY, "what made the trial infeasible ('none' when feasible): a run status"),
    ("index", NOT_A_QUANTITY, f"{ZERO_BASED} motor (torque_limit), cable (min_tension, tension_infeasible) or DOF (error_bound) of the violation, -1 if none"),
    ("time", "s", "time of the first violation, NaN when feasible"),
    ("torque_ratio", DIMENSIONLESS, "peak commanded torque / torque-speed envelope over motors and time (> 1 = outside)"),
    ("error_ratio", DIMENSIONLESS, "max position error over the window / error bound E (> 1 = outside); NaN without E"),
    ("torque_margin", TORQUE_UNITS, "min over motors and time of the distance to the envelope (< 0 = outside)"),
    ("error_margin", "m", "E minus the max position error over the window; NaN without E"),
    ("search_round", NOT_A_QUANTITY, f"{ZERO_BASED} round (grid, bisect, exact) or batch of increments (linear) of the search"),
)


def _write_dlcc_group(file: h5py.File, result: DlccResult, *, compress: bool) -> None:
    """`dlcc/` with the answer as attributes, `dlcc/history/*` (one row per trial), the runs either side of
    the capacity, and `dlcc/profile/*` when the search computed one."""
    group = file.create_group("dlcc", track_order=True)
    binding = result.binding
    answer = {
        "method": result.method,
        "outcome": result.outcome,
        "capacity": float(result.capacity),
        "capacity.unit": "kg",
        "tolerance": float(result.tolerance),
        "payload_min": float(result.payload_min),
        "payload_max": float(result.payload_max),
        "binding_constraint": binding.constraint if binding else "none",
        "binding_index": int(binding.index) + 1 if binding and binding.index >= 0 else 0,
        "binding_index.convention": BINDING_INDEX_CONVENTION,
        "binding_time": float(binding.time) if binding else float("nan"),
        "binding_payload": float(binding.payload_mass) if binding else float("nan"),
        "monotone": bool(result.monotone),
        "warnings": "\n".join(result.warnings),
        "runs": int(result.runs),
        "simulated_seconds": float(result.simulated_seconds),
        "wall_seconds": float(result.wall_seconds),
    }
    for name, value in answer.items():
        group.attrs[name] = value
    for field, units, description in _TRIAL_SPECS:
        values = [getattr(trial, field) for trial in result.trials]
        if field == "constraint":
            data = np.array(values, dtype=h5py.string_dtype("utf-8"))
        else:
            data = np.array(values)
        dataset = group.create_dataset(f"history/{field}", data=data)
        _describe(dataset, units=units, description=description, columns=None)
    for path, run in ((DLCC_LAST_FEASIBLE, result.last_feasible), (DLCC_FIRST_INFEASIBLE, result.first_infeasible)):
        if run is not None:
            write_run_group(file.create_group(path, track_order=True), run, compress=compress)
    if result.profile is not None:
        profile = result.profile
        for name, values, units, description in (
            ("time", profile.time, "s", "sample times of the capacity profile"),
            ("capacity", profile.capacity, "kg", "payload each instant alone allows (inf where no motor limits it)"),
            ("binding_motor", profile.binding_motor, NOT_A_QUANTITY, f"{ZERO_BASED} motor setting the capacity, -1 if none"),
            ("binding_constraint", profile.binding_constraint, NOT_A_QUANTITY,
             "constraint setting the capacity: torque_limit or min_tension, none where nothing binds"),
        ):
            values = np.asarray(values)
            if values.dtype.kind == "U":
                values = values.astype(h5py.string_dtype("utf-8"))
            dataset = _write_array(group, f"profile/{name}", values, compress=compress)
            _describe(dataset, units=units, description=description, columns=None)


def write_dlcc(
    path: StrPath,
    result: DlccResult,
    *,
    scenario_name: str,
    scenario_yaml: str,
    scenario_sha256: str,
    gains: GainsLike,
    summary_rows: Sequence[SummaryRow],
    dof_names: Sequence[str],
    cable_count: int,
    extra_root_attrs: Mapping[str, str | float | int] | None = None,
    force: bool = False,
    output_set: OutputSet | None = None,
    compress: bool = False,
) -> Path:
    """Write the result of `cablebot dlcc` (kind "dlcc", root status = the search outcome) and its summary
    tables, atomically, with the same refusal rules as `write_simulation`; `dof_names` and `cable_count` label
    the root's axes (the gains); `compress` as there. Returns the HDF5 path."""
    return _write_result_file(
        Path(path),
        kind="dlcc",
        status=result.outcome,
        write_body=lambda file: _write_dlcc_group(file, result, compress=compress),
        scenario_name=scenario_name,
        scenario_yaml=scenario_yaml,
        scenario_sha256=scenario_sha256,
        gains=gains,
        summary_rows=summary_rows,
        extra_root_attrs=extra_root_attrs,
        force=force,
        dof_names=dof_names,
        cable_count=cable_count,
        output_set=output_set,
    )
