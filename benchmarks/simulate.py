"""Speed and memory of the simulation kernel, each beside its target. Run: python benchmarks/simulate.py [--yardstick DIR]

For the shipped Table 1 circle (8 s at dt = 1 ms), in this process unless said otherwise:

1. one run (best of several, wall and CPU time of the calling thread);
2. a batch of 32 payloads (0–5 kg) in one call, on every core;
3. one run of each of the other robot classes and its ratio to the ICaSbot run: the 8-cable spatial robot
   (tension distribution in the loop), the planar bar on four cables and the planar point mass on three;
4. the circle DLCC (grid, nominal controller model, E = 0.1 m) and its ratio to one run, with the least time
   its own runs could take on these cores (`search_floor`: rounds run one after another, runs are not split);
5. `cablebot simulate scenarios/icasbot_circle.yaml` end to end as a fresh process, with the compiled kernel
   and Python's bytecode cached (fresh_process.py: as any run after the first on a user's machine; also without
   the bytecode, as this sandbox's PYTHONDONTWRITEBYTECODE would have it) and with an empty cache and no
   bytecode (the first run after an install), and the first run of the 8-cable move (the first robot with more
   cables than DOFs compiles the tension distribution too);
6. the peak memory of a fresh `cablebot simulate` of a 600 000-step recorded run, beside the bytes it records
   (its HDF5 datasets) and beside the same command for a 1-step run (the interpreter and libraries).

`--yardstick DIR` names a directory holding a standalone compiled kernel of the same closed loop
(`reference_kernel.py`, with `simulate`, `batch_par`, `make_params` and `geometry`); its one run and its batch of
32 are then timed in this process, beside the project's, and the ratio targets are checked against them.
Timings on a shared machine vary: compare figures measured back to back.
"""

from __future__ import annotations

import argparse
import importlib
import itertools
import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import h5py
import numba
import numpy as np

from fresh_process import (
    BYTECODE_SWITCH,
    bytecode_note,
    remove_package_bytecode,
    user_environment,
    without_bytecode_environment,
)

from cablebot_cli.dlcc import find_dlcc
from cablebot_cli.jit import CACHE_ENVIRONMENT_VARIABLE, available_cores
from cablebot_cli.outcome import DlccResult
from cablebot_cli.scenario import load_scenario
from cablebot_cli.simulator import prepare, run_payloads

REPOSITORY = Path(__file__).resolve().parents[1]
SCENARIO = REPOSITORY / "scenarios" / "icasbot_circle.yaml"
DLCC_SCENARIO = REPOSITORY / "scenarios" / "icasbot_circle_dlcc.yaml"
OTHER_CLASSES = (
    ("8-cable spatial move", "spatial_8cable_move.yaml", 1.61),
    ("planar bar, 4 cables, circle", "planar_4cable_circle.yaml", 0.98),
    ("planar point, 3 cables, circle", "fig9_planar_point.yaml", 0.98),
)
"""Label, scenario file and the run's time as a multiple of the ICaSbot run before the constant-size kernel
(measured back to back at commit 00ddde9: 0.0725, 0.0442 and 0.0442 s against 0.0450 s), all 8 s at dt = 1 ms."""
MEMORY_STEPS = 600_000
ROUNDS = 5
PAYLOADS = np.linspace(0.0, 5.0, 32)


def one_run(scenario_path: Path) -> Callable[[], None]:
    """One unrecorded run of `scenario_path`, its kernel compiled or loaded."""
    prepared = prepare(load_scenario(scenario_path))

    def run() -> None:
        run_payloads(prepared, [0.0], record=False)

    run()
    return run


