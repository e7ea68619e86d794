"""Workspace maps and the static capacity (`cablebot workspace`, capacity.py, studies/maps.py): closed forms of the
capacity, a map against the same poses computed one by one, the statics row and a DLCC of a hold, the map file
(xarray-readable, one output set) and the refusal of bad map files (docs/model.md §13, README "Workspace maps")."""

from __future__ import annotations

import math
import textwrap
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from cablebot_cli.capacity import static_capacity
from cablebot_cli.cli import app
from cablebot_cli.jobs import static_capacity_of
from cablebot_cli.statics import statics_of
from cablebot_cli.robot.kinematics import cable_kinematics, jacobian_condition
from cablebot_cli.scenario import load_scenario
from cablebot_cli.simulator import robot_arrays
from cablebot_cli.studies.map_file import read_map_file
from cablebot_cli.studies.maps import compute_map, read_map

from conftest import REPOSITORY, assert_alias_bomb_refused, local_process_cluster

SCENARIOS = REPOSITORY / "scenarios"
GRAVITY = 9.81
ICASBOT_HORIZONTAL_REACH_M = 0.637887
"""d_h: the horizontal length of each cable at the home pose, from its attachment point to its exit point
(docs/model.md §2)."""
ICASBOT_MAX_TENSION_N = 0.75 / 0.015
"""Stall torque 0.75 N·m on a 0.015 m drum: 50 N."""
runner = CliRunner()


def _scenario(name: str, *overrides: str):
    return load_scenario(SCENARIOS / name, list(overrides))


def _write_map(tmp_path: Path, base: str, workspace: str, name: str = "map.yaml", extra: str = "") -> Path:
    path = tmp_path / name
    text = f"name: test_map\nbase: {SCENARIOS / base}\n{extra}workspace:\n" + textwrap.indent(textwrap.dedent(workspace), "  ")
    path.write_text(text, encoding="utf-8")
    return path


# --- Check 23: the ICaSbot's static capacity at the home pose ------------------------------------------------------


@pytest.mark.parametrize("z, rounded", [(0.45, 16.528), (0.1, 3.636)])
def test_icasbot_static_capacity_is_the_closed_form(z, rounded):
    """At (0, 0, z) every tension is M g₀ √(z² + d_h²)/(6z) ≤ 50 N, so M_max = 50·6z/(g₀√(z² + d_h²)) and the
    capacity is M_max − 1.1 kg: 16.528 kg at z = 0.45, 3.636 kg at z = 0.1. Tolerance 1e-3 kg (d_h to 6 digits)."""
    closed_form = ICASBOT_MAX_TENSION_N * 6 * z / (GRAVITY * math.hypot(z, ICASBOT_HORIZONTAL_REACH_M)) - 1.1
    assert closed_form == pytest.approx(rounded, abs=5e-4)
    capacity = static_capacity_of(_scenario("icasbot_p2p.yaml"), np.array([0.0, 0.0, z, 0.0, 0.0, 0.0]))
    assert capacity == pytest.approx(closed_form, abs=1e-3)


def test_symmetric_four_cable_point_mass_capacity_is_the_closed_form():
    """Anchors (±a, ±a, 0), point mass at (0, 0, z): by symmetry the best tensions are equal, T = M g₀ √(2a² + z²)/(4z)
    ≤ T_max = 50 N, so M_max = 4 z T_max/(g₀ √(2a² + z²)); capacity M_max − m. a = 0.5, z = 0.6, m = 2:
    11.1906 kg. Tolerance 1e-6 kg (LP optimality)."""
    a, z, mass = 0.5, 0.6, 2.0
    anchors = [[a, a, 0.0], [-a, a, 0.0], [-a, -a, 0.0], [a, -a, 0.0]]
    overrides = [f"robot.cables.{i}.base_point={anchor}" for i, anchor in enumerate(anchors)]
    scenario = _scenario("camera_4cable_waypoints.yaml", *overrides, f"robot.platform.mass={mass}")
    closed_form = 4 * z * ICASBOT_MAX_TENSION_N / (GRAVITY * math.sqrt(2 * a**2 + z**2)) - mass
    assert closed_form == pytest.approx(11.1906, abs=1e-4)
    assert static_capacity_of(scenario, np.array([0.0, 0.0, z])) == pytest.approx(closed_form, abs=1e-6)


