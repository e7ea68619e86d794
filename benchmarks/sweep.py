"""Wall-time figures of `cablebot sweep` (issue: studies on Dask). Run: python benchmarks/sweep.py [--shell-points N]

A 256-point simulate sweep of the shipped Table 1 circle (8 s at dt = 1 ms): 16 payloads (0–3 kg) × 16 sliding
slopes λ (10–25 1/s), controller model nominal. Prints:

1. the single-process rate: the sweep's own tasks (8 payloads per kernel call) run one after the other in this
   warm process, on one kernel thread — what one core does;
2. `cablebot sweep` end to end as a fresh process, best of two (LocalCluster of one thread per core started and
   stopped, study file written; Python's bytecode kept, as on a user's machine: fresh_process.py), the same `run_sweep` in this warm process (its own local cluster, as the command starts
   it: the command without its start-up), and the same sweep on an already running cluster of worker processes;
   each with its parallel efficiency, rate / (cores × single-process rate); and, for the strong-scaling reading
   of efficiency, `cablebot sweep --workers 1` end to end, T(1 worker) / (cores × T(cores workers));
3. a shell loop of `cablebot simulate --set ... -q -o ...` (what users did before), timed over the first
   `--shell-points` points (default 8) and scaled to 256, and the speed-up of `cablebot sweep` over it;
4. the machine's own ceiling: the same tasks on a plain `multiprocessing` pool of one process per core (warm, no
   Dask, no files) — on a shared or throttled machine this, not Dask, bounds the efficiency of figure 2;
5. the start-up a fresh `cablebot sweep` pays whatever its size (a 2-point sweep end to end: interpreter, imports,
   numba's first cached load, the cluster, the files), and the end-to-end efficiency that start-up alone leaves
   for these 256 points even if they ran at the machine's full speed on every core.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import textwrap
import time
from pathlib import Path

from fresh_process import bytecode_note, user_environment

from cablebot_cli.jit import available_cores
from cablebot_cli.studies.description import read_sweep
from cablebot_cli.studies.executor import plan_tasks, run_task
from cablebot_cli.studies.sweep import run_sweep

REPOSITORY = Path(__file__).resolve().parents[1]
SMALL_SWEEP = f"""\
name: benchmark_2
base: {REPOSITORY / "scenarios" / "icasbot_circle.yaml"}
set: {{controller.model_mass: nominal}}
grid:
  - {{field: payload.mass, values: [0, 1]}}
"""
SWEEP = f"""\
name: benchmark_256
base: {REPOSITORY / "scenarios" / "icasbot_circle.yaml"}
set: {{controller.model_mass: nominal}}
grid:
  - {{field: controller.gains.sliding_slope, linspace: [10, 25, 16]}}
  - {{field: payload.mass, linspace: [0, 3, 16]}}
