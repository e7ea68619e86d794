"""The sweep file: a pydantic model of it, and its expansion into validated points.

A sweep file names a base scenario and says which of its fields vary and how:

    name: circle_error_bound          # study name, used in the default output file name
    base: ../scenarios/icasbot_circle_dlcc.yaml   # relative to the sweep file
    set: {simulation.duration: 4.0, disturbance.kind: motor_torque}   # fixed overrides of the base, as `--set`
    command: dlcc                     # simulate (default) or dlcc, run at every point
    grid:                             # axes; several axes form their product, the last varying fastest
      - {field: limits.position_error, linspace: [0.01, 0.15, 15]}
      - zip:                          # fields that vary together, as one axis
          - {field: controller.gains.sliding_slope, values: [10, 20]}
          - {field: controller.gains.switching_gain, values: [100, 200]}
    random:                           # Monte Carlo (optional; crossed with the grid when both are given)
      samples: 500
      seed: 2026
      fields:
        disturbance.amplitude: {distribution: uniform, low: 0.0, high: 0.1}
    keep_recordings: none             # none (default), all, or a list of point indices
    batch_size: 8                     # most points per task (one kernel call)

Field paths are those of `--set` (`robot.platform.inertia.0`, `disturbance.amplitude`); a value is any finite
YAML value. The point count is checked against MAX_SWEEP_POINTS from the axes and samples alone, then every point
is validated as a scenario before anything runs (`expand_points`).

This module stays light (no numpy-heavy imports beyond the sampler, no dask, no numba).
"""

from __future__ import annotations

import copy
import functools
import hashlib
import itertools
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any, Literal, Union

import numpy as np
import yaml
from pydantic import Discriminator, Field, StrictStr, Tag, ValidationError, model_validator

from cablebot_cli.errors import InputError
from cablebot_cli.files import NumberFriendlyYamlLoader
from cablebot_cli.input_kinds import SWEEP, other_kind_message
from cablebot_cli.scenario import Scenario, load_scenario
from cablebot_cli.scenario.fields import (
    FieldError,
    FiniteFloat,
    NonNegativeFloat,
    PositiveFloat,
    Section,
    exact_count,
    one_or_list,
)
from cablebot_cli.scenario.messages import describe_value
from cablebot_cli.scenario.origins import DataPath
from cablebot_cli.studies.description_files import read_description_file, validate_description

FieldPath = Annotated[StrictStr, Field(pattern=r"^[A-Za-z0-9_]+(\.[A-Za-z0-9_]+)*$")]
"""A dotted field path of the scenario, as `--set` takes it."""
Spacing = Annotated[tuple[FiniteFloat, FiniteFloat, int], exact_count(3, "values [start, stop, count]")]
"""[start, stop, count] of an evenly or geometrically spaced axis (start and stop finite: numpy would spread NaN)."""
PAYLOAD_FIELD = "payload.mass"
"""The payload's mass [kg]: a `simulate` sweep runs its values as one batched kernel call; a DLCC search sets it
itself, so a `dlcc` sweep cannot vary it."""
MAX_SWEEP_POINTS = 100_000
"""Most points in one sweep (grid points × samples), checked before any point is expanded: each point is then
validated as a scenario and held in memory (about 1 ms and 14 kB per point, so some 2 min and 1.4 GB at the cap,
which a machine with a few GB of memory can hold; a larger study is split into several sweep files)."""

SPACING_DIGITS = 12
"""linspace and logspace values are rounded to this many significant digits, so that `linspace: [0.01, 0.15, 15]`
gives exactly 0.05 (and not 0.05000000000000001), the value a user would type."""


def refuse_non_finite(location: DataPath, value: Any) -> None:
    """Raise FieldError at the first NaN or ±inf inside the YAML value `value` (found at `location`).

    A point's values reach its scenario as `--set` text, where NaN and inf would be read back as strings; the
    scenario refuses them anyway, so they are refused here, where the message can say why.
    """
    if isinstance(value, float) and not math.isfinite(value):
        raise FieldError(
            location, f"{describe_value(value)} is not finite (NaN and inf are not allowed as scenario values)"
        )
    if isinstance(value, dict):
        items: Any = value.items()
    elif isinstance(value, list):
        items = enumerate(value)
    else:
        return
    for key, item in items:
        refuse_non_finite((*location, key), item)


