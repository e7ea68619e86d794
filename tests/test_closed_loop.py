"""The closed loop against docs/model.md §7 checks 9, 14 (errors), 15 and 16, and the simulator's contracts.

All runs go through `simulator.simulate`/`run_payloads`, the functions `cablebot simulate` uses.
"""

import numpy as np
import pytest

from cablebot_cli.robot.kinematics import cable_kinematics, jacobian_condition
from cablebot_cli.scenario import load_scenario
from cablebot_cli.simulator import prepare, run_payloads, simulate
from conftest import EQ24_DAMPING, EQ24_STIFFNESS, decoupled_error

CIRCLE = "scenarios/icasbot_circle.yaml"
DISTURBED = "scenarios/icasbot_circle_disturbed.yaml"
P2P = "scenarios/icasbot_p2p.yaml"
TABLE3_GAINS = [
    "controller.gains.position_weight=[1.0, 1.0, 10.0, 1.0, 1.0, 1.0]",
    "controller.gains.velocity_weight=[1.0, 1.0, 10.0, 1.0, 1.0, 1.0]",
    "controller.gains.input_weight=[1.0, 1.0, 0.1, 1.0, 1.0, 1.0]",
]


def test_zero_error_tracking_of_the_circle_with_positive_tensions():
    """Check 9 (RK4, dt = 2e-3): with m̂ = m and d = 0 the closed loop is Ẍ = a, so e ≡ 0 up to integration
    error: max‖e‖ < 1e-6 m; T ∈ [2.718, 3.479] N and τ ∈ [0.0408, 0.0522] N·m (prototype, printed to 4 digits,
    so ±1e-3 N and ±1e-4 N·m)."""
    run = simulate(load_scenario(CIRCLE, ["simulation.time_step=0.002"]))
    monitors, recording = run.monitors, run.recording
    assert monitors.status == "completed" and not monitors.slack
    assert monitors.max_position_error < 1e-6
    assert recording.cable_tension.min() == pytest.approx(2.718, abs=1e-3)
    assert recording.cable_tension.max() == pytest.approx(3.479, abs=1e-3)
    assert recording.motor_torque.min() == pytest.approx(0.0408, abs=1e-4)
    assert recording.motor_torque.max() == pytest.approx(0.0522, abs=1e-4)
    np.testing.assert_allclose(monitors.min_tension, recording.cable_tension.min(axis=0))


@pytest.mark.parametrize("payload, expected_error", [(1.0, 0.0225), (2.0, 0.0474), (4.7, 0.1230)])
def test_nominal_model_error_grows_with_the_unknown_payload(payload, expected_error):
    """Check 14: controller model without the payload, Table 2 gains, sat Φ = 10: max‖e_pos‖ (prototype, ±5e-4 m)."""
    scenario = load_scenario(CIRCLE, ["controller.model_mass=nominal", "limits.position_error=1.0"])
    (run,) = run_payloads(prepare(scenario), [payload], record=False)
    assert run.monitors.max_position_error == pytest.approx(expected_error, abs=5e-4)


def _settling_time(time, error_norm, fraction=0.02):
    outside = np.nonzero(error_norm > fraction * error_norm[0])[0]
    return time[outside[-1] + 1]


@pytest.mark.parametrize(
    "overrides, stiffness, damping, expected_settling",
    [
        ([], EQ24_STIFFNESS, EQ24_DAMPING, 3.3),
        (TABLE3_GAINS, [1, 1, 10], [np.sqrt(3), np.sqrt(3), np.sqrt(120)], 3.95),
    ],
    ids=["eq24", "table3"],
)
def test_point_to_point_settles_like_the_decoupled_error_system(overrides, stiffness, damping, expected_settling):
    """Check 15: known payload ⇒ Ẍ = a, so each DOF follows ë + k_d ė + k_p e = 0 exactly (closed form, 1e-6 m
    for RK4 at dt = 1 ms); 2%-settling 3.3 s (Eq. 24) and 3.9–4.0 s (Table 3), ±0.1 s; final error 0."""
    run = simulate(load_scenario(P2P, ["payload.mass=0.0", *overrides]))
    recording = run.recording
    initial_error = recording.error[0, :3]
    np.testing.assert_allclose(
        recording.error[:, :3], decoupled_error(recording.time, initial_error, stiffness, damping), atol=1e-6
    )
    error_norm = np.linalg.norm(recording.error[:, :3], axis=1)
    assert _settling_time(recording.time, error_norm) == pytest.approx(expected_settling, abs=0.1)
    assert run.monitors.final_position_error < 1e-6


