"""Time per call of the tension distribution as the kernel calls it. Run: python benchmarks/distribution.py

`distribute_tensions_into` is called from a compiled loop with one workspace (as in the kernel, once per RK4
stage) for:
1. an 8-cable spatial robot, no bound active (one n×n Cholesky: the weighted minimum-norm solution),
2. the same robot with the upper bounds of two cables cut below their minimum-norm tensions (2 active bounds),
3. a 4-cable planar robot (x, z, θ), no bound active (lower bounds 0, all minimum-norm tensions positive),
each for both methods where it applies. Prints the mean over many calls (best of several repeats).
"""

from __future__ import annotations

import time

import numpy as np

from cablebot_cli.jit import compiled
from cablebot_cli.robot.distribution import (
    DISTRIBUTION_CLOSED_FORM,
    DISTRIBUTION_QUADRATIC,
    distribute_tensions,
    distribute_tensions_into,
    later_stages,
    new_distribution_workspace,
)

CALLS = 200_000
REPEATS = 5


@compiled
def _call_repeatedly(method, jacobian, force, lower, upper, weights, tensions, calls, later_stages_address):
    n_cables, n_dof = jacobian.shape
    work = new_distribution_workspace(n_dof, later_stages_address)
    feasible_calls = 0
    for _ in range(calls):
        feasible, _, _ = distribute_tensions_into(method, jacobian, force, lower, upper, weights, work, tensions)
        feasible_calls += feasible
    return feasible_calls


def spatial_jacobian() -> np.ndarray:
    """8 cables from the corners of a 2 × 2 × 0.4 m frame to the crossed corners of a 0.2 × 0.2 × 0.1 m platform
    at (0.05, −0.03, 0.45), no rotation: rows [−u_iᵀ, −(b_i × u_i)ᵀ]."""
    corners = np.array([[x, y, z] for z in (-0.2, 0.2) for x, y in ((1, 1), (-1, 1), (-1, -1), (1, -1))], dtype=float)
    attachments = corners[[1, 0, 3, 2, 5, 4, 7, 6]] * [0.1, 0.1, 0.25]
    directions = corners - np.array([0.05, -0.03, 0.45]) - attachments
    directions /= np.linalg.norm(directions, axis=1)[:, None]
    return np.hstack([-directions, -np.cross(attachments, directions)])


def planar_jacobian() -> np.ndarray:
    """4 cables in the x–z plane from anchors at x = ±0.4, ±0.6 m on the ceiling (z = 0) to the ends of a 0.1 m
    bar at (0.02, 0.4), crossed: rows [−u_x, −u_z, −(b_i × u_i)_y]."""
    anchors = np.array([[-0.6, 0.0, 0.0], [-0.4, 0.0, 0.0], [0.4, 0.0, 0.0], [0.6, 0.0, 0.0]])
    attachments = np.array([[-0.05, 0.0, -0.02], [0.05, 0.0, -0.02], [-0.05, 0.0, -0.02], [0.05, 0.0, -0.02]])
    directions = anchors - np.array([0.02, 0.0, 0.4]) - attachments
    directions /= np.linalg.norm(directions, axis=1)[:, None]
    moments = np.cross(attachments, directions)
    return np.column_stack([-directions[:, 0], -directions[:, 2], -moments[:, 1]])


def microseconds_per_call(method: int, jacobian, force, lower, upper) -> float:
    weights = np.ones(len(lower))
    tensions = np.empty(len(lower))
    arguments = (method, jacobian, force, lower, upper, weights, tensions)
    _call_repeatedly(*arguments, 10, later_stages.address())  # compile or load
    best = np.inf
    for _ in range(REPEATS):
        start = time.perf_counter()
        _call_repeatedly(*arguments, CALLS, later_stages.address())
        best = min(best, time.perf_counter() - start)
    return best / CALLS * 1e6


def main() -> None:
    spatial = spatial_jacobian()
    spatial_force = np.array([1.0, -0.5, -2.0 * 9.81, 0.02, -0.01, 0.005])
    minimum_norm = -spatial @ np.linalg.solve(spatial.T @ spatial, spatial_force)
    wide = np.full(8, -1e3), np.full(8, 1e3)
    assert np.all(np.abs(minimum_norm) < 1e3)
    cut_upper = np.full(8, 1e3)
    two_largest = np.argsort(minimum_norm)[-2:]
    cut_upper[two_largest] = 0.8 * minimum_norm[two_largest]
    cut = np.full(8, -1e3), cut_upper
    result = distribute_tensions(spatial, spatial_force, *cut)
    assert result.feasible and np.count_nonzero(result.tensions == cut_upper) == 2
    planar = planar_jacobian()
    planar_force = np.array([0.5, -1.5 * 9.81, 0.01])
    planar_bounds = np.zeros(4), np.full(4, 1e3)
    planar_minimum_norm = -planar @ np.linalg.solve(planar.T @ planar, planar_force)
    assert np.all(planar_minimum_norm > 0.0)
    cases = [
        ("8-cable spatial, no active bound", spatial, spatial_force, wide),
        ("8-cable spatial, 2 active bounds", spatial, spatial_force, cut),
        ("4-cable planar, no active bound", planar, planar_force, planar_bounds),
    ]
    print(f"mean time per call of distribute_tensions_into, best of {REPEATS} × {CALLS} calls in a compiled loop")
    for name, jacobian, force, (lower, upper) in cases:
        quadratic = microseconds_per_call(DISTRIBUTION_QUADRATIC, jacobian, force, lower, upper)
        closed_form = microseconds_per_call(DISTRIBUTION_CLOSED_FORM, jacobian, force, lower, upper)
        print(f"  {name:34s} quadratic {quadratic:6.3f} µs   closed_form {closed_form:6.3f} µs")


if __name__ == "__main__":
    main()