class Axis(Section):
    """One grid axis: a field and its values, given as a list or as a linear or geometric spacing (of the values
    themselves: `logspace: [0.01, 1, 3]` gives 0.01, 0.1, 1)."""

    field: FieldPath = Field(description="Scenario field path, as --set takes it.")
    values: list[Any] | None = Field(None, description="The values, any YAML values.")
    linspace: Spacing | None = Field(None, description="[start, stop, count], evenly spaced.")
    logspace: Spacing | None = Field(
        None, description="[start, stop, count], geometrically spaced from start to stop (both > 0)."
    )

    @model_validator(mode="after")
    def _one_spacing(self) -> Axis:
        given = [name for name in ("values", "linspace", "logspace") if getattr(self, name) is not None]
        if len(given) != 1:
            raise ValueError(f"axis {self.field!r}: give exactly one of values, linspace, logspace (found {given or 'none'})")
        if self.values is not None and not self.values:
            raise ValueError(f"axis {self.field!r}: values is empty")
        spacing = self.linspace or self.logspace
        if spacing is not None and spacing[2] < 1:
            raise ValueError(f"axis {self.field!r}: the count must be at least 1")
        if self.logspace is not None and min(self.logspace[:2]) <= 0:
            raise ValueError(f"axis {self.field!r}: logspace start and stop must be > 0")
        return self

    @model_validator(mode="after")
    def _finite_values(self) -> Axis:
        refuse_non_finite(("values",), self.values or [])
        return self

    @property
    def count(self) -> int:
        """How many values the axis has, without computing a spacing's values."""
        return len(self.values) if self.values is not None else (self.linspace or self.logspace)[2]

    def points(self) -> list[Any]:
        """The axis values in order (floats for a spacing)."""
        if self.values is not None:
            return list(self.values)
        start, stop, count = self.linspace or self.logspace
        spaced = np.linspace(start, stop, count) if self.linspace else np.geomspace(start, stop, count)
        return [float(f"{value:.{SPACING_DIGITS}g}") for value in spaced]


class ZippedAxes(Section):
    """Several fields that vary together: one axis of the grid, their value lists of equal length."""

    zip: list[Axis] = Field(min_length=1, description="Axes whose values are taken together, point by point.")

    @model_validator(mode="after")
    def _equal_lengths(self) -> ZippedAxes:
        lengths = {axis.field: axis.count for axis in self.zip}
        if len(set(lengths.values())) > 1:
            raise ValueError(f"zipped axes must have equal lengths; found {lengths}")
        return self


class Uniform(Section):
    """Uniform on [low, high); low = high is allowed and draws low every time (as `std: 0` draws the mean)."""

    distribution: Literal["uniform"]
    low: FiniteFloat
    high: FiniteFloat

    @model_validator(mode="after")
    def _ordered_bounds(self) -> Uniform:
        if self.high < self.low:
            raise FieldError(
                ("high",), f"expected a number greater than or equal to low = {self.low}, found {self.high}"
            )
        if not math.isfinite(self.high - self.low):
            raise FieldError(("high",), f"high - low = {self.high} - ({self.low}) is beyond the float range; narrow it")
        return self

    def sample(self, generator: np.random.Generator, count: int) -> np.ndarray:
        return generator.uniform(self.low, self.high, count)


class Normal(Section):
    """N(mean, std²); `std: 0` draws the mean every time."""

    distribution: Literal["normal"]
    mean: FiniteFloat
    std: NonNegativeFloat

    def sample(self, generator: np.random.Generator, count: int) -> np.ndarray:
        return generator.normal(self.mean, self.std, count)


class LogNormal(Section):
    """exp(N(ln median, sigma²)): a positive quantity spread by a factor e^sigma around its median."""

    distribution: Literal["lognormal"]
    median: PositiveFloat
    sigma: NonNegativeFloat

    def sample(self, generator: np.random.Generator, count: int) -> np.ndarray:
        return generator.lognormal(math.log(self.median), self.sigma, count)


class Choice(Section):
    """One of `values`, with probabilities `weights` (normalised; default equal)."""

    distribution: Literal["choice"]
    values: list[Any] = Field(min_length=1)
    weights: list[NonNegativeFloat] | None = None

    @model_validator(mode="after")
    def _weights_match(self) -> Choice:
        # A sum beyond the float range would make every probability 0 or NaN, which numpy refuses.
        if self.weights is not None and (len(self.weights) != len(self.values) or not 0 < sum(self.weights) < math.inf):
            raise FieldError(
                ("weights",), "expected one non-negative number per value, not all zero, with a finite sum"
            )
        return self

    @model_validator(mode="after")
    def _finite_values(self) -> Choice:
        refuse_non_finite(("values",), self.values)
        return self

    def sample(self, generator: np.random.Generator, count: int) -> list[Any]:
        probabilities = None if self.weights is None else np.array(self.weights) / sum(self.weights)
        return [self.values[number] for number in generator.choice(len(self.values), count, p=probabilities)]


