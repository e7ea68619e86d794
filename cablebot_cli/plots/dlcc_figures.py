"""Figures of a DLCC search file, like the paper's Figs. 10–11 and 16–18: the search history, the binding run's
saturating torque and its error, and the per-time capacity profile (docs/model.md §6).

Each `figure_*` function takes a read DLCC result file and returns a new matplotlib Figure.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from cablebot_cli.errors import InputError
from cablebot_cli.outcome import Recording, Run
from cablebot_cli.plots.canvas import new_figure
from cablebot_cli.plots.panels import (
    BOUND_COLOR,
    TIME_LABEL,
    TORQUE_LABEL,
    color_of,
    draw_columns,
    draw_error_bound,
    draw_event_time,
    draw_position_error,
    draw_torque_in_envelope,
    legend_outside,
    motor_label,
    motor_labels,
)
from cablebot_cli.plots.sources import (
    cable_count,
    dof_groups,
    envelope_usage,
    error_bound,
    has_recording,
    position_error_norm,
    recorded_run,
)
from cablebot_cli.results import DLCC_FIRST_INFEASIBLE, DLCC_LAST_FEASIBLE, ResultFile

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

FEASIBLE_COLOR = "tab:green"
INFEASIBLE_COLOR = "tab:red"
_RATIOS: tuple[tuple[str, str, str], ...] = (
    ("torque_ratio", "o", "peak torque / envelope"),
    ("error_ratio", "s", "max ‖e‖ / E"),
)
"""(history dataset, marker, legend name) of the constraint ratios of a trial."""
_NEIGHBOUR_STYLES: tuple[tuple[str, str], ...] = (("-", "black"), ("--", "0.5"))
"""(line style, colour) of the runs just above and just below the capacity."""
_PROFILE_VIEW_FACTOR = 4.0  # the profile's y axis stops at this many times the capacity (where a motor's torque
#                            barely depends on the payload, the instant allows thousands of kg)


def _answer(result: ResultFile) -> dict[str, Any]:
    """The search's answer: the attributes of `dlcc/` (capacity, method, binding_constraint, binding_index, …)."""
    return result.group_attrs["dlcc"]


def _binding_description(result: ResultFile) -> str:
    """"torque_limit on motor 2 at t = 1.903 s" as the file's summary table words it (else just the constraint's
    name); "none" when nothing binds."""
    rows = {row.quantity: row.value for row in result.summary()}
    return str(rows.get("binding constraint", _answer(result)["binding_constraint"]))


def _capacity_label(capacity_kg: float) -> str:
    return f"DLCC = {capacity_kg:.4g} kg"


def figure_dlcc_history(result: ResultFile) -> Figure:
    """Every payload the search tried: its torque and error ratios (feasible and infeasible trials marked apart),
    the limit ratio 1 and the capacity; and the payloads in the order they were tried."""
    answer = _answer(result)
    capacity_kg = float(answer["capacity"])
    figure = new_figure(
        result,
        f"DLCC search ({answer['method']}, {answer['outcome']}): {_capacity_label(capacity_kg)}; "
        f"binding: {_binding_description(result)}",
        size_in=(12.0, 4.8),
    )
    ratio_axes, order_axes = figure.subplots(1, 2, width_ratios=(3, 2))
    history = {name.removeprefix("dlcc/history/"): values for name, values in result.datasets.items()
               if name.startswith("dlcc/history/")}
    feasible = history["feasible"].astype(bool)
    _draw_ratios(ratio_axes, history, feasible, capacity_kg)
    _draw_search_order(order_axes, history["payload_mass"], feasible, capacity_kg)
    return figure


def _draw_trials(
    axes: Axes, x: np.ndarray, y: np.ndarray, feasible: np.ndarray, *, marker: str, name: str = ""
) -> None:
    """One marker per trial: feasible ones filled green, infeasible ones open red, labelled "<name>, feasible"."""
    for mask, verdict, color in ((feasible, "feasible", FEASIBLE_COLOR), (~feasible, "infeasible", INFEASIBLE_COLOR)):
        if mask.any():
            axes.plot(x[mask], y[mask], linestyle="none", marker=marker, color=color,
                      markerfacecolor=color if verdict == "feasible" else "none",
                      label=f"{name}, {verdict}" if name else verdict)


def _draw_ratios(axes: Axes, history: dict[str, np.ndarray], feasible: np.ndarray, capacity_kg: float) -> None:
    for field, marker, name in _RATIOS:
        values = history[field]
        if np.all(np.isnan(values)):
            continue  # no error bound: the error ratio is undefined
        _draw_trials(axes, history["payload_mass"], values, feasible, marker=marker, name=name)
    axes.axhline(1.0, color="black", linewidth=1.0, label="ratio 1: the limit")
    if math.isfinite(capacity_kg):
        axes.axvline(capacity_kg, color=BOUND_COLOR, linestyle="--", linewidth=1.2, label=_capacity_label(capacity_kg))
    axes.set_xlabel("payload m_p [kg]")
    axes.set_ylabel("ratio to the limit [–]")
    # A trial stops at its first violation, so an infeasible trial's ratios stop near 1 (or short of it).
    axes.set_title("constraint ratios of every trial, up to its first violation")
    axes.legend(loc="best", fontsize="small")


