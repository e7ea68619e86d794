"""Drawings on one set of axes that several figures share: a torque inside its envelope, ‖e‖ against E; and the
labels and colours of the motors, cables and DOFs, the same in every figure.

Every `draw_*` function takes a matplotlib `Axes` and plain arrays in SI units, draws, and returns nothing; the
artists carry labels (`motor 2`, `E = 0.1 m (error bound)`) so that legends, and tests, can find them.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from cablebot_cli.outcome import Recording
from cablebot_cli.plots.sources import ErrorBound
from cablebot_cli.robot.classes import SPATIAL_DOF_NAMES

if TYPE_CHECKING:
    from collections.abc import Sequence

    from matplotlib.artist import Artist
    from matplotlib.axes import Axes

TIME_LABEL = "time [s]"
TORQUE_LABEL = "torque [N·m]"
ENVELOPE_LABEL = "torque–speed envelope τ_l … τ_u"
OUTSIDE_LABEL = "outside the envelope"
COMMANDED_TORQUE_LABEL = "commanded τ_c"
APPLIED_TORQUE_LABEL = "applied τ_c + d"
APPLIED_TORQUE_COLOR = "0.55"

BOUND_COLOR = "tab:red"
REFERENCE_STYLE = {"color": "black", "linestyle": "--", "linewidth": 1.0}
_SERIES_COLORS: tuple[str, ...] = (
    "tab:blue", "tab:orange", "tab:green", "tab:purple", "tab:brown", "tab:cyan",
    "tab:pink", "tab:olive", "navy", "teal", "goldenrod", "darkviolet",
)
"""Twelve distinguishable colours without red, which is kept for limits and violations, and without grey, which
is kept for neutral legend entries and the applied torque."""
_SERIES_LINE_STYLES: tuple[str, ...] = ("-", "--", ":")
"""Past twelve series the colours come round again, dashed and then dotted."""
_ENVELOPE_ALPHA = 0.15  # light enough for the torque line to read through it


def motor_label(motor: int) -> str:
    """"motor 1" for the 0-based `motor` 0."""
    return f"motor {motor + 1}"


def motor_labels(count: int) -> tuple[str, ...]:
    """"motor 1" … "motor m" for `count` = m motors."""
    return tuple(motor_label(motor) for motor in range(count))


def cable_labels(count: int) -> tuple[str, ...]:
    """"cable 1" … "cable m" for `count` = m cables."""
    return tuple(f"cable {cable + 1}" for cable in range(count))


def color_of(index: int) -> str:
    """The colour of motor, cable or series `index` (0-based), the same in every figure."""
    return _SERIES_COLORS[index % len(_SERIES_COLORS)]


def line_style_of(index: int) -> str:
    """The line style of series `index` (0-based): solid for the first twelve, then dashed, then dotted."""
    return _SERIES_LINE_STYLES[(index // len(_SERIES_COLORS)) % len(_SERIES_LINE_STYLES)]


def dof_series_indices(dof_names: Sequence[str]) -> tuple[int, ...]:
    """The series index (for `color_of`) of each DOF: its place in the spatial X = (x, y, z, roll, pitch, yaw),
    so that z or pitch has the same colour whatever the robot class."""
    return tuple(SPATIAL_DOF_NAMES.index(name) for name in dof_names)


def draw_torque_in_envelope(axes: Axes, recording: Recording, motor: int, *, label: str, color: str) -> None:
    """Motor `motor`'s (0-based) commanded torque as a line inside its torque–speed envelope drawn as a band (with
    thin edges, so that a torque running along a limit is seen to touch it), with the samples outside the band
    marked."""
    time_s = recording.time
    torque_nm = recording.motor_torque[:, motor]
    lower_nm, upper_nm = recording.torque_lower[:, motor], recording.torque_upper[:, motor]
    # Rasterized: as vectors, a band of a 15 000-sample run is megabytes of SVG/PDF polygon that path
    # simplification (which thins lines) does not reduce; a soft fill looks the same as pixels.
    axes.fill_between(time_s, lower_nm, upper_nm, color=color, alpha=_ENVELOPE_ALPHA, linewidth=0,
                      label=ENVELOPE_LABEL, rasterized=True)
    for limit_nm in (lower_nm, upper_nm):
        axes.plot(time_s, limit_nm, color=color, alpha=0.6, linewidth=0.6, label="_nolegend_")
    axes.plot(time_s, torque_nm, color=color, linewidth=1.2, label=label)
    outside = (torque_nm > upper_nm) | (torque_nm < lower_nm)
    if outside.any():
        # A thick line over each excursion (a marker per sample would be tens of thousands of SVG elements),
        # and a dot where each one starts, so that a single-sample excursion shows too.
        excursion_starts = np.flatnonzero(outside & ~np.concatenate(([False], outside[:-1])))
        axes.plot(time_s, np.where(outside, torque_nm, np.nan), color=BOUND_COLOR, linewidth=2.5,
                  marker=".", markevery=excursion_starts.tolist(), label=OUTSIDE_LABEL)
    axes.axhline(0.0, color="0.6", linewidth=0.6)


def torque_legend_handles(*, disturbed: bool) -> list[Artist]:
    """Legend entries, in neutral grey, for panels that each draw one motor in its own colour: the envelope band,
    the commanded torque, the applied torque (when `disturbed`) and the samples outside the envelope."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    handles = [
        Patch(color="0.5", alpha=3 * _ENVELOPE_ALPHA, linewidth=0, label=ENVELOPE_LABEL),
        Line2D([], [], color="0.25", linewidth=1.2, label=f"{COMMANDED_TORQUE_LABEL} (motor colour)"),
    ]
    if disturbed:
        handles.append(Line2D([], [], color=APPLIED_TORQUE_COLOR, linewidth=0.7, label=APPLIED_TORQUE_LABEL))
    handles.append(Line2D([], [], color=BOUND_COLOR, linewidth=2.5, label=OUTSIDE_LABEL))
    return handles


