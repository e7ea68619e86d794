"""`frame: z_up` (docs/model.md §1.1): a scenario written in the z-up frame U loads to the frame-F scenario.

Frame U: origin on the floor below the base centroid, x as in F, z up. The z-up copies of the shipped scenarios are
built here from the geometry of the frames alone: a point is p_U = Rx(π)·(p_F − (0, 0, H)), a body point
b_U = Rx(π)·b_F, an orientation R_U = Rx(π)·R_F·Rx(π) with its Euler angles extracted from the matrix
(R = Rz(φ)·Ry(θ)·Rx(ψ)), and a circle's sense reversed. None of it calls the code under test.
"""

from __future__ import annotations

import math
import re

import h5py
import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from cablebot_cli.cli import app
from cablebot_cli.files import NumberFriendlyYamlLoader
from cablebot_cli.robot.kinematics import cable_kinematics
from cablebot_cli.scenario import Scenario, load_scenario
from cablebot_cli.simulator import reference_samples, robot_arrays, simulate
from cablebot_cli.trajectories import circle_reference

from conftest import REPOSITORY

SCENARIOS = REPOSITORY / "scenarios"
GRAVITY = 9.81
PRESET_FRAME_HEIGHT_M = 1.2
"""H of the icasbot preset (docs/model.md §3)."""
FLIP = np.diag([1.0, -1.0, -1.0])
"""Rx(π): the rotation that takes U to F and back."""
DOF_NAMES = {
    "spatial": ("x", "y", "z", "roll", "pitch", "yaw"),
    "point_mass": ("x", "y", "z"),
    "planar": ("x", "z", "pitch"),
    "planar_point": ("x", "z"),
}
SPATIAL = DOF_NAMES["spatial"]
runner = CliRunner()


