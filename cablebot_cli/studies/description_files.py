"""Reading a study description file (sweep, tune or map) the way a scenario file is read: hostile YAML is refused
(scenario/yaml_reading.py) and a validation error reads like a scenario's, `file:line: field.path: expected ...,
found ...` (scenario/messages.py)."""

from __future__ import annotations

from collections.abc import Collection
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TypeVar

from pydantic import BaseModel, ValidationError

from cablebot_cli.errors import InputError
from cablebot_cli.scenario.messages import validation_message
from cablebot_cli.scenario.origins import Origins
from cablebot_cli.scenario.yaml_reading import parse_yaml, read_input_text

ModelT = TypeVar("ModelT", bound=BaseModel)


@dataclass(frozen=True)
class DescriptionFile:
    """A description file as read: its text as written, its data, and where each value of the data is."""

    text: str
    data: Any
    origins: Origins


def read_description_file(source: Path, noun: str) -> DescriptionFile:
    """Read and parse the `noun` ("sweep file") at `source`; InputError naming the file (and the line) when it
    cannot be read or is not safe YAML."""
    text = read_input_text(source, noun)
    data, key_lines = parse_yaml(text, str(source))
    return DescriptionFile(text=text, data=data, origins=Origins(str(source), key_lines))


def validate_description(
    model: type[ModelT],
    description_file: DescriptionFile,
    *,
    discriminator_keys: Collection[str] = (),
    tags: Collection[str] = (),
) -> ModelT:
    """The file's data validated as `model`; InputError with the first problems, each named by line and field.

    `discriminator_keys` and `tags` are the model's union tags, which the field paths leave out (see
    `validation_message`).
    """
    try:
        return model.model_validate(description_file.data)
    except ValidationError as error:
        message = validation_message(
            error, description_file.data, description_file.origins, discriminator_keys=discriminator_keys, tags=tags
        )
        raise InputError(message) from None
