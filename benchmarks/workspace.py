"""Wall time of a 50 × 50 × 20 position map of the ICaSbot. Run: python benchmarks/workspace.py

The map of the README's Speed table: x, y ∈ [−0.3, 0.3] m (50 each), z ∈ [0.1, 1.1] m (20), at the home
orientation, static capacity and cond(S_j), no payloads (the statics of each payload cost about 0.2 ms per pose
more; the second figure times them on a 10 × 10 × 10 map). Prints each stage: the Jacobians (the compiled
kinematics in a Python loop), the capacity LPs (chunks of 500 poses, one block-diagonal HiGHS LP each), cond(S_j),
and the whole `compute_map`, the best of a few repeats.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np

from cablebot_cli.capacity import DEFAULT_CHUNK_POSES, capacity_of_jacobians, jacobian_conditions, jacobians, tension_bounds
from cablebot_cli.simulator import robot_arrays
from cablebot_cli.studies.maps import compute_map, read_map

REPEATS = 3
SCENARIO = Path(__file__).resolve().parent.parent / "scenarios" / "icasbot_p2p.yaml"
MAP_TEXT = """name: benchmark_icasbot
base: {base}
workspace:
  axes:
    x: {{linspace: [-0.3, 0.3, {count_xy}]}}
    y: {{linspace: [-0.3, 0.3, {count_xy}]}}
    z: {{linspace: [0.1, 1.1, {count_z}]}}
  pose: [0, 0, 0.45, 0, 0, 0]
  payloads: {payloads}
"""


def _map(directory: Path, count_xy: int, count_z: int, payloads: str) -> object:
    path = directory / f"map_{count_xy}_{count_z}.yaml"
    path.write_text(MAP_TEXT.format(base=SCENARIO, count_xy=count_xy, count_z=count_z, payloads=payloads))
    return read_map(path)


def _best(function: object) -> float:
    times = []
    for _ in range(REPEATS):
        started = time.perf_counter()
        function()
        times.append(time.perf_counter() - started)
    return min(times)


def main() -> None:
    with tempfile.TemporaryDirectory() as directory:
        big = _map(Path(directory), 50, 20, "[]")
        small = _map(Path(directory), 10, 10, "[5.0]")
    robot = robot_arrays(big.scenario)
    poses = big.poses()
    compute_map(small)  # warm: load the compiled kernels once
    stack = jacobians(robot, poses)
    lower, upper = tension_bounds(robot, 0.0)
    chunks = [stack[start : start + DEFAULT_CHUNK_POSES] for start in range(0, len(stack), DEFAULT_CHUNK_POSES)]
    print(f"ICaSbot map of {len(poses)} poses (50 x 50 x 20), best of {REPEATS}:")
    print(f"  Jacobians                 {_best(lambda: jacobians(robot, poses)):7.2f} s")
    lp = _best(lambda: [capacity_of_jacobians(chunk, robot.z_slot, robot.gravity, 1.1, lower, upper) for chunk in chunks])
    print(f"  capacity LPs ({len(chunks)} chunks)   {lp:7.2f} s ({lp / len(poses) * 1e6:.0f} us per pose)")
    print(f"  cond(S_j)                 {_best(lambda: jacobian_conditions(stack)):7.2f} s")
    print(f"  compute_map, end to end   {_best(lambda: compute_map(big)):7.2f} s (target <= 10 s)")
    statics = _best(lambda: compute_map(small))
    print(f"  10 x 10 x 10 map with one payload's statics: {statics:.2f} s "
          f"({statics / small.point_count * 1e3:.2f} ms per pose, capacity included)")
    capacity = compute_map(big).capacity
    print(f"  largest capacity {np.nanmax(capacity):.3f} kg, smallest {np.nanmin(capacity):.3f} kg")


if __name__ == "__main__":
    main()
