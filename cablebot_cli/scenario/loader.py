"""`load_scenario`: read a file, expand a robot preset, apply the `--set` overrides, and validate.

Every failure is a `ScenarioError` whose message is one short paragraph: the file, the line (or the `--set`
override responsible), the dotted field path, what was expected and what was found.
"""

from __future__ import annotations

import copy
import os
from collections.abc import Sequence
from pathlib import Path

from pydantic import ValidationError

from cablebot_cli.presets import ROBOT_PRESETS
from cablebot_cli.scenario.errors import ScenarioError
from cablebot_cli.scenario.messages import describe_value, validation_message
from cablebot_cli.scenario.model import Scenario
from cablebot_cli.scenario.origins import Origins
from cablebot_cli.scenario.overrides import apply_override
from cablebot_cli.scenario.yaml_reading import parse_yaml, read_scenario_text


def load_scenario(path: str | os.PathLike, overrides: Sequence[str] = ()) -> Scenario:
    """Read, resolve and validate a scenario file; raise `ScenarioError` on any problem.

    `overrides` are `path.to.field=VALUE` strings (`--set`), applied in order after a preset robot has been
    expanded, so they can change any field of it; VALUE is read as YAML (`2`, `[0, 0.7, 0]`, `null`).
    """
    source = Path(path)
    return scenario_from_text(read_scenario_text(source), str(source), overrides)


def scenario_from_text(text: str, source: str, overrides: Sequence[str]) -> Scenario:
    """Validate scenario YAML `text` after applying `overrides`; `source` names it in every error."""
    data, key_lines = parse_yaml(text, source)
    if not isinstance(data, dict):
        raise ScenarioError(
            f"{source}: expected a mapping of sections (name, robot, controller, trajectory, ...) at the top level, "
            f"found {describe_value(data)}"
        )
    origins = Origins(source, key_lines)
    _expand_robot_preset(data, origins)
    for override in overrides:
        origins.overrides.append((apply_override(data, override, source), override))
        _expand_robot_preset(data, origins)
    try:
        return Scenario.model_validate(data)
    except ValidationError as error:
        raise ScenarioError(validation_message(error, data, origins)) from None


def _expand_robot_preset(data: dict, origins: Origins) -> None:
    """Replace a preset name under `robot` by a copy of the preset's explicit mapping."""
    robot = data.get("robot")
    if not isinstance(robot, str):
        return
    if robot not in ROBOT_PRESETS:
        raise ScenarioError(
            f"{origins.describe(('robot',))}: robot: unknown robot preset {robot!r}; expected a mapping or one of: "
            f"{', '.join(sorted(ROBOT_PRESETS))}"
        )
    data["robot"] = copy.deepcopy(ROBOT_PRESETS[robot])