def test_capacity_separates_the_payloads_the_statics_can_hold():
    """At poses of the 8-cable robot (more cables than DOFs, the quadratic distribution), the scenario's statics hold
    1 % below the LP capacity and cannot 1 % above it."""
    scenario = _scenario("spatial_8cable_hold.yaml")
    for pose in ([0.0, 0.0, 1.5, 0.0, 0.0, 0.0], [0.6, -0.4, 1.0, 0.05, -0.05, 0.1], [1.2, 1.0, 2.0, 0.0, 0.0, 0.0]):
        capacity = static_capacity_of(scenario, np.array(pose))
        assert capacity > 0
        assert statics_of(scenario, tuple(pose), payload=0.99 * capacity).feasible
        assert not statics_of(scenario, tuple(pose), payload=1.01 * capacity).feasible


def test_capacity_is_nan_where_nothing_can_be_held_and_a_mixed_chunk_equals_its_poses_one_by_one():
    """With T_min = 5 N the Fig. 9 robot cannot hold even a weightless point far outside its anchors (NaN), while
    it can at the centre; a chunk holding both gives each pose's own capacity (the infeasible block is split off)."""
    scenario = _scenario("fig9_planar_point.yaml", "limits.min_tension=5.0")
    robot = robot_arrays(scenario)
    poses = np.array([[0.0, 0.45], [1.5, 0.1], [0.1, 0.6], [-1.5, 0.05], [0.0, 1.0]])
    together = static_capacity(robot, poses, 1.1, min_tension=5.0)
    one_by_one = np.array([static_capacity(robot, pose[None], 1.1, min_tension=5.0)[0] for pose in poses])
    assert np.isnan(together[[1, 3]]).all()
    assert np.isfinite(together[[0, 2, 4]]).all()
    np.testing.assert_allclose(together, one_by_one, rtol=1e-9, atol=1e-9, equal_nan=True)


# --- A map against the same poses one by one -----------------------------------------------------------------------


@pytest.mark.parametrize(
    "base, workspace",
    [
        ("spatial_8cable_hold.yaml", """\
            axes: {x: {linspace: [-1.0, 1.0, 3]}, z: {values: [0.8, 2.2]}}
            pose: [0, 0.3, 1.5, 0, 0, 0.1]
            payloads: [0.0, 20.0]
            chunk_size: 4
        """),
        ("fig9_planar_point.yaml", """\
            axes: {x: {range: [-0.4, 0.4, 0.2]}, z: {linspace: [0.05, 1.0, 4]}}
            payloads: [1.0]
        """),
        ("icasbot_p2p.yaml", """\
            axes: {roll: {values: [-0.2, 0.0]}, yaw: {linspace: [-0.3, 0.3, 3]}}
            pose: [0.02, 0, 0.45, 0, 0.1, 0]
            payloads: [5.0]
        """),
    ],
)
def test_map_points_equal_the_same_poses_computed_one_by_one(tmp_path, base, workspace):
    """Every map figure equals `static_capacity_of`, `statics_of` and `jacobian_condition` at that pose alone, to
    1e-9 (the capacity, whose block-diagonal LP stops within HiGHS's tolerances, to 1e-7 kg)."""
    workspace_map = read_map(_write_map(tmp_path, base, workspace))
    result = compute_map(workspace_map)
    scenario = workspace_map.scenario
    coordinates = scenario.robot_class.coordinates
    robot = robot_arrays(scenario)
    for flat, pose in enumerate(workspace_map.poses()):
        at = np.unravel_index(flat, workspace_map.grid_shape)
        assert result.capacity[at] == pytest.approx(static_capacity_of(scenario, pose), abs=1e-7)
        kinematics = cable_kinematics(pose, np.zeros_like(pose), robot.base_points, robot.platform_points, coordinates)
        assert result.condition[at] == pytest.approx(jacobian_condition(kinematics.jacobian), rel=1e-12)
        for which, payload in enumerate(workspace_map.description.workspace.payloads):
            equilibrium = statics_of(scenario, tuple(pose), payload)
            np.testing.assert_allclose(result.tension[(which, *at)], equilibrium.tension, rtol=1e-9, atol=1e-9)
            assert result.feasible[(which, *at)] == equilibrium.feasible
            assert result.binding_cable[(which, *at)] == equilibrium.limiting_cable + 1


