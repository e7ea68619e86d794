"""What one closed-loop run produces: its time series (when recorded) and its monitor verdict.

These plain containers are the hand-over between the simulator (which fills them) and the results
layer (which writes them to HDF5 and summary tables). They hold numbers only, in SI units and frame F
of docs/model.md §1.1 (origin at the base centroid, z down); they know nothing of files or the CLI.

Shapes: N recorded samples, n DOFs (the robot class's subset of x, y, z [m], ψ, θ, φ [rad], named by
`Monitors.dof_names`), m motors/cables (motor i drives cable i).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cablebot_cli.reprs import compact_repr

STATUS_COMPLETED = "completed"
"""The run reached the end of its time span without stopping."""

STATUS_CODES: dict[int, str] = {
    0: STATUS_COMPLETED,
    1: "torque_limit",
    2: "error_bound",
    3: "min_tension",
    4: "left_workspace",
    5: "ill_conditioned",
    6: "non_finite",
    7: "orientation_singular",
    8: "tension_infeasible",
}
"""Kernel status code → status name. Codes 1–3 and 8 are constraint violations (they stop a run only when it
was asked to stop at its first violation, as a DLCC trial is); codes 4–7 are divergence and always stop the run.
`tension_infeasible` (more cables than DOFs): no tensions within their bounds realise the controller's force."""

BOUND_NAMES: dict[int, str] = {0: "", 1: "min_tension", 2: "motor_lower", 3: "motor_upper"}
"""Kernel bound code (controllers.smc.BOUND_FROM_*) → the bound a `tension_infeasible` event hit."""

DIVERGENCE_STATUSES: frozenset[str] = frozenset(
    {"left_workspace", "ill_conditioned", "non_finite", "orientation_singular"}
)


@dataclass(frozen=True, repr=False)
class Recording:
    """Full time series of one run (one payload), sampled every `record_every` steps.

    All arrays have N rows; the last sample is where the run ended (t_f, or the step at which it stopped).
    """

    __repr__ = compact_repr

    time: np.ndarray  # (N,) s
    pose: np.ndarray  # (N,n) X in frame F: m, rad
    velocity: np.ndarray  # (N,n) Ẋ: m/s, rad/s
    reference_pose: np.ndarray  # (N,n) X_d
    reference_velocity: np.ndarray  # (N,n) Ẋ_d
    reference_acceleration: np.ndarray  # (N,n) Ẍ_d
    error: np.ndarray  # (N,n) e = X − X_d
    sliding_surface: np.ndarray  # (N,n) s = ė + Λe: m/s, rad/s
    motor_torque: np.ndarray  # (N,m) commanded τ_c, N·m
    motor_torque_applied: np.ndarray  # (N,m) τ_c + d, N·m
    motor_speed: np.ndarray  # (N,m) β̇, winding positive, rad/s
    torque_upper: np.ndarray  # (N,m) τ_u = k1 − k2 β̇ (or capped), N·m
    torque_lower: np.ndarray  # (N,m) τ_l = −k1 − k2 β̇ (or capped), N·m
    cable_tension: np.ndarray  # (N,m) T, N (negative = slack, reported, never clipped)
    cable_length: np.ndarray  # (N,m) q, m
    jacobian_condition: np.ndarray  # (N,) ‖S_j‖∞‖S_j⁻¹‖∞ (m = n) or √cond₁(S_jᵀS_j) (m > n)


