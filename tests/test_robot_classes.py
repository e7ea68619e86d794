"""Robot classes (point mass, planar, planar point, spatial with m ≥ n cables): their kinematics, dynamics, statics
and closed loop against closed forms, finite differences and the 6-DOF model (docs/model.md §9–10, §12, and §7
checks 17–19, 21)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from typer.testing import CliRunner

from cablebot_cli.cli import app
from cablebot_cli.statics import statics_of
from cablebot_cli.robot.classes import ROBOT_CLASSES
from cablebot_cli.robot.dynamics import (
    coupled_acceleration_into,
    restrict_to_class_into,
    rigid_body_terms_into,
    set_body_mass_into,
)
from cablebot_cli.robot.kinematics import cable_kinematics
from cablebot_cli.scenario import load_scenario
from cablebot_cli.simulator import prepare, run_payloads, simulate
from cablebot_cli.summary import statics_verdict
from cablebot_cli.trajectories import circle_reference

from conftest import REPOSITORY

SCENARIOS = REPOSITORY / "scenarios"
GRAVITY = 9.81
RNG = np.random.default_rng(20261216)

POINT_MASS_ANCHORS = np.array([[2.0, 1.5, 0.0], [-2.0, 1.5, 0.0], [-2.0, -1.5, 0.0], [2.0, -1.5, 0.0]])
PLANAR_ANCHORS = np.array([[-1.0, 0.0, 0.0], [-0.9, 0.0, 0.0], [0.9, 0.0, 0.0], [1.0, 0.0, 0.0]])
PLANAR_ATTACHMENTS = np.array([[-0.15, 0.0, 0.0], [0.15, 0.0, 0.0], [-0.15, 0.0, 0.0], [0.15, 0.0, 0.0]])
CLASS_GEOMETRIES = {
    "point_mass": (POINT_MASS_ANCHORS, np.zeros((4, 3)), np.array([0.3, -0.2, 1.4])),
    "planar": (PLANAR_ANCHORS, PLANAR_ATTACHMENTS, np.array([0.1, 0.55, 0.2])),
    "planar_point": (PLANAR_ANCHORS[[0, 2]], np.zeros((2, 3)), np.array([0.05, 0.5])),
}


def _coordinates(kind: str) -> np.ndarray:
    return np.array(ROBOT_CLASSES[kind].coordinates)


def _embedded(kind: str, values: np.ndarray) -> np.ndarray:
    full = np.zeros(6)
    full[_coordinates(kind)] = values
    return full


# --- S_j of each class: finite differences of the cable lengths, and the spatial columns ----------------------------


@pytest.mark.parametrize("kind", sorted(CLASS_GEOMETRIES))
def test_class_jacobian_matches_central_differences_in_its_own_coordinates(kind):
    anchors, attachments, pose = CLASS_GEOMETRIES[kind]
    coordinates = _coordinates(kind)
    step = 1e-6  # central differences: truncation ~1e-12, round-off ~1e-10 (as for the spatial check 6)

    def lengths(values):
        return cable_kinematics(values, np.zeros(values.size), anchors, attachments, coordinates).lengths

    numeric = np.column_stack([
        (lengths(pose + step * unit) - lengths(pose - step * unit)) / (2 * step) for unit in np.eye(pose.size)
    ])
    analytic = cable_kinematics(pose, np.zeros(pose.size), anchors, attachments, coordinates).jacobian
    assert analytic.shape == (len(anchors), pose.size)
    np.testing.assert_allclose(analytic, numeric, atol=1e-8)


@pytest.mark.parametrize("kind", sorted(CLASS_GEOMETRIES))
def test_class_rate_term_is_the_second_derivative_of_the_cable_lengths(kind):
    """Ṡ_jẊ = q̈ at Ẍ = 0: along X(t) = X + Ẋ t, q(t)'' at t = 0 by central differences (h = 1e-4, error ~1e-8)."""
    anchors, attachments, pose = CLASS_GEOMETRIES[kind]
    coordinates = _coordinates(kind)
    velocity = RNG.uniform(-0.3, 0.3, pose.size)
    step = 1e-4

    def lengths(time):
        return cable_kinematics(pose + velocity * time, velocity, anchors, attachments, coordinates).lengths

    numeric = (lengths(step) - 2 * lengths(0.0) + lengths(-step)) / step**2
    analytic = cable_kinematics(pose, velocity, anchors, attachments, coordinates).jacobian_rate_term
    np.testing.assert_allclose(analytic, numeric, atol=1e-6)


@pytest.mark.parametrize("kind", sorted(CLASS_GEOMETRIES))
def test_class_dynamics_equal_the_six_dof_model_with_the_missing_coordinates_at_zero(kind):
    """docs/model.md §9: drive the class's robot and the full 6-DOF model of the same geometry with the same torques
    from the same in-class state; the 6-DOF model must not accelerate along the coordinates the class lacks, and
    must accelerate along the others exactly as the class's model does (round-off, 1e-12 relative)."""
    anchors, attachments, pose = CLASS_GEOMETRIES[kind]
    coordinates = _coordinates(kind)
    cable_count, dof_count = len(anchors), pose.size
    velocity = RNG.uniform(-0.2, 0.2, dof_count)
    torque = RNG.uniform(0.02, 0.2, cable_count)
    inertia = np.array([0.011, 0.013, 0.017])
    drum = (np.full(cable_count, 0.015), np.full(cable_count, 3.3e-6 * 50), np.full(cable_count, 1e-4))

    def acceleration(class_coordinates, class_pose, class_velocity):
        size = class_coordinates.size
        kinematics = cable_kinematics(class_pose, class_velocity, anchors, attachments, class_coordinates)
        full_matrix, full_bias = np.empty((6, 6)), np.empty(6)
        full_velocity = np.zeros(6)
        full_velocity[class_coordinates] = class_velocity
        rigid_body_terms_into(1.7, inertia, GRAVITY, full_velocity, kinematics.rate_matrix,
                              kinematics.rate_matrix_dot, full_matrix, full_bias)
        mass_matrix, bias = np.empty((size, size)), np.empty(size)
        restrict_to_class_into(full_matrix, full_bias, class_coordinates, mass_matrix, bias)
        result = np.empty(size)
        assert coupled_acceleration_into(
            mass_matrix, bias, kinematics.jacobian, kinematics.jacobian_rate_term, kinematics.jacobian @ class_velocity,
            torque, *drum, np.zeros(size), np.empty((size, size)), np.empty(cable_count), np.empty(cable_count), result,
        )
        return result

    in_class = acceleration(coordinates, pose, velocity)
    full = acceleration(np.arange(6), _embedded(kind, pose), _embedded(kind, velocity))
    missing = np.setdiff1d(np.arange(6), coordinates)
    np.testing.assert_allclose(full[missing], 0.0, atol=1e-12 * np.abs(full).max())
    np.testing.assert_allclose(full[coordinates], in_class, rtol=1e-12, atol=1e-13)


