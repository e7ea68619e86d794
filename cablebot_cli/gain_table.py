"""The text of `cablebot gains`: a controller's gains and closed-loop poles per DOF, as one aligned table."""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from cablebot_cli.controllers.lqr import GainSet
    from cablebot_cli.scenario import Scenario

_LAW_NAMES = {
    "smc": "smc (sliding mode, Eq. 12)",
    "lqr": "lqr (feedback linearisation: a = Xdd_d - k_d de - k_p e)",
    "open_loop": "open_loop (replays a closed loop's nominal torques)",
}


def format_gain_table(gain_set: GainSet, scenario: Scenario) -> str:
    """Aligned table of GainSet.table_rows(), with the law and units in the header."""
    controller = scenario.controller
    header = ("DOF", "k_p [1/s^2]", "k_d [1/s]", "lambda [1/s]", "k [m/s^2]", "pole 1 [1/s]", "pole 2 [1/s]")
    gain_rows = gain_set.table_rows(scenario.robot_class.dof_names)
    rows = [
        (row.dof, f"{row.stiffness:.6g}", f"{row.damping:.6g}", f"{row.sliding_slope:.6g}",
         f"{row.switching_gain:.6g}", _format_pole(row.slow_pole), _format_pole(row.fast_pole))
        for row in gain_rows
    ]
    widths = [max(len(line[column]) for line in [header, *rows]) for column in range(len(header))]
    # The switching function and its boundary layer belong to the sliding-mode law alone.
    switching = (f", switching {controller.switching}, boundary layer {controller.boundary_layer:g} m/s"
                 if controller.law == "smc" else "")
    lines = [
        f"gains of {scenario.name!r}: law {_LAW_NAMES[controller.law]}{switching}, design {controller.gains.design}",
        "  ".join(cell.ljust(width) for cell, width in zip(header, widths)),
    ]
    lines += ["  ".join(cell.ljust(width) for cell, width in zip(line, widths)) for line in rows]
    if any(row.sliding_slope != row.sliding_slope for row in gain_rows):
        lines.append("nan: no real Eq. 20 mapping between (k_p, k_d) and (lambda, k) for this DOF.")
    if scenario.robot_class.dof_count > scenario.robot_class.translational_count:
        lines.append("Rotational DOFs: k in rad/s^2.")
    return "\n".join(lines)


def _format_pole(pole: complex) -> str:
    if pole != pole:  # NaN: no linear band, no in-band poles
        return "-"
    if abs(pole.imag) < 1e-12:
        return f"{pole.real:.6g}"
    return f"{pole.real:.6g}{pole.imag:+.6g}j"
