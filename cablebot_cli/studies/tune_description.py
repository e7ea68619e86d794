"""The tune file: a pydantic model of it, and its resolution against the base scenario.

A tune file names a base scenario with a `dlcc` section and the gain fields to search:

    name: p2p_eq24_tune                 # study name: results/<name>.tune.h5 by default
    base: ../scenarios/icasbot_p2p_eq24_dlcc.yaml   # relative to the tune file
    set: {dlcc.method: exact}           # fixed overrides of the base, as `--set` (optional)
    parameters:                         # the search space, one entry per searched value
      - name: q1_z                      # default: the first field
        fields: [controller.gains.position_weight.2]   # one field, or several tied to one value
        bounds: [0.01, 1000.0]
        scale: log                      # linear (default) or log
    objective:                          # maximise the DLCC of the scenario's dlcc section under its limits
      secondary: {figure: rms_position_error, payload: 2.0, weight: 1.0}   # optional, see Secondary
    budget: {evaluations: 200, wall_time: 600}   # at least one of them
    optimizer: {popsize: 8, mutation: [0.5, 1.0], recombination: 0.7, tol: 0.01}
    seed: 2026

Every searched field starts from its value in the base scenario (tied fields must start equal); the start and
both bounds of every parameter are validated as scenarios before anything runs, so a field that does not exist
or a bound the schema refuses exits with code 2 naming the tune file, the parameter and the field.

This module stays light (no dask, no numba).
"""

from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
import yaml
from pydantic import BaseModel, Field, StrictStr, model_validator
from pydantic.fields import FieldInfo

from cablebot_cli.errors import InputError
from cablebot_cli.files import NumberFriendlyYamlLoader
from cablebot_cli.input_kinds import TUNE, other_kind_message
from cablebot_cli.scenario import Scenario, load_scenario
from cablebot_cli.scenario.fields import (
    FieldError,
    FiniteFloat,
    NonNegativeFloat,
    PositiveFloat,
    Section,
    exact_count,
    one_or_list,
    takes_one_or_each,
    unknown_key_message,
)
from cablebot_cli.scenario.messages import describe_value
from cablebot_cli.scenario.origins import Origins
from cablebot_cli.studies.description import FieldPath, override_text, refuse_non_finite
from cablebot_cli.studies.description_files import read_description_file, validate_description

Interval = Annotated[tuple[float, float], exact_count(2, "values [low, high]")]
"""[low, high]."""
MutationConstant = Annotated[FiniteFloat, Field(ge=0, lt=2)]
"""A mutation constant in [0, 2), what scipy's differential_evolution accepts."""
Mutation = one_or_list(
    MutationConstant, Annotated[tuple[MutationConstant, MutationConstant], exact_count(2, "values [low, high]")]
)
"""scipy's mutation constant, or [low, high] for dithering."""


class Parameter(Section):
    """One searched value, written to every field in `fields` (tied), between `bounds`, searched on `scale`."""

    name: Annotated[StrictStr, Field(pattern=r"^[A-Za-z0-9_.-]+$")] | None = Field(
        None, description="Column name in the output (default: the first field)."
    )
    fields: list[FieldPath] = Field(min_length=1, description="Scenario field paths that take this value.")
    bounds: Interval = Field(description="[low, high] of the value, in the field's unit.")
    scale: Literal["linear", "log"] = Field("linear", description="Search on the value (linear) or its log10.")

    @model_validator(mode="after")
    def _ordered_bounds(self) -> Parameter:
        low, high = self.bounds
        if not (math.isfinite(low) and math.isfinite(high) and low < high):
            raise FieldError(("bounds",), f"expected finite values with low < high, found [{low}, {high}]")
        if self.scale == "log" and low <= 0:
            raise FieldError(("bounds",), f"a log scale needs bounds > 0, found low = {low}")
        if len(set(self.fields)) != len(self.fields):
            raise FieldError(("fields",), "a field is listed twice")
        return self

    @property
    def label(self) -> str:
        return self.name or self.fields[0]

    def to_search(self, value: float) -> float:
        """The optimiser's coordinate of a field value: the value, or its log10."""
        return math.log10(value) if self.scale == "log" else value

    def from_search(self, coordinate: float) -> float:
        """The field value of an optimiser coordinate."""
        return 10.0**coordinate if self.scale == "log" else coordinate

    def search_bounds(self) -> tuple[float, float]:
        return (self.to_search(self.bounds[0]), self.to_search(self.bounds[1]))


