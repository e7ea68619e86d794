"""One paragraph for a failed validation: the file, the line (or `--set`), the dotted field, expected and found."""

from __future__ import annotations

from collections.abc import Collection, Mapping, Sequence
from typing import Any, NamedTuple

from pydantic import ValidationError

from cablebot_cli.scenario.fields import ONE_OR_EACH_TAGS, FieldError
from cablebot_cli.scenario.origins import DataPath, Origins, dotted

_DISCRIMINATOR_KEYS = ("kind", "design")
_COMPARISONS = frozenset({"greater_than", "greater_than_equal", "less_than", "less_than_equal"})
_MAPPING_TYPES = frozenset({"model_type", "model_attributes_type", "dict_type"})
_LIST_TYPES = frozenset({"tuple_type", "list_type"})
_MISSING = object()
_KEY_STEP = "[key]"
"""What pydantic adds to a location when a mapping's key, rather than its value, is invalid."""


class _UnionTags(NamedTuple):
    """The union tags to leave out of a data path."""

    discriminator_keys: tuple[str, ...]
    """Keys whose value is the tag (`kind: circle`)."""
    names: frozenset[str]
    """Tags that callable discriminators choose: names no key of the data has."""


def validation_message(
    error: ValidationError,
    data: dict,
    origins: Origins,
    *,
    discriminator_keys: Collection[str] = (),
    tags: Collection[str] = (),
) -> str:
    """One paragraph for a failed validation: the first two problems, and how many more there are.

    `discriminator_keys` and `tags` name the union tags of models other than the scenario's (a study
    description's), left out of the field paths like the scenario's own (see `_data_path`).
    """
    union_tags = _UnionTags((*_DISCRIMINATOR_KEYS, *discriminator_keys), ONE_OR_EACH_TAGS | frozenset(tags))
    problems = [_problem(details, data, origins, union_tags) for details in error.errors() if not _is_echo(details)]
    message = problems[0] if len(problems) == 1 else f"{problems[0]}; also {problems[1]}"
    if len(problems) > 2:
        message += f" (and {len(problems) - 2} more)"
    return message


def _is_echo(details: Mapping[str, Any]) -> bool:
    """Whether an error only echoes item errors reported beside it.

    A list whose length was right (`exact_count` checked it) is "too short" after validation only because
    some of its items failed, and those failures are reported on their own.
    """
    if details["type"] != "too_short" or not isinstance(details.get("input"), (list, tuple)):
        return False
    return len(details["input"]) >= details["ctx"]["min_length"]


def _problem(details: Mapping[str, Any], data: dict, origins: Origins, union_tags: _UnionTags) -> str:
    """`file:line: field.path: expected ..., found ...` for one pydantic error."""
    path = _data_path(details["loc"], data, union_tags)
    cause = details.get("ctx", {}).get("error")
    if isinstance(cause, FieldError):
        path = (*path, *cause.path)  # already a data path: it holds no union tags
    if details["type"] in ("union_tag_invalid", "union_tag_not_found"):
        path = (*path, details["ctx"]["discriminator"].strip("'"))
    field_name = dotted(path) or "top level"
    return f"{origins.describe(path)}: {field_name}: {_expectation(details)}"


def _data_path(location: Sequence[str | int], data: Any, union_tags: _UnionTags) -> DataPath:
    """The path in the raw data of a pydantic error location, without the union tags pydantic inserts.

    A tagged union adds its tag to the location: the value of a discriminator key (`kind`/`design` for the
    trajectory, disturbance and gains sections), or a tag chosen by a callable discriminator, such as the
    `one_or_each` tags for a value that may be one or one each.
    """
    path: list[str | int] = []
    node = data
    tag_skipped_here = False
    for step in location:
        if step == _KEY_STEP:
            continue  # the key's own path names it, and finds its line
        if isinstance(node, dict):
            is_tag = (step in union_tags.names and step not in node) or any(
                node.get(key) == step for key in union_tags.discriminator_keys
            )
            if is_tag and not tag_skipped_here:
                tag_skipped_here = True
                continue
            node = node.get(step, _MISSING)
        elif step in union_tags.names:
            continue
        elif isinstance(node, list) and isinstance(step, int) and 0 <= step < len(node):
            node = node[step]
        else:
            node = _MISSING
        path.append(step)
        tag_skipped_here = False
    return tuple(path)


def _expectation(details: Mapping[str, Any]) -> str:
    """What a pydantic error expected and what it found, in the user's terms."""
    kind, context = details["type"], details.get("ctx", {})
    if kind == "missing":
        return "required field is missing"
    if kind == "union_tag_not_found":
        return "required field is missing (it selects the kind of section)"
    if kind == "value_error":
        return str(context["error"])
    if kind == "union_tag_invalid":
        return f"expected one of {context['expected_tags']}, found {context['tag']!r}"
    if kind == "too_short":
        return f"expected at least {context['min_length']} items, found {context['actual_length']}"
    if kind == "too_long":
        return f"expected at most {context['max_length']} items, found {context['actual_length']}"
    return f"{_expected(kind, details['msg'], context)}, found {describe_value(details.get('input'))}"


def _expected(kind: str, message: str, context: Mapping[str, Any]) -> str:
    """`expected ...` for a pydantic error of type `kind`, rephrasing its message ("Input should be ...")."""
    if kind in _MAPPING_TYPES:
        return "expected a mapping"
    if kind in _LIST_TYPES:
        return "expected a list"
    if kind == "string_pattern_mismatch":
        return f"expected a string matching {context['pattern']}"
    if kind.endswith("_parsing") or kind == "int_from_float":
        # "a valid integer, unable to parse string as an integer" or "..., got a number with a fractional part":
        # the rest only repeats what was found, which the message gives.
        message = message.partition(",")[0]
    qualifier = "a number " if kind in _COMPARISONS else ""
    return f"expected {qualifier}{message.removeprefix('Input should be ')}"


def describe_value(value: Any) -> str:
    """A short rendering of a raw YAML value for an error message."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return f"{str(value).lower()} (a boolean)"
    if isinstance(value, str):
        return f"{value!r} (a string)"
    if isinstance(value, int) and abs(value) >= 10**40:
        return f"an integer of {len(str(abs(value)))} digits (too large for a float)"
    if isinstance(value, (int, float)):
        return repr(value)
    if isinstance(value, list):
        return f"a list of {len(value)} item{'' if len(value) == 1 else 's'}"
    if isinstance(value, dict):
        return "a mapping"
    return repr(value)[:60]
