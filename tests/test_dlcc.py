"""The DLCC search against docs/model.md §7 checks 10–14, the agreement of its methods, and its contracts.

Expected capacities are the reference prototype's (docs/model.md §7), to its stated tolerance of 0.01 kg.
"""

import math

import h5py
import numpy as np
import pytest
from typer.testing import CliRunner

from cablebot_cli.cli import app
from cablebot_cli.dlcc import NON_MONOTONE_WARNING, find_dlcc
from cablebot_cli.jobs import dlcc_to_file
from cablebot_cli.presets import ROBOT_PRESETS
from cablebot_cli.results import read_result
from cablebot_cli.scenario import load_scenario

CIRCLE = "scenarios/icasbot_circle_dlcc.yaml"
CIRCLE_TORQUE = "scenarios/icasbot_circle_torque_dlcc.yaml"
P2P_TABLE3 = "scenarios/icasbot_p2p_table3_dlcc.yaml"
P2P_EQ24 = "scenarios/icasbot_p2p_eq24_dlcc.yaml"
CAPACITY_TOLERANCE = 0.01  # kg, docs/model.md §7 checks 10–14


def test_holding_still_near_the_base_gives_the_static_closed_form():
    """Check 10: at (0, 0, 0.1) at rest each motor needs τ = r (m + m_p) g₀ √(z² + d_h²)/(6z) (docs/model.md §2), so
    the stall torque allows m_p = 6 z τ_s/(r g₀ √(z² + d_h²)) − m = 3.636 kg. The exact search must agree to 1e-3
    (docs/model.md: closed form, tolerance 1e-3; the speed term vanishes at rest)."""
    preset = ROBOT_PRESETS["icasbot"]
    motor, height = preset["motors"], 0.1
    base_radius, platform_radius = 2 * 0.59 / math.sqrt(3), 2 * 0.085 / math.sqrt(3)
    reach = math.sqrt(base_radius**2 + platform_radius**2 - base_radius * platform_radius)
    closed_form = (6 * height * motor["stall_torque"]
                   / (motor["drum_radius"] * preset["gravity"] * math.hypot(height, reach)) - preset["platform"]["mass"])
    assert closed_form == pytest.approx(3.636, abs=1e-3)
    hold = ["trajectory.start=[0, 0, 0.1, 0, 0, 0]", "trajectory.duration=1.0", "dlcc.method=exact"]
    result = find_dlcc(load_scenario(P2P_TABLE3, hold))
    assert result.capacity == pytest.approx(closed_form, abs=1e-3)


def test_point_to_point_dlcc_with_table3_gains_binds_at_the_final_hold():
    """Check 11: 3.636 kg (the static limit at the target: the final hold binds), torque, late in the move."""
    result = find_dlcc(load_scenario(P2P_TABLE3))
    assert result.outcome == "found"
    assert result.capacity == pytest.approx(3.636, abs=CAPACITY_TOLERANCE)
    assert result.binding.constraint == "torque_limit"
    assert result.binding.time > 5.0  # after the 2%-settling time of 3.9–4.0 s (check 15): the hold at z = 0.1


def test_point_to_point_dlcc_with_eq24_gains_binds_at_the_start():
    """Check 12: 2.918 kg at t = 0, where the initial z command k_p e ≈ 29 m/s² needs the most torque."""
    result = find_dlcc(load_scenario(P2P_EQ24))
    assert result.capacity == pytest.approx(2.918, abs=CAPACITY_TOLERANCE)
    assert result.binding.constraint == "torque_limit" and result.binding.time == 0.0


def test_circle_torque_dlcc_with_a_known_payload_is_the_closed_form():
    """Check 13: 14.656 kg, motor 2, t ≈ 1.90 s; the direct runs either side bracket it (ratio 0.99937 at
    14.645 kg and 1.00063 at 14.665 kg in the prototype). Also the per-time profile's minimum is the answer."""
    result = find_dlcc(load_scenario(CIRCLE_TORQUE))
    assert result.capacity == pytest.approx(14.656, abs=CAPACITY_TOLERANCE)
    assert result.binding.index == 1 and result.binding.time == pytest.approx(1.90, abs=0.05)
    assert not result.warnings
    assert result.last_feasible.monitors.status == "completed"
    assert result.first_infeasible.monitors.status == "torque_limit"
    assert np.max(result.last_feasible.monitors.max_torque_ratio) < 1.0 < np.max(result.first_infeasible.monitors.max_torque_ratio)
    assert np.min(result.profile.capacity) == pytest.approx(result.capacity, rel=1e-12)