SECONDARY_FIGURES = ("rms_position_error", "max_position_error")


class Secondary(Section):
    """A secondary figure, minimised with weight `weight` [kg/m]: the optimiser minimises
    −DLCC + weight × figure, the figure [m] of one closed-loop run at `payload` [kg]. It separates gains of equal
    DLCC (e.g. a plateau at a static limit) by how closely they track."""

    figure: Literal["rms_position_error", "max_position_error"] = Field(
        description="RMS or maximum of ‖e_xyz‖ over the run, m."
    )
    payload: float = Field(ge=0, description="Payload of the run, kg.")
    weight: float = Field(1.0, ge=0, description="kg of DLCC one metre of the figure is worth, kg/m.")


class Objective(Section):
    """Maximise the DLCC of the base scenario's `dlcc` section under its `limits` (the only objective)."""

    maximise: Literal["dlcc"] = "dlcc"
    secondary: Secondary | None = None


class Budget(Section):
    """When the search stops: after `evaluations` (rounded down to whole generations, of which it must allow at
    least one; the start gains are evaluated on top of it) and/or after `wall_time` [s] (checked after each
    generation; a wall-time stop depends on the machine)."""

    evaluations: int | None = Field(None, ge=1)
    wall_time: PositiveFloat | None = Field(None, description="s")

    @model_validator(mode="after")
    def _some_budget(self) -> Budget:
        if self.evaluations is None and self.wall_time is None:
            raise ValueError("give evaluations, wall_time or both")
        return self


class Optimizer(Section):
    """scipy.optimize.differential_evolution settings (strategy best1bin, updating deferred, no polish)."""

    popsize: int = Field(10, ge=2, description="Population members per parameter (scipy's popsize).")
    mutation: Mutation = (0.5, 1.0)
    recombination: Annotated[FiniteFloat, Field(ge=0, le=1)] = 0.7
    tol: NonNegativeFloat = Field(0.01, description="Relative convergence tolerance of the population's costs.")

    @model_validator(mode="after")
    def _ordered_dither(self) -> Optimizer:
        if isinstance(self.mutation, tuple) and self.mutation[0] > self.mutation[1]:
            low, high = self.mutation
            raise FieldError(("mutation",), f"expected [low, high] with low <= high, found [{low}, {high}]")
        return self


class TuneDescription(Section):
    """The tune file (see the module docstring)."""

    name: Annotated[StrictStr, Field(pattern=r"^[A-Za-z0-9_.-]+$")]
    description: StrictStr = ""
    base: StrictStr = Field(description="Base scenario file (with a dlcc section), relative to the tune file.")
    set: dict[FieldPath, Any] = Field(default_factory=dict, description="Fixed overrides of the base scenario.")
    parameters: list[Parameter] = Field(min_length=1)
    objective: Objective = Objective()
    budget: Budget
    optimizer: Optimizer = Optimizer()
    seed: int = Field(ge=0)

    @model_validator(mode="after")
    def _distinct(self) -> TuneDescription:
        fields = [name for parameter in self.parameters for name in parameter.fields]
        repeated = sorted({name for name in fields if fields.count(name) > 1})
        if repeated:
            raise ValueError(f"fields searched more than once: {', '.join(repeated)}")
        labels = [parameter.label for parameter in self.parameters]
        if len(set(labels)) != len(labels):
            raise ValueError(f"parameter names must differ; found {labels}")
        return self

    @model_validator(mode="after")
    def _finite_set(self) -> TuneDescription:
        refuse_non_finite(("set",), self.set)
        return self

    @model_validator(mode="after")
    def _budget_fills_a_generation(self) -> TuneDescription:
        # scipy evaluates the whole first generation whatever maxiter says, so a smaller budget would be overrun.
        evaluations, size, parameters = self.budget.evaluations, self.population_size(), len(self.parameters)
        if evaluations is not None and evaluations < size:
            raise FieldError(
                ("budget", "evaluations"),
                f"{evaluations} evaluations do not fill one generation of {size} members (max(5, popsize "
                f"{self.optimizer.popsize} × {parameters} parameter{'' if parameters == 1 else 's'})); give at least "
                f"{size} (the start gains are one more evaluation, on top of the budget)",
            )
        return self

    def population_size(self) -> int:
        """Members of one generation: popsize × number of parameters, at least 5 (scipy's rule)."""
        return max(5, self.optimizer.popsize * len(self.parameters))

    def max_generations(self) -> int:
        """Generations after the initial one that the evaluation budget allows (scipy's maxiter)."""
        if self.budget.evaluations is None:
            return 100_000  # the wall time stops it
        return self.budget.evaluations // self.population_size() - 1


