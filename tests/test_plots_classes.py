"""Tests that `cablebot plot` follows the robot class: the figures of a planar point mass (fig9, 2 DOF, 3 cables),
a point-mass camera (3 DOF, 4 cables), a planar bar (3 DOF, 4 cables) and an 8-cable spatial robot name the
class's DOFs and no other, draw one series or panel per motor/cable (m of them), and plot the datasets.

The results are 0.5 s of the shipped scenarios at dt = 2 ms. One DLCC file is assembled, as in test_plots.py,
from two recorded runs of the camera (0 kg feasible, 1 kg error-bound) and a handmade capacity profile; the
other is `cablebot dlcc` of the 8-cable robot."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from test_plots import (
    runner,
    all_axis_labels,
    assert_band_spans,
    figure_legend_texts,
    footer_of,
    handmade_trial,
    legend_texts,
    line_labelled,
    trial_of,
)

from cablebot_cli import plots
from cablebot_cli.cli import app
from cablebot_cli.jobs import simulate_to_file
from cablebot_cli.outcome import CapacityProfile, DlccResult
from cablebot_cli.plots.panels import color_of
from cablebot_cli.plots.run_figures import motor_grid_shape
from cablebot_cli.results import ResultFile, read_result, write_dlcc
from cablebot_cli.robot.classes import SPATIAL_DOF_NAMES
from cablebot_cli.scenario import load_scenario
from cablebot_cli.simulator import prepare, run_payloads
from cablebot_cli.summary import dlcc_summary

REPOSITORY = Path(__file__).resolve().parents[1]
SHORT_RUN = ["simulation.duration=0.5", "simulation.time_step=0.002"]
DLCC_ERROR_BOUND = 0.002  # m: 1 kg on the camera the controller models without it sags past this within 0.5 s

# scenario: (DOF names, cable count m)
ROBOTS: dict[str, tuple[tuple[str, ...], int]] = {
    "fig9_planar_point": (("x", "z"), 3),
    "camera_4cable_waypoints": (("x", "y", "z"), 4),
    "planar_4cable_circle": (("x", "z", "pitch"), 4),
    "spatial_8cable_move": (("x", "y", "z", "roll", "pitch", "yaw"), 8),
}
ANGLES = ("roll", "pitch", "yaw")


@pytest.fixture(scope="session", params=list(ROBOTS))
def robot_run(request, tmp_path_factory) -> tuple[str, ResultFile]:
    """(scenario name, result file) of 0.5 s of each robot."""
    scenario = load_scenario(REPOSITORY / "scenarios" / f"{request.param}.yaml", SHORT_RUN)
    path = simulate_to_file(scenario, tmp_path_factory.mktemp(request.param) / f"{request.param}.h5").result_path
    return request.param, read_result(path)


@pytest.fixture(scope="session")
def camera_dlcc(tmp_path_factory) -> ResultFile:
    """A DLCC file of the 4-cable camera around two recorded runs, 0 kg (feasible) and 1 kg (error-bound), with a
    profile whose binding motor is the last one (motor 4)."""
    scenario = load_scenario(REPOSITORY / "scenarios" / "camera_4cable_waypoints.yaml",
                             [*SHORT_RUN, f"limits.position_error={DLCC_ERROR_BOUND}"])
    prepared = prepare(scenario)
    feasible_run, infeasible_run = run_payloads(prepared, [0.0, 1.0], record=True)
    binding = trial_of(infeasible_run, search_round=0)
    assert not binding.feasible and binding.constraint == "error_bound"
    time = feasible_run.recording.time
    allowed = np.linspace(0.6, 2.0, time.size)  # its minimum is the capacity, as an `exact` search finds it
    allowed[1::7] = np.inf
    profile = CapacityProfile(
        time=time,
        capacity=allowed,
        binding_motor=np.where(np.isinf(allowed), -1, 3),
        binding_constraint=np.where(np.isinf(allowed), "none", "torque_limit"),
    )
    result = DlccResult(
        method="grid", outcome="found", capacity=0.6, tolerance=0.1, payload_min=0.0, payload_max=1.0,
        binding=binding, monotone=True, warnings=(),
        trials=(trial_of(feasible_run, search_round=0), binding, handmade_trial(0.6, True, 0.3, 0.9)), runs=3,
        simulated_seconds=1.5, wall_seconds=1.0, last_feasible=feasible_run, first_infeasible=infeasible_run,
        profile=profile, dof_names=scenario.robot_class.dof_names,
    )
    return read_result(write_dlcc(
        tmp_path_factory.mktemp("camera_dlcc") / "camera.dlcc.h5",
        result,
        scenario_name=scenario.name,
        scenario_yaml=scenario.to_yaml(),
        scenario_sha256=scenario.sha256(),
        gains=prepared.gains,
        summary_rows=dlcc_summary(result, position_error_bound=DLCC_ERROR_BOUND),
        dof_names=scenario.robot_class.dof_names,
        cable_count=scenario.robot.cable_count,
    ))


def missing_dofs(dof_names: tuple[str, ...]) -> list[str]:
    return [name for name in SPATIAL_DOF_NAMES if name not in dof_names]


def error_norm_symbol(dof_names: tuple[str, ...]) -> str:
    return "‖e_" + "".join(name for name in dof_names if name not in ANGLES) + "‖"


def figure_words(figure) -> set[str]:
    """Every axis label, title and legend entry of `figure`, split into words (so that "z" is not found in "size")."""
    texts = [all_axis_labels(figure), *figure_legend_texts(figure)]
    for axes in figure.axes:
        texts.append(axes.get_title())
        if axes.get_legend() is not None:
            texts += legend_texts(axes)
    return set(" ".join(texts).replace(",", " ").replace("–", " ").split())


# ---------------------------------------------------------------------------------------------------
# Simulation figures
# ---------------------------------------------------------------------------------------------------


def test_the_result_files_hold_the_class_shapes(robot_run):
    name, result = robot_run
    dof_names, cable_count = ROBOTS[name]

    assert result.run().monitors.dof_names == dof_names
    assert result.datasets["pose"].shape[1] == len(dof_names)
    assert result.datasets["motor/torque"].shape[1] == cable_count


@pytest.mark.parametrize("view", ["path", "errors", "torques", "tensions", "speeds", "sliding_surfaces"])
def test_no_figure_names_a_dof_the_class_lacks(robot_run, view):
    name, result = robot_run
    dof_names, _ = ROBOTS[name]

    figure = plots.views(result)[view](result)

    words = figure_words(figure)
    assert not words & set(missing_dofs(dof_names)), sorted(words & set(missing_dofs(dof_names)))
    assert f"scenario {name}" in footer_of(figure)


def test_the_errors_figure_has_a_panel_per_kind_of_dof(robot_run):
    name, result = robot_run
    dof_names, _ = ROBOTS[name]
    positions = [dof for dof in dof_names if dof not in ANGLES]
    angles = [dof for dof in dof_names if dof in ANGLES]

    norm_axes, *dof_axes = plots.figure_errors(result).axes

    error = result.datasets["error"]
    symbol = error_norm_symbol(dof_names)
    np.testing.assert_allclose(line_labelled(norm_axes, symbol).get_ydata(),
                               np.linalg.norm(error[:, :len(positions)], axis=1))
    assert norm_axes.get_ylabel() == f"{symbol} [m]"
    assert len(dof_axes) == (2 if angles else 1)
    assert [legend_texts(axes) for axes in dof_axes] == [names for names in (positions, angles) if names]
    for dof, dof_name in enumerate(dof_names):
        axes = dof_axes[0] if dof_name in positions else dof_axes[1]
        line = line_labelled(axes, dof_name)
        np.testing.assert_array_equal(line.get_ydata(), error[:, dof])
        assert line.get_color() == color_of(SPATIAL_DOF_NAMES.index(dof_name))  # z is green in every robot
    assert [axes.get_ylabel() for axes in dof_axes] == ["error [m]", "error [rad]"][: len(dof_axes)]
    assert dof_axes[-1].get_xlabel() == "time [s]"


def test_the_sliding_surfaces_follow_the_dofs(robot_run):
    name, result = robot_run
    dof_names, _ = ROBOTS[name]

    panels = plots.figure_sliding_surfaces(result).axes

    surface = result.datasets["sliding_surface"]
    assert [name for axes in panels for name in legend_texts(axes)] == list(dof_names)
    for dof, dof_name in enumerate(dof_names):
        (line,) = [line for axes in panels for line in axes.get_lines() if line.get_label() == dof_name]
        np.testing.assert_array_equal(line.get_ydata(), surface[:, dof])
    assert panels[0].get_ylabel() == "s [m/s]"
    assert len(panels) == (2 if set(dof_names) & set(ANGLES) else 1)


def test_the_path_views_are_those_of_the_class(robot_run):
    name, result = robot_run
    dof_names, _ = ROBOTS[name]
    positions = [dof for dof in dof_names if dof not in ANGLES]

    figure = plots.figure_path(result)

    pose, reference = result.datasets["pose"], result.datasets["reference/pose"]
    *views, history = figure.axes
    if "y" in dof_names:
        space, plane = views
        np.testing.assert_array_equal(np.array(line_labelled(space, "platform CoM").get_data_3d()).T, pose[:, :3])
        assert space.zaxis_inverted()
        assert (plane.get_xlabel(), plane.get_ylabel()) == ("x [m]", "y [m]")
        np.testing.assert_array_equal(line_labelled(plane, "platform CoM").get_xydata(), pose[:, :2])
    else:
        (plane,) = views
        assert (plane.get_xlabel(), plane.get_ylabel()) == ("x [m]", "z [m], down")
        assert plane.yaxis_inverted()  # z points down the page, as in the room
        np.testing.assert_array_equal(line_labelled(plane, "platform CoM").get_xydata(), pose[:, :2])
        np.testing.assert_array_equal(line_labelled(plane, "reference").get_xydata(), reference[:, :2])
    assert legend_texts(history)[:-1] == positions
    for dof, dof_name in enumerate(positions):
        np.testing.assert_array_equal(line_labelled(history, dof_name).get_ydata(), pose[:, dof])
    assert history.get_title() == f"{', '.join(positions)} over time"


def test_the_torque_figure_has_one_panel_per_motor(robot_run):
    name, result = robot_run
    _, cable_count = ROBOTS[name]

    figure = plots.figure_torques(result)

    assert len(figure.axes) == cable_count
    rows, columns = motor_grid_shape(cable_count)
    assert rows * columns >= cable_count > (rows - 1) * columns
    time = result.datasets["time"]
    for motor, axes in enumerate(figure.axes):
        torque = line_labelled(axes, f"motor {motor + 1} commanded τ_c")
        np.testing.assert_array_equal(torque.get_ydata(), result.datasets["motor/torque"][:, motor])
        assert torque.get_color() == color_of(motor)
        assert_band_spans(axes, time, result.datasets["motor/torque_lower"][:, motor],
                          result.datasets["motor/torque_upper"][:, motor])
        assert axes.get_title().startswith(f"motor {motor + 1}:")
    # Every column's bottom panel says what its x axis is, even when the last row is short.
    assert sum(axes.get_xlabel() == "time [s]" for axes in figure.axes) == columns
    assert sum(axes.get_ylabel() == "torque [N·m]" for axes in figure.axes) == rows


@pytest.mark.parametrize(
    ("make_figure", "dataset", "noun"),
    [(plots.figure_tensions, "cable/tension", "cable"), (plots.figure_speeds, "motor/speed", "motor")],
    ids=["tensions", "speeds"],
)
def test_there_is_one_line_per_cable_and_motor(robot_run, make_figure, dataset, noun):
    name, result = robot_run
    _, cable_count = ROBOTS[name]

    (axes,) = make_figure(result).axes

    labels = [f"{noun} {number}" for number in range(1, cable_count + 1)]
    assert [text for text in legend_texts(axes) if text.startswith(noun)] == labels
    for column, label in enumerate(labels):
        np.testing.assert_array_equal(line_labelled(axes, label).get_ydata(), result.datasets[dataset][:, column])


@pytest.mark.parametrize(("motor_count", "shape"), [(2, (1, 2)), (3, (1, 3)), (4, (2, 2)), (5, (3, 2)),
                                                     (6, (3, 2)), (7, (2, 4)), (8, (2, 4)), (12, (3, 4))])
def test_the_motor_grid_fits_the_motor_count(motor_count, shape):
    assert motor_grid_shape(motor_count) == shape


def test_twelve_series_get_twelve_colours_none_of_them_red():
    colours = [color_of(index) for index in range(12)]

    assert len(set(colours)) == 12 and "tab:red" not in colours
    assert color_of(12) == color_of(0)  # then again, dashed (line_style_of)


# ---------------------------------------------------------------------------------------------------
# DLCC figures of a 4-cable point mass
# ---------------------------------------------------------------------------------------------------


def test_the_binding_torque_shows_the_usage_of_all_four_motors(camera_dlcc):
    torque_axes, usage_axes = plots.figure_binding_torque(camera_dlcc).axes

    group = "dlcc/first_infeasible"
    motor = int(np.argmax(camera_dlcc.datasets[f"{group}/monitors/max_torque_ratio"]))
    line = line_labelled(torque_axes, f"motor {motor + 1} τ_c, m_p = 1 kg (first infeasible)")
    np.testing.assert_array_equal(line.get_ydata(), camera_dlcc.datasets[f"{group}/motor/torque"][:, motor])
    assert legend_texts(usage_axes) == ["motor 1", "motor 2", "motor 3", "motor 4", "envelope limit"]
    torque = camera_dlcc.datasets[f"{group}/motor/torque"]
    limit = np.where(torque >= 0.0, camera_dlcc.datasets[f"{group}/motor/torque_upper"],
                     camera_dlcc.datasets[f"{group}/motor/torque_lower"])
    for motor in range(4):
        np.testing.assert_allclose(line_labelled(usage_axes, f"motor {motor + 1}").get_ydata(),
                                   torque[:, motor] / limit[:, motor])


def test_the_binding_error_is_the_norm_over_x_y_z(camera_dlcc):
    (axes,) = plots.figure_binding_error(camera_dlcc).axes

    run = camera_dlcc.run("dlcc/first_infeasible")
    np.testing.assert_allclose(line_labelled(axes, "‖e_xyz‖, m_p = 1 kg (first infeasible)").get_ydata(),
                               np.linalg.norm(run.recording.error, axis=1))
    assert axes.get_ylabel() == "‖e_xyz‖ [m]"
    assert not figure_words(axes.figure) & set(ANGLES)


def test_the_capacity_profile_axis_spans_the_four_motors(camera_dlcc):
    _, motor_axes = plots.figure_capacity_profile(camera_dlcc).axes

    motor_numbers = line_labelled(motor_axes, "binding motor").get_ydata()
    assert set(motor_numbers[~np.isnan(motor_numbers)]) == {4}
    assert motor_axes.get_ylim() == (0.5, 4.5)
    visible_ticks = [tick for tick in motor_axes.get_yticks() if 0.5 <= tick <= 4.5]
    assert visible_ticks == [1, 2, 3, 4]


# ---------------------------------------------------------------------------------------------------
# DLCC figures of the 8-cable spatial robot, from `cablebot dlcc`
# ---------------------------------------------------------------------------------------------------


@pytest.fixture(scope="session")
def spatial_dlcc(tmp_path_factory) -> ResultFile:
    """`cablebot dlcc` of 0.5 s of the 8-cable move: the tension distribution runs into a motor's envelope."""
    path = tmp_path_factory.mktemp("spatial_dlcc") / "spatial.dlcc.h5"
    overrides = [argument for override in SHORT_RUN for argument in ("--set", override)]
    outcome = runner.invoke(app, ["dlcc", str(REPOSITORY / "scenarios" / "spatial_8cable_move_dlcc.yaml"),
                                  "-o", str(path), "--quiet", *overrides])
    assert outcome.exit_code == 0, outcome.output
    return read_result(path)


def test_a_distribution_beyond_a_motor_envelope_shows_that_motor(spatial_dlcc):
    answer = spatial_dlcc.group_attrs["dlcc"]
    binding_run = spatial_dlcc.run("dlcc/first_infeasible")
    assert answer["binding_constraint"] == "tension_infeasible"
    assert binding_run.monitors.event_bound in ("motor_lower", "motor_upper")
    motor = int(answer["binding_index"]) - 1  # the file's index is 1-based, like the tables

    figure = plots.figure_binding_torque(spatial_dlcc)
    torque_axes, usage_axes = figure.axes

    assert figure.get_suptitle().startswith(f"Saturating torque: motor {motor + 1};")
    label = f"motor {motor + 1} τ_c, m_p = {binding_run.payload_mass:.4g} kg (first infeasible)"
    line = line_labelled(torque_axes, label)
    np.testing.assert_array_equal(line.get_ydata(), binding_run.recording.motor_torque[:, motor])
    assert legend_texts(usage_axes) == [f"motor {number}" for number in range(1, 9)] + ["envelope limit"]
