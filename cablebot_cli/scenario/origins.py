"""Where a value of the raw scenario data is: its path, the dotted name of the path, and its line or `--set`."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Union

DataPath = tuple[Union[str, int], ...]


def dotted(path: DataPath) -> str:
    """`robot.cables[0].base_point` for ('robot', 'cables', 0, 'base_point')."""
    text = ""
    for step in path:
        text += f"[{step}]" if isinstance(step, int) else (f".{step}" if text else str(step))
    return text


@dataclass
class Origins:
    """Where each part of the raw data came from: a line of the file, or a `--set` override."""

    source: str
    key_lines: dict[DataPath, int]
    overrides: list[tuple[DataPath, str]] = field(default_factory=list)

    def field(self, path: DataPath) -> str:
        """`file:line: robot.cables[0]`, how an error about the value at `path` begins."""
        return f"{self.describe(path)}: {dotted(path)}"

    def describe(self, path: DataPath) -> str:
        """`file:line` for `path`, or `file (--set ...)` when an override wrote it."""
        for override_path, override in reversed(self.overrides):
            if path[: len(override_path)] == override_path:
                return f"{self.source} (--set {override})"
        prefixes = (path[:length] for length in range(len(path), 0, -1))
        line = next((self.key_lines[prefix] for prefix in prefixes if prefix in self.key_lines), None)
        where = self.source if line is None else f"{self.source}:{line}"
        below = [override for override_path, override in self.overrides if override_path[: len(path)] == path]
        return f"{where} (after --set {below[-1]})" if below else where