@dataclass(frozen=True)
class Tuning:
    """A tune file read and resolved: the description, the base scenario (fixed `set` applied), its resolved
    YAML, and the start value of every parameter (from the base scenario)."""

    path: Path
    description: TuneDescription
    text: str
    base: Scenario
    base_yaml: str
    start: tuple[float, ...]

    @property
    def parameters(self) -> list[Parameter]:
        return self.description.parameters

    def fingerprint(self) -> str:
        """SHA-256 of what determines every evaluation and the search path: description and base scenario."""
        digest = hashlib.sha256(self.description.model_dump_json().encode("utf-8"))
        digest.update(self.base_yaml.encode("utf-8"))
        return digest.hexdigest()

    def overrides(self, values: tuple[float, ...]) -> list[str]:
        """The `--set` overrides that put `values` (one per parameter, field units) into the base scenario."""
        return [
            override_text(name, float(value))
            for parameter, value in zip(self.parameters, values)
            for name in parameter.fields
        ]

    def start_coordinates(self) -> np.ndarray:
        return np.array([parameter.to_search(value) for parameter, value in zip(self.parameters, self.start)])

    def values_of(self, coordinates: np.ndarray) -> tuple[float, ...]:
        """Field values of an optimiser vector, clipped into the bounds (scipy keeps them inside; 10**log10 may
        round just outside)."""
        return tuple(
            float(min(max(parameter.from_search(float(coordinate)), parameter.bounds[0]), parameter.bounds[1]))
            for parameter, coordinate in zip(self.parameters, coordinates)
        )


def read_tune(path: str | Path) -> Tuning:
    """Read a tune file, load its base scenario and check every parameter; InputError on any problem, naming
    the tune file, the parameter and the field."""
    source = Path(path)
    tune_file = read_description_file(source, "tune file")
    data = tune_file.data
    if not isinstance(data, dict):
        raise InputError(f"{source}: expected a mapping with name, base, parameters, budget and seed")
    if (other_kind := other_kind_message(data, str(source), TUNE)) is not None:
        raise InputError(other_kind)
    description = validate_description(TuneDescription, tune_file)
    fixed = [override_text(name, value) for name, value in description.set.items()]
    try:
        base = load_scenario((source.parent / description.base).resolve(), fixed)
    except InputError as error:
        raise InputError(f"{tune_file.origins.describe(('base',))}: base scenario: {error}") from None
    if base.dlcc is None:
        raise InputError(
            f"{tune_file.origins.field(('base',))}: the scenario has no dlcc section, which the objective needs "
            "(add one with set: {dlcc.method: grid})"
        )
    base_yaml = base.to_yaml()
    base_data = yaml.load(base_yaml, Loader=NumberFriendlyYamlLoader)
    start = tuple(
        _start_value(tune_file.origins, number, parameter, base, base_data)
        for number, parameter in enumerate(description.parameters)
    )
    tuning = Tuning(
        path=source, description=description, text=tune_file.text, base=base, base_yaml=base_yaml, start=start
    )
    _check_bounds(tuning, tune_file.origins)
    return tuning


