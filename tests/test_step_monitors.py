"""The kernel's per-step monitors (cablebot_cli/step_monitors.py), called directly: the order in which a step's
violations and divergences are reported, and the running extremes against numpy on random steps.

The closed-loop tests exercise these inside whole runs; here each rule of the README's "Statuses" paragraph (which
event a step reports when several happen at once) is checked on its own. Exact comparisons: the functions only compare
and copy floats, except envelope usage (τ/τ_u or τ/τ_l), which numpy computes with the same one division.
"""

import math

import numpy as np
import pytest

from cablebot_cli.kernel_arrays import (
    STATUS_COMPLETED,
    STATUS_ERROR_BOUND,
    STATUS_ILL_CONDITIONED,
    STATUS_LEFT_WORKSPACE,
    STATUS_MIN_TENSION,
    STATUS_NON_FINITE,
    STATUS_ORIENTATION_SINGULAR,
    STATUS_TENSION_INFEASIBLE,
    STATUS_TORQUE_LIMIT,
)
from cablebot_cli.step_monitors import divergence_event, first_violation, reset_cable_extremes, track_cable_extremes

HEIGHT = 3.0  # frame height H [m]
MAX_PITCH = 1.4  # [rad]
MAX_CONDITION = 1e6


def _divergence(finite=True, z=1.5, pitch_slot=4, pitch=0.0, condition=10.0):
    return divergence_event(finite, 2, z, HEIGHT, pitch_slot, pitch, MAX_PITCH, condition, MAX_CONDITION)


def test_a_step_inside_every_bound_has_not_diverged():
    status, index, value = _divergence()
    assert (status, index) == (STATUS_COMPLETED, -1) and math.isnan(value)


@pytest.mark.parametrize(
    "arguments, expected",
    [
        # Each divergence alone, with the DOF and value it reports.
        ({"finite": False}, (STATUS_NON_FINITE, -1, None)),
        ({"z": 0.0}, (STATUS_LEFT_WORKSPACE, 2, 0.0)),
        ({"z": HEIGHT + 0.1}, (STATUS_LEFT_WORKSPACE, 2, HEIGHT + 0.1)),
        ({"pitch": -MAX_PITCH}, (STATUS_ORIENTATION_SINGULAR, 4, MAX_PITCH)),
        ({"condition": 2 * MAX_CONDITION}, (STATUS_ILL_CONDITIONED, -1, 2 * MAX_CONDITION)),
        # Several at once: the first in the list above wins.
        ({"finite": False, "z": -1.0, "pitch": 2.0}, (STATUS_NON_FINITE, -1, None)),
        ({"z": -1.0, "pitch": 2.0, "condition": 1e9}, (STATUS_LEFT_WORKSPACE, 2, -1.0)),
        ({"pitch": 2.0, "condition": 1e9}, (STATUS_ORIENTATION_SINGULAR, 4, 2.0)),
        # A class without a pitch (slot −1) never reports one, whatever the value passed.
        ({"pitch_slot": -1, "pitch": 2.0}, (STATUS_COMPLETED, -1, None)),
    ],
)
def test_divergences_are_reported_in_order_with_their_dof_and_value(arguments, expected):
    status, index, value = _divergence(**arguments)
    assert (status, index) == expected[:2]
    if expected[2] is None:
        assert math.isnan(value)
    else:
        assert value == expected[2]


def _violation(distribution_failed=False, worst_motor=-1, in_window=True, error=(0.0, 0.0, 0.0), tension=(5.0, 5.0)):
    error = np.array(error, dtype=float)
    return first_violation(
        distribution_failed, 1, 3, np.array([7.0, 8.0]), worst_motor, 1.25, in_window, error, 3,
        float(np.linalg.norm(error)), 0.1, np.array([0.05, 0.2, 0.2]), np.array(tension, dtype=float), 1.0,
    )


@pytest.mark.parametrize(
    "arguments, expected",
    [
        ({}, (STATUS_COMPLETED, -1, None, 0)),
        # Each constraint alone.
        ({"distribution_failed": True}, (STATUS_TENSION_INFEASIBLE, 1, 8.0, 3)),
        ({"worst_motor": 0}, (STATUS_TORQUE_LIMIT, 0, 1.25, 0)),
        ({"error": (0.02, -0.09, 0.06)}, (STATUS_ERROR_BOUND, 1, math.sqrt(0.02**2 + 0.09**2 + 0.06**2), 0)),
        ({"error": (0.06, 0.0, 0.0)}, (STATUS_ERROR_BOUND, 0, 0.06, 0)),  # inside E, outside its own DOF bound
        ({"tension": (5.0, 0.5)}, (STATUS_MIN_TENSION, 1, 0.5, 0)),
        # Outside the error window an error counts for nothing.
        ({"in_window": False, "error": (0.3, 0.0, 0.0)}, (STATUS_COMPLETED, -1, None, 0)),
        # Several at once: tension distribution, then torque, then error, then minimum tension.
        ({"distribution_failed": True, "worst_motor": 0, "tension": (0.0, 0.0)}, (STATUS_TENSION_INFEASIBLE, 1, 8.0, 3)),
        ({"worst_motor": 0, "error": (0.5, 0.0, 0.0), "tension": (0.0, 0.0)}, (STATUS_TORQUE_LIMIT, 0, 1.25, 0)),
        ({"error": (0.5, 0.0, 0.0), "tension": (0.0, 0.0)}, (STATUS_ERROR_BOUND, 0, 0.5, 0)),
    ],
)
def test_violations_are_reported_in_order_with_their_index_value_and_bound(arguments, expected):
    status, index, value, bound = _violation(**arguments)
    assert (status, index, bound) == (expected[0], expected[1], expected[3])
    if expected[2] is None:
        assert math.isnan(value)
    else:
        assert value == pytest.approx(expected[2], rel=1e-15)