def test_map_grid_is_the_product_of_the_axes_in_c_order(tmp_path):
    """Poses run over the axes in C order (last fastest) with the fixed pose elsewhere; a range includes its stop."""
    workspace_map = read_map(_write_map(tmp_path, "icasbot_p2p.yaml", """\
        axes: {x: {values: [0.0, 0.1]}, z: {range: [0.1, 1.1, 0.5]}}
        pose: [0, 0.05, 0.45, 0, 0, 0.2]
    """))
    np.testing.assert_allclose(workspace_map.poses(), [
        [0.0, 0.05, 0.1, 0, 0, 0.2], [0.0, 0.05, 0.6, 0, 0, 0.2], [0.0, 0.05, 1.1, 0, 0, 0.2],
        [0.1, 0.05, 0.1, 0, 0, 0.2], [0.1, 0.05, 0.6, 0, 0, 0.2], [0.1, 0.05, 1.1, 0, 0, 0.2],
    ], atol=1e-12)


# --- statics and DLCC agree with the capacity ------------------------------------------------------------------------


def test_statics_prints_the_static_capacity():
    """`cablebot statics` ends with the static capacity at its pose: 3.63627 kg at (0, 0, 0.1) (check 23)."""
    outcome = runner.invoke(app, ["statics", str(SCENARIOS / "icasbot_p2p.yaml"), "--pose", "0,0,0.1,0,0,0"])
    assert outcome.exit_code == 0, outcome.output
    line = [line for line in outcome.output.splitlines() if line.startswith("static capacity")][0]
    assert float(line.split()[-2]) == pytest.approx(3.63627, abs=1e-5)


def test_dlcc_of_a_hold_agrees_with_the_static_capacity(tmp_path):
    """`cablebot dlcc` of a set-point hold at (0, 0, 0.1) with a known payload (the motion cannot depend on the
    payload, so only the torque at rest binds) finds the static capacity to within the search tolerance, 0.01 kg."""
    hold = "[0.0, 0.0, 0.1, 0.0, 0.0, 0.0]"
    output = tmp_path / "hold.dlcc.h5"
    outcome = runner.invoke(app, [
        "dlcc", str(SCENARIOS / "icasbot_p2p_table3_dlcc.yaml"), "-o", str(output), "-q",
        "--set", f"trajectory.start={hold}", "--set", f"trajectory.target={hold}",
        "--set", "trajectory.duration=0.5",
    ])
    assert outcome.exit_code == 0, outcome.output
    from cablebot_cli.results import read_result

    dlcc = read_result(output).group_attrs["dlcc"]["capacity"]
    capacity = static_capacity_of(_scenario("icasbot_p2p.yaml"), np.array([0.0, 0.0, 0.1, 0.0, 0.0, 0.0]))
    assert abs(dlcc - capacity) <= 0.01


# --- The map file and the command -------------------------------------------------------------------------------------