@pytest.mark.parametrize("kind", sorted(ROBOT_CLASSES))
def test_a_body_that_differs_only_in_mass_has_the_other_bodys_terms_with_the_mass_entries_set(kind):
    """The kernel's plant with the controller model's inertia: its D and bias are the model's with
    `set_body_mass_into`, bit for bit the terms `rigid_body_terms_into` computes for its own mass."""
    coordinates = _coordinates(kind)
    size = coordinates.size
    inertia = np.array([0.011, 0.013, 0.017])
    full_velocity = _embedded(kind, RNG.uniform(-0.5, 0.5, size))
    pose = _embedded(kind, RNG.uniform(-0.3, 0.3, size))
    anchors, attachments = RNG.uniform(-1.0, 1.0, (6, 3)), RNG.uniform(-0.1, 0.1, (6, 3))
    kinematics = cable_kinematics(pose, full_velocity, anchors, attachments, np.arange(6))

    def class_terms(mass):
        full_matrix, full_bias = np.empty((6, 6)), np.empty(6)
        rigid_body_terms_into(mass, inertia, GRAVITY, full_velocity, kinematics.rate_matrix, kinematics.rate_matrix_dot,
                              full_matrix, full_bias)
        mass_matrix, bias = np.empty((size, size)), np.empty(size)
        restrict_to_class_into(full_matrix, full_bias, coordinates, mass_matrix, bias)
        return mass_matrix, bias

    model_matrix, model_bias = class_terms(1.7)
    plant_matrix, plant_bias = class_terms(1.7 + 2.345)
    assert not np.array_equal(model_matrix, plant_matrix)  # every class translates: the mass is in its D
    set_body_mass_into(1.7 + 2.345, GRAVITY, coordinates, model_matrix, model_bias)
    np.testing.assert_array_equal(model_matrix, plant_matrix)
    np.testing.assert_array_equal(model_bias, plant_bias)


# --- Statics (docs/model.md §7, checks 18, 19, 21) --------------------------------------------------------------------


