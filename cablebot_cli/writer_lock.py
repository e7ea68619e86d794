"""One writer per study output: a study (`sweep`, `tune`) that runs for minutes or hours writes its progress
beside its output as it goes, and a second run to the same output would interleave its progress with the
first's. `exclusive_writer` holds an exclusive `flock` on a hidden lock file beside the output for the whole
run, so the second run is refused at its start instead of failing halfway.

The lock file, `.<output name>.lock`, is removed when the run ends; a killed run leaves it, unlocked (the
kernel releases a dead process's locks), and the next run takes it over. `study_outputs` is what a study holds:
the checks of its output names, then the lock.
"""

from __future__ import annotations

import fcntl
import os
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path

from cablebot_cli.errors import InputError
from cablebot_cli.files import refuse_colliding_outputs
from cablebot_cli.output_set import check_output_directory


def lock_path(target: Path) -> Path:
    """The lock file of the output `target`: `.<name>.lock` beside it."""
    return target.with_name(f".{target.name}.lock")


@contextmanager
def study_outputs(
    outputs: Sequence[Path], progress: Path, *, inputs: Sequence[Path], command: str, what: str
) -> Iterator[None]:
    """Hold the outputs of a study (`cablebot <command>`: its `what` file first, then the files beside it) for the
    block: InputError first when their directory cannot hold them or the record of its `progress` (names too long,
    a path through a file), when two of them are one file or one is an input it reads, and then while another
    process writes them (`exclusive_writer`)."""
    target = outputs[0]
    names = [path.name for path in (*outputs, progress, lock_path(target))]
    check_output_directory(target.parent, names, what=what)
    refuse_colliding_outputs(outputs, inputs)
    with exclusive_writer(target, command=command):
        yield


@contextmanager
def exclusive_writer(target: Path, *, command: str) -> Iterator[None]:
    """Hold the lock of the output `target` while the block runs; InputError at once when another process
    (a `cablebot <command>` writing the same output) holds it. Creates the output's directory when it is missing
    and removes it again at the end when it is still empty (nothing was written)."""
    directory = target.parent
    created = [path for path in (directory, *directory.parents) if not path.exists()]
    try:
        directory.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise InputError(f"{directory}: cannot create the output directory: {error.strerror}") from None
    try:
        descriptor = _locked_descriptor(lock_path(target), target, command)
        try:
            yield
        finally:
            lock_path(target).unlink(missing_ok=True)  # still ours: no one else can have replaced it
            os.close(descriptor)
    finally:
        for path in created:  # innermost first; only while empty
            try:
                path.rmdir()
            except OSError:
                break


def _locked_descriptor(path: Path, target: Path, command: str) -> int:
    """Open and lock `path`. A holder that ends removes the file it locked, so a lock taken on a file that is no
    longer at `path` is given up and taken again on the file that is."""
    while True:
        try:
            descriptor = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
        except OSError as error:
            raise InputError(f"{path}: cannot create the output's lock file: {error.strerror}") from None
        try:
            fcntl.flock(descriptor, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(descriptor)
            raise InputError(
                f"{target}: another `cablebot {command}` is writing this output now; wait for it to end (then "
                "--resume continues it if it was interrupted) or choose another output path"
            ) from None
        try:
            current = os.stat(path)
        except FileNotFoundError:
            current = None
        held = os.fstat(descriptor)
        if current is not None and (current.st_ino, current.st_dev) == (held.st_ino, held.st_dev):
            return descriptor
        os.close(descriptor)
