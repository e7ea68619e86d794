"""Output sets: every file a command writes (HDF5, summary tables, figures, CSV) appears as one unit, or not at all.

A command stages its files in a private directory beside the targets, `.cablebot-tmp-<pid>-<random>/`, and then
commits them:

1. it takes an exclusive `flock` on the targets' directory, so that no other cablebot writer checks or renames
   in that directory at the same time;
2. without `force`, if any target exists, it refuses (InputError) and touches nothing;
3. it writes `COMMIT` (the list of staged files) into the staging directory, renames every staged file onto its
   target, the `.h5` files last, and removes the staging directory.

SIGINT and SIGTERM are blocked during step 3, so an interruption finishes the renames first. A process killed
outright (SIGKILL, a crash) leaves its staging directory behind; the next cablebot writer in that directory
finds it (its PID is no longer alive) and removes it, or, when it holds a `COMMIT` list, completes the renames
(roll forward), so the set is again complete. The HDF5 file is renamed last: a reader that finds the new HDF5
file finds the new tables beside it.
"""

from __future__ import annotations

import errno
import fcntl
import os
import re
import shutil
import signal
import tempfile
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from types import TracebackType

from cablebot_cli.errors import InputError
from cablebot_cli.files import longest_file_name, refuse_overlong_names
from cablebot_cli.interrupts import interruptions_deferred

STAGING_PREFIX = ".cablebot-tmp-"
"""Name prefix of a staging directory: `.cablebot-tmp-<pid>-<random>`."""
_STAGING_PATTERN = re.compile(r"^\.cablebot-tmp-(\d+)-")
_LEGACY_TEMPORARY_PATTERN = re.compile(r"^\..+\.tmp-(\d+)$")
"""Temporary files of earlier versions (`.NAME.tmp-PID`), removed like staging directories of dead processes."""
_COMMIT_LIST = "COMMIT"
_BLOCKED_SIGNALS = {signal.SIGINT, signal.SIGTERM}
_commits_in_this_process = 0


def commit_count() -> int:
    """How many output sets this process has committed (lets the CLI say whether an interrupted command wrote)."""
    return _commits_in_this_process


def _process_alive(pid: int) -> bool:
    """Whether a process with this PID exists (on this machine)."""
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True  # it exists, owned by someone else
    return True


@contextmanager
def directory_lock(directory: Path) -> Iterator[None]:
    """Hold an exclusive advisory lock on `directory` (flock on the directory itself: no lock file to leave)."""
    descriptor = os.open(directory, os.O_RDONLY | os.O_DIRECTORY)
    try:
        fcntl.flock(descriptor, fcntl.LOCK_EX)
        yield
    finally:
        os.close(descriptor)  # closing releases the lock


@contextmanager
def signals_deferred() -> Iterator[None]:
    """Block SIGINT and SIGTERM in this thread, and hold back the `Interrupted` a signal that reached another
    thread raises (`interrupts.interruptions_deferred`); a signal sent meanwhile takes effect when the block ends."""
    previous = signal.pthread_sigmask(signal.SIG_BLOCK, _BLOCKED_SIGNALS)
    try:
        with interruptions_deferred():
            yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, previous)


def _staged_files(staging: Path) -> list[Path]:
    """Files under `staging` (relative paths), `.h5` files last, so the HDF5 file is the last to appear."""
    files = [path.relative_to(staging) for path in staging.rglob("*") if path.is_file() and path.name != _COMMIT_LIST]
    return sorted(files, key=lambda path: (path.suffix == ".h5", str(path)))


def _rename_into_place(staging: Path, directory: Path, files: Sequence[Path]) -> None:
    """Rename each staged file onto its target in `directory` (creating subdirectories), then drop `staging`."""
    for relative in files:
        source = staging / relative
        if not source.exists():
            continue  # already renamed before an interruption (roll forward)
        target = directory / relative
        target.parent.mkdir(parents=True, exist_ok=True)
        os.replace(source, target)
    shutil.rmtree(staging, ignore_errors=True)


def clean_debris(directory: Path) -> None:
    """Finish or remove what dead cablebot writers left in `directory`. Call it holding `directory_lock`.

    A staging directory with a `COMMIT` list is rolled forward (its commit was under way); one without is
    removed; so are temporary files of earlier versions whose process is gone.
    """
    try:
        entries = list(directory.iterdir())
    except OSError:
        return
    for entry in entries:
        staging = _STAGING_PATTERN.match(entry.name)
        legacy = _LEGACY_TEMPORARY_PATTERN.match(entry.name)
        if staging and entry.is_dir() and not _process_alive(int(staging.group(1))):
            commit_list = entry / _COMMIT_LIST
            if commit_list.is_file():
                files = [Path(line) for line in commit_list.read_text(encoding="utf-8").splitlines() if line]
                _rename_into_place(entry, directory, files)
            else:
                shutil.rmtree(entry, ignore_errors=True)
        elif legacy and entry.is_file() and not _process_alive(int(legacy.group(1))):
            entry.unlink(missing_ok=True)


def _existing_ancestor(path: Path) -> Path:
    for candidate in (path, *path.parents):
        if candidate.exists():
            return candidate
    return Path(".")


