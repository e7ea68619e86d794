"""Field types and helpers shared by every section of the scenario schema.

Typing is strict: a number must be written as a number (not "0.5", not true), NaN and ±inf are rejected,
an int is accepted where a float is expected, and unknown keys are errors.
"""

from __future__ import annotations

import difflib
from collections.abc import Mapping, Sequence
from typing import Annotated, Any, Union

from pydantic import (
    AllowInfNan,
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Discriminator,
    Field,
    Strict,
    Tag,
    model_validator,
)
from pydantic.fields import FieldInfo

from cablebot_cli.robot.classes import SPATIAL_DOF_NAMES

MAX_CABLES = 64
"""Most cables (and motors) a robot may have."""
MAX_DOFS = len(SPATIAL_DOF_NAMES)
"""Most DOFs a robot class has (a spatial platform: x, y, z, roll ψ, pitch θ, yaw φ)."""

FiniteFloat = Annotated[float, Strict(), AllowInfNan(False)]
"""A finite float; an int is accepted, a string or a bool is not."""
PositiveFloat = Annotated[FiniteFloat, Field(gt=0)]
NonNegativeFloat = Annotated[FiniteFloat, Field(ge=0)]
PositiveInt = Annotated[int, Strict(), Field(ge=1)]


def exact_count(count: int, noun: str) -> BeforeValidator:
    """Reject a list whose length is not `count`, saying so in the user's terms ("exactly 6 cables, got 5").

    It runs before pydantic's own length check, whose message ("Tuple should have at least 6 items after
    validation") names neither the thing counted nor the exact number wanted.
    """

    def check_count(value: Any) -> Any:
        if isinstance(value, (list, tuple)) and len(value) != count:
            raise ValueError(f"expected exactly {count} {noun}, got {len(value)}")
        return value

    return BeforeValidator(check_count)


def fixed_list(element: Any, count: int, noun: str) -> Any:
    """A list of exactly `count` elements, held as a tuple so that a frozen model is truly immutable."""
    return Annotated[tuple[element, ...], Field(min_length=count, max_length=count), exact_count(count, noun)]


def sized_list(element: Any, most: int, noun: str) -> Any:
    """A list of 1 to `most` elements whose exact count depends on the robot (its class's DOFs, its cables);
    `Scenario` checks the count, so that the message can say which robot wants how many."""

    def check_count(value: Any) -> Any:
        if isinstance(value, (list, tuple)) and not 1 <= len(value) <= most:
            raise ValueError(f"expected 1 to {most} {noun}, got {len(value)}")
        return value

    return Annotated[tuple[element, ...], Field(min_length=1, max_length=most), BeforeValidator(check_count)]


def capped_list(element: Any, most: int, noun: str) -> Any:
    """A list of at most `most` elements whose least count depends on the robot (a class's DOFs), checked where
    the message can say which robot wants how many: an empty list is left to that check too."""

    def check_count(value: Any) -> Any:
        if isinstance(value, (list, tuple)) and len(value) > most:
            raise ValueError(f"expected at most {most} {noun}, got {len(value)}")
        return value

    return Annotated[tuple[element, ...], Field(max_length=most), BeforeValidator(check_count)]


Point3 = fixed_list(FiniteFloat, 3, "coordinates (x, y, z)")
"""A point (x, y, z), m."""
Pose = sized_list(FiniteFloat, MAX_DOFS, "values (one per DOF of the robot class)")
"""X in frame F (z down [R1]): the robot class's DOFs (x, y, z [m], ψ, θ, φ [rad] for a spatial robot); also
used for the velocity Ẋ (m/s, rad/s)."""

_ONE_FOR_ALL = "one_for_all"
_ONE_EACH = "one_each"
ONE_OR_EACH_TAGS = frozenset({_ONE_FOR_ALL, _ONE_EACH})


def _one_or_each_tag(value: Any) -> str:
    """Which branch of a `one_or_each` union a raw value is meant for: a list is one value each."""
    return _ONE_EACH if isinstance(value, (list, tuple)) else _ONE_FOR_ALL