def yardstick_runs(directory: Path) -> tuple[Callable[[], None], Callable[[], None]]:
    """One run and the batch of 32 of the standalone reference kernel in `directory`, compiled."""
    sys.path.insert(0, str(directory))  # imported by name, as numba's cache of it expects
    # numba's cache directory is one setting for the process, and cablebot's lies inside the package: the
    # yardstick's machine code goes to a directory of its own (the setting is read when a function is decorated).
    package_cache = numba.config.CACHE_DIR
    numba.config.CACHE_DIR = str(Path(tempfile.gettempdir()) / "cablebot-yardstick-cache")
    try:
        kernel = importlib.import_module("reference_kernel")
    finally:
        numba.config.CACHE_DIR = package_cache
    parameters = kernel.make_params()
    base_points, platform_points = kernel.geometry()
    start = np.array([0.05, 0, 0.45, 0, 0, 0.0])
    empty = np.empty((0, 6))
    platform_mass = 1.1

    def one() -> None:
        kernel.simulate(platform_mass, 1.0, start, 8.0, 1e-3, parameters, base_points, platform_points, False,
                        False, empty, empty, empty)

    def batch() -> None:
        kernel.batch_par(platform_mass + PAYLOADS, 1.0, start, 8.0, 1e-3, parameters, base_points, platform_points,
                         False)

    one()
    batch()
    return one, batch


def interleaved_best(functions: dict[str, Callable[[], None]], repeat: int, timer: Callable[[Callable], float]) -> dict[str, float]:
    """The least time of each function over ROUNDS rounds that take turns, `repeat` calls per round: on a shared
    machine whose speed drifts, figures compared with each other must be measured in the same stretch."""
    best = {name: float("inf") for name in functions}
    for _ in range(ROUNDS):
        for name, function in functions.items():
            best[name] = min(best[name], min(timer(function) for _ in range(repeat)))
    return best


def wall_seconds(function: Callable[[], None]) -> float:
    started = time.perf_counter()
    function()
    return time.perf_counter() - started


def cpu_seconds(function: Callable[[], None]) -> float:
    """CPU time of the calling thread (the single runs run in it)."""
    started = time.thread_time()
    function()
    return time.thread_time() - started


def end_to_end_seconds(cache_directory: str | None, scenario: Path = SCENARIO, bytecode: bool = True) -> float:
    """Wall time of a fresh `cablebot simulate` of `scenario` with numba's cache in `cache_directory` (None: the
    package's own). `bytecode`: with Python's bytecode caching, as a user has it (a first run after an install
    removes the package's bytecode first); False: the package's modules compiled from source at the start."""
    if bytecode:
        environment = user_environment()
    else:
        remove_package_bytecode()
        environment = without_bytecode_environment()
    if cache_directory is not None:
        environment[CACHE_ENVIRONMENT_VARIABLE] = cache_directory
    with tempfile.TemporaryDirectory() as output_directory:
        command = [sys.executable, "-m", "cablebot_cli", "simulate", str(scenario), "-q",
                   "-o", str(Path(output_directory) / "circle.h5")]
        started = time.perf_counter()
        subprocess.run(command, check=True, env=environment, cwd=output_directory)
        return time.perf_counter() - started


def peak_memory_bytes(steps: int) -> tuple[int, int]:
    """Peak resident memory of a fresh `cablebot simulate` of the circle integrated for `steps` steps of 1 ms,
    recording every step, and the bytes of the datasets its HDF5 file holds."""
    # VmHWM starts afresh at exec; ru_maxrss would keep the peak of this process, which forked the command.
    script = (
        "import sys\n"
        "from cablebot_cli.cli import main\n"
        "sys.argv = ['cablebot', *sys.argv[1:]]\n"
        "try:\n    main()\nexcept SystemExit:\n    pass\n"
        "print(int(open('/proc/self/status').read().split('VmHWM:')[1].split()[0]) * 1024)\n"
    )
    with tempfile.TemporaryDirectory() as output_directory:
        result_path = Path(output_directory) / "long.h5"
        command = [sys.executable, "-c", script, "simulate", str(SCENARIO), "-q", "-o", str(result_path),
                   "--set", f"simulation.duration={steps * 1e-3}", "--set", "limits.position_error=1e3"]
        finished = subprocess.run(command, check=True, capture_output=True, text=True)
        peak = int(finished.stdout.strip().splitlines()[-1])
        with h5py.File(result_path, "r") as result:
            datasets: list[h5py.Dataset] = []
            result.visititems(lambda _name, item: datasets.append(item) if isinstance(item, h5py.Dataset) else None)
            recorded = sum(dataset.size * dataset.dtype.itemsize for dataset in datasets)
    return peak, recorded