def test_torque_disturbance_with_the_default_boundary_layer_diverges_and_says_when_and_why():
    """Check 16: Eq. 23 with Φ = 10 diverges (the platform tumbles out of the workspace the coordinates cover);
    the run stops, and records the reason, the time and the offending value."""
    scenario = load_scenario(DISTURBED, ["controller.boundary_layer=10.0"])
    run = simulate(scenario)
    monitors = run.monitors
    assert monitors.stopped
    assert monitors.status in {"left_workspace", "orientation_singular", "ill_conditioned", "non_finite"}
    assert 0.0 < monitors.event_time < 8.0
    # The offending value is past the bound the status names (the pitch is DOF 4, 0-based).
    limits = scenario.limits
    beyond = {
        "left_workspace": not 0.0 < monitors.event_value < scenario.robot.frame_height,
        "orientation_singular": monitors.event_index == 4 and abs(monitors.event_value) > limits.max_pitch,
        "ill_conditioned": monitors.event_value > limits.max_condition,
        "non_finite": True,
    }
    assert beyond[monitors.status]
    assert monitors.end_time == pytest.approx(monitors.event_time)
    assert run.recording.time[-1] == pytest.approx(monitors.event_time)


def test_torque_disturbance_with_a_thin_boundary_layer_is_rejected():
    """Check 16: Φ = 1: ‖e_pos‖ ≤ 0.026 m and every tension stays positive."""
    monitors = simulate(load_scenario(DISTURBED)).monitors
    assert monitors.status == "completed"
    assert monitors.max_position_error <= 0.026
    assert not monitors.slack and monitors.min_tension.min() > 0


def test_acceleration_disturbance_gives_the_linear_steady_state_amplitude():
    """Check 16, acceleration reading: in the band each DOF is ë + k_d ė + k_p e = d(t), so the steady error
    amplitude is A/|k_p − ω² + j k_d ω| = 0.5/|375 + 200j| = 1.18 mm per DOF, √3× that for the three in-phase
    translations: 2.04 mm (docs/model.md §7 check 16: "≤ 2.04 mm"). The start transient may add a little: 5%."""
    monitors = simulate(load_scenario(DISTURBED, ["disturbance.kind=acceleration", "controller.boundary_layer=10.0"])).monitors
    steady_amplitude = np.sqrt(3) * 0.5 / abs(400 - 25 + 1j * 40 * 5)
    assert monitors.max_position_error == pytest.approx(steady_amplitude, rel=0.05)


def test_a_batch_of_payloads_gives_the_same_numbers_as_separate_runs():
    """The batch axis is independent per element: bitwise the same monitors as one-payload calls."""
    prepared = prepare(load_scenario(CIRCLE, ["controller.model_mass=nominal", "limits.position_error=1.0"]))
    payloads = [0.0, 1.5, 3.0]
    batch = run_payloads(prepared, payloads, record=False)
    for payload, batched in zip(payloads, batch):
        (single,) = run_payloads(prepared, [payload], record=False)
        assert batched.monitors.max_position_error == single.monitors.max_position_error
        np.testing.assert_array_equal(batched.monitors.max_torque_ratio, single.monitors.max_torque_ratio)


def test_threads_claim_every_element_once_however_long_its_run(monkeypatch):
    """Two threads claiming elements as they finish: with runs that stop early (heavy payloads against a tight
    error bound) mixed with full ones, every element is run exactly once and gets its one-payload numbers."""
    from cablebot_cli import closed_loop

    prepared = prepare(load_scenario(CIRCLE, ["controller.model_mass=nominal", "limits.position_error=0.1"]))
    payloads = [0.0, 12.0, 1.0, 15.0, 18.0, 2.0, 20.0]
    claimed: list[int] = []
    compiled = closed_loop._specialised_kernel

    def counting_kernel(arguments: tuple):
        kernel = compiled(arguments)

        def run(element: int, *rest) -> None:
            claimed.append(element)
            kernel(element, *rest)
        return run
    monkeypatch.setattr(closed_loop, "_specialised_kernel", counting_kernel)
    batch = run_payloads(prepared, payloads, record=False, stop_on_violation=True, threads=2)
    assert sorted(claimed) == list(range(len(payloads)))
    monkeypatch.undo()
    end_times = set()
    for payload, batched in zip(payloads, batch):
        (single,) = run_payloads(prepared, [payload], record=False, stop_on_violation=True)
        assert (batched.monitors.status, batched.monitors.end_time) == (single.monitors.status, single.monitors.end_time)
        assert batched.monitors.max_position_error == single.monitors.max_position_error
        end_times.add(single.monitors.end_time)
    assert len(end_times) >= 3  # the runs do end at different times: the claims were uneven