@dataclass(frozen=True, repr=False)
class Monitors:
    """The verdict of one run, reduced at every integration step inside the kernel (docs/model.md §6 `check`).

    `status` is a value of STATUS_CODES. When the run stopped or first violated a constraint,
    `event_time`/`event_index`/`event_value` say when, on which motor (torque, tension) or DOF (error),
    and the offending value (torque ratio, error in m, tension in N, z in m, condition number, |θ| in rad).
    Before any event they are NaN / −1.
    """

    __repr__ = compact_repr

    status: str
    stopped: bool  # True when the integration ended before t_f
    event_time: float  # s, NaN when no event
    event_index: int  # motor/cable (0-based) or DOF (0-based, into dof_names) of the event, −1 when not applicable
    event_value: float
    event_bound: str  # the bound a tension_infeasible event hit (BOUND_NAMES), "" otherwise
    end_time: float  # s, time of the last integrated sample
    max_torque_ratio: np.ndarray  # (m,) max over t of τ_c/τ_u (τ_c ≥ 0) or τ_c/τ_l (τ_c < 0); > 1 = violation
    max_torque_ratio_time: np.ndarray  # (m,) s, when each motor's ratio peaked
    min_torque_margin: np.ndarray  # (m,) N·m, min over t of min(τ_u − τ_c, τ_c − τ_l); < 0 = violation
    max_position_error: float  # m, max over the error window of ‖e_xyz‖
    max_position_error_time: float  # s
    final_position_error: float  # m, ‖e_xyz‖ at end_time
    max_orientation_error: float  # rad, max over t and the robot's angles of |e_angle| (0 without angles)
    rms_position_error: float  # m, RMS over all integrated steps of ‖e_xyz‖
    max_dof_error: np.ndarray  # (n,) max over the error window of |e_j|
    min_tension: np.ndarray  # (m,) N
    max_tension: np.ndarray  # (m,) N
    slack: bool  # any tension < 0 at any step
    first_slack_time: float  # s, NaN when never slack
    max_condition: float  # max over t of the condition number of S_j (see Recording.jacobian_condition)
    dof_names: tuple[str, ...]  # the robot class's DOFs, in the order of the per-DOF arrays


@dataclass(frozen=True, repr=False)
class Run:
    """One closed-loop run: the payload it carried, its monitors, and its recording when one was kept."""

    __repr__ = compact_repr

    payload_mass: float  # kg
    monitors: Monitors
    recording: Recording | None


@dataclass(frozen=True, repr=False)
class Trial:
    """One payload tried by a DLCC search (docs/model.md §6 `check`), reduced to what the search history keeps."""

    __repr__ = compact_repr

    payload_mass: float  # kg
    feasible: bool
    constraint: str  # "none" when feasible, else the status that made it infeasible (a STATUS_CODES value)
    index: int  # motor (torque), cable (tension) or DOF (error) of the violation, 0-based; −1 when none
    bound: str  # the bound a tension_infeasible violation hit (BOUND_NAMES), "" otherwise
    time: float  # s, when the violation happened; NaN when feasible
    torque_ratio: float  # max over motors and t of the envelope usage (> 1 = outside), up to where the run stopped
    error_ratio: float  # max over the error window of ‖e_xyz‖ / E (> 1 = outside); NaN without an error bound
    torque_margin: float  # N·m, min over motors and t of min(τ_u − τ_c, τ_c − τ_l)
    error_margin: float  # m, E − max ‖e_xyz‖; NaN without an error bound
    search_round: int  # 0-based round (grid, bisect, exact) or batch of increments (linear) that tried it


@dataclass(frozen=True, repr=False)
class CapacityProfile:
    """The paper's "DLCC at each time" (docs/model.md §6 variant 3): the payload each instant alone would allow."""

    __repr__ = compact_repr

    time: np.ndarray  # (N,) s
    capacity: np.ndarray  # (N,) kg; +inf where no motor constrains the payload at that instant
    binding_motor: np.ndarray  # (N,) int, 0-based motor (or its cable) that sets the capacity then, −1 when none
    binding_constraint: np.ndarray  # (N,) str: torque_limit or min_tension, "none" where nothing binds


@dataclass(frozen=True, repr=False)
class DlccResult:
    """The answer of a DLCC search, with what it cost and the runs either side of the capacity."""

    __repr__ = compact_repr

    method: str  # grid | linear | bisect | exact
    outcome: str  # "found" | "feasible_over_range" | "infeasible_at_minimum"
    capacity: float  # kg: the heaviest feasible payload found (within `tolerance`); payload_max when never
    #                  infeasible; NaN when even payload_min is infeasible
    tolerance: float  # kg: the width the capacity is known to (a linear search's step)
    payload_min: float  # kg
    payload_max: float  # kg
    binding: Trial | None  # the first infeasible trial just above the capacity (None when never infeasible)
    monotone: bool  # False when a heavier payload than an infeasible one was found feasible again
    warnings: tuple[str, ...]
    trials: tuple[Trial, ...]  # the search history, in the order tried
    runs: int  # closed-loop trajectories integrated
    simulated_seconds: float  # s of simulated time integrated in all
    wall_seconds: float  # s
    last_feasible: Run | None  # recorded run at the capacity
    first_infeasible: Run | None  # recorded run at the binding payload
    profile: CapacityProfile | None  # `exact` only
    dof_names: tuple[str, ...]  # the robot class's DOFs (names `Trial.index` of an error_bound trial)