_DISTRIBUTION_KEY = "distribution"
Distribution = Annotated[Union[Uniform, Normal, LogNormal, Choice], Field(discriminator=_DISTRIBUTION_KEY)]


_AXIS_TAG, _ZIPPED_TAG = "one_axis", "zipped_axes"
GRID_ENTRY_TAGS = frozenset({_AXIS_TAG, _ZIPPED_TAG})
"""The tags of `GridEntry`'s branches, which pydantic puts in an error's location: names that no key of a sweep
file has, so that the message can leave them out of the field path (a key such as `zip` could not be told apart)."""


def _grid_entry_tag(entry: Any) -> str:
    """Which branch of `GridEntry` an entry is: pydantic asks with the file's mapping when it validates and with
    the model when it serialises, so both must give the branch that holds the entry."""
    return _ZIPPED_TAG if isinstance(entry, ZippedAxes) or (isinstance(entry, dict) and "zip" in entry) else _AXIS_TAG


GridEntry = Annotated[
    Union[Annotated[Axis, Tag(_AXIS_TAG)], Annotated[ZippedAxes, Tag(_ZIPPED_TAG)]],
    Discriminator(_grid_entry_tag),
]
"""A grid entry: one axis, or (with a `zip` key) several zipped ones."""
KeptRecordings = one_or_list(Literal["none", "all"], list[Annotated[int, Field(ge=0)]])
"""Which points keep their full recordings: none, all, or a list of point indices."""


class RandomSampling(Section):
    """Monte Carlo: `samples` points, each field drawn from its distribution by numpy's default generator
    seeded with `seed`, the fields drawn in file order (the same file gives the same points anywhere)."""

    samples: int = Field(ge=1)
    seed: int = Field(ge=0)
    fields: dict[FieldPath, Distribution] = Field(min_length=1)


class SweepDescription(Section):
    """The `sweep` file (see the module docstring)."""

    name: Annotated[StrictStr, Field(pattern=r"^[A-Za-z0-9_.-]+$")]
    description: StrictStr = ""
    base: StrictStr = Field(description="Base scenario file, relative to the sweep file.")
    set: dict[FieldPath, Any] = Field(default_factory=dict, description="Fixed overrides of the base scenario.")
    command: Literal["simulate", "dlcc"] = "simulate"
    grid: list[GridEntry] = Field(default_factory=list)
    random: RandomSampling | None = None
    keep_recordings: KeptRecordings = "none"
    batch_size: int = Field(8, ge=1, le=1024)

    @model_validator(mode="after")
    def _something_varies(self) -> SweepDescription:
        if not self.grid and self.random is None:
            raise ValueError("a sweep needs a grid, a random section, or both")
        fields = self.varied_fields()
        repeated = sorted({name for name in fields if fields.count(name) > 1})
        if repeated:
            raise ValueError(f"fields varied more than once: {', '.join(repeated)}")
        return self

    @model_validator(mode="after")
    def _finite_set(self) -> SweepDescription:
        refuse_non_finite(("set",), self.set)
        return self

    @model_validator(mode="after")
    def _payload_not_varied_by_dlcc(self) -> SweepDescription:
        if self.command == "dlcc" and PAYLOAD_FIELD in self.varied_fields():
            raise FieldError(
                self._where_varied(PAYLOAD_FIELD),
                f"{PAYLOAD_FIELD} has no effect under command: dlcc, whose search sets the payload itself (from "
                "dlcc.payload_min to dlcc.payload_max): vary it under command: simulate, or vary dlcc.payload_max",
            )
        return self

    @model_validator(mode="after")
    def _at_most_max_points(self) -> SweepDescription:
        count = self.point_count()
        if count > MAX_SWEEP_POINTS:
            factors = [" × ".join(str(size) for size in self.grid_shape()) + " grid points"] if self.grid else []
            factors += [f"{self.random.samples} samples"] if self.random else []
            remedies = ["fewer values (or a smaller count) on an axis"] if self.grid else []
            remedies += ["fewer samples"] if self.random else []
            raise FieldError(
                self._largest_factor(),
                f"{count} points ({' × '.join(factors)}); at most {MAX_SWEEP_POINTS}: use {' or '.join(remedies)}, "
                "or split the study into several sweep files",
            )
        return self

    def _where_varied(self, field: str) -> DataPath:
        """The location in the file of the key that varies `field`: its grid axis's `field`, or its random field."""
        for number, entry in enumerate(self.grid):
            if isinstance(entry, Axis) and entry.field == field:
                return ("grid", number, "field")
            if isinstance(entry, ZippedAxes):
                for inner, axis in enumerate(entry.zip):
                    if axis.field == field:
                        return ("grid", number, "zip", inner, "field")
        return ("random", "fields", field)

    def _largest_factor(self) -> DataPath:
        """The location of the largest factor of the point count: a grid entry, or random.samples."""
        shape = self.grid_shape()
        largest_axis = max(range(len(shape)), key=shape.__getitem__, default=None)
        if self.random is not None and (largest_axis is None or self.random.samples >= shape[largest_axis]):
            return ("random", "samples")
        return ("grid", largest_axis)

    @property
    def is_grid(self) -> bool:
        """A pure grid (no random part): its table reshapes to one dimension per axis."""
        return self.random is None

    def axis_groups(self) -> list[list[Axis]]:
        """The grid dimensions, each a list of the fields that vary along it (one, or several zipped)."""
        return [entry.zip if isinstance(entry, ZippedAxes) else [entry] for entry in self.grid]

    def grid_shape(self) -> tuple[int, ...]:
        """The number of values along each grid dimension."""
        return tuple(group[0].count for group in self.axis_groups())

    def point_count(self) -> int:
        """Grid points × random samples, counted without expanding either."""
        return math.prod(self.grid_shape()) * (self.random.samples if self.random else 1)

    def varied_fields(self) -> list[str]:
        """Every varied field path: grid axes in order, then the random fields."""
        return [axis.field for axis in _axes(self)] + list(self.random.fields if self.random else [])


