"""Result files: the HDF5 layout (README, Outputs) in `layout`, its writers in `writing` and its reader in `reading`
(the tables are in `summary`).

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

from cablebot_cli.results.layout import (
    BINDING_INDEX_CONVENTION,
    DLCC_FIRST_INFEASIBLE,
    DLCC_LAST_FEASIBLE,
    FRAME_DESCRIPTION,
    LAYOUT_VERSION,
    RESULT_KINDS,
)
from cablebot_cli.results.reading import ResultFile, file_kind, read_result, read_run_group
from cablebot_cli.results.writing import (
    GainsLike,
    atomic_h5_file,
    write_dlcc,
    write_gains_group,
    write_root_attributes,
    write_run_group,
    write_simulation,
    write_summary_group,
)

__all__ = [
    "BINDING_INDEX_CONVENTION",
    "DLCC_FIRST_INFEASIBLE",
    "DLCC_LAST_FEASIBLE",
    "FRAME_DESCRIPTION",
    "GainsLike",
    "LAYOUT_VERSION",
    "RESULT_KINDS",
    "ResultFile",
    "atomic_h5_file",
    "file_kind",
    "read_result",
    "read_run_group",
    "write_dlcc",
    "write_gains_group",
    "write_root_attributes",
    "write_run_group",
    "write_simulation",
    "write_summary_group",
]
