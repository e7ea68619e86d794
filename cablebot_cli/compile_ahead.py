"""The first run's kernel compile, overlapped with the checks that come before the run.

The first run of a robot size compiles its kernel (jit.py: 10–30 s), and before it the command's checks compile
the start pose's kinematics and statics (3–15 s) in the same process, one after the other. On a machine with a
second core `compile_ahead(scenario)` compiles the kernel in a forked process, which leaves it in the cache,
while this process runs the checks; the kernel's first call here waits for that process and then loads what it
left (`jit.compiling_elsewhere`). Where it cannot help — the kernel is cached, one core, no `fork`, or other
threads in this process (a forked copy of a thread's lock can never be released) — it does nothing, and the
kernel compiles here as before. Either way the numbers are the same: the cache holds the same machine code.

The fork compiles the kernel alone: the tension distribution's later stages (more cables than DOFs), which the
kernel calls by address (robot/distribution/later_stages.py), are this process's, which its statics compile
anyway. The two processes share the rest: this process compiles, before its statics, the small functions that
the fork's typing of the kernel reaches last, which the fork then loads (`compile_the_kernels_last_callees`);
with more cables than DOFs the fork compiles first the torque command of this process's statics, which this
process reaches only after the later stages (`statics.compile_the_distributed_rest_command`), and then finds in
the cache; the kernel calls the same compiled command, which the fork then already has.
"""

from __future__ import annotations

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


def compile_the_kernels_last_callees(dof_count: int, cable_count: int) -> None:
    """Compile (or load) the small compiled functions that the kernel's typing reaches last — the motor
    equations and envelope, the divergence check, the trace writer — with the argument types the kernel gives
    them (floats, int64 slots, C-contiguous float64 vectors). The fork compiling the kernel then finds them in the
    cache, where it would compile them one after another on its critical path (0.5 s of the ICaSbot's fork
    timeline). Where the fork got there first, they load here from the cache instead."""
    import numpy as np

    from cablebot_cli.kernel_arrays import trace_width
    from cablebot_cli.robot.motors import (
        cable_tension,
        envelope_usage,
        torque_envelope,
        torque_for_tension,
        winding_speed,
    )
    from cablebot_cli.step_monitors import divergence_event, record_sample

    cable_tension(0.0, 0.0, 0.0, 1.0, 0.0, 0.0)
    torque_for_tension(0.0, 0.0, 0.0, 1.0, 0.0, 0.0)
    winding_speed(0.0, 1.0)
    torque_envelope(0.0, 1.0, 1.0, True)
    envelope_usage(0.0, -1.0, 1.0)
    divergence_event(True, 0, 0.5, 1.0, -1, 0.0, 1.0, 1.0, 2.0)
    dof_vector, cable_vector = np.zeros(dof_count), np.zeros(cable_count)
    record_sample(
        np.zeros(trace_width(dof_count, cable_count)), np.zeros(2 * dof_count), dof_vector, dof_vector,
        cable_vector, cable_vector, cable_vector, cable_vector, cable_vector, cable_vector, cable_vector, 0.0,
    )


def compile_for_the_fork(dof_count: int, cable_count: int) -> None:
    """Called just before this process's checks compile the start pose's statics: compile first the kernel's
    last callees (`compile_the_kernels_last_callees`), which the fork reaches while those statics compile (in
    the ICaSbot's timeline it had started compiling them itself 0.3 s before they ended). The statics would
    compile the motor equations anyway; the divergence check and the trace writer, which they do not use, this
    process compiles in place of the fork. Does nothing unless a fork compiles the kernel."""
    if any(compiler.is_alive() for compiler in _started):
        compile_the_kernels_last_callees(dof_count, cable_count)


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
    """In the forked process: compile the kernel (`run_payloads(..., compile_only=True)`), which also caches it.
    Any failure is left for the parent to meet and report (it then compiles the kernel itself)."""
    from cablebot_cli.simulator import prepare, run_payloads

    # The parent's signal handlers would have this copy raise and clean up; it has nothing to clean up (numba
    # writes each cache file whole, by a rename), so a signal ends it at once.
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    try:
        if scenario.robot.cable_count > scenario.robot_class.dof_count:
            from cablebot_cli.statics import compile_the_distributed_rest_command

            compile_the_distributed_rest_command()
        # The command checks the start pose itself; the kernel then finds the kinematics it compiles for that
        # in the cache rather than compiling them first.
        run_payloads(prepare(scenario, check_start=False), [scenario.payload.mass], record=False, threads=1,
                     compile_only=True)
    except Exception:  # an input error: the parent's to report, not this copy's
        os._exit(1)