def one_or_list(single: Any, listed: Any) -> Any:
    """A `single` value, or `listed` when the raw value is a list.

    The union is tagged by shape, so a bad value gets one error from the branch it was meant for instead
    of one error per branch.
    """
    return Annotated[
        Union[Annotated[single, Tag(_ONE_FOR_ALL)], Annotated[listed, Tag(_ONE_EACH)]],
        Discriminator(_one_or_each_tag),
    ]


def takes_one_or_each(field: FieldInfo) -> bool:
    """Whether a model field is a `one_or_list` value: one value for all its entries, or a list of one each."""
    return any(isinstance(item, Discriminator) and item.discriminator is _one_or_each_tag for item in field.metadata)


def one_or_each(element: Any, most: int, noun: str) -> Any:
    """One `element` shared by every DOF (or motor), or a list with one each (its count checked by `Scenario`)."""
    return one_or_list(element, sized_list(element, most, noun))


_PER_DOF_NOUN = "values (one per DOF of the robot class)"
PerDof = one_or_each(FiniteFloat, MAX_DOFS, _PER_DOF_NOUN)
"""A finite float for every DOF, or a list with one per DOF of the robot class (x, y, z, roll, pitch, yaw for a
spatial robot)."""
PositivePerDof = one_or_each(PositiveFloat, MAX_DOFS, _PER_DOF_NOUN)
NonNegativePerDof = one_or_each(NonNegativeFloat, MAX_DOFS, _PER_DOF_NOUN)
_PER_MOTOR_NOUN = "values (one per motor, in cable order)"
PerMotor = one_or_each(FiniteFloat, MAX_CABLES, _PER_MOTOR_NOUN)
"""A finite float for every motor, or a list with one per motor in cable order."""
PositivePerMotor = one_or_each(PositiveFloat, MAX_CABLES, _PER_MOTOR_NOUN)
PrincipalInertia = fixed_list(PositiveFloat, 3, "principal inertias (Ixx, Iyy, Izz)")
"""(Ixx, Iyy, Izz), kg·m²."""


def broadcast(value: float | Sequence[float], count: int) -> tuple[float, ...]:
    """The `count` per-DOF (or per-motor) values of a `PerDof`/`PerMotor` field: a scalar is repeated."""
    if isinstance(value, (int, float)):
        return (float(value),) * count
    if len(value) != count:
        raise ValueError(f"expected a number or {count} numbers, got {len(value)}")
    return tuple(float(item) for item in value)


class FieldError(ValueError):
    """A validation failure located at `path` below the model being validated.

    Pydantic locates an error raised in a model validator at the model itself; the loader appends `path`
    so that the message names (and finds the line of) the offending field.
    """

    def __init__(self, path: tuple[str | int, ...], message: str) -> None:
        super().__init__(message)
        self.path = path


class Section(BaseModel):
    """Base of every scenario model, and of the study description files' models: frozen, and strict about
    unknown keys."""

    # `extra="forbid"` puts `additionalProperties: false` in the JSON Schema; the validator below gives
    # the friendlier message (closest valid key) for the same mistake.
    model_config = ConfigDict(extra="forbid", frozen=True)

    @model_validator(mode="before")
    @classmethod
    def _reject_unknown_keys(cls, data: Any) -> Any:
        if isinstance(data, Mapping):
            for key in data:
                if key not in cls.model_fields:
                    raise FieldError((key,), unknown_key_message(key, list(cls.model_fields)))
        return data


def unknown_key_message(key: object, valid_keys: list[str]) -> str:
    """`unknown key 'mas'; did you mean 'mass'? valid keys here: mass, inertia_scaling`."""
    close = difflib.get_close_matches(str(key), valid_keys, n=1)
    suggestion = f"; did you mean {close[0]!r}?" if close else ";"
    return f"unknown key {key!r}{suggestion} valid keys here: {', '.join(valid_keys)}"