def test_progress_reports_every_step_once_and_changes_nothing():
    """`on_progress` sees the steps of the whole batch, never decreasing, ending at B·N; the runs are bitwise those
    without it (the kernel only publishes its step count)."""
    prepared = prepare(load_scenario(CIRCLE, ["trajectory.duration=40", "limits.position_error=1.0"]))
    payloads = [0.0, 2.0, 4.0]
    reports = []
    with_progress = run_payloads(prepared, payloads, record=False,
                                 on_progress=lambda done, in_all: reports.append((done, in_all)))
    without = run_payloads(prepared, payloads, record=False)
    steps_in_all = len(payloads) * prepared.n_steps
    assert reports[-1] == (steps_in_all, steps_in_all)
    assert all(in_all == steps_in_all for _, in_all in reports)
    done = [count for count, _ in reports]
    assert done == sorted(done) and 0 <= done[0]
    for reported, plain in zip(with_progress, without):
        assert reported.monitors.max_position_error == plain.monitors.max_position_error
        np.testing.assert_array_equal(reported.monitors.min_tension, plain.monitors.min_tension)


@pytest.mark.parametrize(
    "overrides",
    [["simulation.record_every=4"],  # 8000 steps: every sample on the stride, the reference rows a slice
     ["simulation.record_every=7"],  # the last sample (step 8000) off the stride
     ["simulation.record_every=4", "payload.mass=8.0", "limits.position_error=0.01"],  # stops at step 51
     ["simulation.record_every=7", "disturbance.kind=motor_torque", "disturbance.amplitude=0.5",
      "disturbance.frequency=5.0"]],  # a torque disturbance (Eq. 23) on top of the commanded torque
    ids=["evenly_spaced", "last_sample_off_the_stride", "stopped_early", "disturbed"],
)
def test_the_recorded_reference_is_the_excitation_at_the_recorded_steps(overrides):
    """Whether the recording's reference columns are views (samples evenly spaced) or gathered rows, they hold
    X_d, Ẋ_d, Ẍ_d and the disturbance of the half-step grid at each recorded step, row 2k for step k; and the
    error and the applied torque the kernel records are bit for bit X − X_d and τ_c + d at those rows."""
    prepared = prepare(load_scenario(CIRCLE, ["controller.model_mass=nominal", *overrides]))
    (run,) = run_payloads(prepared, [prepared.scenario.payload.mass], record=True, stop_on_violation=True)
    recording, excitation = run.recording, prepared.excitation
    rows = 2 * np.rint(recording.time / prepared.time_step).astype(int)
    assert rows[-1] == 2 * round(run.monitors.end_time / prepared.time_step)
    np.testing.assert_array_equal(recording.reference_pose, excitation.reference_pose[rows])
    np.testing.assert_array_equal(recording.reference_velocity, excitation.reference_velocity[rows])
    np.testing.assert_array_equal(recording.reference_acceleration, excitation.reference_acceleration[rows])
    np.testing.assert_array_equal(recording.error, recording.pose - excitation.reference_pose[rows])
    np.testing.assert_array_equal(recording.motor_torque_applied,
                                  recording.motor_torque + excitation.disturbance_torque[rows])