batch_size: 8
"""


def single_process_seconds(sweep) -> float:
    tasks = plan_tasks(sweep, sweep.points)
    run_task(tasks[0])  # load the compiled kernel
    started = time.perf_counter()
    for task in tasks:
        run_task(task)
    return time.perf_counter() - started


def cli_sweep_seconds(sweep_path: Path, output: Path, workers: int) -> float:
    started = time.perf_counter()
    subprocess.run([sys.executable, "-m", "cablebot_cli", "sweep", str(sweep_path), "-o", str(output), "-q",
                    "--workers", str(workers)], check=True, env=user_environment())
    return time.perf_counter() - started


def warm_process_seconds(sweep, output: Path) -> float:
    run_sweep(sweep, output.with_name("warm-process-up.h5"))  # the cluster's first start imports and sets up more
    started = time.perf_counter()
    run_sweep(sweep, output)
    return time.perf_counter() - started


def warm_cluster_seconds(sweep, output: Path) -> float:
    from distributed import Client, LocalCluster

    with LocalCluster(n_workers=available_cores(), threads_per_worker=1, dashboard_address=None) as cluster:
        with Client(cluster) as client:
            client.run(lambda: __import__("cablebot_cli.simulator"))  # workers import and load the kernel once
        run_sweep(sweep, output.with_name("warm-up.h5"), scheduler=cluster.scheduler_address)
        started = time.perf_counter()
        run_sweep(sweep, output, scheduler=cluster.scheduler_address)
        return time.perf_counter() - started


def _load_kernel() -> None:
    import cablebot_cli.simulator  # noqa: F401  (the pool's processes load the compiled kernel before the clock)


def pool_seconds(sweep, cores: int) -> float:
    import multiprocessing

    tasks = plan_tasks(sweep, sweep.points)
    with multiprocessing.get_context("spawn").Pool(cores, initializer=_load_kernel) as pool:
        pool.map(run_task, tasks[:cores], chunksize=1)  # every process has run a task: the kernel is loaded
        started = time.perf_counter()
        pool.map(run_task, tasks, chunksize=1)
        return time.perf_counter() - started


def shell_loop_seconds(sweep, directory: Path, count: int) -> float:
    base = sweep.path.parent / sweep.description.base
    fixed = [f"{field}={value}" for field, value in sweep.description.set.items()]
    started = time.perf_counter()
    for point in sweep.points[:count]:
        overrides = [argument for override in fixed + point.overrides for argument in ("--set", override)]
        subprocess.run([sys.executable, "-m", "cablebot_cli", "simulate", str(base), *overrides, "-q",
                        "-o", str(directory / f"point{point.index}.h5")], check=True, env=user_environment())
    return time.perf_counter() - started


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--shell-points", type=int, default=8, help="points the shell loop is timed over")
    arguments = parser.parse_args()
    cores = available_cores()
    with tempfile.TemporaryDirectory() as directory:
        work = Path(directory)
        sweep_path = work / "benchmark_256.yaml"
        sweep_path.write_text(textwrap.dedent(SWEEP), encoding="utf-8")
        sweep = read_sweep(sweep_path)
        small_path = work / "benchmark_2.yaml"
        small_path.write_text(textwrap.dedent(SMALL_SWEEP), encoding="utf-8")
        points = len(sweep.points)
        single = single_process_seconds(sweep)
        cli_sweep_seconds(small_path, work / "bytecode.h5", cores)  # the first start writes the bytecode
        end_to_end, one_worker = float("inf"), float("inf")
        for attempt in range(2):  # interleaved: the machine's speed drifts
            end_to_end = min(end_to_end, cli_sweep_seconds(sweep_path, work / f"cli{attempt}.h5", cores))
            one_worker = min(one_worker, cli_sweep_seconds(sweep_path, work / f"one{attempt}.h5", 1))
        in_process = warm_process_seconds(sweep, work / "in-process.h5")
        warm = warm_cluster_seconds(sweep, work / "warm.h5")
        pool = pool_seconds(sweep, cores)
        start_up = min(cli_sweep_seconds(small_path, work / f"small{attempt}.h5", cores) for attempt in range(3))
        shell = shell_loop_seconds(sweep, work, arguments.shell_points) * points / arguments.shell_points

    def efficiency(seconds: float) -> float:
        return (points / seconds) / (cores * points / single)

    print(f"cores: {cores}, points: {points} (8 s circle each, 8000 RK4 steps); {bytecode_note()}")
    print(f"1. single process, same tasks one after another: {single:7.2f} s  ({points / single:6.1f} points/s)")
    print(f"2. cablebot sweep, fresh process, LocalCluster:  {end_to_end:7.2f} s  ({points / end_to_end:6.1f} points/s)"
          f"  parallel efficiency {efficiency(end_to_end):.0%}")
    print(f"   the same with --workers 1:                   {one_worker:7.2f} s  ({points / one_worker:6.1f} points/s)"
          f"  strong-scaling efficiency {one_worker / (cores * end_to_end):.0%}")
    print(f"   the same in this warm process:               {in_process:7.2f} s  ({points / in_process:6.1f} points/s)"
          f"  parallel efficiency {efficiency(in_process):.0%} (the command without its start-up)")
    print(f"   the same on a running cluster:               {warm:7.2f} s  ({points / warm:6.1f} points/s)"
          f"  parallel efficiency {efficiency(warm):.0%}")
    print(f"3. shell loop of cablebot simulate (timed over {arguments.shell_points}, scaled to {points}): "
          f"{shell:7.1f} s; cablebot sweep is {shell / end_to_end:.0f}x faster")
    print(f"4. multiprocessing pool, same tasks, warm:       {pool:7.2f} s  ({points / pool:6.1f} points/s)"
          f"  parallel efficiency {efficiency(pool):.0%} (the machine's ceiling)")
    bound = single / (cores * (start_up + single / cores))
    print(f"5. start-up of a fresh cablebot sweep (2 points end to end, best of 3): {start_up:5.2f} s; with it, "
          f"256 points at full speed on {cores} cores would reach at most {bound:.0%} end to end")
    print(f"load average at the end: {os.getloadavg()[0]:.2f} on {cores} cores (other processes slow every figure)")


if __name__ == "__main__":
    main()
