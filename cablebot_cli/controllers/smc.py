"""The optimal sliding-mode control law (docs/model.md §4.1, Eq. 5–12 as corrected, Eq. 19 switching [R8]).

e = X − X_d, ė = Ẋ − Ẋ_d, s = ė + Λe (Λ = diag(λ_i), λ_i > 0).
Commanded acceleration (Eq. 10):  a = Ẍ_d − Λė − K σ(s)          (law `smc`)
                                 a = Ẍ_d − k_d ė − k_p e          (law `lqr`, docs/model.md §4.2: the LQR law
                                                                   that the SMC equals in every band)
Motor torque (Eq. 12 [R7]): the cable tensions that realise a under the controller's model, S_jᵀT̂ = −(D̂a + ĉ + ĝ)
(solved directly when m = n, by the tension distribution when m > n), turned into drum torques with the
COMMANDED winding acceleration β̈_cmd = −(S_j a + Ṡ_jẊ)/r.
"""

import numpy as np

from cablebot_cli.jit import compiled, compiled_inline
from cablebot_cli.robot.distribution import BOUND_UPPER, DistributionWorkspace, distribute_redundant_tensions_into
from cablebot_cli.robot.linalg import lu_factor_in_place, lu_solve_in_place
from cablebot_cli.robot.motors import cable_tension, torque_envelope, torque_for_tension, winding_speed

LAW_SLIDING = 0
LAW_LINEAR = 1
LAW_OPEN_LOOP = 2
"""No feedback: the kernel replays a recorded torque history (the surfaces are reported as for `lqr`)."""
CONTROL_LAWS = {"smc": LAW_SLIDING, "lqr": LAW_LINEAR, "open_loop": LAW_OPEN_LOOP}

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
    """Fill the sliding surface s (n,) and the commanded acceleration a (n,) (Eq. 5–10; docs/model.md §4.1–4.2).

    Gains are (n,) per DOF: λ [1/s], k [m/s² or rad/s²], k_p [1/s²], k_d [1/s]. For the `lqr` law (feedback
    linearisation) the surface is reported with λ = k_d, the paper's out-of-band mapping (Eq. 20).
    """
    for dof in range(error.shape[0]):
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
    """Eq. 12 (sign-checked [R7], β per [R3]) for as many cables as DOFs (m = n): the motor torques τ_c (n,)
    [N·m] that realise the command a. (More cables than DOFs: `redundant_torque_command_into`.)

    Parameters
    ----------
    model_mass_matrix, model_bias : D̂ (n×n) and ĉ + ĝ (n,) with the controller's model mass and inertia.
    command : (n,) commanded acceleration a.
    jacobian, jacobian_rate_term, cable_speed : S_j (n×n), Ṡ_jẊ and q̇ = S_jẊ (n,) of the measured state.
    transposed_factors, pivots : (n×n), (n,) output: the LU factors of S_jᵀ (reused for the condition number).
    tension : (n,) output, the model's required tensions T̂ = −S_j⁻ᵀ(D̂a + ĉ + ĝ) [N].
    torque : (n,) output τ_c.

    Returns False when S_j is singular.
    """
    size = command.shape[0]
    for i in range(size):
        for j in range(size):
            transposed_factors[i, j] = jacobian[j, i]
    for i in range(size):
        generalised_force = model_bias[i]
        for j in range(size):
            generalised_force += model_mass_matrix[i, j] * command[j]
        tension[i] = -generalised_force
    if not lu_factor_in_place(transposed_factors, pivots):
        return False
    lu_solve_in_place(transposed_factors, pivots, tension)
    for cable in range(size):
        commanded_cable_acceleration = jacobian_rate_term[cable]
        for j in range(size):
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


BOUND_FROM_MIN_TENSION = 1
"""A tension's lower bound that the minimum tension set (not the motor envelope)."""
BOUND_FROM_LOWER_ENVELOPE = 2
"""A tension's lower bound that the motor's lower torque envelope set."""
BOUND_FROM_UPPER_ENVELOPE = 3
"""A tension's upper bound (always the motor's upper torque envelope)."""


