"""The first run's kernel compile in a background process (compile_ahead.py): it happens only where it can help,
the run it serves gives the numbers a warm-cache run gives, and no process of it outlives the command, even one
ended by a signal. The end-to-end tests use a cache directory of their own, so they pay a real first compile."""

import json
import multiprocessing
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from cablebot_cli import compile_ahead as ahead
from cablebot_cli.jit import CACHE_ENVIRONMENT_VARIABLE
from cablebot_cli.results import read_result
from cablebot_cli.scenario import load_scenario
from cablebot_cli.simulator import simulate

REPOSITORY = Path(__file__).resolve().parents[1]
CIRCLE = REPOSITORY / "scenarios" / "icasbot_circle.yaml"
PLANAR_POINT = REPOSITORY / "scenarios" / "fig9_planar_point.yaml"
SHORT = ["--set", "trajectory.duration=0.5", "--set", "trajectory.radius=0.000195", "--set", "simulation.time_step=0.002"]
"""Half a second of the circle (its radius scaled by (0.5/8)², as in test_output_safety): the compile is the work."""
NOTICE = "compiling the simulation kernel"
needs_fork = pytest.mark.skipif(not ahead.can_fork_here(), reason="needs fork and two cores")


def cablebot(cache: Path, *arguments: str) -> subprocess.Popen:
    environment = {**os.environ, CACHE_ENVIRONMENT_VARIABLE: str(cache)}
    return subprocess.Popen([sys.executable, "-m", "cablebot_cli", *arguments], env=environment,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def children_of(pid: int) -> set[int]:
    """Processes whose parent is `pid` (Linux /proc)."""
    found = set()
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
            except OSError:  # ended while we looked
                continue
            if int(fields[1]) == pid:
                found.add(int(entry.name))
    return found


def alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


def test_the_background_compile_leaves_the_start_pose_check_to_the_command():
    """The forked compile prepares the kernel's inputs without the start check (`check_start=False`), so that it
    does not compile the kinematics first; the command's own `prepare` still refuses a bad start."""
    from cablebot_cli.errors import InputError
    from cablebot_cli.simulator import prepare

    scenario = load_scenario(CIRCLE, ["simulation.initial_pose=[0, 0, 0.000001, 0, 0, 0]"])
    with pytest.raises(InputError, match="ill-conditioned at the start pose"):
        prepare(scenario)
    unchecked = prepare(scenario, check_start=False)
    np.testing.assert_array_equal(unchecked.initial_state[:6], [0, 0, 1e-6, 0, 0, 0])


def test_nothing_starts_when_the_kernel_is_cached(monkeypatch):
    monkeypatch.setattr(ahead, "can_fork_here", lambda: True)  # the cache alone must stop it
    scenario = load_scenario(CIRCLE)
    simulate(scenario.model_copy(update={"duration": 0.01}), record=False)  # this process has it cached now
    assert ahead.compile_ahead(scenario) is False
    assert not multiprocessing.active_children()


def test_nothing_starts_beside_another_thread(monkeypatch):
    """A forked copy of a process with other threads may hold a copy of their locks, never released."""
    monkeypatch.setattr(ahead, "kernel_cache_is_warm", lambda specialisation: False)
    monkeypatch.setattr(ahead, "available_cores", lambda: 2)  # the thread alone must stop it
    release = threading.Event()
    bystander = threading.Thread(target=release.wait)
    bystander.start()
    try:
        assert ahead.compile_ahead(load_scenario(CIRCLE)) is False
    finally:
        release.set()
        bystander.join()
    assert not multiprocessing.active_children()


@needs_fork
@pytest.mark.parametrize("scenario_path", [CIRCLE, PLANAR_POINT], ids=["6x6", "2x3, tension distribution"])
def test_a_first_run_compiled_ahead_gives_the_numbers_of_a_cached_run(tmp_path, scenario_path):
    """Also with more cables than DOFs, where the fork waits for the distribution stages this process compiles."""
    cache = tmp_path / "cache"
    first = cablebot(cache, "simulate", str(scenario_path), *SHORT, "-o", str(tmp_path / "first.h5"))
    _, first_errors = first.communicate(timeout=600)
    assert first.returncode == 0, first_errors
    assert first_errors.count(NOTICE) == 1, first_errors
    assert not children_of(first.pid)

    second = cablebot(cache, "simulate", str(scenario_path), *SHORT, "-o", str(tmp_path / "second.h5"))
    _, second_errors = second.communicate(timeout=600)
    assert second.returncode == 0, second_errors
    assert NOTICE not in second_errors  # the kernel the background process cached is the one this run loads

    first_file, second_file = read_result(tmp_path / "first.h5"), read_result(tmp_path / "second.h5")
    # Bitwise: the same machine code, whichever process compiled it.
    assert [(row.quantity, row.value) for row in first_file.summary()] == \
        [(row.quantity, row.value) for row in second_file.summary()]
    first_recording, second_recording = first_file.run().recording, second_file.run().recording
    np.testing.assert_array_equal(first_recording.pose, second_recording.pose)
    np.testing.assert_array_equal(first_recording.cable_tension, second_recording.cable_tension)


@needs_fork
@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="lists processes through /proc")
@pytest.mark.parametrize(("sent", "after_s"), [(signal.SIGTERM, 1.0), (signal.SIGINT, 1.0), (signal.SIGTERM, 6.0)])
def test_a_signal_during_the_first_compile_ends_the_background_compile_too(tmp_path, sent, after_s):
    """About 1 s in, the command is still in its checks; about 6 s in (on this machine) its run waits for the
    background compile, in a worker thread that the signal abandons."""
    command = cablebot(tmp_path / "cache", "simulate", str(CIRCLE), *SHORT, "-o", str(tmp_path / "out.h5"))
    deadline = time.perf_counter() + 60
    compilers: set[int] = set()
    while not compilers:
        assert time.perf_counter() < deadline and command.poll() is None, "no background compile started"
        compilers = children_of(command.pid)
        time.sleep(0.01)
    time.sleep(after_s)
    command.send_signal(sent)  # to the command alone, not to its process group: it must end its compile itself
    _, errors = command.communicate(timeout=60)
    assert command.returncode == {signal.SIGINT: 130, signal.SIGTERM: 143}[sent], errors
    deadline = time.perf_counter() + 10
    while any(alive(pid) for pid in compilers):
        assert time.perf_counter() < deadline, f"background compile {compilers} outlived the command"
        time.sleep(0.05)
    assert not (tmp_path / "out.h5").exists()
    # Ended, not waited for: a compile that had been let finish would have left its marker in the cache.
    assert not list((tmp_path / "cache").rglob("kernel-*.cached"))


