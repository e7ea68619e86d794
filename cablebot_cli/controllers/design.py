"""From the scenario's controller section to the gains the control law runs with (docs/model.md §4.2).

The `smc` law needs (λ, k); the `lqr` law needs (k_p, k_d); an open loop needs those of the law it replays. Gains may be given as either pair or designed by
LQR; the other pair follows from the in-band mapping of Eq. 20 with the switching function's band slope σ'.
A pair that does not exist (complex Eq. 20 roots; `sign` switching, which has no linear band) is NaN, and is
an error only when the chosen law needs it.
"""

import numpy as np

from cablebot_cli.controllers.lqr import (
    PAPER_SWITCHING_SLOPE,
    GainMappingError,
    GainSet,
    closed_loop_poles,
    design_linear_gains,
)
from cablebot_cli.errors import InputError
from cablebot_cli.robot.classes import RobotClass
from cablebot_cli.scenario import Controller, broadcast


def band_slope(controller: Controller) -> float | None:
    """σ' = dσ/ds inside the switching function's linear band [s/m]: 1/Φ (`sat`), 0.1 (`paper`), none (`sign`)."""
    if controller.switching == "sat":
        return 1.0 / controller.boundary_layer
    if controller.switching == "paper":
        return PAPER_SWITCHING_SLOPE
    return None


def design_gains(controller: Controller, robot_class: RobotClass) -> GainSet:
    """The controller's GainSet (k_p, k_d, λ, k and in-band poles of each DOF of `robot_class`).

    Raises InputError (GainMappingError for complex Eq. 20 roots) when the law needs a pair that does not exist.
    """
    gains = controller.gains
    slope = band_slope(controller)
    dof_count, dof_names = robot_class.dof_count, robot_class.dof_names

    def per_dof(value: float | tuple[float, ...]) -> tuple[float, ...]:
        return broadcast(value, dof_count)

    if gains.design == "sliding":
        sliding_slope, switching_gain = per_dof(gains.sliding_slope), per_dof(gains.switching_gain)
        if slope is not None:
            return GainSet.from_sliding_gains(sliding_slope, switching_gain, slope)
        if controller.feedback_law == "lqr":
            raise InputError(
                "controller.gains: the lqr law needs stiffness k_p and damping k_d, and sliding gains (λ, k) have "
                "no linear equivalent under `sign` switching (it has no band); give design: linear or design: lqr."
            )
        unmapped = np.full(dof_count, np.nan)
        return GainSet(
            unmapped, unmapped, np.array(sliding_slope), np.array(switching_gain), np.full((dof_count, 2), np.nan + 0j)
        )

    if gains.design == "linear":
        stiffness, damping = per_dof(gains.stiffness), per_dof(gains.damping)
    else:
        stiffness, damping = design_linear_gains(
            per_dof(gains.position_weight), per_dof(gains.velocity_weight), per_dof(gains.input_weight)
        )
    if controller.feedback_law == "smc":
        if slope is None:
            raise InputError(
                f"controller.gains: design '{gains.design}' gives (k_p, k_d), which become sliding gains (λ, k) only "
                "through a linear switching band (Eq. 20), and `sign` switching has none; use switching: sat, "
                "or give design: sliding."
            )
        return GainSet.from_linear_gains(stiffness, damping, slope, dof_names)
    try:
        return GainSet.from_linear_gains(stiffness, damping, slope, dof_names)
    except GainMappingError:
        # The lqr law runs on (k_p, k_d) alone; λ and k are only the paper-style equivalent, here complex.
        stiffness, damping = np.asarray(stiffness, float), np.asarray(damping, float)
        unmapped = np.full(dof_count, np.nan)
        return GainSet(stiffness, damping, unmapped, unmapped, closed_loop_poles(stiffness, damping))
