"""Wall-time figures of the DLCC search (issue: `cablebot dlcc`). Run: python benchmarks/dlcc.py

Prints, in a warm process (kernel compiled and loaded first), the wall time and the number of integrated
trajectories of the circle DLCC with the nominal controller model, E = 0.1 m, tolerance 0.01 kg, for the
methods that apply to it (grid with the default 8 payloads per round and with 16, bisect, linear), and of the
known-payload torque-only circle for `exact` (the only case `exact` applies to: with the nominal model the
motion depends on the payload).
"""

from __future__ import annotations

import math
import os
import time
from pathlib import Path

from cablebot_cli.dlcc import find_dlcc
from cablebot_cli.scenario import load_scenario

REPOSITORY = Path(__file__).resolve().parents[1]
NOMINAL_CIRCLE = REPOSITORY / "scenarios" / "icasbot_circle_dlcc.yaml"
KNOWN_PAYLOAD_CIRCLE = REPOSITORY / "scenarios" / "icasbot_circle_torque_dlcc.yaml"
REPEATS = 3
"""Best of this many searches (this machine's timings vary by about ±20% from run to run); `linear` runs once."""


def measure(scenario_path: Path, method: str, *overrides: str) -> None:
    scenario = load_scenario(scenario_path, [f"dlcc.method={method}", "dlcc.tolerance=0.01", *overrides])
    wall = math.inf
    for _ in range(REPEATS if method != "linear" else 1):
        started = time.perf_counter()
        result = find_dlcc(scenario)
        wall = min(wall, time.perf_counter() - started)
    label = f"{method} (B = {scenario.dlcc.batch_size})" if method == "grid" else method
    print(f"{label:>14}  {scenario.name:<28} DLCC {result.capacity:8.4f} kg   {wall:7.3f} s   "
          f"{result.runs:4d} trajectories   {result.simulated_seconds:8.1f} simulated s")


def main() -> None:
    find_dlcc(load_scenario(KNOWN_PAYLOAD_CIRCLE))  # compile or load the kernel
    print(f"cores: {os.cpu_count()}")
    for method in ("grid", "bisect", "linear"):
        measure(NOMINAL_CIRCLE, method)
    measure(NOMINAL_CIRCLE, "grid", "dlcc.batch_size=16")  # the reference prototype's grid, for comparison
    measure(KNOWN_PAYLOAD_CIRCLE, "exact")


if __name__ == "__main__":
    main()
