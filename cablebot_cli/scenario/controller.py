"""The controller section: the control law, its switching function, its model and its gains."""

from __future__ import annotations

from typing import Annotated, Literal, Union

from pydantic import Field, model_validator

from cablebot_cli.scenario.fields import (
    FieldError,
    NonNegativePerDof,
    PositiveFloat,
    PositivePerDof,
    PositivePerMotor,
    Section,
)


class SlidingGains(Section):
    """The sliding-mode gains given directly (Eq. 10; Table 2 has λ = 20, k = 200)."""

    design: Literal["sliding"] = Field("sliding", description="Selects gains given as sliding-mode λ and k.")
    sliding_slope: PositivePerDof = Field(
        description="Sliding-surface slope λ of s = ė + λe, 1/s; one value or one per DOF."
    )
    switching_gain: NonNegativePerDof = Field(
        description="Switching gain k of the term −k·σ(s), m/s² (x, y, z) or rad/s² (angles); one value or one "
        "per DOF."
    )


class LinearGains(Section):
    """The gains of the linear law a = Ẍ_d − k_d ė − k_p e given directly (docs/model.md §4.2)."""

    design: Literal["linear"] = Field("linear", description="Selects gains given as stiffness k_p and damping k_d.")
    stiffness: PositivePerDof = Field(description="Stiffness k_p, 1/s²; one value or one per DOF.")
    damping: PositivePerDof = Field(description="Damping k_d, 1/s; one value or one per DOF.")


class LqrWeights(Section):
    """Gains designed by LQR on the decoupled error double integrators (Eq. 14–17, [R9])."""

    design: Literal["lqr"] = Field("lqr", description="[R9] Selects gains designed by LQR from the weights below.")
    position_weight: PositivePerDof = Field(
        description="[R9] Weight q1 on the error e in Q = diag(q1, q2), 1/m² (rad⁻² for angles); one value or one "
        "per DOF."
    )
    velocity_weight: NonNegativePerDof = Field(
        description="[R9] Weight q2 on the error rate ė in Q = diag(q1, q2), s²/m² (s²/rad² for angles); one value "
        "or one per DOF."
    )
    input_weight: PositivePerDof = Field(
        description="[R9] Weight r on the virtual acceleration u = ë, s⁴/m² (s⁴/rad² for angles); one value or one "
        "per DOF."
    )


Gains = Annotated[Union[SlidingGains, LinearGains, LqrWeights], Field(discriminator="design")]


class Controller(Section):
    """The control law, its switching function, the model it is built on, and its gains."""

    law: Literal["smc", "lqr", "open_loop"] = Field(
        "smc",
        description="smc: the sliding-mode law of Eq. 12; lqr: feedback linearisation, the linear law "
        "a = Ẍ_d − k_d ė − k_p e with the same computed-torque map (docs/model.md §4.2; the SMC equals it inside its "
        "boundary layer), used for point-to-point control and as the paper's comparison controller; open_loop: "
        "no feedback, the torques that the `open_loop_law` commands on the nominal plant (model mass, no "
        "disturbance) replayed on the true plant (docs/model.md §11).",
    )
    open_loop_law: Literal["smc", "lqr"] = Field(
        "smc",
        description="With law: open_loop, the closed-loop law whose torque history on the nominal plant is "
        "replayed; unused otherwise.",
    )
    switching: Literal["sat", "paper", "sign"] = Field(
        "sat",
        description="[R8] Switching function σ(s): sat = clip(s/Φ, −1, 1) (continuous); paper = the literal Eq. 19 "
        "(discontinuous, results depend on the time step); sign = pure sign (chatters, needs a time step ≤ 2e-4 s).",
    )
    boundary_layer: PositiveFloat = Field(
        10.0, description="[R8] Boundary-layer width Φ of the sat switching function, m/s (rad/s for angles)."
    )
    model_mass: Literal["nominal", "known_payload"] = Field(
        "nominal",
        description="Mass m̂ in the controller's model: nominal = the platform only; known_payload = platform plus "
        "payload (then tracking is exact without disturbance).",
    )
    gains: Gains = Field(description="The gains, selected by `design`: sliding, linear or lqr.")
    distribution: Literal["quadratic", "closed_form"] = Field(
        "quadratic",
        description="[R11] Tension distribution for robots with more cables than DOFs: quadratic = the bounded "
        "minimum of Σ w_i T_i² (exact); closed_form = Pott's closed-form method (fast, may leave the bounds near "
        "the workspace edge). Bounds: limits.min_tension and each motor's torque-speed envelope. Unused when the "
        "robot has as many cables as DOFs.",
    )
    tension_weights: PositivePerMotor = Field(
        1.0, description="Weights w_i of the quadratic distribution's Σ w_i T_i² (no unit); one value or one per cable."
    )

    @property
    def feedback_law(self) -> str:
        """The law that computes the torques: `law`, or for an open loop the law whose torques it replays."""
        return self.open_loop_law if self.law == "open_loop" else self.law

    @model_validator(mode="after")
    def _check_open_loop_model(self) -> Controller:
        if self.law == "open_loop" and self.model_mass != "nominal":
            raise FieldError(
                ("model_mass",),
                "expected 'nominal' with law: open_loop (its torques come from the nominal plant; with the payload "
                "known the open loop would be the closed loop)",
            )
        return self
