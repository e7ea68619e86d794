"""`load_scenario`: read a file, expand a robot preset, apply the `--set` overrides, and validate (which converts
a `frame: z_up` file to frame F, frames.py).

Every failure is a `ScenarioError` whose message is one short paragraph: the file, the line (or the `--set`
override responsible), the dotted field path, what was expected and what was found.
"""

from __future__ import annotations

import copy
import os
from collections.abc import Callable, Sequence
from functools import partial
from pathlib import Path

from pydantic import ValidationError

from cablebot_cli.presets import ROBOT_PRESETS
from cablebot_cli.input_kinds import SCENARIO, other_kind_message
from cablebot_cli.scenario.errors import ScenarioError
from cablebot_cli.scenario.frames import GIVEN_IN_FRAME_F, z_up_rule
from cablebot_cli.scenario.messages import describe_value, validation_message
from cablebot_cli.scenario.model import Scenario
from cablebot_cli.scenario.origins import DataPath, Origins
from cablebot_cli.scenario.overrides import apply_override
from cablebot_cli.scenario.yaml_reading import parse_yaml, read_input_text


def load_scenario(
    path: str | os.PathLike, overrides: Sequence[str] = (), on_note: Callable[[str], None] | None = None
) -> Scenario:
    """Read, resolve and validate a scenario file; raise `ScenarioError` on any problem.

    `overrides` are `path.to.field=VALUE` strings (`--set`), applied in order after a preset robot has been
    expanded, so they can change any field of it; VALUE is read as YAML (`2`, `[0, 0.7, 0]`, `null`) in the file's
    frame. `on_note`, when given, receives one line (`file:line: frame: ...`) when the file was converted from
    `frame: z_up` to frame F.
    """
    source = Path(path)
    return scenario_from_text(read_input_text(source), str(source), overrides, on_note)


def scenario_from_text(
    text: str, source: str, overrides: Sequence[str], on_note: Callable[[str], None] | None = None
) -> Scenario:
    """Validate scenario YAML `text` after applying `overrides`; `source` names it in every error."""
    data, key_lines = parse_yaml(text, source)
    if not isinstance(data, dict):
        raise ScenarioError(
            f"{source}: expected a mapping of sections (name, robot, controller, trajectory, ...) at the top level, "
            f"found {describe_value(data)}"
        )
    if (other_kind := other_kind_message(data, source, SCENARIO)) is not None:
        raise ScenarioError(other_kind)
    origins = Origins(source, key_lines)
    # Overrides applied after the last preset expansion wrote their paths in the file's frame.
    preset_overridden_from = 0 if _expand_robot_preset(data, origins) else None
    for override in overrides:
        origins.overrides.append((apply_override(data, override, source), override))
        if _expand_robot_preset(data, origins):
            preset_overridden_from = len(origins.overrides)
    given_in_frame_f = partial(_written_by_preset, origins, preset_overridden_from)
    try:
        scenario = Scenario.model_validate(data, context={GIVEN_IN_FRAME_F: given_in_frame_f})
    except ValidationError as error:
        raise ScenarioError(validation_message(error, data, origins)) from None
    if on_note is not None and data.get("frame") == "z_up":
        rule = z_up_rule(scenario.robot.frame_height)
        on_note(
            f"{origins.field(('frame',))}: z_up: converted to frame F (z down from the base plane): {rule}; "
            "every value printed or stored from here on is in F"
        )
    return scenario


def _written_by_preset(origins: Origins, overridden_from: int | None, path: DataPath) -> bool:
    """Whether the value at `path` is a robot preset's (frame F): the robot was a preset and no override applied
    after its expansion (`origins.overrides[overridden_from:]`) wrote the value."""
    if overridden_from is None or path[:1] != ("robot",):
        return False
    return not any(path[: len(written)] == written for written, _ in origins.overrides[overridden_from:])


def _expand_robot_preset(data: dict, origins: Origins) -> bool:
    """Replace a preset name under `robot` by a copy of the preset's explicit mapping; whether it did."""
    robot = data.get("robot")
    if not isinstance(robot, str):
        return False
    if robot not in ROBOT_PRESETS:
        raise ScenarioError(
            f"{origins.field(('robot',))}: unknown robot preset {robot!r}; expected a mapping or one of: "
            f"{', '.join(sorted(ROBOT_PRESETS))}"
        )
    data["robot"] = copy.deepcopy(ROBOT_PRESETS[robot])
    return True