def _scenario(name: str, *overrides: str):
    return load_scenario(SCENARIOS / name, list(overrides))


def test_symmetric_four_cable_point_mass_holds_with_equal_closed_form_tensions():
    """Check 18: anchors (±a, ±a, 0), mass m at (0, 0, z) at rest: every T_i = m g₀ √(2a² + z²)/(4z); for a = 0.5,
    z = 0.6, m = 2 that is 7.58118 N. Tolerance 1e-9 relative (closed form)."""
    a, z, mass = 0.5, 0.6, 2.0
    anchors = [[a, a, 0.0], [-a, a, 0.0], [-a, -a, 0.0], [a, -a, 0.0]]
    overrides = [f"robot.cables.{i}.base_point={anchor}" for i, anchor in enumerate(anchors)]
    scenario = _scenario("camera_4cable_waypoints.yaml", *overrides, f"robot.platform.mass={mass}", "payload.mass=0")
    equilibrium = statics_of(scenario, pose=(0.0, 0.0, z))
    closed_form = mass * GRAVITY * math.sqrt(2 * a**2 + z**2) / (4 * z)
    assert closed_form == pytest.approx(7.58118, abs=5e-6)
    np.testing.assert_allclose(equilibrium.tension, closed_form, rtol=1e-9)
    assert equilibrium.feasible


@pytest.mark.parametrize(
    "pose, expected",
    [
        ((0.0, 0.45), (3.77065, 6.21759, 3.77065)),
        ((0.05, 0.45), (3.24713, 6.17895, 4.34589)),
        ((0.0, 0.1), (1.70788, 10.2202, 1.70788)),
    ],
)
def test_fig9_robot_statics_are_the_minimum_norm_tensions(pose, expected):
    """Check 19 (docs/model.md §12 values, given to 6 digits): the quadratic distribution with no active bound is the
    minimum-norm solution. Tolerance 1e-5 N, and 1e-9 relative against the pseudo-inverse computed here."""
    scenario = _scenario("fig9_planar_point.yaml")
    equilibrium = statics_of(scenario, pose=pose)
    np.testing.assert_allclose(equilibrium.tension, expected, atol=1e-4 if max(expected) > 10 else 1e-5)
    robot = prepare(scenario).robot
    jacobian = cable_kinematics(np.array(pose), np.zeros(2), robot.base_points, robot.platform_points,
                                robot.coordinates).jacobian
    weight = np.array([0.0, -1.1 * GRAVITY])  # F = g on the left-hand side of Eq. 1, z down
    np.testing.assert_allclose(equilibrium.tension, -np.linalg.pinv(jacobian.T) @ weight, rtol=1e-9)


def test_eight_cable_robot_with_inactive_bounds_gets_the_pseudo_inverse_tensions():
    """Check 21: at a tilted pose where every bound is inactive, T = −(S_jᵀ)⁺F to 1e-9 relative."""
    scenario = _scenario("spatial_8cable_hold.yaml")
    pose = (0.3, -0.2, 1.3, 0.05, -0.04, 0.1)
    equilibrium = statics_of(scenario, pose=pose, payload=2.0)
    robot = prepare(scenario).robot
    jacobian = cable_kinematics(np.array(pose), np.zeros(6), robot.base_points, robot.platform_points).jacobian
    weight = np.array([0.0, 0.0, -(5.0 + 2.0) * GRAVITY, 0.0, 0.0, 0.0])
    minimum_norm = -np.linalg.pinv(jacobian.T) @ weight
    assert np.all(minimum_norm > 0.0) and np.all(minimum_norm < equilibrium.tension_upper)
    np.testing.assert_allclose(equilibrium.tension, minimum_norm, rtol=1e-9)
    np.testing.assert_allclose(jacobian.T @ equilibrium.tension, -weight, atol=1e-9 * np.abs(weight).max())


def test_icasbot_statics_through_the_class_code_are_part_one_check_7():
    """m = n through the general code: the home-pose tensions of docs/model.md §7 check 7 (3.1200 N at z = 0.45)."""
    equilibrium = statics_of(_scenario("icasbot_circle.yaml"), pose=(0, 0, 0.45, 0, 0, 0))
    np.testing.assert_allclose(equilibrium.tension, 3.1200, rtol=1e-4)
    np.testing.assert_allclose(equilibrium.torque, 0.046799, rtol=1e-4)
    assert not equilibrium.distributed and equilibrium.feasible


