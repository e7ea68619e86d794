"""Kernel CPU time and a fingerprint of its results, per scenario, for comparing two trees back to back.
Run: python benchmarks/kernel.py [--repeats N] [SCENARIO ...]   (default: one scenario of each robot class)

For each scenario, in this process: the best thread-CPU time of one unrecorded run (payload as in the scenario, one
kernel thread, `--repeats` runs after the kernel is loaded), and a SHA-256 of everything two recorded runs return
(the scenario's payload and 0.5 kg more: monitors and recordings, every array byte for byte). Two trees give the same
fingerprint only if their kernels compute the same numbers bit for bit. To compare a change, alternate the two trees
a few times, e.g. `PYTHONPATH=OLD python benchmarks/kernel.py` then `python benchmarks/kernel.py`: the machine's speed
drifts, and only interleaved figures are comparable.
"""

from __future__ import annotations

import argparse
import dataclasses
import hashlib
import time
from pathlib import Path

import numpy as np

from cablebot_cli.scenario import load_scenario
from cablebot_cli.simulator import prepare, run_payloads

REPOSITORY = Path(__file__).resolve().parents[1]
DEFAULT_SCENARIOS = (
    "icasbot_circle.yaml",
    "spatial_8cable_move.yaml",
    "planar_4cable_circle.yaml",
    "fig9_planar_point.yaml",
    "camera_4cable_waypoints.yaml",
)


def _digest(value: object, digest: "hashlib._Hash") -> None:
    """Feed every array, number and string reachable from a run's result (dataclasses, tuples, lists) to `digest`."""
    if isinstance(value, np.ndarray):
        digest.update(np.ascontiguousarray(value).tobytes())
    elif isinstance(value, (bool, int, float, str)) or value is None:
        digest.update(repr(value).encode())
    elif dataclasses.is_dataclass(value):
        for field in dataclasses.fields(value):
            _digest(getattr(value, field.name), digest)
    elif isinstance(value, (list, tuple)):
        for item in value:
            _digest(item, digest)
    else:
        raise TypeError(f"cannot fingerprint a {type(value).__name__}")


def measure(scenario_path: Path, repeats: int) -> tuple[float, str]:
    """(best thread-CPU seconds of one unrecorded run, fingerprint of two recorded runs) for one scenario."""
    scenario = load_scenario(scenario_path)
    prepared = prepare(scenario)
    runs = run_payloads(prepared, [scenario.payload.mass, scenario.payload.mass + 0.5], record=True, threads=1)
    digest = hashlib.sha256()
    _digest(runs, digest)
    best = np.inf
    for _ in range(repeats):
        started = time.thread_time()
        run_payloads(prepared, [scenario.payload.mass], record=False, threads=1)
        best = min(best, time.thread_time() - started)
    return best, digest.hexdigest()[:16]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenarios", nargs="*", type=Path, help="scenario files (default: one per robot class)")
    parser.add_argument("--repeats", type=int, default=25, help="timed runs per scenario (default 25)")
    arguments = parser.parse_args()
    paths = arguments.scenarios or [REPOSITORY / "scenarios" / name for name in DEFAULT_SCENARIOS]
    for path in paths:
        seconds, fingerprint = measure(path, arguments.repeats)
        print(f"{path.stem:32s} CPU {seconds * 1e3:7.2f} ms per run   fingerprint {fingerprint}")


if __name__ == "__main__":
    main()
