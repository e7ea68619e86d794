"""The disturbance section: none, a sinusoidal torque on each motor, or a sinusoidal acceleration per DOF."""

from __future__ import annotations

from typing import Annotated, ClassVar, Literal, Union

from pydantic import Field

from cablebot_cli.scenario.fields import PerDof, PerMotor, Section


class NoDisturbance(Section):
    """No disturbance."""

    kind: Literal["none"] = Field("none", description="Selects no disturbance.")


class MotorTorqueDisturbance(Section):
    """Eq. 23: d_i = A_i sin(ω_i t + φ_i) added to each motor's commanded torque."""

    kind: Literal["motor_torque"] = Field("motor_torque", description="Selects a sinusoidal torque on each motor.")
    per_motor_fields: ClassVar[tuple[str, ...]] = ("amplitude", "frequency", "phase")
    amplitude: PerMotor = Field(0.5, description="Amplitude A_i, N·m; one value or one per motor.")
    frequency: PerMotor = Field(5.0, description="Angular frequency ω_i, rad/s; one value or one per motor.")
    phase: PerMotor = Field(0.0, description="Phase φ_i, rad; one value or one per motor.")


class AccelerationDisturbance(Section):
    """A sinusoidal acceleration A_j sin(ω_j t + φ_j) added to each DOF (docs/model.md §7 check 16)."""

    kind: Literal["acceleration"] = Field("acceleration", description="Selects a sinusoidal acceleration per DOF.")
    per_dof_fields: ClassVar[tuple[str, ...]] = ("amplitude", "frequency", "phase")
    amplitude: PerDof = Field(
        0.5,
        description="Amplitude A_j, m/s² (x, y, z) or rad/s² (angles); one value or one per DOF. With frame: z_up "
        "in the z-up frame, converted as (x, −y, −z, ψ, −θ, −φ) (frequency and phase do not change).",
    )
    frequency: PerDof = Field(5.0, description="Angular frequency ω_j, rad/s; one value or one per DOF.")
    phase: PerDof = Field(0.0, description="Phase φ_j, rad; one value or one per DOF.")


Disturbance = Annotated[
    Union[NoDisturbance, MotorTorqueDisturbance, AccelerationDisturbance], Field(discriminator="kind")
]
