"""The first run's kernel compile, overlapped with the checks that come before the run.

The first run of a robot size compiles its kernel (jit.py: 10–30 s), and before it the command's checks compile
the start pose's kinematics and statics (3–15 s) in the same process, one after the other. On a machine with a
second core `compile_ahead(scenario)` compiles the kernel in a forked process, which leaves it in the cache,
while this process runs the checks; the kernel's first call here waits for that process and then loads what it
left (`jit.compiling_elsewhere`). Where it cannot help — the kernel is cached, one core, no `fork`, or other
threads in this process (a forked copy of a thread's lock can never be released) — it does nothing, and the
kernel compiles here as before. Either way the numbers are the same: the cache holds the same machine code.
"""

from __future__ import annotations

import dataclasses
import multiprocessing
import os
import signal
import threading
from multiprocessing.process import BaseProcess

from cablebot_cli.jit import available_cores, compiling_elsewhere, kernel_cache_is_warm, kernel_specialisation
from cablebot_cli.scenario import Scenario

_started: list[BaseProcess] = []


def compile_ahead(scenario: Scenario) -> bool:
    """Start compiling the kernel that `scenario` runs in a background process, unless it is cached or this
    machine or process cannot (module docstring). True when it started."""
    specialisation = kernel_specialisation(scenario.robot_class.dof_count, scenario.robot.cable_count)
    if kernel_cache_is_warm(specialisation) or not can_fork_here():
        return False
    compiler = multiprocessing.get_context("fork").Process(
        target=_compile_kernel, args=(scenario,), name=f"cablebot kernel compile {specialisation}", daemon=True
    )
    compiler.start()
    _started.append(compiler)
    compiling_elsewhere(specialisation, compiler.join)
    return True


def can_fork_here() -> bool:
    """Whether a background compile can run: a second core, `fork`, and no other thread in this process."""
    return (
        available_cores() >= 2
        and "fork" in multiprocessing.get_all_start_methods()
        and threading.active_count() == 1
    )


def stop_compiling_ahead() -> None:
    """End the background compiles this process started that still run (an interrupted command ends at once)."""
    for compiler in _started:
        if compiler.is_alive():
            compiler.kill()
    _started.clear()


def _compile_kernel(scenario: Scenario) -> None:
    """In the forked process: compile the kernel by running the scenario's closed loop for zero steps, which also
    caches it. Any failure is left for the parent to meet and report (it then compiles the kernel itself)."""
    from cablebot_cli.simulator import prepare, run_payloads

    # The parent's signal handlers would have this copy raise and clean up; it has nothing to clean up (numba
    # writes each cache file whole, by a rename), so a signal ends it at once.
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    try:
        # The command checks the start pose itself; the kernel then finds the kinematics it compiles for that
        # in the cache rather than compiling them first.
        prepared = dataclasses.replace(prepare(scenario, check_start=False), n_steps=0)
        run_payloads(prepared, [scenario.payload.mass], record=False, threads=1)
    except Exception:  # an input error: the parent's to report, not this copy's
        os._exit(1)