def draw_error_bound(axes: Axes, bound: ErrorBound, end_time_s: float) -> None:
    """E as a horizontal line over the window in which it is checked (the whole axis when only at the end)."""
    if bound.window == "final":
        axes.axhline(bound.bound_m, color=BOUND_COLOR, linestyle=":", linewidth=1.5, label=bound.label)
        axes.plot([end_time_s], [bound.bound_m], marker="v", color=BOUND_COLOR, linestyle="none")
    else:
        axes.hlines(bound.bound_m, bound.window_start_s, end_time_s, color=BOUND_COLOR, linestyle="--",
                    linewidth=1.5, label=bound.label)


def draw_position_error(
    axes: Axes,
    time_s: np.ndarray,
    error_norm_m: np.ndarray,
    *,
    symbol: str,
    label: str,
    color: str,
    linestyle: str = "-",
) -> None:
    """The translational error norm `error_norm_m` (N,) over time on a logarithmic axis labelled `symbol` [m]
    (e.g. "‖e_xz‖"), which shows a 1e-7 m tracking error and a 0.1 m bound together; exact zeros (a run starting
    on its reference) are left out rather than drawn at -∞."""
    axes.plot(time_s, error_norm_m, color=color, linestyle=linestyle, linewidth=1.2, label=label)
    axes.set_yscale("log", nonpositive="mask")
    axes.set_ylabel(f"{symbol} [m]")


def draw_event_time(axes: Axes, time_s: float, label: str) -> None:
    """A vertical dotted line at the time of an event (a first violation), labelled for the legend."""
    if np.isfinite(time_s):
        axes.axvline(time_s, color="0.3", linestyle=":", linewidth=1.0, label=label)


def draw_columns(
    axes: Axes,
    time_s: np.ndarray,
    values: np.ndarray,
    labels: Sequence[str],
    series_indices: Sequence[int] | None = None,
) -> None:
    """One line per column of `values` (N, len(labels)) against time, each named by its label and drawn in the
    colour and style of its series index (`series_indices`, default the column's own index)."""
    indices = range(len(labels)) if series_indices is None else series_indices
    for column, (label, index) in enumerate(zip(labels, indices)):
        axes.plot(time_s, values[:, column], color=color_of(index), linestyle=line_style_of(index), linewidth=1.1,
                  label=label)


def legend_outside(axes: Axes) -> None:
    """The legend of `axes` to the right of it, out of the way of the curves (constrained layout makes room)."""
    axes.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small", frameon=False)
