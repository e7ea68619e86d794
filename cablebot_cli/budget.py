"""The size of a command before it starts: steps, memory and wall time, and a refusal when it cannot fit.

Memory is dominated by two arrays whose size follows from the scenario alone, for n DOFs and m cables:

* the reference and disturbance sampled on the RK4 half-step grid, 2N + 1 rows for N steps, allocated in full
  whatever `record_every` is: `grid_bytes_per_step(n, m)`;
* the recorded trace of each recorded run, N / record_every + 2 samples, with the recording built from it and
  written to the HDF5 file: `record_bytes_per_sample(n, m)` per sample and recorded run.

Both count the float64 columns numpy allocates, times `MEMORY_MARGIN` for what the resident memory adds to them
(allocator slack, HDF5 buffers). Measured on the shipped scenarios (growth of the peak resident memory between a
1-step and a 300 000-step simulate, recording every step; `tests/test_hardening.py` checks it): 954 B per step
for the ICaSbot (estimate 1672), 1257 and 1081 for the 8-cable move and hold (1848), 866 for the 4-cable camera
(1100), 668 for the 4-cable planar bar (1100), 480 for the Fig. 9 point (880).

Wall time is `SECONDS_PER_STEP` per step and payload on one core (6-cable robot, measured on the 2-core
development machine: 3.5 µs for one payload, 1.75 µs per payload for a batch of 32 on two cores), whatever the
robot: the 8-cable robot's runs, which solve a tension distribution every step, take 1.7 times as long, the
planar robots' 0.7–0.8 times, all within what "about" covers in a message.

A command is refused (InputError naming the field and the largest value that fits) when its memory would exceed
`MEMORY_FRACTION` of the memory available to the process (MemAvailable of /proc/meminfo, or the cgroup limit
when that is lower). This module loads neither numba nor h5py: `validate` runs it too.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path

from cablebot_cli.errors import InputError
from cablebot_cli.kernel_arrays import trace_width
from cablebot_cli.scenario import Scenario
from cablebot_cli.trajectories import POSE_SIZE

MEMORY_MARGIN = 1.1
"""Resident memory per byte numpy allocates for the grid and the recordings (measured: 0.7–0.9 before it)."""
_FLOAT_BYTES = 8
TRIAL_BYTES = 2048.0
"""Bytes per DLCC trial kept in the search history (a `Trial` and its row in the result file), generous."""
SECONDS_PER_STEP = 3.6e-6
"""Wall time of one RK4 step of one payload on one core, s (6-cable robot; see the module docstring)."""
MEMORY_FRACTION = 0.5
"""Share of the available memory a command may plan to use."""
LONG_RUN_S = 10.0
"""Estimated wall time above which a command says how long it expects to take, s."""
_TRACE_EXTRA_SAMPLES = 2
_GRID_SHARE = 0.8
"""When the half-step grid alone takes more than this share of the budget, fewer steps are the remedy; below it,
a sparser recording (`record_every`) is."""
MAX_TIME_STEP_S = 0.05
"""The schema's largest `simulation.time_step`, s."""


def grid_bytes_per_step(dof_count: int, cable_count: int) -> float:
    """Peak bytes per integration step of the half-step grid (two rows a step) for n DOFs and m cables: the time,
    the reference X_d, Ẋ_d, Ẍ_d computed on all six coordinates of X and the class's n-column copies of them, and
    the disturbance torque (m) and acceleration (n). (A 6-DOF robot keeps the six columns without copies: for it
    the count errs high, by 19 % of the ICaSbot's estimate.)"""
    columns = 1 + 3 * POSE_SIZE + 3 * dof_count + cable_count + dof_count
    return MEMORY_MARGIN * 2 * _FLOAT_BYTES * columns


def record_bytes_per_sample(dof_count: int, cable_count: int) -> float:
    """Peak bytes per recorded sample of one run for n DOFs and m cables: the kernel's trace row (the error and
    the applied torque among its channels), what the recording computes from it (its time, X_d, Ẋ_d, Ẍ_d: 1 + 3n),
    and the contiguous copy of a per-cable channel that h5py makes to write it (m). X_d, Ẋ_d, Ẍ_d are copies only
    when a run ends off the `record_every` stride (views of the grid otherwise, always with `record_every` 1): the
    count takes the copies, and errs high by 3n columns for the others."""
    columns = trace_width(dof_count, cable_count) + 1 + 3 * dof_count + cable_count
    return MEMORY_MARGIN * _FLOAT_BYTES * columns