def test_circle_torque_dlcc_with_the_nominal_model():
    """Check 14 (torque only): 14.56 kg, motor 5 at t ≈ 0.59 s, the initial sag transient."""
    result = find_dlcc(load_scenario(CIRCLE, ["limits.position_error=null", "dlcc.payload_min=10.0"]))
    assert result.capacity == pytest.approx(14.56, abs=CAPACITY_TOLERANCE)
    assert result.binding.index == 4 and result.binding.time == pytest.approx(0.59, abs=0.05)


@pytest.mark.parametrize("error_bound, expected", [(0.01, 0.456), (0.05, 2.098), (0.10, 3.905), (0.12, 4.593)])
def test_circle_dlcc_with_an_error_bound(error_bound, expected):
    """Check 14: DLCC(E) with the nominal model, Table 2 gains, sat Φ = 10 (the paper's 4.7 kg is E ≈ 0.123 m)."""
    result = find_dlcc(load_scenario(CIRCLE, [f"limits.position_error={error_bound}"]))
    assert result.capacity == pytest.approx(expected, abs=CAPACITY_TOLERANCE)
    assert result.binding.constraint == "error_bound"
    assert result.monotone


@pytest.mark.parametrize("batch_size", [3, 4, 7])
def test_grid_refinement_finds_the_same_capacity_with_small_batches(batch_size):
    """With few points per round a refinement round can be feasible throughout; the crossing is then between its
    heaviest point and the bracket's infeasible end, and the search must go on there (check 14, E = 0.1 m)."""
    result = find_dlcc(load_scenario(CIRCLE, [f"dlcc.batch_size={batch_size}"]))
    assert result.capacity == pytest.approx(3.905, abs=CAPACITY_TOLERANCE)
    assert result.binding.payload_mass - result.capacity <= 0.01


def test_linear_bisect_and_grid_agree_on_a_monotone_case():
    """The three bracketing searches find the same first crossing, to the tolerance, where feasibility is monotone."""
    window = ["limits.position_error=0.05", "dlcc.payload_min=1.6", "dlcc.payload_max=2.6", "dlcc.tolerance=0.05"]
    capacities = {
        method: find_dlcc(load_scenario(CIRCLE, [*window, f"dlcc.method={method}"])).capacity
        for method in ("linear", "bisect", "grid")
    }
    assert max(capacities.values()) - min(capacities.values()) <= 0.05, capacities
    assert capacities["grid"] == pytest.approx(2.098, abs=0.05)


def test_a_linear_search_reports_its_step_as_what_the_capacity_is_known_to():
    """With `dlcc.step` 0.5 kg the linear search knows the capacity to 0.5 kg, not to the 0.01 kg tolerance it does
    not use (which its summary printed): the first infeasible increment lies one step above the answer."""
    result = find_dlcc(load_scenario(CIRCLE, ["dlcc.method=linear", "dlcc.step=0.5", "dlcc.payload_max=6"]))
    assert result.tolerance == 0.5
    assert result.binding.payload_mass - result.capacity == pytest.approx(0.5, abs=1e-12)


def test_exact_agrees_with_grid_on_the_known_payload_circle():
    grid = find_dlcc(load_scenario(CIRCLE_TORQUE, ["dlcc.method=grid", "dlcc.payload_min=13.0", "dlcc.payload_max=16.0"]))
    exact = find_dlcc(load_scenario(CIRCLE_TORQUE))
    assert grid.capacity == pytest.approx(exact.capacity, abs=CAPACITY_TOLERANCE)
    assert grid.binding.index == exact.binding.index


def test_paper_switching_makes_feasibility_non_monotone_and_says_so():
    """docs/model.md §6 case (b): the discontinuous Eq. 19 chatters; with dt = 2 ms a payload above the first
    infeasible one is feasible again. The grid keeps the first crossing and warns."""
    chattering = ["controller.switching=paper", "simulation.time_step=0.002", "limits.position_error=null",
                  "dlcc.payload_min=5.0", "dlcc.payload_max=6.5", "dlcc.batch_size=16"]
    result = find_dlcc(load_scenario(CIRCLE, chattering))
    assert not result.monotone
    assert NON_MONOTONE_WARNING in result.warnings
    first_infeasible = min(trial.payload_mass for trial in result.trials if not trial.feasible)
    assert result.capacity < first_infeasible
    assert any(trial.feasible and trial.payload_mass > first_infeasible for trial in result.trials)


