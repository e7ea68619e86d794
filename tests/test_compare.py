"""`cablebot compare`: the table equals each file's own summary, mismatched files are refused, and the overlay
figures draw exactly the stored datasets."""

from __future__ import annotations

import math

import numpy as np
import pytest
from typer.testing import CliRunner

from cablebot_cli.cli import app
from cablebot_cli.compare import load_comparison
from cablebot_cli.jobs import dlcc_to_file, simulate_to_file
from cablebot_cli.results import DLCC_LAST_FEASIBLE, read_result
from cablebot_cli.scenario import load_scenario

from conftest import REPOSITORY

SHORT = ["simulation.duration=0.5", "simulation.time_step=0.002"]
runner = CliRunner()


@pytest.fixture(scope="module")
def fig9_pair(tmp_path_factory):
    """Half a second of the Fig. 9 SMC and FL runs under the disturbance."""
    directory = tmp_path_factory.mktemp("compare")
    return [
        simulate_to_file(load_scenario(REPOSITORY / "scenarios" / f"{name}.yaml", SHORT), directory / f"{name}.h5")
        .result_path
        for name in ("fig9_smc_disturbed", "fig9_fl_disturbed")
    ]


@pytest.fixture(scope="module")
def icasbot_path(tmp_path_factory):
    """Half a second of the ICaSbot circle: a spatial robot (six DOFs, six motors) beside the planar Fig. 9 one."""
    return simulate_to_file(
        load_scenario(REPOSITORY / "scenarios" / "icasbot_circle.yaml", SHORT),
        tmp_path_factory.mktemp("icasbot") / "icasbot.h5",
    ).result_path


def circle_dlcc(directory, overrides=()):
    """The circle's torque DLCC (exact method) over the same half second: the ICaSbot circle's robot and
    trajectory."""
    scenario = load_scenario(REPOSITORY / "scenarios" / "icasbot_circle_torque_dlcc.yaml", [*SHORT, *overrides])
    return dlcc_to_file(scenario, directory / "circle.dlcc.h5").result_path


def test_the_table_holds_each_files_own_summary_and_the_differences(fig9_pair):
    comparison = load_comparison(fig9_pair)
    summaries = [{row.quantity: row.value for row in read_result(path).summary()} for path in fig9_pair]
    assert comparison.labels == ("fig9_smc_disturbed", "fig9_fl_disturbed")
    assert {row.quantity for row in comparison.rows} == set(summaries[0]) | set(summaries[1])
    for row in comparison.rows:
        assert row.values == tuple(summary.get(row.quantity) for summary in summaries)
        first, second = row.values
        if isinstance(first, float) and isinstance(second, float) and math.isfinite(first) and math.isfinite(second):
            assert row.differences[1] == second - first


def test_files_of_different_robots_are_refused_unless_forced(fig9_pair, icasbot_path, tmp_path):
    outcome = runner.invoke(app, ["compare", str(fig9_pair[0]), str(icasbot_path), "-o", str(tmp_path / "out")])
    assert outcome.exit_code == 2
    assert "has another robot" in outcome.output and "--force" in outcome.output
    assert not (tmp_path / "out").exists()
    forced = runner.invoke(app, ["compare", str(fig9_pair[0]), str(icasbot_path), "--force"])
    assert forced.exit_code == 0, forced.output


def test_one_file_is_not_a_comparison(fig9_pair):
    outcome = runner.invoke(app, ["compare", str(fig9_pair[0])])
    assert outcome.exit_code == 2 and "at least two result files" in outcome.output


def test_the_overlay_figures_draw_the_stored_datasets(fig9_pair, tmp_path):
    pytest.importorskip("matplotlib")
    from cablebot_cli.plots.overlay_figures import (
        comparison_overlay, figure_overlay_error_norm, figure_overlay_path, figure_overlay_torques,
    )

    comparison = load_comparison(fig9_pair)
    overlay = comparison_overlay(comparison)
    runs = [read_result(path).run() for path in fig9_pair]
    path_lines = {line.get_label(): line for line in figure_overlay_path(overlay).axes[0].get_lines()}
    for label, run in zip(comparison.labels, runs):
        np.testing.assert_array_equal(path_lines[label].get_xdata(), run.recording.pose[:, 0])
        np.testing.assert_array_equal(path_lines[label].get_ydata(), run.recording.pose[:, 1])
    norm_lines = {line.get_label(): line for line in figure_overlay_error_norm(overlay).axes[0].get_lines()}
    for label, run in zip(comparison.labels, runs):
        np.testing.assert_allclose(norm_lines[label].get_ydata(), np.linalg.norm(run.recording.error, axis=1))
    torque_axes = [axes for axes in figure_overlay_torques(overlay).axes if axes.get_visible()]
    assert len(torque_axes) == 3  # one panel per motor of the 3-cable robot
    for motor, axes in enumerate(torque_axes):
        lines = {line.get_label(): line for line in axes.get_lines()}
        for label, run in zip(comparison.labels, runs):
            np.testing.assert_array_equal(lines[label].get_ydata(), run.recording.motor_torque[:, motor])