def test_the_statics_verdict_names_the_cable_furthest_below_its_bound():
    """Far outside the ICaSbot's anchors cables 1, 3 and 4 would push (-21.2, -24.6 and -61.0 N): the verdict
    names cable 4, which would push hardest, not cable 1, and counts the other two."""
    equilibrium = statics_of(_scenario("icasbot_circle.yaml"), pose=(2, 0, 0.45, 0, 0, 0))
    assert np.flatnonzero(equilibrium.tension < 0).tolist() == [0, 2, 3]
    assert statics_verdict(equilibrium) == (
        f"cannot hold: cable 4 would need {equilibrium.tension[3]:.6g} N (a cable cannot push); "
        "2 more below their bounds"
    )


def test_the_statics_verdict_says_when_a_tension_only_falls_short_of_min_tension():
    """Off centre every tension is positive (2.7–3.5 N) but below a 4 N min_tension: the verdict names the lowest,
    cable 4, as short of that bound, not as pushing."""
    equilibrium = statics_of(_scenario("icasbot_circle.yaml", "limits.min_tension=4"), pose=(0.05, 0, 0.45, 0, 0, 0))
    assert np.all((equilibrium.tension > 0) & (equilibrium.tension < 4)) and np.argmin(equilibrium.tension) == 3
    assert statics_verdict(equilibrium) == (
        f"cannot hold: cable 4 would need {equilibrium.tension[3]:.6g} N (below its 4 N bound); "
        "5 more below their bounds"
    )



def test_the_statics_verdict_of_the_closed_form_distribution_blames_the_method_not_the_pose():
    """At the Fig. 9 robot's start pose the closed form gives cable 2 a negative tension, but tensions within the
    bounds exist: the quadratic distribution holds the pose. The verdict said "no tensions within the bounds hold
    the weight", which was false; it now says that the closed form left them."""
    closed_form = statics_of(_scenario("fig9_planar_point.yaml", "controller.distribution=closed_form"))
    quadratic = statics_of(_scenario("fig9_planar_point.yaml"))
    assert quadratic.feasible and not closed_form.feasible and closed_form.tension[1] < 0
    assert statics_verdict(closed_form) == (
        "cannot hold with the closed-form distribution: its tensions leave the bounds (cable 2, min_tension bound); "
        "the quadratic one finds tensions within them whenever any exist"
    )

# --- Closed loop of each class ---------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", ["fig9_planar_point.yaml", "planar_4cable_circle.yaml"])
def test_known_payload_circle_is_tracked_exactly_by_every_class(name):
    """With the model's mass equal to the plant's and no disturbance the closed loop is Ẍ = a ([R7]), so tracking
    is exact to the RK4 error of the reference (< 1e-6 m at dt = 1 ms, as in check 9); no cable pushes."""
    run = simulate(_scenario(name, "simulation.duration=2.0"))
    assert run.monitors.status == "completed"
    assert run.monitors.max_position_error < 1e-6
    assert run.monitors.min_tension.min() > 0.0


def test_eight_cable_hold_settles_where_the_nominal_model_balances_the_payload():
    """A payload unknown to the controller. In the boundary layer a = −k_p e at rest; the controller's torques
    realise M̂a + ĝ, where M̂ = D̂ + S_jᵀ diag(J/r²) S_j includes the drum inertia it commands (J β̈_cmd), so
    equilibrium with the true weight needs M̂(−k_p e) = −m_p g₀ ê_z: e = M̂⁻¹ m_p g₀ ê_z / k_p. (Neglecting the
    drums gives m_p g₀/(m̂ k_p) = 1.47 cm; they lower it by 3 %, and couple z to yaw through the twisted cables.)
    The distribution must realise the controller's force exactly for this to hold. Tolerance 1e-9 m: the run is
    settled to e⁻⁶⁰ after 5 s and M̂ is evaluated at the final pose."""
    scenario = _scenario("spatial_8cable_hold.yaml")
    run = simulate(scenario)
    prepared = prepare(scenario)
    robot = prepared.robot
    final_pose = run.recording.pose[-1]
    kinematics = cable_kinematics(final_pose, np.zeros(6), robot.base_points, robot.platform_points)
    model_matrix, model_bias = np.empty((6, 6)), np.empty(6)
    rigid_body_terms_into(prepared.platform_mass, prepared.platform_inertia, GRAVITY, np.zeros(6),
                          kinematics.rate_matrix, kinematics.rate_matrix_dot, model_matrix, model_bias)
    reflected = kinematics.jacobian.T @ np.diag(robot.rotor_inertia / robot.drum_radius**2) @ kinematics.jacobian
    stiffness = prepared.gains.stiffness
    expected = np.linalg.solve(model_matrix + reflected, np.array([0, 0, 3.0 * GRAVITY, 0, 0, 0])) / stiffness
    np.testing.assert_allclose(run.recording.error[-1], expected, atol=1e-9)
    assert expected[2] == pytest.approx(3.0 * GRAVITY / (5.0 * 400.0), rel=0.05)
    assert run.monitors.status == "completed" and run.monitors.min_tension.min() > 0.0