def test_workspace_command_writes_a_labelled_map_with_its_summary(tmp_path):
    """The map opens in xarray with the axes as coordinates; the summary's feasible area is the count of feasible
    poses × the cell area, and its largest capacity is the map's maximum, where it is."""
    xarray = pytest.importorskip("xarray")
    path = _write_map(tmp_path, "fig9_planar_point.yaml", """\
        axes: {x: {linspace: [-0.4, 0.4, 9]}, z: {linspace: [0.1, 1.1, 11]}}
        payloads: [0.0, 3.0]
    """)
    output = tmp_path / "out" / "fig9.map.h5"
    outcome = runner.invoke(app, ["workspace", str(path), "-o", str(output)])
    assert outcome.exit_code == 0, outcome.output
    assert sorted(item.name for item in output.parent.iterdir()) == [
        "fig9.map.h5", "fig9.map.summary.csv", "fig9.map.summary.md"]
    dataset = xarray.open_dataset(output, engine="h5netcdf", phony_dims="access")
    assert dataset["capacity"].dims == ("x", "z")
    assert dataset["tension"].dims == ("payload", "x", "z", "cable_number")
    assert dataset["capacity"].attrs["units"] == "kg"
    scenario = _scenario("fig9_planar_point.yaml")
    assert float(dataset["capacity"].sel(x=0.1, z=0.5)) == pytest.approx(
        static_capacity_of(scenario, np.array([0.1, 0.5])), abs=1e-7)
    stored = read_map_file(output)
    summary = {row.quantity: row.value for row in stored.summary}
    feasible = dataset["feasible"].sel(payload=3.0).values
    assert summary["feasible area at 3 kg"] == pytest.approx(feasible.sum() * 0.1 * 0.1, rel=1e-12)
    assert summary["largest static capacity"] == pytest.approx(float(dataset["capacity"].max()), rel=1e-12)
    best = dataset["capacity"].where(dataset["capacity"] == dataset["capacity"].max(), drop=True)
    assert summary["largest static capacity at"] == f"x = {float(best.x[0]):.6g}, z = {float(best.z[0]):.6g}"
    dataset.close()
    again = runner.invoke(app, ["workspace", str(path), "-o", str(output)])
    assert again.exit_code == 2 and "--force" in again.output


@pytest.mark.parametrize(
    "workspace, field",
    [
        ("axes: {w: {values: [0.1]}}", "workspace.axes.w"),
        ("axes: {x: {values: [0.1]}, roll: {values: [0.0]}}", "workspace.axes"),
        ("axes: {z: {linspace: [0.0, 1.0, 3]}}", "map.yaml:4: workspace.axes.z"),
        ("axes: {x: {values: [0.1]}}\npose: [0, 0, 0.45]", "map.yaml:5: workspace.pose"),
        ("axes: {x: {values: [0.1]}}\npayloads: [-1.0]", "workspace.payloads"),
        ("axes: {x: {range: [0.0, 1.0, -0.1]}}", "workspace.axes.x"),
        ("axes: {x: {values: [0.1], linspace: [0, 1, 2]}}", "workspace.axes.x"),
        ("axes: {x: {values: [0.1]}}\nchunk_size: 0", "workspace.chunk_size"),
        ("axis: {x: {values: [0.1]}}", "workspace.axis"),
    ],
)
def test_bad_map_sections_exit_2_naming_the_field_and_write_nothing(tmp_path, workspace, field):
    path = _write_map(tmp_path, "icasbot_p2p.yaml", workspace)
    output = tmp_path / "out" / "bad.map.h5"
    outcome = runner.invoke(app, ["workspace", str(path), "-o", str(output)])
    assert outcome.exit_code == 2, outcome.output
    assert str(path) in outcome.output and field in outcome.output
    assert not output.parent.exists()