@dataclass(frozen=True)
class WorkEstimate:
    """What a command will cost, from the scenario alone."""

    steps: float  # integration steps N of one run (float: it may be astronomically large)
    kernel_runs: float  # payload runs integrated (DLCC: the expected search, worst case for linear)
    recorded_runs: int  # runs kept with a full recording
    samples: float  # recorded samples of each recorded run
    grid_bytes_per_step: float  # `grid_bytes_per_step` of the scenario's robot
    record_bytes_per_sample: float  # `record_bytes_per_sample` of the scenario's robot
    memory_bytes: float  # planned peak memory
    seconds: float  # estimated wall time of the integrations

    def describe(self) -> str:
        """"8000 steps, 1 run, about 60 MiB and 0.06 s"."""
        runs = f"{self.kernel_runs:.0f} run{'s' if self.kernel_runs != 1 else ''}"
        return f"{self.steps:.0f} steps, {runs}, about {format_bytes(self.memory_bytes)} and {format_seconds(self.seconds)}"


def format_bytes(count: float) -> str:
    for unit, size in (("TiB", 2.0**40), ("GiB", 2.0**30), ("MiB", 2.0**20), ("KiB", 2.0**10)):
        if count >= size:
            return f"{count / size:.3g} {unit}"
    return f"{count:.0f} B"


def format_seconds(seconds: float) -> str:
    if seconds >= 86400:
        return f"{seconds / 86400:.3g} days"
    if seconds >= 3600:
        return f"{seconds / 3600:.3g} h"
    if seconds >= 60:
        return f"{seconds / 60:.3g} min"
    return f"{seconds:.2g} s"


def _read_number(path: Path) -> float | None:
    try:
        text = path.read_text(encoding="ascii").strip()
    except (OSError, UnicodeDecodeError):
        return None
    return float(text) if text.isdigit() else None


