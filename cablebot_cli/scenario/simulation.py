"""How a scenario is run and judged: the integration settings, the limits checked, and a DLCC search."""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

from pydantic import Field, Strict, field_validator, model_validator

from cablebot_cli.scenario.fields import (
    FieldError,
    FiniteFloat,
    NonNegativeFloat,
    PositiveFloat,
    PositiveInt,
    PositivePerDof,
    Pose,
    Section,
)


class Simulation(Section):
    """Fixed-step RK4 integration settings."""

    time_step: Annotated[PositiveFloat, Field(le=0.05)] = Field(1e-3, description="RK4 time step, s (at most 0.05 s).")
    duration: PositiveFloat | None = Field(None, description="Simulated time, s; null = the trajectory's duration.")
    initial_pose: Pose | None = Field(
        None,
        description="Initial pose X(0) in frame F (z down [R1]), one value per DOF of the robot class (spatial: "
        "x, y, z in m, ψ, θ, φ in rad); null = the reference at t = 0 (set_point: its start). With frame: z_up in "
        "the z-up frame, converted as (x, −y, H − z, ψ, −θ, −φ).",
    )
    initial_velocity: Pose | None = Field(
        None,
        description="Initial velocity Ẋ(0), one value per DOF of the robot class (spatial: ẋ, ẏ, ż in m/s, "
        "ψ̇, θ̇, φ̇ in rad/s); null = at rest. With frame: z_up in the z-up frame, converted as "
        "(ẋ, −ẏ, −ż, ψ̇, −θ̇, −φ̇).",
    )
    record_every: PositiveInt = Field(1, description="Keep every n-th integration step in the result file (count).")


class Limits(Section):
    """Constraints checked at every step, and the bounds beyond which a run counts as diverged."""

    position_error: PositiveFloat | None = Field(
        None,
        description="Error bound E on the Euclidean norm of the translational error, m; null = no error constraint.",
    )
    dof_error: PositivePerDof | None = Field(
        None, description="Bounds on |e_j| per DOF, m (x, y, z) or rad (angles); null = none."
    )
    error_window: Literal["all", "final"] = Field(
        "all",
        description="When the error bounds apply: all = from error_window_start to the end (tracking); "
        "final = at the final time only (point-to-point).",
    )
    error_window_start: NonNegativeFloat = Field(
        0.0, description="Start t_on of the error window, s (only with error_window = all)."
    )
    min_tension: NonNegativeFloat | None = Field(
        0.0,
        description="[R12] Minimum cable tension T_min, N: a tension below it is a constraint violation (a cable "
        "cannot push, so the default 0 makes every negative tension one, and a negative T_min is refused); it is "
        "also the lower bound of the tension distribution, at most each motor's stall tension stall_torque / "
        "drum_radius. null = negative tensions are only reported as slack.",
    )
    max_condition: Annotated[FiniteFloat, Field(gt=1)] = Field(
        1e6, description="Condition number of the Jacobian S_j above which the run counts as diverged (no unit)."
    )
    max_pitch: Annotated[FiniteFloat, Field(gt=0, lt=math.pi / 2)] = Field(
        math.radians(80.0),
        description="Pitch |θ| at or beyond which the Euler coordinates count as singular, rad (docs/model.md §1.1; "
        "default 80°).",
    )

    @field_validator("position_error", mode="before")
    @classmethod
    def _explain_zero_bound(cls, value: Any) -> Any:
        # A bound of 0 is most likely an attempt to switch the constraint off; say how to do that.
        if type(value) in (int, float) and value == 0:
            raise ValueError(
                "expected an error bound greater than 0 m, found 0; omit position_error (or set it to null) "
                "for no error constraint"
            )
        return value

    @field_validator("min_tension", mode="before")
    @classmethod
    def _explain_negative_tension(cls, value: Any) -> Any:
        # A negative bound would let the distribution and the monitors accept a cable that pushes.
        if type(value) in (int, float) and value < 0:
            raise ValueError(
                f"expected a tension of at least 0 N (a cable cannot push, [R12]), found {value:g}; set min_tension "
                "to null to only report negative tensions as slack"
            )
        return value

    @model_validator(mode="after")
    def _check_window(self) -> Limits:
        if self.error_window == "final" and self.error_window_start != 0.0:
            raise FieldError(
                ("error_window_start",),
                f"expected 0 with error_window 'final' (a window start applies only to 'all'), "
                f"found {self.error_window_start} s",
            )
        return self


class Dlcc(Section):
    """A Dynamic Load Carrying Capacity search over the payload mass (docs/model.md §6)."""

    method: Literal["grid", "linear", "bisect", "exact"] = Field(
        "grid",
        description="grid: batched grid refinement, first crossing; linear: the paper's search in steps; "
        "bisect: bisection (assumes monotone feasibility); exact: closed form (known payload, no disturbance).",
    )
    payload_min: NonNegativeFloat = Field(0.0, description="Lower end of the payload range searched, kg.")
    payload_max: PositiveFloat = Field(20.0, description="Upper end of the payload range searched, kg.")
    tolerance: PositiveFloat = Field(0.01, description="Width of the final payload bracket, kg.")
    batch_size: Annotated[int, Strict(), Field(ge=3)] = Field(
        8,
        description="Payloads integrated at once per grid round (count, at least 3). More points find the first "
        "crossing and non-monotone feasibility on a finer first grid; fewer cost less wall time per round "
        "(8 on two cores: 0.35 s for the circle DLCC against 0.73 s with 16).",
    )
    step: PositiveFloat | None = Field(
        None, description="Payload increment of the linear search, kg; null = the tolerance."
    )

    @property
    def linear_search_step(self) -> float:
        """Payload increment of the linear search, kg."""
        return self.tolerance if self.step is None else self.step

    @model_validator(mode="after")
    def _check_range(self) -> Dlcc:
        if self.payload_max <= self.payload_min:
            raise FieldError(
                ("payload_max",),
                f"expected payload_max greater than payload_min = {self.payload_min} kg, found {self.payload_max} kg "
                "(the payload range is empty or inverted)",
            )
        return self