def search_floor(result: DlccResult, duration: float, cores: int) -> float:
    """The least wall time a search's own runs can take on `cores` kernel threads, in run lengths: each round's
    trials (a feasible one runs the whole `duration`, an infeasible one until its violation) shared out among
    the cores as well as they can be, no round starting before the one it depends on has ended, then the
    recorded runs either side of the capacity."""
    rounds: dict[int, list[float]] = {}
    for trial in result.trials:
        rounds.setdefault(trial.search_round, []).append(1.0 if trial.feasible else trial.time / duration)
    recorded = [1.0] * (result.runs - len(result.trials))
    return sum(_least_makespan(lengths, cores) for lengths in (*rounds.values(), recorded) if lengths)


def _least_makespan(lengths: list[float], cores: int) -> float:
    """The least time in which `cores` workers can run jobs of these lengths, each on one worker: every
    assignment is tried (the first job on the first worker, by symmetry) while that is at most 10⁵ of them; for
    more jobs or cores, the lower bound max(longest job, total / cores)."""
    if cores >= len(lengths):
        return max(lengths)
    if cores ** (len(lengths) - 1) > 100_000:
        return max(max(lengths), sum(lengths) / cores)
    return min(
        max(sum(length for length, core in zip(lengths, (0, *assignment)) if core == worker) for worker in range(cores))
        for assignment in itertools.product(range(cores), repeat=len(lengths) - 1)
    )