def available_memory_bytes() -> float:
    """Memory this process may still use, bytes: MemAvailable, capped by the cgroup (v2 or v1) limit."""
    available = math.inf
    try:
        for line in Path("/proc/meminfo").read_text(encoding="ascii").splitlines():
            if line.startswith("MemAvailable:"):
                available = float(line.split()[1]) * 1024.0
                break
    except OSError:
        pass
    if math.isinf(available):
        try:
            available = float(os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
        except (OSError, ValueError):
            available = 2.0**32  # no way to know: plan for a small machine
    for limit_file, usage_file in (
        ("/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory.current"),
        ("/sys/fs/cgroup/memory/memory.limit_in_bytes", "/sys/fs/cgroup/memory/memory.usage_in_bytes"),
    ):
        limit, usage = _read_number(Path(limit_file)), _read_number(Path(usage_file))
        if limit is not None and limit < 2.0**60:
            available = min(available, limit - (usage or 0.0))
    return max(available, 0.0)


def _cores() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:
        return max(1, os.cpu_count() or 1)


def _duration_field(scenario: Scenario) -> str:
    if scenario.simulation.duration is not None:
        return "simulation.duration"
    return "trajectory.waypoints" if scenario.trajectory.kind == "waypoints" else "trajectory.duration"


def _dlcc_runs(scenario: Scenario, cores: int) -> tuple[float, float, int]:
    """(payload runs, kernel calls of `cores` payloads, recorded runs) of the scenario's DLCC search."""
    settings = scenario.dlcc
    assert settings is not None
    span = settings.payload_max - settings.payload_min
    if settings.method == "linear":
        runs = math.floor(span / settings.linear_search_step + 1e-9) + 1
        return runs, math.ceil(runs / cores), 2
    if settings.method == "bisect":
        runs = 2 + math.ceil(math.log2(max(2.0, span / settings.tolerance)))
        return runs, runs, 2
    if settings.method == "exact":
        return 4, 2, 4
    batch = settings.batch_size
    rounds = 1 + max(0, math.ceil(math.log(max(1.0, span / (batch - 1) / settings.tolerance)) / math.log(batch + 1)))
    return rounds * batch, rounds * math.ceil(batch / cores), 2


def estimate(scenario: Scenario, command: str) -> WorkEstimate:
    """The cost of `command` ("simulate" or "dlcc"; "validate" estimates `simulate`) on `scenario`."""
    time_step = scenario.simulation.time_step
    steps = scenario.duration / time_step
    samples = steps / scenario.simulation.record_every + _TRACE_EXTRA_SAMPLES
    cores = _cores()
    if command == "dlcc" and scenario.dlcc is not None:
        runs, calls, recorded = _dlcc_runs(scenario, cores)
        trials = runs * TRIAL_BYTES
    else:
        runs, calls, recorded, trials = 1.0, 1.0, 1, 0.0
    dof_count, cable_count = scenario.robot_class.dof_count, scenario.robot.cable_count
    grid_bytes, record_bytes = grid_bytes_per_step(dof_count, cable_count), record_bytes_per_sample(dof_count, cable_count)
    memory = steps * grid_bytes + recorded * samples * record_bytes + trials
    return WorkEstimate(
        steps=steps,
        kernel_runs=runs,
        recorded_runs=recorded,
        samples=samples,
        grid_bytes_per_step=grid_bytes,
        record_bytes_per_sample=record_bytes,
        memory_bytes=memory,
        seconds=steps * calls * SECONDS_PER_STEP,
    )


def check_fits(scenario: Scenario, command: str, source: str) -> WorkEstimate:
    """The estimate of `command`, or InputError (naming `source`, the field and what would fit) when its memory
    would exceed `MEMORY_FRACTION` of the available memory."""
    work = estimate(scenario, command)
    budget = MEMORY_FRACTION * available_memory_bytes()
    if work.memory_bytes <= budget:
        return work
    have = f"this machine has {format_bytes(budget / MEMORY_FRACTION)} available (a run may plan to use half)"
    time_step = scenario.simulation.time_step
    grid_bytes = work.steps * work.grid_bytes_per_step
    if grid_bytes > _GRID_SHARE * budget or not math.isfinite(work.steps):
        # The half-step grid alone (nearly) fills the budget: only fewer steps help.
        recorded_bytes_per_step = work.recorded_runs * work.record_bytes_per_sample / scenario.simulation.record_every
        steps_fitting = _GRID_SHARE * budget / (work.grid_bytes_per_step + recorded_bytes_per_step)
        size = (
            f"is {work.steps:.3g} integration steps, which need about {format_bytes(work.memory_bytes)} (the "
            f"reference grid alone {format_bytes(grid_bytes)})" if math.isfinite(work.memory_bytes)
            else "is more integration steps than can be counted"
        )
        fitting_step = scenario.duration / steps_fitting
        alternative = (
            f", or a time_step of at least {fitting_step:.3g} s" if fitting_step <= MAX_TIME_STEP_S else ""
        )
        raise InputError(
            f"{source}: {_duration_field(scenario)}: {scenario.duration:.6g} s at simulation.time_step = "
            f"{time_step:g} s {size}; {have}. What fits: a duration of at most {steps_fitting * time_step:.3g} s "
            f"at this time step{alternative} (the integration takes one step per time_step)"
        )
    if command == "dlcc" and work.kernel_runs * TRIAL_BYTES > 0.5 * budget:
        linear_step = scenario.dlcc.method == "linear" and scenario.dlcc.step is not None
        field = "dlcc.step" if linear_step else "dlcc.tolerance"
        raise InputError(
            f"{source}: {field}: the search would try about {work.kernel_runs:.3g} payloads, whose history needs "
            f"{format_bytes(work.kernel_runs * TRIAL_BYTES)}; {have}. Use a larger {field}"
        )
    samples_fitting = (budget - grid_bytes) / (work.recorded_runs * work.record_bytes_per_sample) - _TRACE_EXTRA_SAMPLES
    every_fitting = math.ceil(work.steps / max(samples_fitting, 1.0))
    raise InputError(
        f"{source}: simulation.record_every: recording every {scenario.simulation.record_every} step(s) of "
        f"{work.steps:.3g} keeps {work.samples:.3g} samples per recorded run, which need about "
        f"{format_bytes(work.memory_bytes)}; {have}. What fits: record_every of at least {every_fitting}"
    )
