"""The names the writers and the reader of result files share: the layout version, the result kinds and the
frame, the units and axis (dimension-scale) names, where each field of a run goes (`DatasetSpec`), and the DLCC
groups.
"""

from __future__ import annotations

from dataclasses import dataclass

LAYOUT_VERSION = 2
"""Version of the HDF5 layout this package writes and reads; bumped on any incompatible change."""

RESULT_KINDS: tuple[str, ...] = ("simulation", "dlcc")
FRAME_DESCRIPTION = "F: z down from the base plane"

DIMENSIONLESS = "1"
NOT_A_QUANTITY = "n/a"
POSE_UNITS = "m, rad"
VELOCITY_UNITS = "m/s, rad/s"
ACCELERATION_UNITS = "m/s^2, rad/s^2"
"""Per-DOF units: the first for positions, the second for angles; `writing._dof_units` names the DOFs of each."""
MIXED_DOF_UNITS = frozenset({POSE_UNITS, VELOCITY_UNITS, ACCELERATION_UNITS})
TORQUE_UNITS = "N m"
DOF_SCALE = "dof"
CABLE_SCALE = "cable_number"
TIME_SCALE = "time"
UNIT_SUFFIX = ".unit"
ZERO_BASED = "0-based"
"""How the description of an index dataset that counts from 0 begins (the printed tables count from 1)."""


@dataclass(frozen=True)
class DatasetSpec:
    """Where one field of a container goes in a run group, and the attributes that describe it.

    `axis` names the column axis: "dof" (units given as "position unit, angle unit"), "motor" or "cable"
    (both on the cable scale: motor i drives cable i), "pole", or None for no column axis.
    """

    path: str
    field: str
    units: str
    description: str
    axis: str | None = None


RECORDING_SPECS: tuple[DatasetSpec, ...] = (
    DatasetSpec("time", "time", "s", "simulation time of each recorded sample"),
    DatasetSpec("pose", "pose", POSE_UNITS,
                 "platform pose X in frame F (the robot class's DOFs of x, y, z, roll psi, pitch theta, yaw phi)",
                 DOF_SCALE),
    DatasetSpec("velocity", "velocity", VELOCITY_UNITS, "pose rate dX/dt in frame F", DOF_SCALE),
    DatasetSpec("reference/pose", "reference_pose", POSE_UNITS, "reference pose X_d in frame F",
                 DOF_SCALE),
    DatasetSpec("reference/velocity", "reference_velocity", VELOCITY_UNITS,
                 "reference pose rate dX_d/dt in frame F", DOF_SCALE),
    DatasetSpec("reference/acceleration", "reference_acceleration", ACCELERATION_UNITS,
                 "reference pose acceleration d2X_d/dt2 in frame F", DOF_SCALE),
    DatasetSpec("error", "error", POSE_UNITS, "tracking error e = X - X_d", DOF_SCALE),
    DatasetSpec("sliding_surface", "sliding_surface", VELOCITY_UNITS,
                 "sliding surface s = de/dt + lambda e", DOF_SCALE),
    DatasetSpec("motor/torque", "motor_torque", TORQUE_UNITS, "commanded motor torque tau_c",
                 "motor"),
    DatasetSpec("motor/torque_applied", "motor_torque_applied", TORQUE_UNITS,
                 "torque applied to the drum, tau_c + disturbance d", "motor"),
    DatasetSpec("motor/speed", "motor_speed", "rad/s", "motor shaft speed d(beta)/dt, winding positive",
                 "motor"),
    DatasetSpec("motor/torque_upper", "torque_upper", TORQUE_UNITS,
                 "upper bound tau_u of the torque-speed envelope at the current speed", "motor"),
    DatasetSpec("motor/torque_lower", "torque_lower", TORQUE_UNITS,
                 "lower bound tau_l of the torque-speed envelope at the current speed", "motor"),
    DatasetSpec("cable/tension", "cable_tension", "N",
                 "cable tension T (negative = slack; bilateral model, never clipped)", CABLE_SCALE),
    DatasetSpec("cable/length", "cable_length", "m", "cable length q from exit point to attachment",
                 CABLE_SCALE),
    DatasetSpec("cable/jacobian_condition", "jacobian_condition", DIMENSIONLESS,
                 "condition number of the cable Jacobian S_j = dq/dX (infinity norm when square, "
                 "sqrt of the 1-norm one of S_j^T S_j with more cables than DOFs)"),
)
"""Recording field → dataset of a run group."""