def test_the_kernel_is_looked_up_by_a_key_that_tells_apart_every_type_numba_does():
    """`closed_loop._type_key` stands for the kernel's signature: arguments with equal keys must have equal numba
    types, or a batch would call a kernel compiled for other types (layouts, read-only arrays, dtypes, tuples)."""
    from collections import namedtuple

    import numba

    from cablebot_cli.closed_loop import _type_key

    square = np.arange(12.0).reshape(3, 4)
    read_only = square.copy()
    read_only.flags.writeable = False
    Pair = namedtuple("Pair", "first second")
    values = [
        square, square.copy(), np.asfortranarray(square), square[:, ::2], square.T, read_only, square.astype(np.float32),
        square.astype(np.int64), square[0], square[:, 0], np.zeros((3, 4, 2)), 1.5, np.float64(1.5), 3, True, None,
        Pair(square, square[0]), Pair(square, square[:, 0]), Pair(square[0], square[0]), (square[0], square[0]),
        Pair(read_only, square[0]), Pair(1.5, 2.5), Pair(1, 2.5),
    ]
    for first in values:
        for second in values:
            if _type_key(first) == _type_key(second):
                assert numba.typeof(first) == numba.typeof(second), (first, second)


def test_recording_and_monitors_agree():
    scenario = load_scenario(CIRCLE, ["controller.model_mass=nominal", "payload.mass=2.0", "limits.position_error=1.0"])
    run = simulate(scenario)
    recording, monitors = run.recording, run.monitors
    error_norm = np.linalg.norm(recording.error[:, :3], axis=1)
    assert monitors.max_position_error == pytest.approx(error_norm.max(), rel=1e-12)
    usage = np.where(recording.motor_torque >= 0, recording.motor_torque / recording.torque_upper,
                     recording.motor_torque / recording.torque_lower)
    np.testing.assert_allclose(monitors.max_torque_ratio, usage.max(axis=0), rtol=1e-12)
    # β̇ = −q̇/r [R3], against central differences of the recorded cable lengths (every step recorded), whose
    # truncation error is at most dt²/6·max|q⃛|/r, q⃛ from third differences of the same lengths; 10% margin for the
    # third differences' own error (the round-off of the differences, ~1e-11 rad/s, is far below).
    time_step, drum_radius = scenario.simulation.time_step, prepare(scenario).robot.drum_radius
    lengths = recording.cable_length
    assert np.allclose(np.diff(recording.time), time_step)
    speed_from_lengths = -(lengths[2:] - lengths[:-2]) / (2 * time_step * drum_radius)
    jerk = np.abs(lengths[3:] - 3 * lengths[2:-1] + 3 * lengths[1:-2] - lengths[:-3]).max(axis=0) / time_step**3
    truncation_bound = 1.1 * time_step**2 / 6 * jerk / drum_radius
    assert np.all(np.abs(recording.motor_speed[1:-1] - speed_from_lengths) <= truncation_bound)


def test_a_torque_violation_is_reported_without_stopping_a_simulation():
    """Check 12's case as a plain simulation: 4 kg with the Eq. 24 gains exceeds the envelope at t = 0."""
    monitors = simulate(load_scenario(P2P)).monitors
    assert monitors.status == "torque_limit"
    assert not monitors.stopped and monitors.end_time == pytest.approx(15.0)
    assert monitors.event_time == 0.0 and monitors.event_value > 1.0


@pytest.mark.parametrize("scenario_file", [CIRCLE, "scenarios/spatial_8cable_move.yaml", "scenarios/fig9_planar_point.yaml"])
def test_the_condition_monitor_is_the_condition_of_the_jacobian_at_each_recorded_pose(scenario_file):
    """The kernel's cond(S_j) (m = n: from the controller's LU of S_jᵀ; m > n: from the LU of S_jᵀS_j) against
    numpy's 1-norm condition of S_j computed at the recorded poses (`kinematics.jacobian_condition`). Both are the
    exact 1-norm condition from an LU (no estimate), so they differ by round-off only: rel 1e-9 at cond ≤ 1e3."""
    scenario = load_scenario(scenario_file)
    prepared = prepare(scenario)
    recording = run_payloads(prepared, [scenario.payload.mass], record=True)[0].recording
    robot = prepared.robot
    samples = np.linspace(0, recording.time.size - 1, 25).astype(int)
    expected = [
        jacobian_condition(cable_kinematics(recording.pose[sample], recording.velocity[sample], robot.base_points,
                                            robot.platform_points, robot.coordinates).jacobian)
        for sample in samples
    ]
    assert max(expected) < 1e3
    np.testing.assert_allclose(recording.jacobian_condition[samples], expected, rtol=1e-9)
