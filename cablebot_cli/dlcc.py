"""Dynamic Load Carrying Capacity: the heaviest payload for which every constraint holds (docs/model.md §6).

A trial is one closed-loop run at one payload that stops at its first violation: a motor's commanded torque
outside its torque–speed envelope (Eq. 21–22), the position error outside its bound E (over the error window),
a tension below `limits.min_tension` (when set), or a divergence (leaving the workspace, a singular orientation,
an ill-conditioned Jacobian, a non-finite state). Four searches over [payload_min, payload_max]:

* `linear` — the paper's algorithm: fixed increments from payload_min until the first failure.
* `bisect` — halve the bracket; valid only where feasibility is monotone in the payload (said in the output).
* `grid` (default) — B payloads per batched integration, refined inside the first infeasible interval;
  first-crossing semantics like `linear`, with a warning when a heavier payload is feasible again.
* `exact` — when the controller knows the payload and there is no disturbance the closed loop is Ẍ = a, so the
  motion does not depend on the payload and every torque is affine in it, τ_c(t; m_p) = τ₀(t) + m_p τ₁(t):
  the capacity is a closed form over one pair of runs, confirmed by direct runs just below and above it.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from cablebot_cli.errors import InputError
from cablebot_cli.jit import available_cores
from cablebot_cli.outcome import STATUS_COMPLETED, CapacityProfile, DlccResult, Run, Trial
from cablebot_cli.scenario import Scenario
from cablebot_cli.simulator import PreparedSimulation, prepare, run_payloads

ProgressCallback = Callable[[int, int, str], None]
"""progress(completed_steps, expected_steps, description), called as a search advances."""

NON_MONOTONE_WARNING = (
    "feasibility is not monotone in the payload: a payload heavier than the first infeasible one was feasible "
    "again; the capacity reported is the first crossing (as the paper's linear search would find)"
)
BISECT_ASSUMPTION = "bisect assumes feasibility is monotone in the payload; it was not verified"
BRACKET_STALLED_WARNING = (
    "the payload bracket stopped shrinking at {width:.3g} kg (float resolution), above the tolerance "
    "{tolerance:g} kg: the capacity is known to that width only"
)


@dataclass
class _SearchLog:
    """The trials a search has run, in order, and what they cost."""

    error_bound: float | None
    trials: list[Trial] = field(default_factory=list)
    runs: int = 0
    simulated_seconds: float = 0.0

    def record(self, runs: Sequence[Run], search_round: int) -> list[Trial]:
        trials = [_trial(run, self.error_bound, search_round) for run in runs]
        self.trials.extend(trials)
        self.runs += len(runs)
        self.simulated_seconds += sum(run.monitors.end_time for run in runs)
        return trials


def find_dlcc(scenario: Scenario, *, progress: ProgressCallback | None = None, threads: int | None = None) -> DlccResult:
    """Run the DLCC search the scenario's `dlcc` section asks for and return its answer and history.

    `threads` is the kernel threads of every trial batch (default one per core; a Dask task asks for 1).

    Raises InputError when the scenario has no `dlcc` section, or asks for `exact` where it does not apply.
    """
    settings = scenario.dlcc
    if settings is None:
        raise InputError("dlcc: the scenario has no dlcc section; add one (e.g. `dlcc: {method: grid}`) or use --set dlcc.method=grid")
    if settings.method == "exact":
        require_exact_conditions(scenario)
    started = time.perf_counter()
    prepared = dataclasses.replace(prepare(scenario), kernel_threads=threads)
    log = _SearchLog(scenario.limits.position_error)
    report = progress or (lambda completed, expected, description: None)
    search = {"linear": _linear_search, "bisect": _bisection, "grid": _grid_refinement, "exact": _exact_search}[settings.method]
    outcome = search(prepared, log, report)
    return DlccResult(
        method=settings.method,
        outcome=outcome.outcome,
        capacity=outcome.capacity,
        # What the capacity is known to: a linear search's increment, which need not be the tolerance it ignores.
        tolerance=settings.linear_search_step if settings.method == "linear" else settings.tolerance,
        payload_min=settings.payload_min,
        payload_max=settings.payload_max,
        binding=outcome.binding,
        monotone=outcome.monotone,
        warnings=tuple(outcome.warnings),
        trials=tuple(log.trials),
        runs=log.runs + outcome.extra_runs,
        simulated_seconds=log.simulated_seconds + outcome.extra_simulated_seconds,
        wall_seconds=time.perf_counter() - started,
        last_feasible=outcome.last_feasible,
        first_infeasible=outcome.first_infeasible,
        profile=outcome.profile,
        dof_names=scenario.robot_class.dof_names,
    )


@dataclass
class _SearchOutcome:
    """What one search method found: the answer, the runs either side of it, and the runs it cost beyond the
    logged trials (the recordings)."""

    outcome: str
    capacity: float
    binding: Trial | None
    monotone: bool = True
    warnings: list[str] = field(default_factory=list)
    last_feasible: Run | None = None
    first_infeasible: Run | None = None
    profile: CapacityProfile | None = None
    extra_runs: int = 0
    extra_simulated_seconds: float = 0.0


def _trial(run: Run, error_bound: float | None, search_round: int) -> Trial:
    """Reduce a trial run to its search-history row (docs/model.md §6 `check`)."""
    monitors = run.monitors
    feasible = monitors.status == STATUS_COMPLETED
    error_ratio = math.nan if error_bound is None else monitors.max_position_error / error_bound
    error_margin = math.nan if error_bound is None else error_bound - monitors.max_position_error
    return Trial(
        payload_mass=run.payload_mass,
        feasible=feasible,
        constraint="none" if feasible else monitors.status,
        index=-1 if feasible else monitors.event_index,
        bound="" if feasible else monitors.event_bound,
        time=math.nan if feasible else monitors.event_time,
        torque_ratio=float(np.max(monitors.max_torque_ratio)),
        error_ratio=error_ratio,
        torque_margin=float(np.min(monitors.min_torque_margin)),
        error_margin=error_margin,
        search_round=search_round,
    )


def _recorded_pair(
    prepared: PreparedSimulation, feasible_payload: float | None, infeasible_payload: float | None
) -> tuple[Run | None, Run | None, int, float]:
    """Full recordings (not stopped at the first violation) of the runs either side of the capacity."""
    payloads = [mass for mass in (feasible_payload, infeasible_payload) if mass is not None]
    if not payloads:
        return None, None, 0, 0.0
    runs = iter(run_payloads(prepared, payloads, record=True))
    last_feasible = next(runs) if feasible_payload is not None else None
    first_infeasible = next(runs) if infeasible_payload is not None else None
    recorded = [run for run in (last_feasible, first_infeasible) if run is not None]
    return last_feasible, first_infeasible, len(recorded), sum(run.monitors.end_time for run in recorded)


def _bracketed_outcome(
    prepared: PreparedSimulation, feasible: Trial | None, infeasible: Trial | None, monotone: bool, warnings: list[str]
) -> _SearchOutcome:
    """The answer of a bracketing search from its best feasible and first infeasible trials."""
    settings = prepared.scenario.dlcc
    if feasible is None:
        outcome, capacity = "infeasible_at_minimum", math.nan
        warnings.append(f"even the lightest payload, {settings.payload_min:g} kg, is infeasible")
    elif infeasible is None:
        outcome, capacity = "feasible_over_range", feasible.payload_mass
        warnings.append(f"every payload up to {settings.payload_max:g} kg is feasible: the capacity is at least that")
    else:
        outcome, capacity = "found", feasible.payload_mass
    last_feasible, first_infeasible, runs, seconds = _recorded_pair(
        prepared,
        None if feasible is None else feasible.payload_mass,
        None if infeasible is None else infeasible.payload_mass,
    )
    return _SearchOutcome(
        outcome=outcome,
        capacity=capacity,
        binding=infeasible,
        monotone=monotone,
        warnings=warnings,
        last_feasible=last_feasible,
        first_infeasible=first_infeasible,
        extra_runs=runs,
        extra_simulated_seconds=seconds,
    )


def _linear_search(prepared: PreparedSimulation, log: _SearchLog, report: ProgressCallback) -> _SearchOutcome:
    """The paper's algorithm: m_p = payload_min, +Δm until the first infeasible payload; DLCC = that − Δm.

    Payloads are integrated a core's worth at a time; the answer is still the first failure in order.
    """
    settings = prepared.scenario.dlcc
    step = settings.linear_search_step
    count = int(math.floor((settings.payload_max - settings.payload_min) / step + 1e-9)) + 1
    payloads = settings.payload_min + step * np.arange(count)
    chunk = _batch_width()
    feasible: Trial | None = None
    for first in range(0, count, chunk):
        trials = log.record(_trial_runs(prepared, payloads[first : first + chunk]), search_round=first // chunk)
        for trial in trials:
            if not trial.feasible:
                report(count, count, "linear search")
                return _bracketed_outcome(prepared, feasible, trial, True, [])
            feasible = trial
        report(min(first + chunk, count), count, "linear search")
    return _bracketed_outcome(prepared, feasible, None, True, [])


def _bisection(prepared: PreparedSimulation, log: _SearchLog, report: ProgressCallback) -> _SearchOutcome:
    """Bisection of [payload_min, payload_max] to the tolerance: log₂(range/tol) runs (monotone case only)."""
    settings = prepared.scenario.dlcc
    expected = int(math.ceil(math.log2(max(2.0, (settings.payload_max - settings.payload_min) / settings.tolerance)))) + 1
    low, high = log.record(_trial_runs(prepared, [settings.payload_min, settings.payload_max]), 0)
    report(1, expected, "bisection")
    if not low.feasible:
        return _bracketed_outcome(prepared, None, low, True, [BISECT_ASSUMPTION])
    if high.feasible:
        return _bracketed_outcome(prepared, high, None, True, [BISECT_ASSUMPTION])
    search_round = 1
    warnings = [BISECT_ASSUMPTION]
    while high.payload_mass - low.payload_mass > settings.tolerance:
        middle_payload = 0.5 * (low.payload_mass + high.payload_mass)
        if not low.payload_mass < middle_payload < high.payload_mass:
            warnings.append(_stalled(high.payload_mass - low.payload_mass, settings.tolerance))
            break
        (middle,) = log.record(_trial_runs(prepared, [middle_payload]), search_round)
        low, high = (middle, high) if middle.feasible else (low, middle)
        search_round += 1
        report(search_round, expected, "bisection")
    return _bracketed_outcome(prepared, low, high, True, warnings)


def _stalled(width: float, tolerance: float) -> str:
    return BRACKET_STALLED_WARNING.format(width=width, tolerance=tolerance)


def _grid_refinement(prepared: PreparedSimulation, log: _SearchLog, report: ProgressCallback) -> _SearchOutcome:
    """Batched grid refinement (docs/model.md §6 variant 1): B payloads per integration; each round keeps the interval
    below the first infeasible point and tries B points inside it, until it is narrower than the tolerance."""
    settings = prepared.scenario.dlcc
    batch = settings.batch_size
    span = settings.payload_max - settings.payload_min
    expected = 1 + max(0, int(math.ceil(math.log(max(1.0, span / (batch - 1) / settings.tolerance)) / math.log(batch + 1))))
    grid = np.linspace(settings.payload_min, settings.payload_max, batch)
    feasible: Trial | None = None
    infeasible: Trial | None = None
    monotone = True
    stalled: list[str] = []
    search_round = 0
    while True:
        trials = log.record(_trial_runs(prepared, grid), search_round)
        search_round += 1
        report(min(search_round, expected), expected, "grid refinement")
        first_bad = next((number for number, trial in enumerate(trials) if not trial.feasible), None)
        if first_bad is None:
            # Every point of this round holds: the crossing lies between its heaviest point and the infeasible
            # bound of the bracket (none in the first round: then the whole range is feasible).
            feasible = trials[-1]
            if infeasible is None:
                break
        else:
            if any(trial.feasible for trial in trials[first_bad + 1 :]):
                monotone = False
            infeasible = trials[first_bad]
            if first_bad > 0:
                feasible = trials[first_bad - 1]
            if feasible is None:
                break  # the lightest payload of the range is infeasible
        if infeasible.payload_mass - feasible.payload_mass <= settings.tolerance:
            break
        grid = np.unique(np.linspace(feasible.payload_mass, infeasible.payload_mass, batch + 2)[1:-1])
        grid = grid[(grid > feasible.payload_mass) & (grid < infeasible.payload_mass)]
        if grid.size == 0:
            stalled.append(_stalled(infeasible.payload_mass - feasible.payload_mass, settings.tolerance))
            break
    report(expected, expected, "grid refinement")
    warnings = ([] if monotone else [NON_MONOTONE_WARNING]) + stalled
    return _bracketed_outcome(prepared, feasible, infeasible, monotone, warnings)


def require_exact_conditions(scenario: Scenario) -> None:
    """`exact` needs the closed loop Ẍ = a (a controller that knows the payload, no disturbance) and torques and
    tensions affine in the payload (as many cables as DOFs: a tension distribution with bounds is not)."""
    problems = []
    if scenario.controller.model_mass != "known_payload":
        problems.append("controller.model_mass is 'nominal' (it must be 'known_payload')")
    if scenario.disturbance.kind != "none":
        problems.append(f"disturbance.kind is '{scenario.disturbance.kind}' (it must be 'none')")
    if scenario.robot.cable_count > scenario.robot_class.dof_count:
        problems.append(
            f"the robot has {scenario.robot.cable_count} cables for {scenario.robot_class.dof_count} DOFs (its "
            "tension distribution is not affine in the payload)"
        )
    if problems:
        raise InputError(
            "dlcc.method: 'exact' applies only when the controller knows the payload, there is no disturbance and "
            "the robot has as many cables as DOFs, "
            "so that the motion does not depend on the payload and torques and tensions are affine in it "
            "(docs/model.md §6 variant 3); here "
            + " and ".join(problems)
            + ". Use method: grid."
        )


def _exact_search(prepared: PreparedSimulation, log: _SearchLog, report: ProgressCallback) -> _SearchOutcome:
    """Closed form from two full runs at different payloads (τ_c is affine in m_p), then two recorded confirmation
    runs just below and above the answer."""
    settings = prepared.scenario.dlcc
    base_payload, probe_payload = settings.payload_min, settings.payload_min + 1.0
    base, probe = run_payloads(prepared, [base_payload, probe_payload], record=True)
    log.record([base, probe], search_round=0)
    report(1, 2, "exact: closed form")
    if base.monitors.status not in (STATUS_COMPLETED, "torque_limit"):
        # Something other than torque already fails, whatever the payload: the closed form has nothing to add.
        return _bracketed_outcome(prepared, None, _trial(base, log.error_bound, 0), True, [])

    profile = _capacity_profile(base, probe, prepared.scenario.limits.min_tension)
    finite = np.isfinite(profile.capacity)
    if not finite.any() or profile.capacity.min() > settings.payload_max:
        return _bracketed_outcome(prepared, _trial(probe, log.error_bound, 0), None, True, [])
    sample = int(np.argmin(profile.capacity))
    capacity = float(profile.capacity[sample])
    if capacity < settings.payload_min:
        return _bracketed_outcome(prepared, None, _trial(base, log.error_bound, 0), True, [])

    half_tolerance = 0.5 * settings.tolerance
    # Recorded in full (not stopped): they are also the runs either side of the capacity in the result file.
    below, above = run_payloads(
        prepared, [max(settings.payload_min, capacity - half_tolerance), capacity + half_tolerance], record=True
    )
    below_trial, above_trial = log.record([below, above], search_round=1)
    report(2, 2, "exact: confirming runs")
    warnings = []
    if not below_trial.feasible or above_trial.feasible:
        warnings.append(
            f"the direct runs at {below.payload_mass:.6g} kg ({'feasible' if below_trial.feasible else 'infeasible'}) "
            f"and {above.payload_mass:.6g} kg ({'feasible' if above_trial.feasible else 'infeasible'}) do not bracket "
            f"the closed-form capacity {capacity:.6g} kg"
        )
    binding = Trial(
        payload_mass=capacity,
        feasible=False,
        constraint=str(profile.binding_constraint[sample]),
        index=int(profile.binding_motor[sample]),
        bound="",
        time=float(profile.time[sample]),
        torque_ratio=1.0,
        error_ratio=above_trial.error_ratio,
        torque_margin=0.0,
        error_margin=above_trial.error_margin,
        search_round=1,
    )
    return _SearchOutcome(
        outcome="found",
        capacity=capacity,
        binding=binding,
        warnings=warnings,
        last_feasible=below,
        first_infeasible=above,
        profile=profile,
    )


def _capacity_profile(base: Run, probe: Run, min_tension: float | None) -> CapacityProfile:
    """The payload each sampled instant alone allows.

    The motion does not depend on m_p, so neither does the envelope, and the torque and the tension of every
    motor are affine in it: τ_c = τ₀ + m_p τ₁ and T = T₀ + m_p T₁ (slopes from the two runs' difference). Motor i
    allows m_p ≤ (τ_u − τ₀)/τ₁ where τ₁ > 0 and m_p ≤ (τ_l − τ₀)/τ₁ where τ₁ < 0 (docs/model.md §6 variant 3); its cable
    allows m_p ≤ (T_min − T₀)/T₁ where T₁ < 0 (a tension that falls with the payload).
    """
    base_recording, probe_recording = base.recording, probe.recording
    payload_step = probe.payload_mass - base.payload_mass
    torque_per_kg = (probe_recording.motor_torque - base_recording.motor_torque) / payload_step
    torque_at_zero = base_recording.motor_torque - base.payload_mass * torque_per_kg
    upper, lower = base_recording.torque_upper, base_recording.torque_lower
    with np.errstate(divide="ignore", invalid="ignore"):
        allowed_by_torque = np.where(
            torque_per_kg > 0,
            (upper - torque_at_zero) / torque_per_kg,
            np.where(torque_per_kg < 0, (lower - torque_at_zero) / torque_per_kg, np.inf),
        )
        allowed_by_tension = np.full_like(allowed_by_torque, np.inf)
        if min_tension is not None:
            tension_per_kg = (probe_recording.cable_tension - base_recording.cable_tension) / payload_step
            tension_at_zero = base_recording.cable_tension - base.payload_mass * tension_per_kg
            allowed_by_tension = np.where(tension_per_kg < 0, (min_tension - tension_at_zero) / tension_per_kg, np.inf)
    tension_binds = allowed_by_tension < allowed_by_torque
    allowed = np.where(tension_binds, allowed_by_tension, allowed_by_torque)
    binding_motor = np.argmin(allowed, axis=1)
    rows = np.arange(allowed.shape[0])
    capacity = allowed[rows, binding_motor]
    binding_constraint = np.where(tension_binds[rows, binding_motor], "min_tension", "torque_limit")
    binding_motor = np.where(np.isfinite(capacity), binding_motor, -1)
    return CapacityProfile(
        time=base_recording.time.copy(),
        capacity=capacity,
        binding_motor=binding_motor,
        binding_constraint=np.where(np.isfinite(capacity), binding_constraint, "none"),
    )


def _batch_width() -> int:
    """Payloads per kernel call for the sequential searches: one per core."""
    return available_cores()


def _trial_runs(prepared: PreparedSimulation, payloads: Sequence[float]) -> list[Run]:
    """DLCC trials: no recording, each run stopping at its first violation."""
    return run_payloads(prepared, payloads, record=False, stop_on_violation=True)
