"""Result files: the HDF5 layout (README, Outputs), its writers and its reader (the tables are in `summary`).

Everything here takes plain values (a `Run`, a gains object, text) and knows nothing of the scenario
schema, the simulator kernel or the CLI.

HDF5 layout (`layout_version` 2), for a run group G (the file root for a simulation file) of a robot with n DOFs
and m cables:

* `G/dof` — (n,) UTF-8 names of the robot class's DOFs (x, y, z, roll, pitch, yaw or a subset), and
  `G/cable_number` — (m,) cable (= motor) numbers 1…m; both are HDF5 dimension scales, attached to the DOF and cable axes of every
  dataset below, so xarray and other netCDF readers label those axes.
* `G/payload_mass` — scalar dataset, kg.
* `G/monitors/<field>` — one dataset per `Monitors` field (0-d for scalars, (n,) per DOF, (m,) per motor or
  cable); `status` is a UTF-8 string, `stopped` and `slack` are booleans, `event_index` is 0-based.
* `G/time` (a dimension scale), `G/pose`, …, `G/cable/jacobian_condition` — the `Recording`, only when the run
  kept one; (N,) or (N, n) or (N, m).

Every dataset carries `units` and `description` attributes; a dataset with a column axis also carries
`columns` (comma-separated names, 1-based motor and cable numbers). Dimensionless numbers have units
"1"; text, flags and indices have units "n/a". Pose-like datasets have mixed units, stated per column.
Recording datasets are gzip-compressed (level 4, byte shuffle), which keeps their content deterministic.

A simulation file adds, at its root:

* attributes `cablebot_version`, `created_utc`, `kind`, `scenario_name`, `scenario_yaml`,
  `scenario_sha256`, `frame`, `status`, `layout_version` (int) and any extra attributes;
* `controller/` — the gains: `stiffness` [1/s^2], `damping` [1/s], `sliding_slope` [1/s],
  `switching_gain` [m/s^2, rad/s^2], each (n,) per DOF, and `poles` (n, 2) [1/s] stored as native
  complex128 (HDF5 compound type with float64 fields `r` and `i`, which h5py reads back as complex);
* `summary/` — a group with no datasets whose attributes are the summary rows in table order:
  attribute `<quantity>` holds the value (float64, string or bool) and `<quantity>.unit` its unit
  ("" for dimensionless figures and text). `ResultFile.summary()` reads them back as `SummaryRow`s.

A result file and its summary tables are one output set (`cablebot_cli.output_set`): written in a private
staging directory and committed together under a lock, the HDF5 file last, so that an interrupted or racing
write never leaves a half-written file or a mixed set under the requested names.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from datetime import datetime, timezone
from pathlib import Path
from typing import Any, Protocol

import h5py
import numpy as np

from cablebot_cli import __version__
from cablebot_cli.errors import InputError
from cablebot_cli.files import StrPath
from cablebot_cli.interrupts import raise_if_interrupted
from cablebot_cli.output_set import OutputSet
from cablebot_cli.outcome import DOF_NAMES, DlccResult, Monitors, Recording, Run
from cablebot_cli.summary import SummaryRow, event_value_unit, summary_table_paths, write_summary_tables

LAYOUT_VERSION = 2
"""Version of the HDF5 layout this module writes and reads; bumped on any incompatible change."""

RESULT_KINDS: tuple[str, ...] = ("simulation", "dlcc")
FRAME_DESCRIPTION = "F: z down from the base plane"

_DIMENSIONLESS = "1"
_NOT_A_QUANTITY = "n/a"
_POSE_UNITS = "m, rad"
_VELOCITY_UNITS = "m/s, rad/s"
_ACCELERATION_UNITS = "m/s^2, rad/s^2"
"""Per-DOF units: the first for positions, the second for angles; `_dof_units` names the DOFs of each."""
_MIXED_DOF_UNITS = frozenset({_POSE_UNITS, _VELOCITY_UNITS, _ACCELERATION_UNITS})
_TORQUE_UNITS = "N m"
_DOF_SCALE = "dof"
_CABLE_SCALE = "cable_number"
_TIME_SCALE = "time"
_UNIT_SUFFIX = ".unit"
_COMPRESSION = {"compression": "gzip", "compression_opts": 4, "shuffle": True}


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


_ANGLE_NAMES = frozenset(DOF_NAMES[3:])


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
    if axis == _DOF_SCALE:
        return ", ".join(dof_names)
    noun = "cable" if axis == _CABLE_SCALE else axis
    return ", ".join(f"{noun} {number + 1}" for number in range(count))


@dataclass(frozen=True)
class _DatasetSpec:
    """Where one field of a container goes in a run group, and the attributes that describe it.

    `axis` names the column axis: "dof" (units given as "position unit, angle unit"), "motor" or "cable"
    (both on the cable scale: motor i drives cable i), "pole", or None for no column axis.
    """

    path: str
    field: str
    units: str
    description: str
    axis: str | None = None


_RECORDING_SPECS: tuple[_DatasetSpec, ...] = (
    _DatasetSpec("time", "time", "s", "simulation time of each recorded sample"),
    _DatasetSpec("pose", "pose", _POSE_UNITS,
                 "platform pose X in frame F (the robot class's DOFs of x, y, z, roll psi, pitch theta, yaw phi)",
                 _DOF_SCALE),
    _DatasetSpec("velocity", "velocity", _VELOCITY_UNITS, "pose rate dX/dt in frame F", _DOF_SCALE),
    _DatasetSpec("reference/pose", "reference_pose", _POSE_UNITS, "reference pose X_d in frame F",
                 _DOF_SCALE),
    _DatasetSpec("reference/velocity", "reference_velocity", _VELOCITY_UNITS,
                 "reference pose rate dX_d/dt in frame F", _DOF_SCALE),
    _DatasetSpec("reference/acceleration", "reference_acceleration", _ACCELERATION_UNITS,
                 "reference pose acceleration d2X_d/dt2 in frame F", _DOF_SCALE),
    _DatasetSpec("error", "error", _POSE_UNITS, "tracking error e = X - X_d", _DOF_SCALE),
    _DatasetSpec("sliding_surface", "sliding_surface", _VELOCITY_UNITS,
                 "sliding surface s = de/dt + lambda e", _DOF_SCALE),
    _DatasetSpec("motor/torque", "motor_torque", _TORQUE_UNITS, "commanded motor torque tau_c",
                 "motor"),
    _DatasetSpec("motor/torque_applied", "motor_torque_applied", _TORQUE_UNITS,
                 "torque applied to the drum, tau_c + disturbance d", "motor"),
    _DatasetSpec("motor/speed", "motor_speed", "rad/s", "motor shaft speed d(beta)/dt, winding positive",
                 "motor"),
    _DatasetSpec("motor/torque_upper", "torque_upper", _TORQUE_UNITS,
                 "upper bound tau_u of the torque-speed envelope at the current speed", "motor"),
    _DatasetSpec("motor/torque_lower", "torque_lower", _TORQUE_UNITS,
                 "lower bound tau_l of the torque-speed envelope at the current speed", "motor"),
    _DatasetSpec("cable/tension", "cable_tension", "N",
                 "cable tension T (negative = slack; bilateral model, never clipped)", _CABLE_SCALE),
    _DatasetSpec("cable/length", "cable_length", "m", "cable length q from exit point to attachment",
                 _CABLE_SCALE),
    _DatasetSpec("cable/jacobian_condition", "jacobian_condition", _DIMENSIONLESS,
                 "condition number of the cable Jacobian S_j = dq/dX (infinity norm when square, "
                 "sqrt of the 1-norm one of S_j^T S_j with more cables than DOFs)"),
)
"""Recording field → dataset of a run group."""

_MONITOR_SPECS: tuple[_DatasetSpec, ...] = (
    _DatasetSpec("monitors/status", "status", _NOT_A_QUANTITY,
                 "run status: completed, or the constraint violation / divergence that ended or marked the run"),
    _DatasetSpec("monitors/stopped", "stopped", _NOT_A_QUANTITY,
                 "true when the integration ended before the end time t_f"),
    _DatasetSpec("monitors/event_time", "event_time", "s", "time of the event; NaN when no event"),
    _DatasetSpec("monitors/event_index", "event_index", _NOT_A_QUANTITY,
                 "0-based motor (torque), cable (tension, tension_infeasible) or DOF (error) of the event; -1 when "
                 "not applicable"),
    _DatasetSpec("monitors/event_value", "event_value", _NOT_A_QUANTITY,
                 "offending value of the event (torque ratio, error, tension, z, condition number or |pitch|)"),
    _DatasetSpec("monitors/event_bound", "event_bound", _NOT_A_QUANTITY,
                 "the bound a tension_infeasible event hit: min_tension, motor_lower or motor_upper ('' otherwise)"),
    _DatasetSpec("monitors/end_time", "end_time", "s", "time of the last integrated sample"),
    _DatasetSpec("monitors/max_torque_ratio", "max_torque_ratio", _DIMENSIONLESS,
                 "max over t of tau_c/tau_u (tau_c >= 0) or tau_c/tau_l (tau_c < 0); > 1 is a violation",
                 "motor"),
    _DatasetSpec("monitors/max_torque_ratio_time", "max_torque_ratio_time", "s",
                 "time at which each motor's torque ratio peaked", "motor"),
    _DatasetSpec("monitors/min_torque_margin", "min_torque_margin", _TORQUE_UNITS,
                 "min over t of min(tau_u - tau_c, tau_c - tau_l); < 0 is a violation", "motor"),
    _DatasetSpec("monitors/max_position_error", "max_position_error", "m",
                 "max over the error window of the Euclidean translational error |e_xyz|"),
    _DatasetSpec("monitors/max_position_error_time", "max_position_error_time", "s",
                 "time of the max translational error"),
    _DatasetSpec("monitors/final_position_error", "final_position_error", "m",
                 "translational error |e_xyz| at the end time"),
    _DatasetSpec("monitors/max_orientation_error", "max_orientation_error", "rad",
                 "max over t and the robot's angles of |e_angle| (0 without angles)"),
    _DatasetSpec("monitors/rms_position_error", "rms_position_error", "m",
                 "RMS over all integrated steps of |e_xyz|"),
    _DatasetSpec("monitors/max_dof_error", "max_dof_error", _POSE_UNITS,
                 "max over the error window of |e_j| per DOF", _DOF_SCALE),
    _DatasetSpec("monitors/min_tension", "min_tension", "N", "min over t of each cable tension",
                 _CABLE_SCALE),
    _DatasetSpec("monitors/max_tension", "max_tension", "N", "max over t of each cable tension",
                 _CABLE_SCALE),
    _DatasetSpec("monitors/slack", "slack", _NOT_A_QUANTITY, "true when any tension was < 0 at any step"),
    _DatasetSpec("monitors/first_slack_time", "first_slack_time", "s",
                 "time of the first negative tension; NaN when never slack"),
    _DatasetSpec("monitors/max_condition", "max_condition", _DIMENSIONLESS,
                 "max over t of the condition number of S_j (see cable/jacobian_condition)"),
)
"""Monitors field → dataset of a run group; `event_value` gets its units from the status."""

_PAYLOAD_MASS_PATH = "payload_mass"


def _event_value_units(status: str) -> str:
    """Units of `Monitors.event_value` for a run of this status ("n/a" when it carries no value)."""
    unit = event_value_unit(status)
    if unit is None:
        return _NOT_A_QUANTITY
    return unit or _DIMENSIONLESS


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
    group: h5py.Group, spec: _DatasetSpec, value: Any, *, units: str, compress: bool, dof_names: Sequence[str],
    scales: h5py.Group, time_axis: bool = False,
) -> None:
    """Write one container field as described by its spec, its axes attached to the dimension scales in
    `scales` (`time` on axis 0 when `time_axis`, the spec's DOF or cable scale on the last axis)."""
    if isinstance(value, np.ndarray):
        dataset = _write_array(group, spec.path, value, compress=compress)
        has_columns = spec.axis is not None and value.ndim > (1 if time_axis else 0)
        columns = _columns(spec.axis, value.shape[-1], dof_names) if has_columns else None
        if spec.axis == _DOF_SCALE and units in _MIXED_DOF_UNITS:
            units = _dof_units(units, dof_names)
        if time_axis and spec.path != _TIME_SCALE:
            dataset.dims[0].attach_scale(scales[_TIME_SCALE])
        if has_columns and spec.axis != "pole":
            dataset.dims[value.ndim - 1].attach_scale(scales[_DOF_SCALE if spec.axis == _DOF_SCALE else _CABLE_SCALE])
    else:
        dataset = _write_scalar(group, spec.path, value)
        columns = None
    _describe(dataset, units=units, description=spec.description, columns=columns)


def _write_axis_scales(group: h5py.Group, dof_names: Sequence[str], cable_count: int) -> None:
    """`group/dof` (the DOF names) and `group/cable` (1…m) as HDF5 dimension scales."""
    dof = group.create_dataset(_DOF_SCALE, data=np.array(dof_names, dtype=h5py.string_dtype("utf-8")))
    _describe(dof, units=_NOT_A_QUANTITY, description="names of the robot class's DOFs, in the order of X", columns=None)
    dof.make_scale(_DOF_SCALE)
    cable = group.create_dataset(_CABLE_SCALE, data=np.arange(1, cable_count + 1, dtype=np.int64))
    _describe(cable, units=_NOT_A_QUANTITY, description="cable numbers, 1-based; motor i drives cable i", columns=None)
    cable.make_scale(_CABLE_SCALE)


def _write_monitors(group: h5py.Group, monitors: Monitors) -> None:
    """Write every Monitors field under `group/monitors/`."""
    for spec in _MONITOR_SPECS:
        units = _event_value_units(monitors.status) if spec.field == "event_value" else spec.units
        _write_spec(group, spec, getattr(monitors, spec.field), units=units, compress=False,
                    dof_names=monitors.dof_names, scales=group)


def _write_recording(group: h5py.Group, recording: Recording, dof_names: Sequence[str]) -> None:
    """Write every Recording time series into `group` at its layout path, gzip-compressed."""
    for spec in _RECORDING_SPECS:
        values = np.asarray(getattr(recording, spec.field))
        _write_spec(group, spec, values, units=spec.units, compress=True, dof_names=dof_names, scales=group,
                    time_axis=True)
        if spec.field == "time":
            group[_TIME_SCALE].make_scale(_TIME_SCALE)


def write_run_group(group: h5py.Group, run: Run) -> None:
    """Write one run into an (empty) HDF5 group: DOF and cable scales, payload mass, monitors and, when kept,
    its recording.

    Use the file itself for a simulation file, or a subgroup (e.g. `dlcc/last_feasible`) to store
    several runs in one file with the same layout. Arrays are stored exactly (same dtype and values).
    """
    _write_axis_scales(group, run.monitors.dof_names, run.monitors.min_tension.size)
    payload = _write_scalar(group, _PAYLOAD_MASS_PATH, float(run.payload_mass))
    _describe(payload, units="kg", description="payload mass carried by the platform in this run",
              columns=None)
    _write_monitors(group, run.monitors)
    if run.recording is not None:
        _write_recording(group, run.recording, run.monitors.dof_names)


class GainsLike(Protocol):
    """What the writer needs of a gain set (duck-typed; see `cablebot_cli.controllers.lqr.GainSet`)."""

    stiffness: np.ndarray  # (n,) k_p, 1/s^2
    damping: np.ndarray  # (n,) k_d, 1/s
    sliding_slope: np.ndarray  # (n,) lambda, 1/s, NaN when not mapped
    switching_gain: np.ndarray  # (n,) k, m/s^2 or rad/s^2, NaN when not mapped
    poles: np.ndarray  # (n, 2) complex closed-loop poles per DOF, 1/s


_GAIN_SPECS: tuple[_DatasetSpec, ...] = (
    _DatasetSpec("stiffness", "stiffness", "1/s^2",
                 "LQR position gain k_p per DOF, a = Xdd_d - k_d de/dt - k_p e", _DOF_SCALE),
    _DatasetSpec("damping", "damping", "1/s", "LQR rate gain k_d per DOF", _DOF_SCALE),
    _DatasetSpec("sliding_slope", "sliding_slope", "1/s",
                 "SMC sliding-surface slope lambda per DOF (s = de/dt + lambda e); NaN when not mapped",
                 _DOF_SCALE),
    _DatasetSpec("switching_gain", "switching_gain", _ACCELERATION_UNITS,
                 "SMC switching gain k per DOF; NaN when not mapped", _DOF_SCALE),
    _DatasetSpec("poles", "poles", "1/s",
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
            controller[spec.path].dims[0].attach_scale(group[_DOF_SCALE])


def write_summary_group(group: h5py.Group, rows: Sequence[SummaryRow]) -> None:
    """Write the summary rows as attributes of `group/summary/`: `<quantity>` = value, `<quantity>.unit`."""
    summary = group.create_group("summary", track_order=True)
    for row in rows:
        summary.attrs[row.quantity] = row.value
        summary.attrs[row.quantity + _UNIT_SUFFIX] = row.unit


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

    The files appear together or not at all (`cablebot_cli.output_set`); on failure nothing is left.
    Returns the HDF5 path.
    """
    return _write_result_file(
        Path(path),
        kind="simulation",
        status=status,
        write_body=lambda file: write_run_group(file, run),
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
                summary_rows=summary_rows, extra_root_attrs=extra_root_attrs, force=force, dof_names=dof_names,
                cable_count=cable_count, output_set=output,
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
        if _DOF_SCALE not in file:
            _write_axis_scales(file, dof_names, cable_count)
        write_gains_group(file, gains, dof_names)
        write_summary_group(file, summary_rows)
    raise_if_interrupted()
    write_summary_tables(staged, summary_rows, force=True)
    return target


# ---------------------------------------------------------------------------------------------------
# DLCC result (`dlcc/`)
# ---------------------------------------------------------------------------------------------------

BINDING_INDEX_CONVENTION = (
    "1-based, as tables name them: motor number (torque_limit), cable number (min_tension) or DOF number "
    "1..6 = x, y, z, roll, pitch, yaw (error_bound); 0 when none. The index datasets (history/index, "
    "monitors/event_index, profile/binding_motor) are 0-based, as their descriptions say."
)
"""The `dlcc/binding_index.convention` attribute: how `dlcc/binding_index` numbers what binds."""

DLCC_LAST_FEASIBLE = "dlcc/last_feasible"
DLCC_FIRST_INFEASIBLE = "dlcc/first_infeasible"

_TRIAL_SPECS: tuple[tuple[str, str, str], ...] = (
    ("payload_mass", "kg", "payload mass tried"),
    ("feasible", _NOT_A_QUANTITY, "whether every constraint held along the whole trajectory"),
    ("constraint", _NOT_A_QUANTITY, "what made the trial infeasible ('none' when feasible): a run status"),
    ("index", _NOT_A_QUANTITY, "0-based motor (torque_limit), cable (min_tension, tension_infeasible) or DOF (error_bound) of the violation, -1 if none"),
    ("time", "s", "time of the first violation, NaN when feasible"),
    ("torque_ratio", _DIMENSIONLESS, "peak commanded torque / torque-speed envelope over motors and time (> 1 = outside)"),
    ("error_ratio", _DIMENSIONLESS, "max position error over the window / error bound E (> 1 = outside); NaN without E"),
    ("torque_margin", _TORQUE_UNITS, "min over motors and time of the distance to the envelope (< 0 = outside)"),
    ("error_margin", "m", "E minus the max position error over the window; NaN without E"),
    ("search_round", _NOT_A_QUANTITY, "0-based round (grid, bisect, exact) or batch of increments (linear) of the search"),
)


def _write_dlcc_group(file: h5py.File, result: DlccResult) -> None:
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
            write_run_group(file.create_group(path, track_order=True), run)
    if result.profile is not None:
        profile = result.profile
        for name, values, units, description in (
            ("time", profile.time, "s", "sample times of the capacity profile"),
            ("capacity", profile.capacity, "kg", "payload each instant alone allows (inf where no motor limits it)"),
            ("binding_motor", profile.binding_motor, _NOT_A_QUANTITY, "0-based motor setting the capacity, -1 if none"),
            ("binding_constraint", profile.binding_constraint, _NOT_A_QUANTITY,
             "constraint setting the capacity: torque_limit or min_tension, none where nothing binds"),
        ):
            values = np.asarray(values)
            if values.dtype.kind == "U":
                values = values.astype(h5py.string_dtype("utf-8"))
            dataset = _write_array(group, f"profile/{name}", values, compress=True)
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
) -> Path:
    """Write the result of `cablebot dlcc` (kind "dlcc", root status = the search outcome) and its summary
    tables, atomically, with the same refusal rules as `write_simulation`; `dof_names` and `cable_count` label
    the root's axes (the gains). Returns the HDF5 path."""
    return _write_result_file(
        Path(path),
        kind="dlcc",
        status=result.outcome,
        write_body=lambda file: _write_dlcc_group(file, result),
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


# ---------------------------------------------------------------------------------------------------
# Reader
# ---------------------------------------------------------------------------------------------------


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


@dataclass(frozen=True)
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
        fields = {spec.field: self._field_value(_join(group, spec.path)) for spec in _MONITOR_SPECS}
        return Monitors(**fields, dof_names=tuple(str(name) for name in self._require(_join(group, _DOF_SCALE))))

    def _recording(self, group: str) -> Recording | None:
        """The Recording stored in `group`, or None when the run was written without one."""
        if _join(group, "time") not in self.datasets:
            return None
        return Recording(**{spec.field: self._require(_join(group, spec.path)) for spec in _RECORDING_SPECS})

    def run(self, group: str = "") -> Run:
        """Rebuild the `Run` stored in `group` ("" for a simulation file, e.g. "dlcc/last_feasible")."""
        payload_mass = float(self._require(_join(group, _PAYLOAD_MASS_PATH)))
        return Run(payload_mass=payload_mass, monitors=self._monitors(group), recording=self._recording(group))

    def summary(self, group: str = "") -> list[SummaryRow]:
        """The summary rows stored in `group/summary/`, in table order."""
        try:
            attributes = self.group_attrs[_join(group, "summary")]
        except KeyError:
            raise InputError(f"{self.path}: no summary group in '{group or '/'}'") from None
        return [
            SummaryRow(name, value, attributes[name + _UNIT_SUFFIX])
            for name, value in attributes.items()
            if not name.endswith(_UNIT_SUFFIX)
        ]


def _check_layout(path: Path, attributes: Mapping[str, Any]) -> None:
    """Raise InputError unless the root attributes mark a cablebot result of a layout this module reads."""
    if "kind" not in attributes or "layout_version" not in attributes:
        raise InputError(
            f"{path} is an HDF5 file but not a cablebot result (no 'kind'/'layout_version' attribute)"
        )
    if attributes["layout_version"] != LAYOUT_VERSION:
        raise InputError(
            f"{path} has result layout_version {attributes['layout_version']!r}; "
            f"this cablebot {__version__} reads layout_version {LAYOUT_VERSION}"
        )
    if attributes["kind"] not in RESULT_KINDS:
        raise InputError(f"{path} has unknown result kind {attributes['kind']!r}; expected one of {RESULT_KINDS}")


def read_result(path: StrPath) -> ResultFile:
    """Read a cablebot result file (any kind) fully into memory.

    Raises InputError for a missing file, a file that is not HDF5, an HDF5 file that is not a cablebot
    result, or a layout_version other than `LAYOUT_VERSION`.
    """
    source = Path(path)
    if not source.is_file():
        raise InputError(f"{source}: no such result file")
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
    datasets: dict[str, np.ndarray] = {}
    dataset_attrs: dict[str, dict[str, Any]] = {}
    with h5py.File(source, "r") as file:
        root_attributes = _read_attributes(file.attrs)
        _check_layout(source, root_attributes)
        group_attrs: dict[str, dict[str, Any]] = {"": root_attributes}

        def collect(name: str, item: h5py.Dataset | h5py.Group) -> None:
            """Store one object's content and attributes under its path (visititems callback)."""
            if isinstance(item, h5py.Dataset):
                datasets[name] = _read_dataset(item)
                dataset_attrs[name] = _read_attributes(item.attrs)
            else:
                group_attrs[name] = _read_attributes(item.attrs)

        file.visititems(collect)
    return ResultFile(source, root_attributes, datasets, dataset_attrs, group_attrs)
