"""Small file helpers shared by the scenario, result, baseline and study modules: YAML reading, refusing to
overwrite (also where an interrupted study may resume), and atomic text writes."""

from __future__ import annotations

import os
import re
from collections.abc import Callable, Sequence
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


DEFAULT_NAME_MAX = 255
"""The longest file name (bytes) of the common file systems: assumed where the system does not say."""


def longest_file_name(directory: Path) -> int:
    """The longest file name (bytes) the file system of the existing `directory` allows."""
    try:
        return os.pathconf(directory, "PC_NAME_MAX")
    except (OSError, ValueError):
        return DEFAULT_NAME_MAX


def refuse_overlong_names(path: Path, what: str) -> None:
    """InputError naming the first component of `path` (a directory or the file name) longer than its file system
    allows (that of the deepest existing directory above it), `what` naming the path ("output", "result file"):
    every system call on such a path fails with "File name too long", whatever it asks."""
    directory = Path(path.anchor or ".")
    for component in path.parts[1:] if path.anchor else path.parts:
        limit = longest_file_name(directory)
        if len(os.fsencode(component)) > limit:
            shown = component if len(component) <= 24 else f"{component[:20]}…"
            raise InputError(
                f"{path}: path component {shown!r} of {len(component)} characters is longer than the file system "
                f"allows ({limit}); choose a shorter {what} path"
            )
        if os.path.isdir(directory / component):  # os.path.isdir, unlike Path.is_dir, says False for any failure
            directory = directory / component


def refuse_unless_regular_file(path: Path, noun: str) -> None:
    """InputError unless `path` is an existing regular file, saying what it is instead: a path with a name too
    long for its file system, nothing ("no such `noun`"), a directory, or another kind of file (a device, a pipe)."""
    refuse_overlong_names(path, noun)
    if not path.exists():
        raise InputError(f"{path}: no such {noun}")
    if path.is_dir():
        raise InputError(f"{path}: is a directory; expected a {noun} (.h5)")
    if not path.is_file():
        raise InputError(f"{path}: is not a regular file (a device or a pipe?); expected a {noun} (.h5)")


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


def refuse_colliding_outputs(outputs: Sequence[Path], inputs: Sequence[Path]) -> None:
    """InputError when two of the files a command writes are one file (`-o study.csv`, whose CSV twin is the
    study file itself), or when one of them is an input it reads (`-o` naming the sweep file)."""
    seen: dict[Path, Path] = {}
    for output in outputs:
        resolved = output.resolve()
        if resolved in seen:
            raise InputError(
                f"{output}: this output name makes two of the files written one file ({seen[resolved]} and "
                f"{output}); give the output a name ending in .h5"
            )
        seen[resolved] = output
    for source in inputs:
        resolved = source.resolve()
        if resolved in seen:
            raise InputError(
                f"{seen[resolved]}: this output would overwrite the input file {source}; choose another output path"
            )


def refuse_unless_resumable(
    outputs: Sequence[Path], progress: Path, *, resume: bool, force: bool, discard_progress: Callable[[], None],
    file_noun: str, run_noun: str, progress_holds: str, resuming_does: str,
) -> None:
    """Before a study computes anything: refuse, or discard what an interrupted run left, by what --resume and
    --force say. `outputs` are what the study writes, its file (a `file_noun` file, .h5) first; `progress` is
    the record an interrupted run leaves beside it, which holds `progress_holds` and from which resuming does
    `resuming_does`; `run_noun` names the whole run.

    * A record and --force without --resume: the record is discarded (`discard_progress`) and the run starts again.
    * A record without --resume: refused, naming both ways on.
    * No record, --resume, the study's file complete and no --force: refused, there is nothing to resume.
    * No record: existing outputs are refused unless --force.

    A path with a name too long for its file system is refused first (`refuse_overlong_names`).
    """
    target = outputs[0]
    refuse_overlong_names(target, f"{file_noun} file")
    if target.is_dir():
        raise InputError(f"{target}: is a directory; expected a {file_noun} file name (.h5)")
    if progress.exists() and force and not resume:
        discard_progress()
    if progress.exists() and not resume:
        raise InputError(
            f"{progress}: {progress_holds} to {target} exist; pass --resume to {resuming_does}, or --force to start again"
        )
    if not progress.exists():
        if resume and target.exists() and not force:
            raise InputError(f"{target}: the {run_noun} is complete, there is nothing to resume; pass --force to run it again")
        refuse_overwrite(outputs, force=force)