def _start_value(origins: Origins, number: int, parameter: Parameter, base: Scenario, base_data: dict) -> float:
    """The base scenario's value of the parameter's fields (equal for tied fields), inside the bounds (an error
    names the parameter's line of the tune file, `origins`); `base_data` is `base` as YAML data."""
    where = f"{origins.describe(('parameters', number))}: parameters.{number} ({parameter.label})"
    values = []
    for name in parameter.fields:
        value = _lookup(base_data, name)
        if not _is_number(value):
            raise InputError(f"{where}: field {name}: {_why_not_a_number(base, name)}")
        values.append(float(value))
    if len(set(values)) > 1:
        raise InputError(
            f"{where}: tied fields start from different values "
            f"({', '.join(f'{name} = {value:g}' for name, value in zip(parameter.fields, values))}); make them equal in set:"
        )
    low, high = parameter.bounds
    if not low <= values[0] <= high:
        raise InputError(
            f"{where}: bounds: the start value {values[0]:g} (field {parameter.fields[0]}) is outside [{low:g}, {high:g}]"
        )
    return values[0]


def _lookup(data: Any, name: str) -> Any:
    """The value at a dotted field path of scenario data, or None when there is none."""
    for key in name.split("."):
        if isinstance(data, dict):
            data = data.get(key)
        elif isinstance(data, list) and key.isdigit() and int(key) < len(data):
            data = data[int(key)]
        else:
            return None
    return data


def _is_number(value: Any) -> bool:
    """Whether a scenario value is a number (a boolean is not)."""
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _why_not_a_number(base: Scenario, name: str) -> str:
    """Why the dotted field path `name` does not lead to a number of the base scenario, walked on its models so
    that an unknown key is named with the closest valid one, as a sweep's point or `--set` names it."""
    node: Any = base
    field: FieldInfo | None = None  # the model field `node` is, when it is one (not an item of a list)
    keys = name.split(".")
    for position, key in enumerate(keys):
        walked = ".".join(keys[:position])
        if isinstance(node, BaseModel):
            fields = type(node).model_fields
            if key not in fields:
                return unknown_key_message(key, list(fields))
            node, field = getattr(node, key), fields[key]
        elif isinstance(node, tuple):
            if not (key.isdigit() and int(key) < len(node)):
                return (
                    f"expected an index 0..{len(node) - 1} into {walked} (a list of {len(node)} items), found {key!r}"
                )
            node, field = node[int(key)], None
        elif _is_number(node) and key.isdigit() and field is not None and takes_one_or_each(field):
            return (
                f"{walked} is one number ({node:g}) for all its entries (one per DOF, motor or cable), so it has no "
                f"entry .{key}: search the whole field {walked}, or give one value per entry in set:"
            )
        else:
            return f"{walked} is {describe_value(node)}, which has no key {key!r}"
    if node is None:
        return "expected a number in the base scenario, found null (give the field a value in set:)"
    if isinstance(node, tuple):
        return (
            f"expected a number in the base scenario, found a list of {len(node)} items: search one entry "
            f"({name}.0 to {name}.{len(node) - 1})"
        )
    return f"expected a number in the base scenario, found {describe_value(node)}"


def _check_bounds(tuning: Tuning, origins: Origins) -> None:
    """Each parameter at each bound (the others at their start) is a valid scenario for the schema (an error
    names the parameter's line of the tune file, `origins`)."""
    for number, parameter in enumerate(tuning.parameters):
        for bound in parameter.bounds:
            values = list(tuning.start)
            values[number] = bound
            try:
                Scenario.from_yaml(tuning.base_yaml, "the base scenario", tuning.overrides(tuple(values)))
            except InputError as error:
                raise InputError(
                    f"{origins.describe(('parameters', number, 'bounds'))}: parameters.{number} ({parameter.label}): "
                    f"bounds: {bound:g} is not a valid value: {error}"
                ) from None
