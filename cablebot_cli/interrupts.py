"""SIGINT and SIGTERM: a prompt, documented end of a command (exit 130 and 143), never a half-written output.

`handling_interrupts()` installs handlers that raise `Interrupted`. Two things would otherwise delay or lose it:

* The compiled kernel holds its threads in native code, and the thread that waits for it cannot run a Python
  signal handler until it returns. `run_interruptibly(work)` therefore runs long work in a worker thread while
  the main thread waits in short slices, so the handler runs within a fraction of a second. The abandoned work
  goes on in the background until the process ends (`abandoned_work()` tells `cli.main` to end it at once).
* An exception raised while h5py is in a callback (a weakref finalizer) is dropped, and Python prints it as
  "Exception ignored in ...". The handler therefore also records the signal, `raise_if_interrupted()` (called
  after each write) raises it again, and while the handlers are installed such a dropped `Interrupted` is not
  printed: the command's one line says what happened.
* A library that runs Python code from native code may wrap the handler's exception in its own: pydantic-core
  reports an `Interrupted` raised while it builds a model's validator as a `SchemaError`. Any exception that
  leaves `handling_interrupts()` after a signal arrived is therefore the interruption, raised as `Interrupted`.
"""

from __future__ import annotations

import signal
import sys
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import TypeVar

import typer

Result = TypeVar("Result")

EXIT_CODES = {signal.SIGINT: 130, signal.SIGTERM: 143}
"""Exit code of a command ended by each signal: 128 + the signal number, as shells report it."""
_WAIT_SLICE_S = 0.1
"""How long the main thread waits for the worker between chances to run a signal handler, s."""

_pending: signal.Signals | None = None
_deferring = False
_abandoned = False


class Interrupted(BaseException):
    """The command was interrupted by a signal. A BaseException, so that `except Exception` lets it through."""

    def __init__(self, signal_number: int) -> None:
        self.signal = signal.Signals(signal_number)
        super().__init__(f"interrupted by {self.signal.name}")

    @property
    def exit_code(self) -> int:
        return EXIT_CODES.get(self.signal, 128 + int(self.signal))


def _raise_interrupted(signal_number: int, _frame: object) -> None:
    global _pending
    _pending = signal.Signals(signal_number)
    if _deferring:
        return  # `interruptions_deferred` raises it when its block ends
    raise Interrupted(signal_number)


@contextmanager
def interruptions_deferred() -> Iterator[None]:
    """Hold back `Interrupted` inside the block (an output set's renames) and raise it when the block ends.

    Blocking the signals in the calling thread is not enough: the kernel delivers a process-directed signal to
    any thread that does not block it, and CPython then runs the handler in the main thread all the same.
    """
    global _deferring
    already_deferring = _deferring
    _deferring = True
    try:
        yield
    finally:
        _deferring = already_deferring
    if not already_deferring:
        raise_if_interrupted()


def _quiet_about_interruptions(default_hook: Callable) -> Callable:
    """An unraisable-exception hook that drops a recorded `Interrupted` silently and reports anything else."""

    def hook(unraisable: sys.UnraisableHookArgs) -> None:
        if not isinstance(unraisable.exc_value, Interrupted):
            default_hook(unraisable)

    return hook


@contextmanager
def handling_interrupts() -> Iterator[None]:
    """Raise `Interrupted` on SIGINT and SIGTERM inside the block (main thread only; a no-op elsewhere).

    An exception that ends the block after a signal arrived leaves it as that signal's `Interrupted`, except the
    exit a command chose after handling the signal itself (`typer.Exit`: a study that reported what it kept).
    """
    global _pending
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    _pending = None
    previous = {number: signal.signal(number, _raise_interrupted) for number in EXIT_CODES}
    previous_hook = sys.unraisablehook
    sys.unraisablehook = _quiet_about_interruptions(previous_hook)
    try:
        yield
    except Exception as error:
        if _pending is not None and not isinstance(error, typer.Exit):
            raise Interrupted(_pending) from error
        raise
    finally:
        sys.unraisablehook = previous_hook
        for number, handler in previous.items():
            signal.signal(number, handler)
        _pending = None  # a signal belongs to the command it ended, not to what the process does next


def raise_if_interrupted() -> None:
    """Raise `Interrupted` when a signal arrived whose exception something swallowed (h5py callbacks)."""
    if _pending is not None:
        raise Interrupted(_pending)


def abandoned_work() -> bool:
    """Whether an interruption left work running in a background thread (then the process must end at once)."""
    return _abandoned


def abandon_running_work() -> None:
    """Record that an interruption leaves work running in threads that cannot be stopped (a compiled kernel in a
    Dask worker thread), so that the command line ends the process at once instead of waiting for it."""
    global _abandoned
    _abandoned = True


def run_interruptibly(work: Callable[[], Result]) -> Result:
    """`work()` in a worker thread, waited for in short slices so that SIGINT/SIGTERM interrupt it promptly.

    From a thread other than the main thread (where no signal handler runs) it simply calls `work()`.
    """
    global _abandoned
    if threading.current_thread() is not threading.main_thread():
        return work()
    outcome: dict[str, object] = {}

    def target() -> None:
        try:
            outcome["value"] = work()
        except BaseException as error:  # handed to the main thread, re-raised there
            outcome["error"] = error

    worker = threading.Thread(target=target, name="cablebot-work", daemon=True)
    worker.start()
    try:
        while worker.is_alive():
            worker.join(_WAIT_SLICE_S)
    except Interrupted:
        _abandoned = True
        raise
    if "error" in outcome:
        raise outcome["error"]  # type: ignore[misc]
    raise_if_interrupted()
    return outcome["value"]  # type: ignore[return-value]
