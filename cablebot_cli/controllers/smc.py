"""The optimal sliding-mode control law (MODEL.md §4.1, Eq. 5–12 as corrected, Eq. 19 switching [R8]).

e = X − X_d, ė = Ẋ − Ẋ_d, s = ė + Λe (Λ = diag(λ_i), λ_i > 0).
Commanded acceleration (Eq. 10):  a = Ẍ_d − Λė − K σ(s)          (law `smc`)
                                 a = Ẍ_d − k_d ė − k_p e          (law `lqr`, MODEL.md §4.2: the LQR law
                                                                   that the SMC equals in every band)
Motor torque (Eq. 12 [R7]): the cable tensions that realise a under the controller's model, T̂ = −S_j⁻ᵀ(D̂a + ĉ + ĝ),
turned into drum torques with the COMMANDED winding acceleration β̈_cmd = −(S_j a + Ṡ_jẊ)/r.
"""

import numpy as np

from cablebot_cli.jit import compiled_inline
from cablebot_cli.robot.linalg import lu_factor_in_place, lu_solve_in_place
from cablebot_cli.robot.motors import torque_for_tension

LAW_SLIDING = 0
LAW_LINEAR = 1
CONTROL_LAWS = {"smc": LAW_SLIDING, "lqr": LAW_LINEAR}

SWITCHING_SAT = 0
SWITCHING_PAPER = 1
SWITCHING_SIGN = 2
SWITCHING_MODES = {"sat": SWITCHING_SAT, "paper": SWITCHING_PAPER, "sign": SWITCHING_SIGN}

PAPER_BAND_EDGE = 2.5
"""|s| at which Eq. 19 switches from the linear band to ±1 [m/s]."""
PAPER_BAND_SLOPE = 0.1
"""Slope of Eq. 19 inside its band (σ = 0.1 s) [s/m]."""


@compiled_inline
def switching_function(surface: float, mode: int, boundary_layer: float) -> float:
    """σ(s), dimensionless, for one DOF [R8].

    `sat`: clip(s/Φ, −1, 1), continuous (default). `paper`: Eq. 19 literally, 0.1 s inside |s| ≤ 2.5 and
    sign(s) outside (a jump from 0.25 to 1). `sign`: sign(s).
    """
    if mode == SWITCHING_SAT:
        return min(1.0, max(-1.0, surface / boundary_layer))
    if mode == SWITCHING_PAPER:
        if abs(surface) > PAPER_BAND_EDGE:
            return 1.0 if surface > 0.0 else -1.0
        return PAPER_BAND_SLOPE * surface
    if surface > 0.0:
        return 1.0
    if surface < 0.0:
        return -1.0
    return 0.0


@compiled_inline
def commanded_acceleration_into(
    law: int,
    switching_mode: int,
    boundary_layer: float,
    sliding_slope: np.ndarray,
    switching_gain: np.ndarray,
    stiffness: np.ndarray,
    damping: np.ndarray,
    error: np.ndarray,
    error_rate: np.ndarray,
    reference_acceleration: np.ndarray,
    surface: np.ndarray,
    command: np.ndarray,
) -> None:
    """Fill the sliding surface s (6,) and the commanded acceleration a (6,) (Eq. 5–10; MODEL.md §4.1–4.2).

    Gains are (6,) per DOF: λ [1/s], k [m/s² or rad/s²], k_p [1/s²], k_d [1/s]. For the `lqr` law the
    surface is reported with λ = k_d, the paper's out-of-band mapping (Eq. 20).
    """
    for dof in range(6):
        if law == LAW_SLIDING:
            surface[dof] = error_rate[dof] + sliding_slope[dof] * error[dof]
            command[dof] = (
                reference_acceleration[dof]
                - sliding_slope[dof] * error_rate[dof]
                - switching_gain[dof] * switching_function(surface[dof], switching_mode, boundary_layer)
            )
        else:
            surface[dof] = error_rate[dof] + damping[dof] * error[dof]
            command[dof] = reference_acceleration[dof] - damping[dof] * error_rate[dof] - stiffness[dof] * error[dof]


@compiled_inline
def motor_torque_command_into(
    model_mass_matrix: np.ndarray,
    model_bias: np.ndarray,
    command: np.ndarray,
    jacobian: np.ndarray,
    jacobian_rate_term: np.ndarray,
    cable_speed: np.ndarray,
    drum_radius: np.ndarray,
    rotor_inertia: np.ndarray,
    viscous_friction: np.ndarray,
    transposed_factors: np.ndarray,
    pivots: np.ndarray,
    tension: np.ndarray,
    torque: np.ndarray,
) -> bool:
    """Eq. 12 (sign-checked [R7], β per [R3]): the motor torques τ_c (6,) [N·m] that realise the command a.

    Parameters
    ----------
    model_mass_matrix, model_bias : D̂ (6×6) and ĉ + ĝ (6,) with the controller's model mass and inertia.
    command : (6,) commanded acceleration a.
    jacobian, jacobian_rate_term, cable_speed : S_j, Ṡ_jẊ and q̇ = S_jẊ of the measured state.
    transposed_factors, pivots : (6×6), (6,) output: the LU factors of S_jᵀ (reused for the condition number).
    tension : (6,) output, the model's required tensions T̂ = −S_j⁻ᵀ(D̂a + ĉ + ĝ) [N].
    torque : (6,) output τ_c.

    Returns False when S_j is singular.
    """
    for i in range(6):
        for j in range(6):
            transposed_factors[i, j] = jacobian[j, i]
    for i in range(6):
        generalised_force = model_bias[i]
        for j in range(6):
            generalised_force += model_mass_matrix[i, j] * command[j]
        tension[i] = -generalised_force
    if not lu_factor_in_place(transposed_factors, pivots):
        return False
    lu_solve_in_place(transposed_factors, pivots, tension)
    for cable in range(6):
        commanded_cable_acceleration = jacobian_rate_term[cable]
        for j in range(6):
            commanded_cable_acceleration += jacobian[cable, j] * command[j]
        torque[cable] = torque_for_tension(
            tension[cable],
            commanded_cable_acceleration,
            cable_speed[cable],
            drum_radius[cable],
            rotor_inertia[cable],
            viscous_friction[cable],
        )
    return True