@pytest.mark.parametrize("cable_count", [6, 8])
def test_while_a_fork_compiles_the_parent_compiles_the_kernels_last_callees_before_its_statics(
    monkeypatch, cable_count
):
    """While a fork compiles the kernel, the parent compiles the kernel's last callees before its statics, for
    any robot size. Without a running fork it compiles nothing (the kernel is cached, or compiles in this
    process later)."""
    events = []
    monkeypatch.setattr(ahead, "compile_the_kernels_last_callees", lambda *sizes: events.append(sizes))
    monkeypatch.setattr(ahead, "_started", [_Compiler(running=True)])
    ahead.compile_for_the_fork(6, cable_count)
    assert events == [(6, cable_count)]
    for compilers in ([_Compiler(running=False)], []):
        monkeypatch.setattr(ahead, "_started", compilers)
        ahead.compile_for_the_fork(6, cable_count)
    assert events == [(6, cable_count)]


class _Compiler:
    """A stand-in for the fork's process, alive or not."""

    def __init__(self, running: bool) -> None:
        self.running = running

    def is_alive(self) -> bool:
        return self.running


_KERNEL_AFTER_ITS_CALLEES = """
import json, sys
from numba.core import event, inline_closurecall
from cablebot_cli.compile_ahead import compile_the_kernels_last_callees
from cablebot_cli.scenario import load_scenario
from cablebot_cli.simulator import prepare, run_payloads
from cablebot_cli.statics import compile_the_distributed_rest_command

scenario = load_scenario(sys.argv[1])
compile_the_kernels_last_callees(scenario.robot_class.dof_count, scenario.robot.cable_count)
compile_the_distributed_rest_command()  # as the fork does first, for more cables than DOFs
compiled, inlined = [], []
inline = inline_closurecall.InlineWorker.inline_function

def recording_inline(worker, caller_ir, block, index, function, *arguments):
    inlined.append(function.__name__)
    return inline(worker, caller_ir, block, index, function, *arguments)

inline_closurecall.InlineWorker.inline_function = recording_inline

class Compiles(event.Listener):
    def on_start(self, data):
        dispatcher = (data.data or {}).get("dispatcher")
        compiled.append(getattr(getattr(dispatcher, "py_func", None), "__name__", ""))

    def on_end(self, data):
        pass

with event.install_listener("numba:compile", Compiles()):
    run_payloads(prepare(scenario, check_start=False), [0.0], record=False, threads=1, compile_only=True)
print(json.dumps({"compiled": compiled, "inlined": inlined}))
"""