@pytest.mark.parametrize(
    "extra, workspace, expected",
    [
        ("descripton: a map\n", "axes: {x: {values: [0.1]}}",
         "3: descripton: unknown key 'descripton'; did you mean 'description'? valid keys here: name, description,"),
        ("", "axes: {x: {values: [0.1]}}\npayloads: [0.0, -1.0]",
         "5: workspace.payloads[1]: expected a number greater than or equal to 0, found -1.0"),
        ("", "axes: {x: {range: [0.0, 1.0]}}", "4: workspace.axes.x.range: expected exactly 3 values [start, stop, step], got 2"),
    ],
    ids=["misspelt key", "wrong value", "short range"],
)
def test_a_bad_map_file_names_the_line_and_the_field_as_a_scenario_does(tmp_path, extra, workspace, expected):
    path = _write_map(tmp_path, "icasbot_p2p.yaml", workspace, extra=extra)
    output = tmp_path / "out" / "bad.map.h5"
    outcome = runner.invoke(app, ["workspace", str(path), "-o", str(output)])
    assert outcome.exit_code == 2, outcome.output
    assert " ".join(outcome.output.split()).startswith(f"error: {path}:{expected}"), outcome.output
    assert not output.parent.exists()


def test_an_alias_bomb_in_a_map_file_is_refused_before_it_expands(tmp_path):
    assert_alias_bomb_refused(tmp_path, "workspace")


# --- Pictures --------------------------------------------------------------------------------------------------------


def test_plot_of_a_map_draws_its_views_and_the_robot_with_cables_of_the_kinematic_lengths(tmp_path):
    """`cablebot plot MAP.h5 --pose ...` writes capacity, feasible_region, condition and robot; in the robot view
    each cable runs from its exit point and is as long as the kinematics' q_i at that pose (to 1e-12 m)."""
    pytest.importorskip("matplotlib")
    from cablebot_cli.plots.map_figures import figure_robot

    path = _write_map(tmp_path, "icasbot_p2p.yaml", """\
        axes: {x: {linspace: [-0.2, 0.2, 3]}, y: {linspace: [-0.2, 0.2, 3]}, z: {values: [0.3, 0.6]}}
        payloads: [0.0, 5.0]
    """)
    output = tmp_path / "icasbot.map.h5"
    assert runner.invoke(app, ["workspace", str(path), "-o", str(output), "-q"]).exit_code == 0
    pose = [0.05, -0.03, 0.5, 0.1, -0.05, 0.2]
    outcome = runner.invoke(app, ["plot", str(output), "--pose", ",".join(map(str, pose))])
    assert outcome.exit_code == 0, outcome.output
    assert sorted(item.name for item in (tmp_path / "icasbot.map_plots").iterdir()) == [
        "capacity.png", "condition.png", "feasible_region.png", "robot.png"]
    robot = robot_arrays(_scenario("icasbot_p2p.yaml"))
    lengths = cable_kinematics(np.array(pose), np.zeros(6), robot.base_points, robot.platform_points).lengths
    space = figure_robot(read_map_file(output), np.array(pose)).axes[0]
    for cable, line in enumerate(space.lines[: len(lengths)]):
        ends = np.array(line.get_data_3d()).T
        np.testing.assert_allclose(ends[0], robot.base_points[cable], atol=1e-12)
        assert np.linalg.norm(ends[1] - ends[0]) == pytest.approx(lengths[cable], abs=1e-12)
    refused = runner.invoke(app, ["plot", str(output), "--pose", "0,0,0.5"])
    assert refused.exit_code == 2 and "--pose" in refused.output


def test_a_map_on_a_dask_cluster_equals_the_map_in_process(tmp_path):
    """`--scheduler`: the capacity LPs of a map solved on a Dask cluster (chunks of 5 poses) are bit for bit those
    solved in the command's process."""
    pytest.importorskip("distributed")
    workspace_map = read_map(_write_map(tmp_path, "spatial_8cable_hold.yaml", """\
        axes: {x: {linspace: [-1.5, 1.5, 4]}, y: {linspace: [-1.5, 1.5, 4]}}
        chunk_size: 5
    """))
    with local_process_cluster(1) as address:
        on_cluster = compute_map(workspace_map, scheduler=address)
    in_process = compute_map(workspace_map)
    np.testing.assert_array_equal(on_cluster.capacity, in_process.capacity)
    assert np.isfinite(in_process.capacity).all()