def test_a_run_that_goes_on_past_a_tension_infeasible_violation_reports_its_divergence_whole():
    """50 kg on the 8-cable robot is more than its motors hold at rest (`cablebot statics` gives a static capacity
    of 32.5 kg): from t = 0 no tension in the bounds realises the controller's force, and a DLCC trial stops there,
    naming the motors' upper envelope. A simulation goes on with the best bounded tensions, the platform falls to
    the floor (z = H = 3 m; z points down) and the run stops. Its event is then the divergence's, every field of
    it: the bound belongs to the tension_infeasible violation and is not carried over (it once was)."""
    prepared = prepare(_scenario("spatial_8cable_move.yaml"))
    (trial,) = run_payloads(prepared, [50.0], record=False, stop_on_violation=True)
    assert (trial.monitors.status, trial.monitors.event_bound) == ("tension_infeasible", "motor_upper")
    assert trial.monitors.event_time == 0.0
    (run,) = run_payloads(prepared, [50.0], record=False)
    monitors = run.monitors
    assert monitors.status == "left_workspace" and monitors.stopped
    assert monitors.event_bound == ""
    assert monitors.dof_names[monitors.event_index] == "z"
    assert monitors.event_value >= prepared.scenario.robot.frame_height
    assert 0.0 < monitors.event_time < prepared.n_steps * prepared.time_step


def test_vertical_circle_runs_in_the_x_z_plane():
    times = np.linspace(0.0, 8.0, 33)
    reference = circle_reference(times, (0.0, 0.0, 0.45), 0.05, 8.0, plane="xz")
    distance = np.hypot(reference.pose[:, 0], reference.pose[:, 2] - 0.45)
    np.testing.assert_allclose(distance, 0.05, rtol=1e-12)
    np.testing.assert_array_equal(reference.pose[:, 1], 0.0)


# --- Bad input per class: exit 2, the field named, no file ---------------------------------------------------------

runner = CliRunner()


@pytest.mark.parametrize(
    "name, overrides, field, expected",
    [
        ("camera_4cable_waypoints.yaml", ["robot.cables.2.platform_point=[0.1, 0, 0]"], "robot.cables[2].platform_point",
         "expected [0, 0, 0] for a point_mass robot"),
        ("planar_4cable_circle.yaml", ["robot.cables.1.base_point=[-0.9, 0.2, 0]"], "robot.cables[1].base_point",
         "expected y = 0 for a planar robot"),
        ("planar_4cable_circle.yaml", ["robot.kind=spatial"], "robot.cables",
         "expected at least 6 cables for a spatial robot"),
        ("fig9_planar_point.yaml", ["trajectory.plane=xy"], "trajectory.plane", "expected 'xz' for a planar_point robot"),
        ("fig9_planar_point.yaml", ["simulation.initial_pose=[0.05, 0, 0.45]"], "simulation.initial_pose",
         "expected 2 values (one per DOF of a planar_point robot: x, z), got 3"),
        ("planar_4cable_circle.yaml", ["robot.platform.inertia=null"], "robot.platform.inertia",
         "a planar robot rotates"),
        ("camera_4cable_waypoints.yaml", ["controller.tension_weights=[1, 2, 3]"], "controller.tension_weights",
         "expected 4 values (one per cable, in cable order), got 3"),
        ("camera_4cable_waypoints.yaml",
         [f"robot.cables.{i}.base_point=[{x}, 0, 0]" for i, x in enumerate((-2, -1, 1, 2))],
         "robot.cables", "rank-deficient or ill-conditioned at the start pose"),
    ],
)
def test_bad_class_input_exits_2_naming_the_field(name, overrides, field, expected, tmp_path):
    output = tmp_path / "out.h5"
    arguments = ["simulate", str(SCENARIOS / name), "-o", str(output), "-q"]
    for override in overrides:
        arguments += ["--set", override]
    outcome = runner.invoke(app, arguments)
    assert outcome.exit_code == 2, outcome.output
    assert field in outcome.output and expected in outcome.output
    assert "Traceback" not in outcome.output
    assert not list(tmp_path.iterdir())


