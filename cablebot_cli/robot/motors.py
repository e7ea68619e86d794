"""Motor/drum model and the motors' torque–speed envelope (docs/model.md §1.4, §3 [R3], [R6]; Eq. 2, 21–22).

β is the WINDING angle, β = (q₀ − q)/r [R3]: positive torque winds cable in and raises the tension, and the
drum equation J β̈ = τ − r T − c β̇ is physical (positive reflected inertia and damping). All functions are
scalar (one motor) so the compiled loop and the Python side share them.
"""

from cablebot_cli.jit import compiled


@compiled
def winding_speed(cable_speed: float, drum_radius: float) -> float:
    """Motor shaft speed β̇ = −q̇/r [rad/s], positive while winding in (cable shortening). [R3]"""
    return -cable_speed / drum_radius


@compiled
def cable_tension(
    torque: float, cable_acceleration: float, cable_speed: float, drum_radius: float, rotor_inertia: float, viscous_friction: float
) -> float:
    """Cable tension T = (τ − J β̈ − c β̇)/r = (τ + (J/r) q̈ + (c/r) q̇)/r [N] (Eq. 2 with [R3]).

    `torque` τ [N·m] is what acts on the drum (commanded plus disturbance); q̈ [m/s²], q̇ [m/s].
    A negative result is a slack cable; it is reported by the monitors, never clipped.
    """
    return (torque + (rotor_inertia * cable_acceleration + viscous_friction * cable_speed) / drum_radius) / drum_radius


@compiled
def torque_for_tension(
    tension: float, cable_acceleration: float, cable_speed: float, drum_radius: float, rotor_inertia: float, viscous_friction: float
) -> float:
    """Motor torque τ = r T + J β̈ + c β̇ that produces tension T at the given q̈, q̇: the inverse of `cable_tension`."""
    return drum_radius * tension - (rotor_inertia * cable_acceleration + viscous_friction * cable_speed) / drum_radius


@compiled
def torque_envelope(speed: float, stall_torque: float, no_load_speed: float, cap_at_stall: bool) -> tuple:
    """Torque–speed bounds (τ_l, τ_u) [N·m] of Eq. 21–22 at shaft speed β̇ [rad/s], winding positive [R6].

    τ_u = k1 − k2 β̇ and τ_l = −k1 − k2 β̇ with k1 = stall torque and k2 = k1/ω_nl. Back-driven (β̇ < 0) the
    line gives τ_u > k1; `cap_at_stall` clips the bounds to ±k1, as a current-limited driver would.
    """
    slope = stall_torque / no_load_speed
    upper = stall_torque - slope * speed
    lower = -stall_torque - slope * speed
    if cap_at_stall:
        upper = min(stall_torque, upper)
        lower = max(-stall_torque, lower)
    return lower, upper


@compiled
def envelope_usage(torque: float, lower: float, upper: float) -> float:
    """How much of the envelope a torque uses: τ/τ_u for τ ≥ 0, τ/τ_l for τ < 0 (> 1 means outside).

    Infinite when the needed side of the envelope has closed (the motor is past its no-load speed).
    """
    if torque >= 0.0:
        return torque / upper if upper > 0.0 else (0.0 if torque == 0.0 else float("inf"))
    return torque / lower if lower < 0.0 else float("inf")
