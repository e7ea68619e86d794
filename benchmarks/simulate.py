"""Wall-time figures of the simulation kernel (issue: `cablebot simulate`). Run: python benchmarks/simulate.py

Prints, for the shipped Table 1 circle (8 s at dt = 1 ms):
1. one run in a warm process (best of several),
2. a batch of 32 payloads in one call (best of several),
3. `cablebot simulate scenarios/icasbot_circle.yaml` end to end as a fresh process, compiled kernel cached,
4. the same with an empty kernel cache (the one-time compile after an install);
and beside them one warm run of each of the other robot classes (8 s at dt = 1 ms): the 8-cable spatial robot
(tension distribution in the loop), the planar bar on four cables and the planar point mass on three.

Wall times; on a loaded machine the CPU time of the calling thread (`time.thread_time()` around one run, which
runs in that thread) is the steadier figure, and is printed beside the warm single runs.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
import timeit
from pathlib import Path

import numpy as np

from cablebot_cli.jit import CACHE_ENVIRONMENT_VARIABLE
from cablebot_cli.scenario import load_scenario
from cablebot_cli.simulator import prepare, run_payloads

REPOSITORY = Path(__file__).resolve().parents[1]
SCENARIO = REPOSITORY / "scenarios" / "icasbot_circle.yaml"
OTHER_CLASSES = (
    ("8-cable spatial move", "spatial_8cable_move.yaml"),
    ("planar bar, 4 cables, circle", "planar_4cable_circle.yaml"),
    ("planar point, 3 cables, circle", "fig9_planar_point.yaml"),
)
"""Label and scenario file of each further robot class, all 8 s at dt = 1 ms."""


def best_of(function, repeat: int) -> float:
    return min(timeit.repeat(function, number=1, repeat=repeat))


def best_cpu_of(function, repeat: int) -> float:
    """Least CPU time of the calling thread over `repeat` calls of `function`."""
    best = float("inf")
    for _ in range(repeat):
        start = time.thread_time()
        function()
        best = min(best, time.thread_time() - start)
    return best


def one_run_seconds(scenario_path: Path, repeat: int) -> tuple[float, float]:
    """Best wall and best thread-CPU seconds of one unrecorded run of `scenario_path` in this (warm) process."""
    prepared = prepare(load_scenario(scenario_path))

    def run() -> None:
        run_payloads(prepared, [0.0], record=False)

    run()  # compile or load the kernel
    return best_of(run, repeat), best_cpu_of(run, repeat)


def end_to_end_seconds(cache_directory: str | None) -> float:
    environment = dict(os.environ)
    if cache_directory is not None:
        environment[CACHE_ENVIRONMENT_VARIABLE] = cache_directory
    with tempfile.TemporaryDirectory() as output_directory:
        command = [sys.executable, "-m", "cablebot_cli", "simulate", str(SCENARIO), "-q",
                   "-o", str(Path(output_directory) / "circle.h5")]
        start = time.perf_counter()
        subprocess.run(command, check=True, env=environment, cwd=output_directory)
        return time.perf_counter() - start


def main() -> None:
    scenario = load_scenario(SCENARIO)
    prepared = prepare(scenario)
    run_payloads(prepared, [0.0], record=False)  # compile or load the kernel
    single = best_of(lambda: run_payloads(prepared, [0.0], record=False), repeat=7)
    single_cpu = best_cpu_of(lambda: run_payloads(prepared, [0.0], record=False), repeat=7)
    recorded = best_of(lambda: run_payloads(prepared, [0.0], record=True), repeat=5)
    payloads = np.linspace(0.0, 5.0, 32)
    batch = best_of(lambda: run_payloads(prepared, payloads, record=False), repeat=3)
    print(f"cores: {os.cpu_count()}, steps per run: {prepared.n_steps} (dt = {prepared.time_step:g} s)")
    print(f"1. one 8 s circle run, warm process:              {single:.4f} s  (CPU {single_cpu:.4f} s; "
          f"recording every step: {recorded:.4f} s)")
    print(f"2. batch of 32 payloads in one call:              {batch:.4f} s")
    for label, file_name in OTHER_CLASSES:
        wall, cpu = one_run_seconds(REPOSITORY / "scenarios" / file_name, repeat=7)
        print(f"   one 8 s run, {label + ':':<34} {wall:.4f} s  (CPU {cpu:.4f} s)")
    print(f"3. cablebot simulate, fresh process, warm cache:  {end_to_end_seconds(None):.2f} s")
    with tempfile.TemporaryDirectory() as empty_cache:
        print(f"4. cablebot simulate, fresh process, no cache:    {end_to_end_seconds(empty_cache):.2f} s")


if __name__ == "__main__":
    main()