def check_output_directory(directory: Path, names: Sequence[str], *, what: str = "output") -> None:
    """Refuse (InputError) an output directory that cannot hold `names`: a path with a name too long for its file
    system, a path through a file, a directory that cannot be created or written, or a file name too long for its
    file system. Creates nothing."""
    refuse_overlong_names(directory, what)
    ancestor = _existing_ancestor(directory)
    if not ancestor.is_dir():
        raise InputError(f"{directory}: {ancestor} is a file, not a directory; cannot write the {what} there")
    if not os.access(ancestor, os.W_OK | os.X_OK):
        verb = "write into" if ancestor == directory else f"create {directory} in"
        raise InputError(f"{directory}: cannot {verb} {ancestor} (permission denied); choose another {what} path")
    limit = longest_file_name(ancestor)
    for name in names:
        if len(name.encode("utf-8", "surrogateescape")) > limit:
            raise InputError(
                f"{directory / name}: file name of {len(name)} characters is longer than the file system allows "
                f"({limit}); choose a shorter output name (or a shorter scenario `name`)"
            )


def refuse_file_as_directory(directory: Path, purpose: str) -> None:
    """Refuse (InputError) an output directory for `purpose` ("the figures") that is a file, or whose path has a
    name too long for its file system; a directory that does not exist yet is fine."""
    refuse_overlong_names(directory, "output")
    if directory.exists() and not directory.is_dir():
        raise InputError(f"{directory}: is a file; expected a directory for {purpose}")


def refuse_existing(targets: Sequence[Path], *, force: bool) -> None:
    """InputError naming every target that is a directory, or that exists when `force` is False."""
    directories = [str(path) for path in targets if path.is_dir()]
    if directories:
        raise InputError(f"{', '.join(directories)}: is a directory; expected an output file name")
    existing = [str(path) for path in targets if path.exists()]
    if existing and not force:
        raise InputError(
            f"refusing to overwrite existing output: {', '.join(existing)}. "
            "Choose another output path or pass --force to replace it."
        )


class OutputSet:
    """A set of output files in one directory, staged privately and committed as one unit (module docstring).

    Use as a context manager::

        with OutputSet(directory, expected=[h5_path, csv_path], force=False) as output:
            write_h5(output.staged(h5_path))   # any file under output.staging appears in `directory` on commit
        # committed here; on an exception (or an interruption) the staging directory is removed instead

    `expected` are the targets known before the work starts: they are checked up front (so a refusal costs no
    computation) and again, under the lock, for every file actually staged.
    """

    def __init__(self, directory: Path, *, expected: Sequence[Path] = (), force: bool = False) -> None:
        self.directory = Path(directory)
        self.expected = [Path(path) for path in expected]
        self.force = force
        self.staging: Path | None = None
        self.committed: list[Path] = []
        self._created: list[Path] = []  # directories __enter__ created, removed again by `discard`

    def _relative(self, target: Path) -> Path:
        """`target` relative to the set's directory (ValueError when it lies elsewhere)."""
        return Path(target).absolute().relative_to(self.directory.absolute())

    def check(self) -> None:
        """The up-front checks: a writable directory, names that fit, no existing target unless `force`."""
        names = [self._relative(path).parts[0] for path in self.expected]
        check_output_directory(self.directory, names)
        refuse_existing(self.expected, force=self.force)

    def __enter__(self) -> OutputSet:
        self.check()
        self._created = [path for path in (self.directory, *self.directory.parents) if not path.exists()]
        try:
            self.directory.mkdir(parents=True, exist_ok=True)
        except OSError as error:
            raise InputError(f"{self.directory}: cannot create the output directory: {error.strerror}") from None
        with directory_lock(self.directory):
            clean_debris(self.directory)
        try:
            self.staging = Path(tempfile.mkdtemp(prefix=f"{STAGING_PREFIX}{os.getpid()}-", dir=self.directory))
        except OSError as error:
            # Where the permission bits allow it but the file system does not (a pseudo or read-only one, as root).
            self.discard()
            raise InputError(
                f"{self.directory}: cannot write the output files there ({error.strerror}); choose another output path"
            ) from None
        return self

    def staged(self, target: Path) -> Path:
        """Where to write `target` (a path in `directory`) until the commit; parent directories are created."""
        assert self.staging is not None, "OutputSet.staged outside its `with` block"
        path = self.staging / self._relative(target)
        path.parent.mkdir(parents=True, exist_ok=True)
        return path

    def commit(self) -> list[Path]:
        """Rename the staged files into place as one unit (module docstring); return the targets written."""
        global _commits_in_this_process
        assert self.staging is not None
        files = _staged_files(self.staging)
        targets = [self.directory / relative for relative in files]
        with directory_lock(self.directory), signals_deferred():
            clean_debris(self.directory)
            refuse_existing(targets, force=self.force)
            (self.staging / _COMMIT_LIST).write_text("".join(f"{path}\n" for path in files), encoding="utf-8")
            _rename_into_place(self.staging, self.directory, files)
            # Still inside the block: a signal deferred until its end must find the commit recorded.
            _commits_in_this_process += 1
            self.staging = None
            self.committed = targets
        return targets

    def discard(self) -> None:
        """Remove the staging directory and everything in it (the targets are untouched)."""
        if self.staging is not None:
            shutil.rmtree(self.staging, ignore_errors=True)
            self.staging = None
        for directory in self._created:  # innermost first; only if still empty (another writer may use it)
            try:
                directory.rmdir()
            except OSError:
                break

    def __exit__(
        self, kind: type[BaseException] | None, error: BaseException | None, traceback: TracebackType | None
    ) -> None:
        if kind is not None:
            self.discard()
            return
        try:
            self.commit()
        except OSError as failure:
            self.discard()
            if failure.errno in (errno.ENOSPC, errno.EDQUOT, errno.EACCES, errno.EROFS, errno.EPERM):
                raise InputError(f"{self.directory}: cannot write the output: {failure.strerror}") from None
            raise
        except BaseException:
            self.discard()
            raise