def _axes(description: SweepDescription) -> list[Axis]:
    return [axis for entry in description.grid for axis in (entry.zip if isinstance(entry, ZippedAxes) else [entry])]


@dataclass(frozen=True)
class Point:
    """One point of a sweep: its 0-based index, the value of every varied field, and its validated scenario."""

    index: int
    values: dict[str, Any]
    scenario: Scenario

    @property
    def overrides(self) -> list[str]:
        """The point's `--set` overrides (the varied fields), applied after the sweep's fixed `set`."""
        return [override_text(field, value) for field, value in self.values.items()]


@dataclass(frozen=True)
class Sweep:
    """A sweep file read and expanded: the description, the resolved base scenario and every point."""

    path: Path
    description: SweepDescription
    text: str  # the sweep file as written (stored in the study file)
    base: Scenario  # the base scenario with the sweep's fixed `set` applied
    base_yaml: str  # its resolved YAML, what every point's scenario is built from
    points: list[Point]

    def fingerprint(self) -> str:
        """SHA-256 of what determines the table: the description and the resolved base scenario."""
        digest = hashlib.sha256(self.description.model_dump_json().encode("utf-8"))
        digest.update(self.base_yaml.encode("utf-8"))
        return digest.hexdigest()

    def kept(self, index: int) -> bool:
        """Whether point `index` keeps its full recordings."""
        keep = self.description.keep_recordings
        return keep == "all" or (isinstance(keep, list) and index in keep)


def override_text(field: str, value: Any) -> str:
    """`field=VALUE` with VALUE as JSON (valid YAML): floats as repr, so the scenario gets the exact value."""
    return f"{field}={_value_text(value)}"


def _value_text(value: Any) -> str:
    """VALUE as JSON, but a non-finite float (a draw beyond the float range) in YAML's spelling: JSON's NaN and
    Infinity read back as strings, and the scenario would say "found 'Infinity' (a string)", not "not finite"."""
    value = _plain(value)
    if isinstance(value, float) and not math.isfinite(value):
        return ".nan" if math.isnan(value) else ("-.inf" if value < 0 else ".inf")
    return json.dumps(value)


def _plain(value: Any) -> Any:
    """numpy scalars as Python ones (json and YAML take those)."""
    return value.item() if isinstance(value, np.generic) else value