@compiled
def redundant_torque_command_into(
    model_mass_matrix: np.ndarray,
    model_bias: np.ndarray,
    command: np.ndarray,
    jacobian: np.ndarray,
    jacobian_rate_term: np.ndarray,
    cable_speed: np.ndarray,
    drum_radius: np.ndarray,
    rotor_inertia: np.ndarray,
    viscous_friction: np.ndarray,
    stall_torque: np.ndarray,
    no_load_speed: np.ndarray,
    cap_at_stall: bool,
    min_tension: float,
    distribution_method: int,
    tension_weights: np.ndarray,
    distribution_work: DistributionWorkspace,
    generalised_force: np.ndarray,
    commanded_cable_acceleration: np.ndarray,
    tension_lower: np.ndarray,
    tension_upper: np.ndarray,
    tension: np.ndarray,
    torque: np.ndarray,
) -> tuple:
    """Eq. 12 for more cables than DOFs (m > n, docs/model.md §10 [R11]): the tensions T (m,) with S_jᵀT = −F,
    F = D̂a + ĉ + ĝ (n,), from the tension distribution, and the motor torques τ_c (m,) [N·m] that produce them.

    Each tension is bounded so that a feasible answer keeps every motor inside its torque–speed envelope at its
    current speed β̇ = −q̇/r (Eq. 21–22) and above `min_tension` [N]:
        T_lo = max(min_tension, T(τ_l)),  T_hi = T(τ_u),  T(τ) = (τ − J β̈_cmd − c β̇)/r,  β̈_cmd = −(S_j a + Ṡ_jẊ)/r.

    Returns (feasible, cable, bound): when no tension in the bounds realises F, the tensions are the bounded
    least-squares ones, `cable` (0-based) is the binding cable and `bound` one of BOUND_FROM_* (else −1, 0).

    A call, not inlined: the kernel and the statics call this one compiled function with the same argument types
    (C-contiguous arrays, the kernel's unowned: numba types them alike), so one compile serves both and every
    robot size, and a kernel's first compile links it instead of copying its IR into the stage (the 8-cable
    kernel's compile 23.0 s → 17.4 s after the statics' compile). The loops here then run to sizes known only at
    run time: 1–1.5 ms more per 8 s run of the small robots (planar bar 12.6 → 14.1 ms, planar point 9.6 → 10.5 ms),
    none measurable for the 8-cable one; the numbers are the same bit for bit (jit.py).
    """
    cable_count, dof_count = jacobian.shape
    for i in range(dof_count):
        force = model_bias[i]
        for j in range(dof_count):
            force += model_mass_matrix[i, j] * command[j]
        generalised_force[i] = force
    for cable in range(cable_count):
        acceleration = jacobian_rate_term[cable]
        for j in range(dof_count):
            acceleration += jacobian[cable, j] * command[j]
        commanded_cable_acceleration[cable] = acceleration
        lower_torque, upper_torque = torque_envelope(
            winding_speed(cable_speed[cable], drum_radius[cable]), stall_torque[cable], no_load_speed[cable], cap_at_stall
        )
        radius, inertia, friction = drum_radius[cable], rotor_inertia[cable], viscous_friction[cable]
        tension_lower[cable] = max(
            min_tension, cable_tension(lower_torque, acceleration, cable_speed[cable], radius, inertia, friction)
        )
        tension_upper[cable] = cable_tension(upper_torque, acceleration, cable_speed[cable], radius, inertia, friction)
    feasible, cable, bound = distribute_redundant_tensions_into(
        distribution_method, jacobian, generalised_force, tension_lower, tension_upper, tension_weights,
        distribution_work, tension,
    )
    for index in range(cable_count):
        torque[index] = torque_for_tension(
            tension[index],
            commanded_cable_acceleration[index],
            cable_speed[index],
            drum_radius[index],
            rotor_inertia[index],
            viscous_friction[index],
        )
        # A tension at a bound set by the envelope needs exactly the envelope's torque: take it, rather than its
        # round trip through T(τ) and back, which can land an ulp outside and read as a torque violation.
        lower_torque, upper_torque = torque_envelope(
            winding_speed(cable_speed[index], drum_radius[index]), stall_torque[index], no_load_speed[index],
            cap_at_stall,
        )
        if tension[index] >= tension_upper[index]:
            torque[index] = upper_torque
        elif tension[index] <= tension_lower[index] and tension_lower[index] > min_tension:
            torque[index] = lower_torque
    if feasible:
        return True, -1, 0
    if bound == BOUND_UPPER:
        return False, cable, BOUND_FROM_UPPER_ENVELOPE
    from_minimum = tension_lower[cable] == min_tension
    return False, cable, BOUND_FROM_MIN_TENSION if from_minimum else BOUND_FROM_LOWER_ENVELOPE