def _draw_search_order(axes: Axes, payload_kg: np.ndarray, feasible: np.ndarray, capacity_kg: float) -> None:
    from matplotlib.ticker import MaxNLocator

    trial_number = np.arange(1, payload_kg.size + 1)
    axes.plot(trial_number, payload_kg, color="0.75", linewidth=0.8, label="_nolegend_")
    _draw_trials(axes, trial_number, payload_kg, feasible, marker="o")
    if math.isfinite(capacity_kg):
        axes.axhline(capacity_kg, color=BOUND_COLOR, linestyle="--", linewidth=1.2, label=_capacity_label(capacity_kg))
    axes.xaxis.set_major_locator(MaxNLocator(integer=True))
    axes.set_xlabel("trial, in the order tried")
    axes.set_ylabel("payload m_p [kg]")
    axes.set_title("payloads tried")
    axes.legend(loc="best", fontsize="small")


def _neighbour_runs(result: ResultFile) -> list[tuple[str, Run, Recording]]:
    """(role, run, recording) of the recorded runs either side of the capacity: first infeasible, then last
    feasible; InputError when the file holds neither."""
    roles = ((DLCC_FIRST_INFEASIBLE, "first infeasible"), (DLCC_LAST_FEASIBLE, "at the capacity"))
    neighbours = [(role, *recorded_run(result, group)) for group, role in roles if has_recording(result, group)]
    if not neighbours:
        raise InputError(f"{result.path}: no recorded run either side of the capacity to plot")
    return neighbours


_MOTOR_BOUNDS = frozenset({"motor_lower", "motor_upper"})
"""The bounds of a `tension_infeasible` event that are a motor's envelope (the other is min_tension)."""


def _motor_binds(result: ResultFile, binding_run: Run) -> bool:
    """Whether a motor's envelope is what binds: a torque_limit, or a tension distribution that needed a cable's
    tension beyond its motor's envelope (tension_infeasible at a motor bound, with m > n cables)."""
    constraint = _answer(result)["binding_constraint"]
    return constraint == "torque_limit" or (
        constraint == "tension_infeasible" and binding_run.monitors.event_bound in _MOTOR_BOUNDS
    )


def _saturating_motor(result: ResultFile, binding_run: Run) -> int:
    """The 0-based motor to show: the binding one when a motor's envelope binds, else the one closest to its
    envelope."""
    binding_index = int(_answer(result)["binding_index"])  # 1-based (results.BINDING_INDEX_CONVENTION)
    if _motor_binds(result, binding_run) and binding_index >= 1:
        return binding_index - 1
    return int(np.argmax(binding_run.monitors.max_torque_ratio))


def figure_binding_torque(result: ResultFile) -> Figure:
    """The torque of the motor that saturates first, inside its envelope, in the run just above the capacity
    (and just below it, dashed); below, the envelope usage of every motor in the run above."""
    binding_run, binding_recording = recorded_run(result, DLCC_FIRST_INFEASIBLE)
    motor = _saturating_motor(result, binding_run)
    torque_binds = _motor_binds(result, binding_run)
    shown = "Saturating torque" if torque_binds else "Torque closest to its envelope"
    figure = new_figure(
        result,
        f"{shown}: {motor_label(motor)}; binding: {_binding_description(result)}",
        size_in=(10.0, 7.0),
    )
    torque_axes, usage_axes = figure.subplots(2, 1, sharex=True, height_ratios=(3, 2))
    draw_torque_in_envelope(
        torque_axes,
        binding_recording,
        motor,
        label=f"{motor_label(motor)} τ_c, m_p = {binding_run.payload_mass:.4g} kg (first infeasible)",
        color=color_of(motor),
    )
    if has_recording(result, DLCC_LAST_FEASIBLE):
        run, recording = recorded_run(result, DLCC_LAST_FEASIBLE)
        label = f"{motor_label(motor)} τ_c, m_p = {run.payload_mass:.4g} kg (at the capacity)"
        torque_axes.plot(recording.time, recording.motor_torque[:, motor], color="black", linestyle="--",
                         linewidth=0.9, label=label)
    if torque_binds:
        binding_time_s = float(_answer(result)["binding_time"])
        draw_event_time(torque_axes, binding_time_s, f"first violation, t = {binding_time_s:.4g} s")
    torque_axes.set_ylabel(TORQUE_LABEL)
    legend_outside(torque_axes)
    usage = envelope_usage(binding_recording)
    draw_columns(usage_axes, binding_recording.time, usage, motor_labels(usage.shape[1]))
    usage_axes.axhline(1.0, color="black", linewidth=1.0, label="envelope limit")
    usage_axes.set_ylabel("τ_c / envelope limit [–]")
    usage_axes.set_xlabel(TIME_LABEL)
    usage_axes.set_title(f"envelope usage of every motor, m_p = {binding_run.payload_mass:.4g} kg", fontsize="medium")
    legend_outside(usage_axes)
    return figure