def verdict(value: float, target: float) -> str:
    return "met" if value <= target else "MISSED"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--yardstick", type=Path, help="directory of a standalone reference kernel to time beside")
    arguments = parser.parse_args()

    # Memory first, in fresh processes, before this one has compiled or loaded anything it could share.
    baseline_peak = min(peak_memory_bytes(1)[0] for _ in range(2))
    peak, recorded_bytes = peak_memory_bytes(MEMORY_STEPS)

    prepared = prepare(load_scenario(SCENARIO))
    singles = {"one run": one_run(SCENARIO)}
    batches = {"batch": lambda: run_payloads(prepared, PAYLOADS, record=False)}
    if arguments.yardstick:
        singles["yardstick one run"], batches["yardstick batch"] = yardstick_runs(arguments.yardstick)
    single = interleaved_best(singles, 5, wall_seconds)
    batch = interleaved_best(batches, 2, wall_seconds)
    recorded = min(wall_seconds(lambda: run_payloads(prepared, [0.0], record=True)) for _ in range(5))

    print(f"cores: {os.cpu_count()}, steps per run: {prepared.n_steps} (dt = {prepared.time_step:g} s); "
          f"best of {ROUNDS} interleaved rounds")
    if arguments.yardstick:
        print(f"   yardstick, one run:                            {single['yardstick one run']:.4f} s")
        print(f"   yardstick, batch of 32:                        {batch['yardstick batch']:.4f} s")
        one_target = 1.2 * single["yardstick one run"]
        print(f"1. one 8 s circle run:                            {single['one run']:.4f} s (recording every step "
              f"{recorded:.4f} s); target <= 1.2 x yardstick = {one_target:.4f} s: {verdict(single['one run'], one_target)}")
        batch_target = min(0.4, 1.2 * batch["yardstick batch"])
    else:
        print(f"1. one 8 s circle run:                            {single['one run']:.4f} s (recording every step "
              f"{recorded:.4f} s); target <= 1.2 x the yardstick (give --yardstick)")
        batch_target = 0.4
    print(f"2. batch of 32 payloads in one call:              {batch['batch']:.4f} s; target <= {batch_target:.3f} s "
          f"(0.4 s{' and 1.2 x yardstick' if arguments.yardstick else ''}): {verdict(batch['batch'], batch_target)}")
    for label, file_name, ratio_before in OTHER_CLASSES:
        cpu = interleaved_best({"icasbot": singles["one run"], label: one_run(REPOSITORY / "scenarios" / file_name)},
                               5, cpu_seconds)
        ratio = cpu[label] / cpu["icasbot"]
        print(f"3. one run, {label + ':':<37} CPU {cpu[label]:.4f} s = {ratio:.2f} x the ICaSbot run "
              f"({cpu['icasbot']:.4f} s); before {ratio_before:.2f} x: {verdict(ratio, ratio_before * 1.05)}")

    time.sleep(1.0)  # let any spinning worker threads of the yardstick's batch go idle
    dlcc_scenario = load_scenario(DLCC_SCENARIO)
    result = find_dlcc(dlcc_scenario)
    figures = interleaved_best({"dlcc": lambda: find_dlcc(dlcc_scenario), "one run": singles["one run"]}, 2,
                               wall_seconds)
    ratio = figures["dlcc"] / figures["one run"]
    print(f"4. circle DLCC (grid, B = {dlcc_scenario.dlcc.batch_size}, nominal, E = 0.1 m):      {figures['dlcc']:.3f} s"
          f" = {ratio:.1f} x one run; target <= 10 x: {verdict(ratio, 10.0)}")
    floor = search_floor(result, dlcc_scenario.duration, available_cores())
    print(f"   its {len(result.trials)} trials in {1 + max(trial.search_round for trial in result.trials)} rounds "
          f"and {result.runs - len(result.trials)} recorded runs need at least {floor:.1f} run lengths on "
          f"{available_cores()} cores, each round waiting for the one before: the floor of this search here")

    print(f"5. {bytecode_note()}")
    end_to_end_seconds(None)  # the first start writes the bytecode
    warm = min(end_to_end_seconds(None) for _ in range(3))
    print(f"   cablebot simulate, fresh process, warm cache:  {warm:.2f} s; target <= 1.0 s: {verdict(warm, 1.0)}")
    no_bytecode = min(end_to_end_seconds(None, bytecode=False) for _ in range(3))
    print(f"   the same compiling the package's bytecode at each start ({BYTECODE_SWITCH}=1, none kept): "
          f"{no_bytecode:.2f} s")
    with tempfile.TemporaryDirectory() as empty_cache:
        remove_package_bytecode()
        cold = end_to_end_seconds(empty_cache)
    print(f"   cablebot simulate, fresh process, no cache:    {cold:.2f} s; target <= 10 s: {verdict(cold, 10.0)}")
    with tempfile.TemporaryDirectory() as empty_cache:
        remove_package_bytecode()
        cold = end_to_end_seconds(empty_cache, REPOSITORY / "scenarios" / OTHER_CLASSES[0][1])
    print(f"   the same for the {OTHER_CLASSES[0][0]}:          {cold:.2f} s; target <= 15 s: {verdict(cold, 15.0)}")

    above_interpreter = peak - baseline_peak
    print(f"6. peak memory of a {MEMORY_STEPS}-step recorded simulate: {peak / 2**20:.0f} MiB, "
          f"{above_interpreter / 2**20:.0f} MiB above a 1-step run, for {recorded_bytes / 2**20:.0f} MiB recorded "
          f"= {above_interpreter / recorded_bytes:.2f} x; target <= 2 x: {verdict(above_interpreter, 2 * recorded_bytes)}")


if __name__ == "__main__":
    main()