def rotation(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """R = Rz(yaw)·Ry(pitch)·Rx(roll), body → frame (docs/model.md §1.1)."""
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    about_x = np.array([[1.0, 0.0, 0.0], [0.0, cr, -sr], [0.0, sr, cr]])
    about_y = np.array([[cp, 0.0, sp], [0.0, 1.0, 0.0], [-sp, 0.0, cp]])
    about_z = np.array([[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]])
    return about_z @ about_y @ about_x


def euler_angles(matrix: np.ndarray) -> tuple[float, float, float]:
    """(roll, pitch, yaw) of R = Rz·Ry·Rx for |pitch| < 90°: R[2,0] = −sin θ, R[2,1]/R[2,2] = tan ψ and
    R[1,0]/R[0,0] = tan φ."""
    return (
        math.atan2(matrix[2, 1], matrix[2, 2]),
        math.asin(-matrix[2, 0]),
        math.atan2(matrix[1, 0], matrix[0, 0]),
    )


def point_in_u(point_f, height_m: float) -> list[float]:
    return (FLIP @ (np.asarray(point_f, dtype=float) - [0.0, 0.0, height_m])).tolist()


def pose_in_u(pose_f, kind: str, height_m: float) -> list[float]:
    """A class's pose in F → the same pose in U, through the position and the rotation matrix."""
    full = dict.fromkeys(SPATIAL, 0.0) | dict(zip(DOF_NAMES[kind], pose_f))
    position = point_in_u([full["x"], full["y"], full["z"]], height_m)
    angles = euler_angles(FLIP @ rotation(full["roll"], full["pitch"], full["yaw"]) @ FLIP)
    in_u = dict(zip(SPATIAL, [*position, *angles]))
    return [in_u[name] for name in DOF_NAMES[kind]]


def read_raw(name: str) -> dict:
    return yaml.load((SCENARIOS / name).read_text(encoding="utf-8"), Loader=NumberFriendlyYamlLoader)


def z_up_copy(data_f: dict) -> dict:
    """The raw scenario `data_f` (frame F) rewritten in frame U with `frame: z_up`; a preset robot stays as it is."""
    data = yaml.safe_load(yaml.safe_dump(data_f))
    robot = data["robot"]
    kind = "spatial" if isinstance(robot, str) else robot.get("kind", "spatial")
    height_m = PRESET_FRAME_HEIGHT_M if isinstance(robot, str) else robot.get("frame_height", 1.2)
    if not isinstance(robot, str):
        for cable in robot["cables"]:
            cable["base_point"] = point_in_u(cable["base_point"], height_m)
            cable["platform_point"] = (FLIP @ np.asarray(cable["platform_point"], dtype=float)).tolist()
    trajectory = data["trajectory"]
    if trajectory["kind"] == "circle":
        trajectory["center"] = point_in_u(trajectory.get("center", [0.0, 0.0, 0.45]), height_m)
        trajectory["sense"] = {"positive": "negative", "negative": "positive"}[trajectory.get("sense", "positive")]
    elif trajectory["kind"] == "set_point":
        trajectory["start"] = pose_in_u(trajectory["start"], kind, height_m)
        trajectory["target"] = pose_in_u(trajectory["target"], kind, height_m)
    else:
        for waypoint in trajectory["waypoints"]:
            waypoint["pose"] = pose_in_u(waypoint["pose"], kind, height_m)
    return {"frame": "z_up", **data}


def write_yaml(path, data: dict):
    path.write_text(yaml.safe_dump(data, sort_keys=False, allow_unicode=True), encoding="utf-8")
    return path


def assert_same_values(first, second, where: str = "scenario", tolerance: float = 1e-12) -> None:
    """Equal mappings, lists and strings; floats within `tolerance` (m, rad and the rest)."""
    if isinstance(first, dict):
        assert first.keys() == second.keys(), where
        for key in first:
            assert_same_values(first[key], second[key], f"{where}.{key}", tolerance)
    elif isinstance(first, (list, tuple)):
        assert len(first) == len(second), where
        for index, (one, other) in enumerate(zip(first, second)):
            assert_same_values(one, other, f"{where}[{index}]", tolerance)
    elif isinstance(first, float) and not isinstance(first, bool):
        assert second == pytest.approx(first, rel=0, abs=tolerance), where
    else:
        assert first == second, where


SHIPPED = ["icasbot_circle.yaml", "icasbot_p2p.yaml", "planar_4cable_circle.yaml", "spatial_8cable_move.yaml",
           "camera_4cable_waypoints.yaml"]


@pytest.mark.parametrize("name", SHIPPED)
def test_a_z_up_copy_loads_to_the_shipped_scenario(tmp_path, name):
    """The z-up copy, converted on load, equals the F original field for field to 1e-12 m / rad, says
    `frame: z_down`, and echoes the same YAML but for rounding."""
    original = load_scenario(SCENARIOS / name)
    converted = load_scenario(write_yaml(tmp_path / name, z_up_copy(read_raw(name))))
    assert converted.frame == "z_down"
    assert_same_values(original.model_dump(), converted.model_dump())


@pytest.mark.parametrize("name", ["icasbot_circle.yaml", "planar_4cable_circle.yaml", "spatial_8cable_move.yaml"])
def test_a_z_up_copy_simulates_like_the_original(tmp_path, name):
    """0.3 s of the closed loop from both: the recorded pose agrees to 1e-12 m / rad and the tensions to 1e-9 N (the
    inputs differ by rounding only: H − (H − z) need not be z to the last bit)."""
    short = ["simulation.duration=0.3"]
    original = simulate(load_scenario(SCENARIOS / name, short)).recording
    copy = write_yaml(tmp_path / name, z_up_copy(read_raw(name)))
    converted = simulate(load_scenario(copy, short)).recording
    np.testing.assert_allclose(converted.pose, original.pose, rtol=0, atol=1e-12)
    np.testing.assert_allclose(converted.reference_pose, original.reference_pose, rtol=0, atol=1e-12)
    np.testing.assert_allclose(converted.cable_tension, original.cable_tension, rtol=0, atol=1e-9)
    np.testing.assert_allclose(converted.motor_torque, original.motor_torque, rtol=0, atol=1e-11)


def test_cable_lengths_from_z_up_data_equal_the_converted_ones(tmp_path):
    """Kinematic invariance for 40 seeded random poses of the 8-cable robot (platform points off the CoM plane):
    |A_U − (p_U + R_U b_U)| from the U data and an independent rotation equals the project's q at the converted
    pose, to 1e-12 m."""
    data_u = z_up_copy(read_raw("spatial_8cable_move.yaml"))
    base_points_u = np.array([cable["base_point"] for cable in data_u["robot"]["cables"]])
    platform_points_u = np.array([cable["platform_point"] for cable in data_u["robot"]["cables"]])
    generator = np.random.default_rng(20260101)
    for _ in range(40):
        position_u = generator.uniform([-0.6, -0.6, 0.8], [0.6, 0.6, 2.2])
        angles_u = generator.uniform(-0.6, 0.6, size=3)
        data_u["simulation"]["initial_pose"] = [*position_u.tolist(), *angles_u.tolist()]
        scenario = load_scenario(write_yaml(tmp_path / "random.yaml", data_u))
        expected = np.linalg.norm(base_points_u - (position_u + platform_points_u @ rotation(*angles_u).T), axis=1)
        robot = robot_arrays(scenario)
        pose_f = np.array(scenario.simulation.initial_pose)
        lengths = cable_kinematics(pose_f, np.zeros(6), robot.base_points, robot.platform_points).lengths
        np.testing.assert_allclose(lengths, expected, rtol=0, atol=1e-12)


def test_the_z_up_rule_converts_poses_velocities_and_amplitudes_as_documented(tmp_path):
    """docs/model.md §1.1 with H = 3 m: a pose (x, y, z, ψ, θ, φ)_U → (x, −y, 3 − z, ψ, −θ, −φ), a velocity and an
    acceleration amplitude → (x, −y, −z, ψ, −θ, −φ); frequencies and phases unchanged. Exact numbers: only a sign
    and one subtraction each."""
    data = z_up_copy(read_raw("spatial_8cable_move.yaml"))
    data["simulation"]["initial_pose"] = [0.1, 0.2, 1.4, 0.03, 0.04, 0.05]
    data["simulation"]["initial_velocity"] = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
    data["disturbance"] = {"kind": "acceleration", "amplitude": 0.5, "frequency": [1, 2, 3, 4, 5, 6], "phase": 0.25}
    scenario = load_scenario(write_yaml(tmp_path / "rule.yaml", data))
    assert scenario.simulation.initial_pose == pytest.approx((0.1, -0.2, 1.6, 0.03, -0.04, -0.05), abs=1e-15)
    assert scenario.simulation.initial_velocity == (0.1, -0.2, -0.3, 0.4, -0.5, -0.6)
    assert scenario.disturbance.amplitude == (0.5, -0.5, -0.5, 0.5, -0.5, -0.5)
    assert scenario.disturbance.frequency == (1, 2, 3, 4, 5, 6) and scenario.disturbance.phase == 0.25


def test_a_planar_robot_converts_its_own_dofs(tmp_path):
    """planar (x, z, pitch) with H = 1.2 m: a pose (0.05, 0.6, 0.1)_U → (0.05, 0.6, −0.1); the amplitude
    (x, z, pitch) 0.5 → (0.5, −0.5, −0.5); every y stays 0."""
    data = z_up_copy(read_raw("planar_4cable_circle.yaml"))
    data["simulation"]["initial_pose"] = [0.05, 0.6, 0.1]
    data["disturbance"] = {"kind": "acceleration", "amplitude": 0.5}
    scenario = load_scenario(write_yaml(tmp_path / "planar.yaml", data))
    assert scenario.simulation.initial_pose == pytest.approx((0.05, 0.6, -0.1), abs=1e-15)
    assert scenario.disturbance.amplitude == (0.5, -0.5, -0.5)
    assert all(cable.base_point[1] == 0.0 and cable.platform_point[1] == 0.0 for cable in scenario.robot.cables)


def test_a_negative_circle_mirrors_the_positive_one():
    """docs/model.md §5 and the `sense` field: x, ẋ, ẍ are the same; y (or z) minus the centre, and its rates,
    change sign exactly. At t = T/4 = 2 s, ϑ = π/4, so y − c_y = −ρ sin(π/4) = −0.0353553 m for ρ = 0.05 m."""
    times = np.linspace(0.0, 8.0, 81)
    center = np.array([0.1, -0.2, 0.45])
    for plane, axis in (("xy", 1), ("xz", 2)):
        positive = circle_reference(times, center, 0.05, 8.0, plane, "positive")
        negative = circle_reference(times, center, 0.05, 8.0, plane, "negative")
        for samples_positive, samples_negative in zip(positive, negative):
            others = [column for column in range(6) if column != axis]
            np.testing.assert_array_equal(samples_negative[:, others], samples_positive[:, others])
        np.testing.assert_allclose(negative.pose[:, axis] - center[axis], -(positive.pose[:, axis] - center[axis]),
                                   rtol=0, atol=1e-16)
        np.testing.assert_array_equal(negative.velocity[:, axis], -positive.velocity[:, axis])
        np.testing.assert_array_equal(negative.acceleration[:, axis], -positive.acceleration[:, axis])
        assert negative.pose[20, axis] - center[axis] == pytest.approx(-0.05 * math.sin(math.pi / 4), abs=1e-15)
        assert negative.pose[20, axis] - center[axis] == pytest.approx(-0.0353553, abs=5e-8)


def test_a_z_up_circle_is_followed_as_drawn(tmp_path):
    """The circle x_U = c_x + ρ cos ϑ, y_U = c_y + ρ sin ϑ (sense positive in U, Table 1's ϑ(t)) drawn in U: the
    reference of the converted scenario, taken back to U, is that circle, to 1e-12 m."""
    data = read_raw("icasbot_circle.yaml") | {"frame": "z_up"}
    data["trajectory"]["center"] = [0.01, 0.02, 0.75]
    scenario = load_scenario(write_yaml(tmp_path / "drawn.yaml", data))
    assert scenario.trajectory.sense == "negative"
    times = np.linspace(0.0, 8.0, 33)
    reference_u = np.array([point_in_u(pose[:3], 1.2) for pose in reference_samples(scenario, times).pose])
    phase = np.where(times <= 4.0, np.pi * times**2 / 16.0, 2.0 * np.pi - np.pi * (8.0 - times) ** 2 / 16.0)
    np.testing.assert_allclose(reference_u[:, 0], 0.01 + 0.05 * np.cos(phase), rtol=0, atol=1e-12)
    np.testing.assert_allclose(reference_u[:, 1], 0.02 + 0.05 * np.sin(phase), rtol=0, atol=1e-12)
    np.testing.assert_allclose(reference_u[:, 2], 0.75, rtol=0, atol=1e-12)


def test_a_preset_robot_is_not_converted_but_an_override_of_it_is(tmp_path):
    """The icasbot preset is in F: a z_up file keeps its points. `--set` writes in the file's frame: a whole base
    point (0.3, 0.4, 1.1)_U → (0.3, −0.4, 0.1)_F, and a single coordinate z = 1.0_U → 0.2_F (H = 1.2 m) while the
    preset's x and y of that point stay."""
    path = write_yaml(tmp_path / "preset.yaml", z_up_copy(read_raw("icasbot_circle.yaml")))
    preset = load_scenario(SCENARIOS / "icasbot_circle.yaml").robot
    assert load_scenario(path).robot == preset
    robot = load_scenario(path, ["robot.cables.0.base_point=[0.3, 0.4, 1.1]", "robot.cables.1.base_point.2=1.0"]).robot
    assert robot.cables[0].base_point == pytest.approx((0.3, -0.4, 0.1), abs=1e-15)
    assert robot.cables[1].base_point[:2] == preset.cables[1].base_point[:2]
    assert robot.cables[1].base_point[2] == pytest.approx(0.2, abs=1e-15)
    assert robot.cables[2:] == preset.cables[2:] and robot.cables[0].platform_point == preset.cables[0].platform_point


def test_a_z_up_robot_with_anchors_above_the_platform_holds_with_positive_tensions(tmp_path):
    """Gravity sanity, `cablebot statics`: four anchors at (±0.5, ±0.5, 3)_U, 3 m above the floor, a 2 kg point
    mass at (0, 0, 2.4)_U, 0.6 m below them. Closed form (docs/model.md §13, as check 18): every
    T = m g₀ √(2a² + h²)/(4h) = 7.58118 N with a = 0.5, h = 0.6. A mirror that left z pointing up would put the
    anchors below the platform, and no positive tension could hold it."""
    data = z_up_copy(read_raw("camera_4cable_waypoints.yaml"))
    data["robot"]["cables"] = [
        {"base_point": [x, y, 3.0], "platform_point": [0.0, 0.0, 0.0]}
        for x, y in ((0.5, 0.5), (-0.5, 0.5), (-0.5, -0.5), (0.5, -0.5))
    ]
    data["robot"]["platform"]["mass"] = 2.0
    data["payload"]["mass"] = 0.0
    data["trajectory"] = {"kind": "set_point", "start": [0.0, 0.0, 2.4], "target": [0.0, 0.0, 2.4], "duration": 1.0}
    outcome = runner.invoke(app, ["statics", str(write_yaml(tmp_path / "up.yaml", data))])
    assert outcome.exit_code == 0, outcome.output
    tensions = [float(value) for value in re.findall(r"cable \d tension\s+(\S+)", outcome.stdout)]
    closed_form = 2.0 * GRAVITY * math.sqrt(2 * 0.5**2 + 0.6**2) / (4 * 0.6)
    assert closed_form == pytest.approx(7.58118, abs=5e-6)
    assert tensions == pytest.approx([closed_form] * 4, rel=1e-5)  # printed to 6 significant digits
    assert "holds" in outcome.stdout
    assert "z = 0.6" in outcome.stdout  # the pose is printed in F: 3 − 2.4 m below the base plane


def test_validate_prints_one_note_and_the_result_file_echoes_frame_f(tmp_path):
    """One `note:` line with the rule (H = 1.2 m) for a z_up file, none for z_down; the result file's scenario_yaml
    is the converted scenario with `frame: z_down`."""
    path = write_yaml(tmp_path / "up.yaml", z_up_copy(read_raw("icasbot_circle.yaml")))
    outcome = runner.invoke(app, ["validate", str(path)])
    assert outcome.exit_code == 0, outcome.output
    notes = [line for line in outcome.stderr.splitlines() if line.startswith("note:")]
    assert notes == [line for line in outcome.stderr.splitlines()]
    assert len(notes) == 1 and f"{path}:1: frame: z_up" in notes[0] and "(x, −y, 1.2 − z)" in notes[0]
    plain = runner.invoke(app, ["validate", str(SCENARIOS / "icasbot_circle.yaml")])
    assert plain.exit_code == 0 and "note:" not in plain.stderr

    result = tmp_path / "run.h5"
    outcome = runner.invoke(app, ["simulate", str(path), "--set", "simulation.duration=0.05", "-o", str(result)])
    assert outcome.exit_code == 0, outcome.output
    assert outcome.stderr.count("note: ") == 1
    with h5py.File(result, "r") as stored:
        echoed = Scenario.from_yaml(stored.attrs["scenario_yaml"])
    assert echoed.frame == "z_down" and echoed.trajectory.sense == "positive"
    assert echoed.trajectory.center == pytest.approx((0.0, 0.0, 0.45), abs=1e-15)
    quiet = runner.invoke(app, ["simulate", str(path), "--set", "simulation.duration=0.05", "-o", str(result),
                                "--force", "-q"])
    assert quiet.exit_code == 0 and quiet.stderr == ""


def test_an_error_quotes_the_value_as_written_in_the_file(tmp_path):
    """A z_up waypoint below the floor: the message names the field and line and quotes z = −0.1 as typed."""
    data = z_up_copy(read_raw("camera_4cable_waypoints.yaml"))
    data["trajectory"]["waypoints"][1]["pose"] = [1.2, 0.8, -0.1]
    outcome = runner.invoke(app, ["validate", str(write_yaml(tmp_path / "below.yaml", data))])
    assert outcome.exit_code == 2
    assert "trajectory.waypoints[1].pose: z = -0.1 m is outside the workspace (0 < z < 3 m)" in outcome.stderr


@pytest.mark.parametrize(
    ("field", "value", "expected"),
    [(["frame"], "z_sideways", "frame: expected 'z_down' or 'z_up', found 'z_sideways'"),
     (["trajectory", "sense"], "clockwise", "trajectory.sense: expected 'positive' or 'negative', found 'clockwise'")],
)
def test_a_bad_frame_or_sense_is_exit_2_with_the_choices_and_no_output(tmp_path, field, value, expected):
    data = read_raw("icasbot_circle.yaml")
    container = data
    for key in field[:-1]:
        container = container[key]
    container[field[-1]] = value
    path = write_yaml(tmp_path / "bad.yaml", data)
    output = tmp_path / "out.h5"
    outcome = runner.invoke(app, ["simulate", str(path), "-o", str(output)])
    assert outcome.exit_code == 2, outcome.output
    assert outcome.stderr.startswith(f"error: {path}:") and expected in outcome.stderr
    assert outcome.stderr.count("\n") == 1
    assert sorted(item.name for item in tmp_path.iterdir()) == ["bad.yaml"]