def figure_binding_error(result: ResultFile) -> Figure:
    """‖e_xyz‖ (over the robot's translational DOFs) against the bound E in the runs just above and just below
    the capacity."""
    neighbours = _neighbour_runs(result)
    figure = new_figure(result, f"Position error at the capacity, binding: {_binding_description(result)}",
                        size_in=(10.0, 4.8))
    axes = figure.subplots()
    for (role, run, recording), (linestyle, color) in zip(neighbours, _NEIGHBOUR_STYLES):
        dofs = dof_groups(run)
        draw_position_error(axes, recording.time, position_error_norm(recording, dofs), symbol=dofs.error_norm_symbol,
                            linestyle=linestyle, color=color,
                            label=f"{dofs.error_norm_symbol}, m_p = {run.payload_mass:.4g} kg ({role})")
    bound = error_bound(result)
    if bound is not None:
        end_time_s = max(float(recording.time[-1]) for _, _, recording in neighbours)
        draw_error_bound(axes, bound, end_time_s)
    answer = _answer(result)
    if answer["binding_constraint"] == "error_bound":
        binding_time_s = float(answer["binding_time"])
        draw_event_time(axes, binding_time_s, f"first violation, t = {binding_time_s:.4g} s")
    axes.set_xlabel(TIME_LABEL)
    axes.set_title("position error norm (log scale)", fontsize="medium")
    legend_outside(axes)
    return figure


def figure_capacity_profile(result: ResultFile) -> Figure:
    """The paper's "DLCC at each time": the payload each instant alone allows (its minimum is the capacity), and
    the motor that sets it."""
    time_s = result.datasets["dlcc/profile/time"]
    allowed_kg = result.datasets["dlcc/profile/capacity"]
    binding_motor = result.datasets["dlcc/profile/binding_motor"]
    capacity_kg = float(_answer(result)["capacity"])
    figure = new_figure(result, f"Capacity at each time: {_capacity_label(capacity_kg)} is its minimum",
                        size_in=(10.0, 6.0))
    capacity_axes, motor_axes = figure.subplots(2, 1, sharex=True, height_ratios=(3, 1))
    _draw_allowed_payload(capacity_axes, time_s, allowed_kg, capacity_kg)
    _draw_binding_motor(motor_axes, time_s, binding_motor, cable_count(result))
    return figure


def _draw_allowed_payload(axes: Axes, time_s: np.ndarray, allowed_kg: np.ndarray, capacity_kg: float) -> None:
    finite = np.isfinite(allowed_kg)
    # +inf (no motor constrains the payload at that instant) has no place on the axis: leave a gap.
    axes.plot(time_s, np.where(finite, allowed_kg, np.nan), color="black", linewidth=1.2,
              label="payload this instant allows")
    if finite.any():
        sample = int(np.argmin(np.where(finite, allowed_kg, np.inf)))
        axes.plot([time_s[sample]], [allowed_kg[sample]], marker="o", color=BOUND_COLOR, linestyle="none",
                  label=f"minimum at t = {time_s[sample]:.4g} s")
    if math.isfinite(capacity_kg):
        axes.axhline(capacity_kg, color=BOUND_COLOR, linestyle="--", linewidth=1.2, label=_capacity_label(capacity_kg))
        if finite.any() and np.max(allowed_kg[finite]) > _PROFILE_VIEW_FACTOR * capacity_kg:
            axes.set_ylim(0.0, _PROFILE_VIEW_FACTOR * capacity_kg)
    axes.set_ylabel("payload m_p [kg]")
    legend_outside(axes)


def _draw_binding_motor(axes: Axes, time_s: np.ndarray, binding_motor: np.ndarray, motor_count: int) -> None:
    """The 1-based number of the motor that sets the capacity at each time (`binding_motor` (N,), 0-based, −1 where
    none does: a gap), on an axis of motors 1 … `motor_count`."""
    from matplotlib.ticker import MaxNLocator

    motor_number = np.where(binding_motor >= 0, binding_motor + 1, np.nan)
    axes.plot(time_s, motor_number, drawstyle="steps-post", color="black", linewidth=1.0, label="binding motor")
    axes.yaxis.set_major_locator(MaxNLocator(integer=True, nbins=6))  # every motor up to 6, then every other
    axes.set_ylim(0.5, motor_count + 0.5)
    axes.set_ylabel("motor [–]")
    axes.set_xlabel(TIME_LABEL)
    legend_outside(axes)