def test_the_output_directory_gets_the_tables_and_figures_and_is_not_overwritten(fig9_pair, tmp_path):
    pytest.importorskip("matplotlib")
    directory = tmp_path / "out"
    first = runner.invoke(app, ["compare", *map(str, fig9_pair), "-o", str(directory)])
    assert first.exit_code == 0, first.output
    assert sorted(path.name for path in directory.iterdir()) == [
        "compare.csv", "compare.md", "compare_error_norm.png", "compare_path.png", "compare_torques.png"
    ]
    again = runner.invoke(app, ["compare", *map(str, fig9_pair), "-o", str(directory)])
    assert again.exit_code == 2 and "--force" in again.output


@pytest.mark.parametrize("refused", ["unknown format", "existing output"])
def test_an_output_it_cannot_write_is_refused_before_the_table_is_printed(fig9_pair, tmp_path, refused):
    """The checks of -o come before any output, as the README's exit code 2 says: nothing on stdout, nothing
    written."""
    pytest.importorskip("matplotlib")
    directory = tmp_path / "out"
    if refused == "existing output":
        assert runner.invoke(app, ["compare", *map(str, fig9_pair), "-o", str(directory)]).exit_code == 0
    before = sorted(directory.iterdir()) if directory.exists() else []
    options = ["--format", "jpg"] if refused == "unknown format" else []
    outcome = runner.invoke(app, ["compare", *map(str, fig9_pair), "-o", str(directory), *options])
    assert outcome.exit_code == 2
    assert outcome.stdout == ""
    assert ("unknown figure format 'jpg'" if refused == "unknown format" else "--force") in outcome.stderr
    assert (sorted(directory.iterdir()) if directory.exists() else []) == before


def test_the_path_is_drawn_in_the_plane_the_runs_move_in(icasbot_path, tmp_path):
    """The circle moves in x–y at constant z; the point-to-point move goes down in x–z at y = 0: each run's path
    figure takes the two DOFs of most travel (an x–y picture of the move would be a dot on a line)."""
    pytest.importorskip("matplotlib")
    from cablebot_cli.plots.overlay_figures import comparison_overlay, figure_overlay_path, path_plane

    moves = [
        simulate_to_file(load_scenario(REPOSITORY / "scenarios" / "icasbot_p2p.yaml", [*SHORT, f"payload.mass={mass}"]),
                         tmp_path / f"p2p{mass}.h5").result_path
        for mass in (0.0, 1.0)
    ]
    heavier_circle = load_scenario(REPOSITORY / "scenarios" / "icasbot_circle.yaml", [*SHORT, "payload.mass=1.0"])
    circles = [icasbot_path, simulate_to_file(heavier_circle, tmp_path / "c1.h5").result_path]
    for paths, plane in ((moves, ("x", "z")), (circles, ("x", "y"))):
        comparison = load_comparison(paths)
        overlay = comparison_overlay(comparison)
        assert path_plane(overlay.runs) == plane
        lines = {line.get_label(): line for line in figure_overlay_path(overlay).axes[0].get_lines()}
        for label, path in zip(comparison.labels, paths):
            recording = read_result(path).run().recording
            np.testing.assert_array_equal(lines[label].get_xdata(), recording.pose[:, 0])
            np.testing.assert_array_equal(lines[label].get_ydata(), recording.pose[:, "xyz".index(plane[1])])


