"""The `--set path.to.field=VALUE` overrides, applied to the raw scenario data before validation."""

from __future__ import annotations

from typing import Any

from cablebot_cli.scenario.errors import ScenarioError
from cablebot_cli.scenario.messages import describe_value
from cablebot_cli.scenario.origins import DataPath, dotted
from cablebot_cli.scenario.yaml_reading import parse_yaml


def apply_override(data: dict, override: str, source: str) -> DataPath:
    """Apply one `path.to.field=VALUE` override to `data` in place; return the data path it set."""
    keys, value = _parse_override(override, source)
    container: Any = data
    resolved: list[str | int] = []
    for position, key in enumerate(keys):
        if isinstance(container, list):
            step: str | int = _list_index(key, container, resolved, override, source)
        elif isinstance(container, dict):
            step = key
        else:
            raise ScenarioError(
                f"{source}: --set {override}: cannot set {key!r} inside {dotted(tuple(resolved))}, which is "
                f"{describe_value(container)}, not a mapping or a list"
            )
        resolved.append(step)
        if position == len(keys) - 1:
            container[step] = value
        else:
            # An absent (or null) section becomes a new mapping, so `--set dlcc.method=bisect` asks for a search.
            if isinstance(container, dict) and container.get(step) is None:
                container[step] = {}
            container = container[step]
    return tuple(resolved)


def _parse_override(override: str, source: str) -> tuple[list[str], Any]:
    """The dotted keys and the YAML value of `path.to.field=VALUE`."""
    path_text, separator, value_text = override.partition("=")
    keys = path_text.strip().split(".")
    if not separator or not all(keys):
        raise ScenarioError(
            f"{source}: --set {override}: expected PATH=VALUE with a dotted PATH, e.g. payload.mass=2.0"
        )
    try:
        value, _ = parse_yaml(value_text, "")
    except ScenarioError as error:
        problem = str(error).split(": ", 1)[-1].removeprefix("invalid YAML: ")
        raise ScenarioError(f"{source}: --set {override}: expected a YAML value after '=': {problem}") from None
    return keys, value


def _list_index(key: str, items: list, path: list, override: str, source: str) -> int:
    if key.isdigit() and int(key) < len(items):
        return int(key)
    raise ScenarioError(
        f"{source}: --set {override}: expected an index 0..{len(items) - 1} into {dotted(tuple(path))} "
        f"(a list of {len(items)} items), found {key!r}"
    )