def test_the_running_extremes_are_numpys_over_the_steps_and_name_the_worst_motor_outside_its_envelope():
    """Twenty random steps of four motors, some torques outside their envelopes and some tensions negative."""
    generator = np.random.default_rng(7)
    steps, motors = 20, 4
    upper = generator.uniform(0.5, 2.0, (steps, motors))
    lower = -generator.uniform(0.5, 2.0, (steps, motors))
    torque = generator.uniform(-2.5, 2.5, (steps, motors))
    tension = generator.uniform(-1.0, 10.0, (steps, motors))
    extremes = [np.empty(motors), np.empty(motors, dtype=np.int64), np.empty(motors), np.empty(motors), np.empty(motors)]
    reset_cable_extremes(*extremes)
    usage = np.where(torque >= 0.0, torque / upper, torque / lower)
    outside = (torque > upper) | (torque < lower)
    for step in range(steps):
        worst_motor, worst_ratio, slack = track_cable_extremes(
            step, torque[step], lower[step], upper[step], tension[step], *extremes
        )
        if outside[step].any():
            expected_motor = int(np.argmax(np.where(outside[step], usage[step], -np.inf)))
            assert (worst_motor, worst_ratio) == (expected_motor, usage[step, expected_motor])
        else:
            assert worst_motor == -1
        assert slack == bool((tension[step] < 0.0).any())
    max_ratio, max_ratio_step, min_margin, min_tension, max_tension = extremes
    np.testing.assert_array_equal(max_ratio, usage.max(axis=0))
    np.testing.assert_array_equal(max_ratio_step, usage.argmax(axis=0))
    np.testing.assert_array_equal(min_margin, np.minimum(upper - torque, torque - lower).min(axis=0))
    np.testing.assert_array_equal(min_tension, tension.min(axis=0))
    np.testing.assert_array_equal(max_tension, tension.max(axis=0))
    assert outside.any() and (tension < 0.0).any()  # the data exercise both branches


def test_a_tension_held_at_min_tension_up_to_round_off_is_on_its_bound_and_one_further_off_is_below_it():
    """The distribution holds a cable at min_tension and the plant's T = (τ + …)/r of that τ comes back from it by
    round-off (1.9999999999999998 N for 2 N, −4e-18 N for 0 in the runs that showed it): that is on the bound.
    A micronewton below is a violation (BOUND_ROUND_OFF is 1e-9 of the step's largest tension, here 5e-9 N)."""
    one_ulp_below = np.nextafter(1.0, 0.0)
    assert _violation(tension=(5.0, one_ulp_below))[0] == STATUS_COMPLETED
    assert _violation(tension=(5.0, 1.0 - 1e-6))[:2] == (STATUS_MIN_TENSION, 1)
    assert _violation(tension=(5.0, 1.0 - 4e-9))[0] == STATUS_COMPLETED
    assert _violation(tension=(5.0, 1.0 - 6e-9))[0] == STATUS_MIN_TENSION


def test_a_torque_on_its_envelope_up_to_round_off_is_inside_and_a_cable_at_zero_up_to_round_off_is_not_slack():
    upper, lower = np.array([2.0, 2.0]), np.array([-1.5, -1.5])
    extremes = [np.empty(2), np.empty(2, dtype=np.int64), np.empty(2), np.empty(2), np.empty(2)]

    def step(torque, tension):
        reset_cable_extremes(*extremes)
        return track_cable_extremes(0, np.array(torque), lower, upper, np.array(tension), *extremes)

    worst_motor, _, slack = step([1.0, np.nextafter(2.0, 3.0)], [10.0, -4e-18])
    assert worst_motor == -1 and not slack
    worst_motor, _, _ = step([1.0, np.nextafter(-1.5, -3.0)], [10.0, 0.0])
    assert worst_motor == -1
    # 1e-9 of the envelope's larger side (2 N·m) is 2e-9 N·m; 1e-9 of the largest tension (10 N) is 1e-8 N.
    worst_motor, worst_ratio, slack = step([1.0, 2.0 + 1e-8], [10.0, -2e-8])
    assert (worst_motor, worst_ratio, slack) == (1, (2.0 + 1e-8) / 2.0, True)