def test_forced_figures_across_robot_classes_use_each_runs_own_dofs(fig9_pair, icasbot_path, tmp_path):
    """The spatial robot first, so that its DOF and motor indices are out of range for the planar one."""
    pytest.importorskip("matplotlib")
    from cablebot_cli.plots.overlay_figures import (
        comparison_overlay, figure_overlay_error_norm, figure_overlay_path, figure_overlay_torques,
    )

    paths = [icasbot_path, fig9_pair[0]]
    comparison = load_comparison(paths, force=True)
    overlay = comparison_overlay(comparison)
    runs = [read_result(path).run() for path in paths]
    assert [len(run.monitors.dof_names) for run in runs] == [6, 2]
    path_lines = {line.get_label(): line for line in figure_overlay_path(overlay).axes[0].get_lines()}
    for label, run in zip(comparison.labels, runs):  # in x–z, the plane both classes have
        names = run.monitors.dof_names
        np.testing.assert_array_equal(path_lines[label].get_xdata(), run.recording.pose[:, names.index("x")])
        np.testing.assert_array_equal(path_lines[label].get_ydata(), run.recording.pose[:, names.index("z")])
    norm_axes = figure_overlay_error_norm(overlay).axes[0]
    norm_lines = {line.get_label(): line for line in norm_axes.get_lines()}
    spatial, planar = runs
    np.testing.assert_allclose(norm_lines[comparison.labels[0]].get_ydata(),
                               np.linalg.norm(spatial.recording.error[:, :3], axis=1))
    np.testing.assert_allclose(norm_lines[comparison.labels[1]].get_ydata(),
                               np.linalg.norm(planar.recording.error, axis=1))
    assert norm_axes.get_ylabel() == "‖e_xyz‖, ‖e_xz‖ [m]"
    torque_axes = [axes for axes in figure_overlay_torques(overlay).axes if axes.get_visible()]
    assert len(torque_axes) == 6  # the spatial robot's six motors; the planar one has the first three
    for motor, axes in enumerate(torque_axes):
        lines = {line.get_label(): line for line in axes.get_lines()}
        drawn = [(label, run) for label, run in zip(comparison.labels, runs)
                 if motor < run.recording.motor_torque.shape[1]]
        assert sorted(lines) == sorted(label for label, _ in drawn)
        for label, run in drawn:
            np.testing.assert_array_equal(lines[label].get_ydata(), run.recording.motor_torque[:, motor])
    directory = tmp_path / "out"
    outcome = runner.invoke(app, ["compare", *map(str, paths), "--force", "-o", str(directory)])
    assert outcome.exit_code == 0, outcome.output
    assert sorted(path.name for path in directory.iterdir()) == [
        "compare.csv", "compare.md", "compare_error_norm.png", "compare_path.png", "compare_torques.png"
    ]


def test_a_dlcc_file_is_overlaid_with_its_run_at_the_capacity_that_its_table_describes(icasbot_path, tmp_path):
    pytest.importorskip("matplotlib")
    from cablebot_cli.plots.overlay_figures import comparison_overlay, figure_overlay_torques

    paths = [icasbot_path, circle_dlcc(tmp_path)]
    comparison = load_comparison(paths)
    at_capacity = read_result(paths[1]).run(DLCC_LAST_FEASIBLE)
    table = {row.quantity: row.values[1] for row in comparison.rows}
    assert table["at capacity: max position error"] == at_capacity.monitors.max_position_error
    figure = figure_overlay_torques(comparison_overlay(comparison))
    lines = {line.get_label(): line for line in figure.axes[0].get_lines()}
    np.testing.assert_array_equal(lines[comparison.labels[1]].get_ydata(), at_capacity.recording.motor_torque[:, 0])
    assert any(f"circle.dlcc.h5 ({DLCC_LAST_FEASIBLE})" in text.get_text() for text in figure.texts)
    directory = tmp_path / "out"
    outcome = runner.invoke(app, ["compare", *map(str, paths), "-o", str(directory)])
    assert outcome.exit_code == 0, outcome.output
    assert len(list(directory.iterdir())) == 5


def test_a_dlcc_file_without_a_feasible_payload_has_no_run_to_overlay(icasbot_path, tmp_path):
    pytest.importorskip("matplotlib")
    dlcc_path = circle_dlcc(tmp_path, ["dlcc.payload_min=25.0"])  # the torque binds below 15 kg
    directory = tmp_path / "out"
    outcome = runner.invoke(app, ["compare", str(icasbot_path), str(dlcc_path), "-o", str(directory)])
    assert outcome.exit_code == 2
    assert outcome.stdout == ""  # refused before the table is printed
    message = " ".join(outcome.stderr.split())  # the console wraps long lines
    assert f"{dlcc_path}:" in message and "'infeasible_at_minimum'" in message and DLCC_LAST_FEASIBLE in message
    assert "leave out -o" in message
    assert not directory.exists()