MONITOR_SPECS: tuple[DatasetSpec, ...] = (
    DatasetSpec("monitors/status", "status", NOT_A_QUANTITY,
                 "run status: completed, or the constraint violation / divergence that ended or marked the run"),
    DatasetSpec("monitors/stopped", "stopped", NOT_A_QUANTITY,
                 "true when the integration ended before the end time t_f"),
    DatasetSpec("monitors/event_time", "event_time", "s", "time of the event; NaN when no event"),
    DatasetSpec("monitors/event_index", "event_index", NOT_A_QUANTITY,
                 f"{ZERO_BASED} motor (torque), cable (tension, tension_infeasible) or DOF (error) of the event; -1 when "
                 "not applicable"),
    DatasetSpec("monitors/event_value", "event_value", NOT_A_QUANTITY,
                 "offending value of the event (torque ratio, error, tension, z, condition number or |pitch|)"),
    DatasetSpec("monitors/event_bound", "event_bound", NOT_A_QUANTITY,
                 "the bound a tension_infeasible event hit: min_tension, motor_lower or motor_upper ('' otherwise)"),
    DatasetSpec("monitors/end_time", "end_time", "s", "time of the last integrated sample"),
    DatasetSpec("monitors/max_torque_ratio", "max_torque_ratio", DIMENSIONLESS,
                 "max over t of tau_c/tau_u (tau_c >= 0) or tau_c/tau_l (tau_c < 0); > 1 is a violation",
                 "motor"),
    DatasetSpec("monitors/max_torque_ratio_time", "max_torque_ratio_time", "s",
                 "time at which each motor's torque ratio peaked", "motor"),
    DatasetSpec("monitors/min_torque_margin", "min_torque_margin", TORQUE_UNITS,
                 "min over t of min(tau_u - tau_c, tau_c - tau_l); < 0 is a violation", "motor"),
    DatasetSpec("monitors/max_position_error", "max_position_error", "m",
                 "max over the error window of the Euclidean translational error |e_xyz|"),
    DatasetSpec("monitors/max_position_error_time", "max_position_error_time", "s",
                 "time of the max translational error"),
    DatasetSpec("monitors/final_position_error", "final_position_error", "m",
                 "translational error |e_xyz| at the end time"),
    DatasetSpec("monitors/max_orientation_error", "max_orientation_error", "rad",
                 "max over t and the robot's angles of |e_angle| (0 without angles)"),
    DatasetSpec("monitors/rms_position_error", "rms_position_error", "m",
                 "RMS over all integrated steps of |e_xyz|"),
    DatasetSpec("monitors/max_dof_error", "max_dof_error", POSE_UNITS,
                 "max over the error window of |e_j| per DOF", DOF_SCALE),
    DatasetSpec("monitors/min_tension", "min_tension", "N", "min over t of each cable tension",
                 CABLE_SCALE),
    DatasetSpec("monitors/max_tension", "max_tension", "N", "max over t of each cable tension",
                 CABLE_SCALE),
    DatasetSpec("monitors/slack", "slack", NOT_A_QUANTITY, "true when any tension was < 0 at any step"),
    DatasetSpec("monitors/first_slack_time", "first_slack_time", "s",
                 "time of the first negative tension; NaN when never slack"),
    DatasetSpec("monitors/max_condition", "max_condition", DIMENSIONLESS,
                 "max over t of the condition number of S_j (see cable/jacobian_condition)"),
)
"""Monitors field → dataset of a run group; `event_value` gets its units from the status."""

PAYLOAD_MASS_PATH = "payload_mass"

BINDING_INDEX_CONVENTION = (
    "1-based, as tables name them: motor number (torque_limit), cable number (min_tension) or DOF number "
    "1..6 = x, y, z, roll, pitch, yaw (error_bound); 0 when none. The index datasets (history/index, "
    "history/search_round, monitors/event_index, profile/binding_motor) are 0-based, as their descriptions say."
)
"""The `dlcc/binding_index.convention` attribute: how `dlcc/binding_index` numbers what binds."""

DLCC_LAST_FEASIBLE = "dlcc/last_feasible"
DLCC_FIRST_INFEASIBLE = "dlcc/first_infeasible"