def test_the_callees_compiled_beside_the_fork_are_the_ones_the_kernel_calls(tmp_path):
    """`compile_the_kernels_last_callees` helps only if it compiles the very signatures the kernel's typing asks
    for: in a fresh cache, with them compiled first, the kernel's compile compiles none of them again (it loads
    them), nor the torque command the fork compiles first for more cables than DOFs, for the statics: the kernel
    calls that very compiled function, and it inlines no m = n branch. And the fork's compile-only run compiles
    nothing of the distribution's later stages, which the kernel calls by address. The planar point, the smallest
    kernel, with its own sizes."""
    environment = {**os.environ, CACHE_ENVIRONMENT_VARIABLE: str(tmp_path)}
    result = subprocess.run([sys.executable, "-c", _KERNEL_AFTER_ITS_CALLEES, str(PLANAR_POINT)], env=environment,
                            capture_output=True, text=True, check=True)
    record = json.loads(result.stdout.splitlines()[-1])
    compiled, inlined = record["compiled"], record["inlined"]
    callees = {"cable_tension", "torque_for_tension", "winding_speed", "torque_envelope", "envelope_usage",
               "divergence_event", "record_sample", "redundant_torque_command_into"}
    later_stages = {"closed_form_into", "least_squares_fallback", "_dual_newton_into", "_bounded_least_squares_into",
                    "_primal_active_set_into", "_later_stages"}
    assert "_integrate_one" in compiled and not (callees | later_stages) & set(compiled), compiled
    # The m > n kernel inlines its own condition monitor and none of the m = n code (`_integrate_one`: pruning).
    assert "redundant_jacobian_condition" in inlined and "motor_torque_command_into" not in inlined, inlined


def test_the_statics_command_compiled_by_the_fork_is_the_one_the_statics_call():
    """`compile_the_distributed_rest_command` (what the fork compiles first for a robot with more cables than DOFs)
    helps only if it compiles the very signature `statics_of` then calls, for every such robot: one overload."""
    from cablebot_cli.controllers.smc import redundant_torque_command_into
    from cablebot_cli.statics import compile_the_distributed_rest_command, statics_of

    compile_the_distributed_rest_command()
    for name in ("fig9_planar_point", "camera_4cable_waypoints", "spatial_8cable_move"):
        assert statics_of(load_scenario(REPOSITORY / "scenarios" / f"{name}.yaml")).distributed
    assert len(redundant_torque_command_into.signatures) == 1


def test_the_later_stages_give_the_compile_notice_when_they_compile(monkeypatch):
    """A first m > n run interrupted once its kernel was cached leaves the distribution's later stages uncompiled;
    the next run's kernel then loads without a notice, so the later stages' compile gives the command's notice
    itself: when they are not cached, and not when they are. Either way they are recorded as cached after."""
    from cablebot_cli import jit
    from cablebot_cli.robot.distribution import later_stages

    notices, recorded = [], []
    monkeypatch.setattr(jit, "_compile_notice", None)
    monkeypatch.setattr(later_stages, "mark_compiled_code_cached", recorded.append)
    addresses = []
    for cached in (True, False):
        monkeypatch.setattr(later_stages, "_entry_point", [])
        monkeypatch.setattr(jit, "compiled_code_is_cached", lambda name, cached=cached: cached)
        jit.notify_before_compiling(lambda what, cached=cached: notices.append((cached, what)))
        addresses.append(later_stages.address())
    assert notices == [(False, later_stages._DESCRIPTION)] and recorded == ["later-stages", "later-stages"]
    assert all(addresses)