def test_bisection_states_its_assumption():
    result = find_dlcc(load_scenario(CIRCLE, ["dlcc.method=bisect", "dlcc.payload_max=5.0", "dlcc.tolerance=0.05"]))
    assert any("monotone" in warning for warning in result.warnings)


def test_a_range_that_is_feasible_throughout_is_reported_as_a_lower_bound():
    result = find_dlcc(load_scenario(CIRCLE, ["dlcc.payload_max=1.0", "dlcc.batch_size=4"]))
    assert result.outcome == "feasible_over_range" and result.capacity == 1.0 and result.binding is None


def test_the_dlcc_file_holds_the_history_the_answer_and_the_runs_either_side(tmp_path):
    scenario = load_scenario(CIRCLE_TORQUE)
    job = dlcc_to_file(scenario, tmp_path / "torque.dlcc.h5")
    stored = read_result(job.result_path)
    assert stored.kind == "dlcc" and stored.attrs["status"] == "found"
    answer = stored.group_attrs["dlcc"]
    assert answer["capacity"] == job.result.capacity and answer["method"] == "exact"
    assert answer["binding_index"] == 2  # motor 2, 1-based as the table says (README: circle torque DLCC)
    assert "1-based" in answer["binding_index.convention"]
    np.testing.assert_array_equal(stored.datasets["dlcc/history/payload_mass"], [t.payload_mass for t in job.result.trials])
    np.testing.assert_array_equal(stored.datasets["dlcc/history/feasible"], [t.feasible for t in job.result.trials])
    for name in ("payload_mass", "torque_ratio", "time"):
        assert stored.dataset_attrs[f"dlcc/history/{name}"]["units"]
    feasible_run = stored.run("dlcc/last_feasible")
    assert feasible_run.payload_mass == job.result.last_feasible.payload_mass
    np.testing.assert_array_equal(feasible_run.recording.motor_torque, job.result.last_feasible.recording.motor_torque)
    assert stored.run("dlcc/first_infeasible").monitors.status == "torque_limit"
    np.testing.assert_array_equal(stored.datasets["dlcc/profile/capacity"], job.result.profile.capacity)
    rows = {row.quantity: row for row in stored.summary()}
    assert rows["DLCC"].value == job.result.capacity and rows["DLCC"].unit == "kg"
    assert "motor 2" in rows["binding constraint"].value


@pytest.mark.parametrize(
    "override, expected",
    [
        ("dlcc.payload_max=0.0", "payload_max"),
        ("dlcc.payload_min=5.0", "payload_max"),
        ("dlcc.tolerance=0.0", "tolerance"),
        ("dlcc.tolerance=-0.01", "tolerance"),
        ("limits.position_error=0.0", "position_error"),
        ("dlcc.method=exact", "exact"),
    ],
)
def test_bad_dlcc_input_exits_2_without_an_output_file(tmp_path, override, expected):
    output = tmp_path / "out.dlcc.h5"
    overrides = ["--set", override]
    if override.startswith("dlcc.payload_min"):
        overrides += ["--set", "dlcc.payload_max=4.0"]
    outcome = CliRunner().invoke(app, ["dlcc", CIRCLE, "-o", str(output), *overrides])
    assert outcome.exit_code == 2, outcome.output
    assert expected in outcome.output and "Traceback" not in outcome.output
    assert not output.exists() and not list(tmp_path.iterdir())


def test_dlcc_refuses_to_overwrite_without_force(tmp_path):
    output = tmp_path / "out.dlcc.h5"
    arguments = ["dlcc", CIRCLE_TORQUE, "-o", str(output), "-q"]
    assert CliRunner().invoke(app, arguments).exit_code == 0
    with h5py.File(output) as file:
        first_capacity = file["dlcc"].attrs["capacity"]
    refused = CliRunner().invoke(app, arguments)
    assert refused.exit_code == 2 and "--force" in refused.output
    assert CliRunner().invoke(app, [*arguments, "--force"]).exit_code == 0
    with h5py.File(output) as file:
        assert file["dlcc"].attrs["capacity"] == first_capacity