def read_sweep(path: str | Path) -> Sweep:
    """Read a sweep file, load its base scenario and validate every point; InputError on any problem.

    The message names the sweep file, and for a bad point its index, its values and the offending field.
    """
    source = Path(path)
    sweep_file = read_description_file(source, "sweep file")
    data = sweep_file.data
    if not isinstance(data, dict):
        raise InputError(f"{source}: expected a mapping with name, base, command and grid or random")
    if (other_kind := other_kind_message(data, str(source), SWEEP)) is not None:
        raise InputError(other_kind)
    description = validate_description(
        SweepDescription, sweep_file, discriminator_keys=(_DISTRIBUTION_KEY,), tags=GRID_ENTRY_TAGS
    )
    base_path = (source.parent / description.base).resolve()
    fixed = [override_text(field, value) for field, value in description.set.items()]
    try:
        base = load_scenario(base_path, fixed)
    except InputError as error:
        raise InputError(f"{sweep_file.origins.describe(('base',))}: base scenario: {error}") from None
    if description.command == "dlcc" and base.dlcc is None:
        raise InputError(
            f"{sweep_file.origins.field(('command',))}: dlcc needs a base scenario with a dlcc section "
            "(add one with set: {dlcc.method: grid})"
        )
    base_yaml = base.to_yaml()
    points = expand_points(source, description, base_yaml)
    keep = description.keep_recordings
    if isinstance(keep, list) and any(index >= len(points) for index in keep):
        raise InputError(
            f"{sweep_file.origins.field(('keep_recordings',))}: point indices must be below "
            f"{len(points)} (found {max(keep)})"
        )
    return Sweep(
        path=source, description=description, text=sweep_file.text, base=base, base_yaml=base_yaml, points=points
    )


def point_values(description: SweepDescription) -> list[dict[str, Any]]:
    """The varied fields' values of every point, in point order: grid points in C order (last axis fastest),
    and for each grid point the random samples in order."""
    groups = description.axis_groups()
    per_dimension = [list(zip(*(axis.points() for axis in group))) for group in groups]
    grid_points: list[dict[str, Any]] = []
    for combination in itertools.product(*per_dimension):
        values: dict[str, Any] = {}
        for group, taken in zip(groups, combination):
            values.update({axis.field: value for axis, value in zip(group, taken)})
        grid_points.append(values)
    if description.random is None:
        return grid_points
    sampling = description.random
    generator = np.random.default_rng(sampling.seed)
    samples = {field: distribution.sample(generator, sampling.samples) for field, distribution in sampling.fields.items()}
    return [
        {**grid_point, **{field: _plain(drawn[number]) for field, drawn in samples.items()}}
        for grid_point in grid_points
        for number in range(sampling.samples)
    ]


def expand_points(source: Path, description: SweepDescription, base_yaml: str) -> list[Point]:
    """Every point with its validated scenario (`base_yaml` with the point's overrides); InputError naming the
    first bad point and field.

    The base is parsed once and each point's overrides set on a copy of it, as `--set` does; a point that fails
    is validated again through `Scenario.from_yaml`, whose message names the override and the field.
    """
    base_data = yaml.load(base_yaml, Loader=NumberFriendlyYamlLoader)
    points = []
    for index, values in enumerate(point_values(description)):
        overrides = [override_text(field, value) for field, value in values.items()]
        try:
            scenario = Scenario.model_validate(_with_overrides(base_data, values))
        except (ValidationError, _NotSettable):
            try:
                scenario = Scenario.from_yaml(base_yaml, "its scenario", overrides)
            except InputError as error:
                shown = ", ".join(f"{field} = {_short(value)}" for field, value in values.items())
                raise InputError(f"{source}: point {index} ({shown}) is invalid: {error}") from None
        points.append(Point(index=index, values=values, scenario=scenario))
    return points


class _NotSettable(Exception):
    """A field path that does not lead to a settable place in the scenario data."""


def _with_overrides(base_data: dict, values: dict[str, Any]) -> dict:
    """A copy of the scenario data with each `field: value` set as `--set field=VALUE` would (VALUE read back
    from its YAML text, so the types are those of the command line); absent or null sections become mappings."""
    data = copy.deepcopy(base_data)
    for field, value in values.items():
        container: Any = data
        keys = field.split(".")
        for position, key in enumerate(keys):
            if isinstance(container, list):
                if not (key.isdigit() and int(key) < len(container)):
                    raise _NotSettable(field)
                step: str | int = int(key)
            elif isinstance(container, dict):
                step = key
            else:
                raise _NotSettable(field)
            if position == len(keys) - 1:
                container[step] = copy.deepcopy(_command_line_value(_value_text(value)))
            else:
                if isinstance(container, dict) and container.get(step) is None:
                    container[step] = {}
                container = container[step]
    return data


@functools.lru_cache(maxsize=4096)
def _command_line_value(text: str) -> Any:
    """`text` read as `--set` reads VALUE: parsed once per distinct text (a grid's points repeat their axes'
    values; 512 parses were 0.15 s of a 256-point sweep's start). Callers copy it before they change it."""
    return yaml.load(text, Loader=NumberFriendlyYamlLoader)


def _short(value: Any) -> str:
    return f"{value:.6g}" if isinstance(value, float) else json.dumps(value)