def test_statics_command_prints_the_fig9_tensions():
    outcome = runner.invoke(app, ["statics", str(SCENARIOS / "fig9_planar_point.yaml"), "--pose", "0, 0.45"])
    assert outcome.exit_code == 0, outcome.output
    assert "cable 2 tension" in outcome.output and "6.21759" in outcome.output and "holds" in outcome.output
    pose_row = next(line for line in outcome.output.splitlines() if line.startswith("pose "))
    assert pose_row.split()[-1] == "m"  # a planar point has no angles


def test_the_statics_pose_units_are_the_classs():
    planar = runner.invoke(app, ["statics", str(SCENARIOS / "planar_4cable_circle.yaml")])
    pose_row = next(line for line in planar.output.splitlines() if line.startswith("pose "))
    assert pose_row.endswith("m, rad") and "pitch = " in pose_row


def test_statics_refuses_a_pose_of_the_wrong_length():
    outcome = runner.invoke(app, ["statics", str(SCENARIOS / "fig9_planar_point.yaml"), "--pose", "0, 0, 0.45"])
    assert outcome.exit_code == 2 and "expected 2 values (x, z)" in outcome.output


def test_the_statics_first_run_says_it_compiles_and_then_is_cached(tmp_path):
    """A first `cablebot statics` after an install compiles numba code for seconds: it says so on stderr, once
    (the second run finds the code cached and says nothing), and the table on stdout is the same."""
    import os
    import subprocess
    import sys

    from cablebot_cli.jit import CACHE_ENVIRONMENT_VARIABLE

    environment = {**os.environ, CACHE_ENVIRONMENT_VARIABLE: str(tmp_path)}
    command = [sys.executable, "-m", "cablebot_cli", "statics", str(SCENARIOS / "icasbot_circle.yaml")]
    first, second = (subprocess.run(command, env=environment, capture_output=True, text=True, check=True)
                     for _ in range(2))
    assert first.stderr.startswith("compiling the statics (first run after an install") and second.stderr == ""
    assert first.stdout == second.stdout and "holds" in first.stdout


def test_any_command_that_computes_the_statics_records_them_as_cached(monkeypatch):
    """`cablebot statics` announces a compile only while the statics of that kind of robot are not cached; the
    statics `simulate` computes for its start check are the same compiled code, so they record it too (before,
    only `statics` and `workspace` did, and a `statics` after a `simulate` announced a compile it did not do)."""
    from cablebot_cli.preflight import preflight

    recorded = []
    monkeypatch.setattr("cablebot_cli.statics.mark_compiled_code_cached", recorded.append)
    for name in ("icasbot_circle", "fig9_planar_point"):
        preflight(load_scenario(SCENARIOS / f"{name}.yaml"), "simulate", name)
    assert recorded == ["statics", "statics-distributed"]


def test_the_statics_notice_names_the_distribution_for_more_cables_than_dofs(monkeypatch):
    monkeypatch.setattr("cablebot_cli.jit.compiled_code_is_cached", lambda name: name != "statics-distributed")
    distributed = runner.invoke(app, ["statics", str(SCENARIOS / "fig9_planar_point.yaml")])
    square = runner.invoke(app, ["statics", str(SCENARIOS / "icasbot_circle.yaml")])
    assert distributed.exit_code == square.exit_code == 0
    assert "compiling the statics and the tension distribution" in distributed.stderr
    assert "compiling" not in square.stderr


def test_a_cable_the_distribution_holds_at_min_tension_is_not_a_violation():
    """The Fig. 9 robot off centre with min_tension = 2 N: the quadratic distribution holds cable 1 at its bound
    for most of the run, and the plant's tensions of those torques come back from 2 N by round-off on both
    sides. The run completes; its smallest tension is the bound to round-off (BOUND_ROUND_OFF, 1e-9 of the
    largest tension), and it was below 2 N at some step, so the test runs through the tolerance."""
    scenario = _scenario("fig9_planar_point.yaml", "trajectory.center=[0.4,0,0.2]", "limits.min_tension=2")
    run = simulate(scenario)
    assert run.monitors.status == "completed"
    smallest = float(np.min(run.monitors.min_tension))
    assert smallest < 2.0
    assert smallest == pytest.approx(2.0, abs=1e-9 * float(np.max(run.monitors.max_tension)))
