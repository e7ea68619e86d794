"""Small file helpers shared by the scenario, result and baseline modules: YAML reading, refusing to overwrite,
and atomic text writes."""

from __future__ import annotations

import os
import re
from collections.abc import Sequence
from pathlib import Path

import yaml

from cablebot_cli.errors import InputError

StrPath = str | os.PathLike[str]


class NumberFriendlyYamlLoader(yaml.SafeLoader):
    """SafeLoader that also reads exponent floats without a dot (`1e-3`) as floats, as YAML 1.2 and people do;
    plain YAML 1.1 would read them as strings, which strict typing would then reject."""


NumberFriendlyYamlLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)[eE][-+]?[0-9]+$"),
    list("-+.0123456789"),
)


def temporary_path(target: Path) -> Path:
    """A hidden temporary file beside `target` (same directory, so the final rename is atomic)."""
    return target.with_name(f".{target.name}.tmp-{os.getpid()}")


def atomic_write_text(target: Path, text: str) -> None:
    """Write UTF-8 text to `target` through a temporary file and a rename; no temporary file survives."""
    target.parent.mkdir(parents=True, exist_ok=True)
    temporary = temporary_path(target)
    try:
        temporary.write_text(text, encoding="utf-8", newline="")
        os.replace(temporary, target)
    except BaseException:
        temporary.unlink(missing_ok=True)
        raise


def refuse_overwrite(paths: Sequence[Path], *, force: bool) -> None:
    """Raise InputError naming every path of `paths` that already exists, unless `force` is True."""
    existing = [str(path) for path in paths if path.exists()]
    if existing and not force:
        raise InputError(
            f"refusing to overwrite existing output: {', '.join(existing)}. "
            "Choose another output path or pass --force to replace it."
        )
