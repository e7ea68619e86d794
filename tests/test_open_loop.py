"""The open-loop law (docs/model.md §11): the nominal closed loop's torques replayed without feedback ("check 22": the
row of the reference checks in docs/model.md §7)."""

from __future__ import annotations

import numpy as np
import pytest

from cablebot_cli.jobs import simulate_to_file
from cablebot_cli.results import read_result
from cablebot_cli.scenario import ScenarioError, load_scenario
from cablebot_cli.simulator import simulate

from conftest import REPOSITORY

SCENARIOS = REPOSITORY / "scenarios"
SHORT = ["trajectory.duration=3.0", "simulation.time_step=0.002"]


def _run(name: str, *overrides: str):
    return simulate(load_scenario(SCENARIOS / name, [*SHORT, *overrides]))


@pytest.mark.parametrize("name, source", [("fig19_open_loop.yaml", "lqr"), ("fig9_planar_point.yaml", "smc")])
def test_on_the_nominal_plant_the_open_loop_retraces_the_closed_loop(name, source):
    """Check 22: with nothing unknown the replayed torques reproduce the closed-loop path to 1e-9 m (here to
    the last bit: the plant sees the very torques, stage by stage). Covers a 6×6 robot and a 2-DOF one on three
    cables (through its tension distribution)."""
    overrides = ["payload.mass=0", "controller.model_mass=nominal"]
    closed = _run(name, *overrides, f"controller.law={source}")
    opened = _run(name, *overrides, "controller.law=open_loop", f"controller.open_loop_law={source}")
    np.testing.assert_allclose(opened.recording.pose, closed.recording.pose, rtol=0, atol=1e-9)
    np.testing.assert_allclose(opened.recording.motor_torque, closed.recording.motor_torque, rtol=0, atol=1e-12)


EQ24_GAINS = [
    "controller.gains.position_weight=[10, 10, 700, 10, 10, 10]",
    "controller.gains.velocity_weight=[10, 50, 500, 10, 10, 10]",
    "controller.gains.input_weight=0.1",
]
"""The Eq. 24 LQR weights ([R10]): z's k_p = 83.67 1/s² against Table 3's 10 1/s²."""


def _final_miss(name: str, payload: float, gains: list[str]) -> float:
    """The final distance to the target [m]; infinite when the run left the workspace (it stopped falling)."""
    monitors = simulate(load_scenario(SCENARIOS / name, [f"payload.mass={payload}", *gains])).monitors
    return float("inf") if monitors.status == "left_workspace" else monitors.final_position_error


@pytest.mark.parametrize("payload", [0.25, 1.0, 3.0])
def test_with_the_eq24_gains_the_closed_loop_ends_closer_than_the_open_loop(payload):
    """Fig. 19's claim holds with the Eq. 24 gains: for every payload the controller does not know, the feedback
    ends nearer the target than the replayed nominal torques (which, from 1 kg on, let the platform fall)."""
    closed = _final_miss("fig19_closed_loop.yaml", payload, EQ24_GAINS)
    opened = _final_miss("fig19_open_loop.yaml", payload, EQ24_GAINS)
    assert closed < 0.5 and opened > closed


def test_with_the_table3_gains_a_light_unknown_payload_sags_more_in_closed_loop():
    """Where the data do not support the paper: with Table 3's soft z gain (k_p = 10 1/s²) a 0.25 kg payload the
    controller does not know sags the closed loop about m_p g₀ /(m̂ k_p) ≈ 0.22 m, while the open loop's fixed
    torques settle within a few cm, the nearly horizontal cables at z = 0.1 m stiffening as the platform sinks."""
    closed = _final_miss("fig19_closed_loop.yaml", 0.25, [])
    opened = _final_miss("fig19_open_loop.yaml", 0.25, [])
    assert closed == pytest.approx(0.25 * 9.81 / (1.1 * 10.0), rel=0.05)
    assert opened < 0.25 * closed


def test_the_result_file_names_the_replayed_controller(tmp_path):
    scenario = load_scenario(SCENARIOS / "fig19_open_loop.yaml", SHORT)
    path = simulate_to_file(scenario, tmp_path / "open.h5").result_path
    assert "the lqr law on the nominal plant" in read_result(path).attrs["feedforward"]


def test_an_open_loop_with_a_known_payload_is_refused_naming_the_field():
    with pytest.raises(ScenarioError, match=r"controller\.model_mass: expected 'nominal' with law: open_loop"):
        load_scenario(SCENARIOS / "fig19_open_loop.yaml", ["controller.model_mass=known_payload"])
