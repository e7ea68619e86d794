"""Tests of `cablebot plot` and `cablebot_cli.plots`: each figure shows the file's data (the plotted lines equal
its datasets, the envelope band spans τ_l..τ_u, E is drawn at the scenario's bound), names its axes with units and
its series in legends, and carries the scenario name; plus the error cases (exit code 2) and lazy imports.

The small results are made by the real pipeline: 1 s of the shipped scenarios at dt = 2 ms, and a DLCC file
assembled from two recorded runs of a nominal-model circle (written with `results.write_dlcc`, the layout
`cablebot dlcc` writes)."""

from __future__ import annotations

import math
import shutil
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest
from matplotlib.collections import LineCollection, PolyCollection
from typer.testing import CliRunner

from cablebot_cli import plots
from cablebot_cli.cli import app
from cablebot_cli.errors import InputError
from cablebot_cli.jobs import simulate_to_file
from cablebot_cli.outcome import CapacityProfile, DlccResult, Run, Trial
from cablebot_cli.plots.canvas import save_figure
from cablebot_cli.results import ResultFile, read_result, write_dlcc
from cablebot_cli.summary import dlcc_summary
from cablebot_cli.scenario import load_scenario
from cablebot_cli.simulator import prepare, run_payloads

REPOSITORY = Path(__file__).resolve().parents[1]
SHORT_RUN = ["trajectory.duration=1.0", "simulation.time_step=0.002"]
SHORT_CIRCLE_RADIUS = "trajectory.radius=0.00078125"
"""The circle lasts 1 s instead of 8 s: its radius scaled by (1/8)² keeps its accelerations, and the tensions
positive, as in the shipped circle."""
DLCC_ERROR_BOUND = 0.005  # m: tight enough that 1 kg on the nominal-model circle violates it within 1 s
MOTORS = [f"motor {motor}" for motor in range(1, 7)]
CABLES = [f"cable {cable}" for cable in range(1, 7)]
SIMULATION_VIEWS = ["path", "errors", "torques", "tensions", "speeds", "sliding_surfaces"]
DLCC_VIEWS = ["search", "binding_torque", "binding_error", "capacity_profile"]

runner = CliRunner()


# ---------------------------------------------------------------------------------------------------
# Small results from the real pipeline
# ---------------------------------------------------------------------------------------------------


def simulate_short(scenario_name: str, directory: Path, extra_overrides: tuple[str, ...] = ()) -> Path:
    scenario = load_scenario(REPOSITORY / "scenarios" / f"{scenario_name}.yaml", [*SHORT_RUN, *extra_overrides])
    return simulate_to_file(scenario, directory / f"{scenario_name}.h5").result_path


@pytest.fixture(scope="session")
def circle_path(tmp_path_factory) -> Path:
    """1 s of the Table 1 circle: every torque well inside its envelope, E = 0.1 m over the whole run."""
    return simulate_short("icasbot_circle", tmp_path_factory.mktemp("circle"), (SHORT_CIRCLE_RADIUS,))


@pytest.fixture(scope="session")
def p2p_path(tmp_path_factory) -> Path:
    """1 s of the point-to-point move with 4 kg: the torques leave their envelopes; E applies at the end only."""
    return simulate_short("icasbot_p2p", tmp_path_factory.mktemp("p2p"))


@pytest.fixture(scope="session")
def circle(circle_path) -> ResultFile:
    return read_result(circle_path)


@pytest.fixture(scope="session")
def p2p(p2p_path) -> ResultFile:
    return read_result(p2p_path)


def trial_of(run: Run, *, search_round: int) -> Trial:
    """The history row of a recorded run, as a search would keep it."""
    monitors = run.monitors
    feasible = monitors.status == "completed"
    return Trial(
        payload_mass=run.payload_mass,
        feasible=feasible,
        constraint="none" if feasible else monitors.status,
        index=-1 if feasible else monitors.event_index,
        bound="",
        time=math.nan if feasible else monitors.event_time,
        torque_ratio=float(np.max(monitors.max_torque_ratio)),
        error_ratio=monitors.max_position_error / DLCC_ERROR_BOUND,
        torque_margin=float(np.min(monitors.min_torque_margin)),
        error_margin=DLCC_ERROR_BOUND - monitors.max_position_error,
        search_round=search_round,
    )


def handmade_trial(payload_mass: float, feasible: bool, torque_ratio: float, error_ratio: float) -> Trial:
    return Trial(
        payload_mass=payload_mass,
        feasible=feasible,
        constraint="none" if feasible else "error_bound",
        index=-1 if feasible else 2,
        bound="",
        time=math.nan if feasible else 0.4,
        torque_ratio=torque_ratio,
        error_ratio=error_ratio,
        torque_margin=0.5,
        error_margin=DLCC_ERROR_BOUND * (1.0 - error_ratio),
        search_round=1,
    )


@pytest.fixture(scope="session")
def dlcc_path(tmp_path_factory) -> Path:
    """A DLCC file around two real runs of the nominal-model circle: 0 kg (feasible) and 1 kg (error-bound)."""
    scenario = load_scenario(
        REPOSITORY / "scenarios" / "icasbot_circle.yaml",
        [*SHORT_RUN, "controller.model_mass=nominal", f"limits.position_error={DLCC_ERROR_BOUND}"],
    )
    prepared = prepare(scenario)
    feasible_run, infeasible_run = run_payloads(prepared, [0.0, 1.0], record=True)
    binding = trial_of(infeasible_run, search_round=0)
    assert not binding.feasible and binding.constraint == "error_bound"
    trials = (
        trial_of(feasible_run, search_round=0),
        binding,
        handmade_trial(0.5, True, 0.2, 0.8),
        handmade_trial(0.75, False, 0.25, 1.02),
        handmade_trial(0.6, True, 0.22, 0.95),
    )
    time = feasible_run.recording.time
    allowed = np.linspace(5.0, 9.0, time.size)
    allowed[::7] = np.inf  # instants at which no motor limits the payload
    profile = CapacityProfile(
        time=time,
        capacity=allowed,
        binding_motor=np.where(np.isinf(allowed), -1, 3),
        binding_constraint=np.where(np.isinf(allowed), "none", "torque_limit"),
    )
    result = DlccResult(
        method="grid", outcome="found", capacity=0.6, tolerance=0.1, payload_min=0.0, payload_max=1.0,
        binding=binding, monotone=True, warnings=(), trials=trials, runs=len(trials), simulated_seconds=5.0,
        wall_seconds=1.0, last_feasible=feasible_run, first_infeasible=infeasible_run, profile=profile,
        dof_names=scenario.robot_class.dof_names,
    )
    return write_dlcc(
        tmp_path_factory.mktemp("dlcc") / "circle.dlcc.h5",
        result,
        scenario_name=scenario.name,
        scenario_yaml=scenario.to_yaml(),
        scenario_sha256=scenario.sha256(),
        gains=prepared.gains,
        summary_rows=dlcc_summary(result, position_error_bound=DLCC_ERROR_BOUND),
        dof_names=scenario.robot_class.dof_names,
        cable_count=scenario.robot.cable_count,
    )


@pytest.fixture(scope="session")
def dlcc(dlcc_path) -> ResultFile:
    return read_result(dlcc_path)


# ---------------------------------------------------------------------------------------------------
# Helpers to find what a figure shows
# ---------------------------------------------------------------------------------------------------


def line_labelled(axes, label: str):
    (line,) = [line for line in axes.get_lines() if line.get_label() == label]
    return line


def legend_texts(axes) -> list[str]:
    return [text.get_text() for text in axes.get_legend().get_texts()]


def figure_legend_texts(figure) -> list[str]:
    return [text.get_text() for legend in figure.legends for text in legend.get_texts()]


def footer_of(figure) -> str:
    """The figure's one text besides its title."""
    (footer,) = [text.get_text() for text in figure.texts if text.get_text() != figure.get_suptitle()]
    return footer


def band_of(axes) -> np.ndarray:
    """Vertices (M, 2) of the envelope band that fill_between drew on `axes`."""
    (band,) = [collection for collection in axes.collections if isinstance(collection, PolyCollection)]
    return np.vstack([path.vertices for path in band.get_paths()])


def assert_band_spans(axes, time, lower, upper) -> None:
    """The band's outline passes through every (t, τ_l(t)) and (t, τ_u(t)) and nothing outside them."""
    vertices = {tuple(vertex) for vertex in np.round(band_of(axes), 12)}
    for edge in (lower, upper):
        assert {tuple(point) for point in np.round(np.column_stack([time, edge]), 12)} <= vertices
    ys = np.array([vertex[1] for vertex in vertices])
    assert ys.min() == pytest.approx(lower.min()) and ys.max() == pytest.approx(upper.max())


def all_axis_labels(figure) -> str:
    labels = []
    for axes in figure.axes:
        labels += [axes.get_xlabel(), axes.get_ylabel()]
        if hasattr(axes, "get_zlabel"):
            labels.append(axes.get_zlabel())
    return " | ".join(labels)


# ---------------------------------------------------------------------------------------------------
# Simulation figures
# ---------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("labels, rows", [
    (["x", "y", "z", "reference"], 1),
    ([f"point {index} (controller.gains.position_weight.2 = {index}0.0)" for index in range(5)], 3),
])
def test_a_figure_legend_takes_as_few_rows_as_fit_the_figure_and_stays_below_the_axes(labels, rows):
    """Measured on the rendered figure: every entry lies inside the figure's width, the legend below the axes,
    and long labels (a study's points) wrap into rows rather than run off the edge: two of them fit the 12-inch
    width side by side (about 320 pt each at 10 pt), so five take three rows."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from cablebot_cli.plots.canvas import add_figure_legend

    figure = Figure(figsize=(12.0, 5.0), dpi=100, layout="constrained")
    axes = figure.add_subplot()
    handles = [axes.plot([0.0, 1.0], [0.0, float(index)], label=label)[0] for index, label in enumerate(labels)]
    add_figure_legend(figure, handles)
    canvas = FigureCanvasAgg(figure)
    canvas.draw()
    renderer = canvas.get_renderer()
    (legend,) = figure.legends
    texts = [text.get_window_extent(renderer) for text in legend.get_texts()]
    assert min(box.x0 for box in texts) >= 0.0 and max(box.x1 for box in texts) <= figure.bbox.width
    assert len({round(box.y0) for box in texts}) == rows
    assert legend.get_window_extent(renderer).y1 <= axes.get_tightbbox(renderer).y0


def test_the_path_is_drawn_against_the_reference_with_z_pointing_down(circle):
    figure = plots.figure_path(circle)
    space, plane, history = figure.axes

    pose, reference = circle.datasets["pose"], circle.datasets["reference/pose"]
    path_in_space = line_labelled(space, "platform CoM")
    np.testing.assert_array_equal(np.array(path_in_space.get_data_3d()).T, pose[:, :3])
    np.testing.assert_array_equal(np.array(line_labelled(space, "reference").get_data_3d()).T, reference[:, :3])
    assert space.zaxis_inverted()
    assert "down" in space.get_zlabel()
    np.testing.assert_array_equal(line_labelled(plane, "platform CoM").get_xydata(), pose[:, :2])
    np.testing.assert_array_equal(line_labelled(plane, "reference").get_xydata(), reference[:, :2])
    np.testing.assert_array_equal(line_labelled(history, "z").get_ydata(), pose[:, 2])
    assert {"platform CoM", "reference", "start"} <= set(figure_legend_texts(figure))
    assert {"x", "y", "z"} <= set(legend_texts(history))
    assert "[m]" in space.get_xlabel() and "[s]" in history.get_xlabel()


def test_the_errors_are_drawn_against_the_scenario_bound(circle):
    figure = plots.figure_errors(circle)
    norm_axes, translation_axes, rotation_axes = figure.axes

    error = circle.datasets["error"]
    np.testing.assert_allclose(line_labelled(norm_axes, "‖e_xyz‖").get_ydata(), np.linalg.norm(error[:, :3], axis=1))
    (bound,) = [collection for collection in norm_axes.collections if isinstance(collection, LineCollection)]
    assert bound.get_label() == "E = 0.1 m (error bound)"
    np.testing.assert_array_equal(bound.get_segments()[0][:, 1], [0.1, 0.1])
    for axes, names, columns in ((translation_axes, ["x", "y", "z"], error[:, :3]),
                                 (rotation_axes, ["roll", "pitch", "yaw"], error[:, 3:])):
        assert legend_texts(axes) == names
        for name, column in zip(names, columns.T):
            np.testing.assert_array_equal(line_labelled(axes, name).get_ydata(), column)
    assert "[m]" in norm_axes.get_ylabel() and "[rad]" in rotation_axes.get_ylabel()
    assert rotation_axes.get_xlabel() == "time [s]"


def test_a_bound_checked_at_the_end_only_says_so(p2p):
    norm_axes = plots.figure_errors(p2p).axes[0]

    bound = line_labelled(norm_axes, "E = 0.01 m (checked at the end time only)")
    np.testing.assert_array_equal(bound.get_ydata(), [0.01, 0.01])


def test_every_motor_torque_is_drawn_inside_its_envelope_band(circle):
    figure = plots.figure_torques(circle)

    time = circle.datasets["time"]
    assert len(figure.axes) == 6
    for motor, axes in enumerate(figure.axes):
        torque = line_labelled(axes, f"motor {motor + 1} commanded τ_c")
        np.testing.assert_array_equal(torque.get_xdata(), time)
        np.testing.assert_array_equal(torque.get_ydata(), circle.datasets["motor/torque"][:, motor])
        assert_band_spans(axes, time, circle.datasets["motor/torque_lower"][:, motor],
                          circle.datasets["motor/torque_upper"][:, motor])
        assert axes.get_title().startswith(f"motor {motor + 1}:")
    assert "torque [N·m]" in all_axis_labels(figure) and "time [s]" in all_axis_labels(figure)
    assert "torque–speed envelope τ_l … τ_u" in figure_legend_texts(figure)


def test_the_torque_outside_its_envelope_is_marked(p2p):
    figure = plots.figure_torques(p2p)

    motor = int(np.argmax(p2p.datasets["monitors/max_torque_ratio"]))
    torque = p2p.datasets["motor/torque"][:, motor]
    outside = torque > p2p.datasets["motor/torque_upper"][:, motor]
    assert outside.any()
    marked = line_labelled(figure.axes[motor], "outside the envelope").get_ydata()
    np.testing.assert_array_equal(np.isnan(marked), ~outside)
    np.testing.assert_array_equal(marked[outside], torque[outside])


@pytest.mark.parametrize(
    ("make_figure", "dataset", "labels", "unit"),
    [
        (plots.figure_tensions, "cable/tension", CABLES, "[N]"),
        (plots.figure_speeds, "motor/speed", MOTORS, "[rad/s]"),
    ],
    ids=["tensions", "speeds"],
)
def test_per_motor_series_are_the_datasets(circle, make_figure, dataset, labels, unit):
    (axes,) = make_figure(circle).axes

    for column, label in enumerate(labels):
        np.testing.assert_array_equal(line_labelled(axes, label).get_ydata(), circle.datasets[dataset][:, column])
    assert legend_texts(axes)[:6] == labels
    assert unit in axes.get_ylabel() and axes.get_xlabel() == "time [s]"


def test_tensions_mark_zero(circle):
    (axes,) = plots.figure_tensions(circle).axes

    np.testing.assert_array_equal(line_labelled(axes, "T = 0 (slack below)").get_ydata(), [0.0, 0.0])


def test_sliding_surfaces_are_the_datasets(circle):
    translation_axes, rotation_axes = plots.figure_sliding_surfaces(circle).axes

    surface = circle.datasets["sliding_surface"]
    for axes, names, first in ((translation_axes, ["x", "y", "z"], 0), (rotation_axes, ["roll", "pitch", "yaw"], 3)):
        assert legend_texts(axes) == names
        for offset, name in enumerate(names):
            np.testing.assert_array_equal(line_labelled(axes, name).get_ydata(), surface[:, first + offset])
    assert "[m/s]" in translation_axes.get_ylabel() and "[rad/s]" in rotation_axes.get_ylabel()


@pytest.mark.parametrize("view", SIMULATION_VIEWS)
def test_every_simulation_figure_names_its_scenario_in_the_footer(circle, view):
    figure = plots.views(circle)[view](circle)

    footer = footer_of(figure)
    assert "scenario icasbot_circle" in footer and "status completed" in footer
    assert figure.get_suptitle()


def test_the_same_figure_gives_the_same_bytes(circle, tmp_path):
    for name in ("first.svg", "second.svg"):
        save_figure(plots.figure_tensions(circle), tmp_path / name, "svg")

    assert (tmp_path / "first.svg").read_bytes() == (tmp_path / "second.svg").read_bytes()


# ---------------------------------------------------------------------------------------------------
# DLCC figures
# ---------------------------------------------------------------------------------------------------


def test_a_dlcc_file_gives_its_four_views(dlcc_path, tmp_path):
    written = plots.plot_result(dlcc_path, tmp_path / "figures", fmt="svg")

    assert [path.name for path in written] == [f"{view}.svg" for view in DLCC_VIEWS]
    assert all(b"<svg" in path.read_bytes()[:1000] for path in written)


def test_the_search_history_marks_feasible_and_infeasible_trials(dlcc):
    ratio_axes, order_axes = plots.figure_dlcc_history(dlcc).axes

    payload = dlcc.datasets["dlcc/history/payload_mass"]
    feasible = dlcc.datasets["dlcc/history/feasible"]
    for ratio, name in (("torque_ratio", "peak torque / envelope"), ("error_ratio", "max ‖e‖ / E")):
        values = dlcc.datasets[f"dlcc/history/{ratio}"]
        for verdict, mask in (("feasible", feasible), ("infeasible", ~feasible)):
            points = line_labelled(ratio_axes, f"{name}, {verdict}")
            np.testing.assert_array_equal(points.get_xdata(), payload[mask])
            np.testing.assert_array_equal(points.get_ydata(), values[mask])
    np.testing.assert_array_equal(line_labelled(ratio_axes, "DLCC = 0.6 kg").get_xdata(), [0.6, 0.6])
    np.testing.assert_array_equal(line_labelled(ratio_axes, "ratio 1: the limit").get_ydata(), [1.0, 1.0])
    np.testing.assert_array_equal(line_labelled(order_axes, "infeasible").get_ydata(), payload[~feasible])
    assert ratio_axes.get_xlabel() == "payload m_p [kg]" and order_axes.get_ylabel() == "payload m_p [kg]"


def test_the_binding_torque_is_the_first_infeasible_run_in_its_envelope(dlcc):
    figure = plots.figure_binding_torque(dlcc)
    torque_axes, usage_axes = figure.axes

    group = "dlcc/first_infeasible"
    motor = int(np.argmax(dlcc.datasets[f"{group}/monitors/max_torque_ratio"]))  # error binds: the closest motor
    time = dlcc.datasets[f"{group}/time"]
    line = line_labelled(torque_axes, f"motor {motor + 1} τ_c, m_p = 1 kg (first infeasible)")
    np.testing.assert_array_equal(line.get_ydata(), dlcc.datasets[f"{group}/motor/torque"][:, motor])
    capacity_line = line_labelled(torque_axes, f"motor {motor + 1} τ_c, m_p = 0 kg (at the capacity)")
    np.testing.assert_array_equal(capacity_line.get_ydata(),
                                  dlcc.datasets["dlcc/last_feasible/motor/torque"][:, motor])
    assert_band_spans(torque_axes, time, dlcc.datasets[f"{group}/motor/torque_lower"][:, motor],
                      dlcc.datasets[f"{group}/motor/torque_upper"][:, motor])
    assert legend_texts(usage_axes)[:6] == MOTORS
    assert "[N·m]" in torque_axes.get_ylabel() and usage_axes.get_xlabel() == "time [s]"
    assert "error_bound on DOF z" in figure.get_suptitle()


def test_the_binding_error_is_drawn_against_the_bound(dlcc):
    (axes,) = plots.figure_binding_error(dlcc).axes

    run = dlcc.run("dlcc/first_infeasible")
    error_norm = np.linalg.norm(run.recording.error[:, :3], axis=1)
    np.testing.assert_allclose(line_labelled(axes, "‖e_xyz‖, m_p = 1 kg (first infeasible)").get_ydata(), error_norm)
    (bound,) = [collection for collection in axes.collections if isinstance(collection, LineCollection)]
    np.testing.assert_array_equal(bound.get_segments()[0][:, 1], [DLCC_ERROR_BOUND] * 2)
    binding_time = line_labelled(axes, f"first violation, t = {run.monitors.event_time:.4g} s")
    np.testing.assert_array_equal(binding_time.get_xdata(), [run.monitors.event_time] * 2)
    assert axes.get_ylabel() == "‖e_xyz‖ [m]"


def test_the_capacity_profile_leaves_gaps_where_nothing_binds(dlcc):
    capacity_axes, motor_axes = plots.figure_capacity_profile(dlcc).axes

    allowed = dlcc.datasets["dlcc/profile/capacity"]
    drawn = line_labelled(capacity_axes, "payload this instant allows")
    np.testing.assert_array_equal(drawn.get_xdata(), dlcc.datasets["dlcc/profile/time"])
    np.testing.assert_array_equal(drawn.get_ydata(), np.where(np.isinf(allowed), np.nan, allowed))
    motor_numbers = line_labelled(motor_axes, "binding motor").get_ydata()
    np.testing.assert_array_equal(np.isnan(motor_numbers), np.isinf(allowed))
    assert set(motor_numbers[~np.isnan(motor_numbers)]) == {4}  # 0-based motor 3 is "motor 4"
    assert capacity_axes.get_ylabel() == "payload m_p [kg]" and motor_axes.get_xlabel() == "time [s]"


@pytest.mark.parametrize("view", DLCC_VIEWS)
def test_every_dlcc_figure_names_its_scenario_in_the_footer(dlcc, view):
    footer = footer_of(plots.views(dlcc)[view](dlcc))

    assert "scenario icasbot_circle" in footer and "dlcc, status found" in footer


# ---------------------------------------------------------------------------------------------------
# CLI and errors
# ---------------------------------------------------------------------------------------------------


def test_the_plot_command_writes_one_png_per_view_beside_the_file_and_refuses_to_overwrite(circle_path, tmp_path):
    result_path = tmp_path / circle_path.name
    shutil.copy(circle_path, result_path)
    directory = tmp_path / f"{circle_path.stem}_plots"

    first = runner.invoke(app, ["plot", str(result_path)])
    again = runner.invoke(app, ["plot", str(result_path)])
    forced = runner.invoke(app, ["plot", str(result_path), "--force", "--quiet"])

    assert first.exit_code == 0, first.output
    written = [directory / f"{view}.png" for view in SIMULATION_VIEWS]
    assert first.output == "wrote " + ", ".join(map(str, written)) + "\n"
    assert all(path.read_bytes().startswith(b"\x89PNG") for path in written)
    assert sorted(directory.iterdir()) == sorted(written)  # no temporary file left behind
    assert again.exit_code == 2 and "refusing to overwrite" in again.output and "--force" in again.output
    assert forced.exit_code == 0 and forced.output == ""


def test_an_unknown_format_is_an_input_error(circle_path, tmp_path):
    with pytest.raises(InputError, match="png, svg, pdf"):
        plots.plot_result(circle_path, tmp_path, fmt="jpg")


def write_not_hdf5(path: Path) -> None:
    path.write_text("quantity,value,unit\n", encoding="utf-8")


def write_plain_hdf5(path: Path) -> None:
    with h5py.File(path, "w") as file:
        file["time"] = np.arange(3.0)


@pytest.mark.parametrize(
    ("make_file", "expected"),
    [(write_not_hdf5, "is not an HDF5 file"), (write_plain_hdf5, "not a cablebot result")],
    ids=["not-hdf5", "no-cablebot-attributes"],
)
def test_a_file_that_is_not_a_result_exits_2(tmp_path, make_file, expected):
    path = tmp_path / "thing.h5"
    make_file(path)

    outcome = runner.invoke(app, ["plot", str(path)])

    assert outcome.exit_code == 2 and expected in outcome.output
    assert not (tmp_path / "thing_plots").exists()


def test_another_layout_version_exits_2(circle_path, tmp_path):
    path = tmp_path / "future.h5"
    shutil.copy(circle_path, path)
    with h5py.File(path, "r+") as file:
        file.attrs["layout_version"] = np.int64(99)

    outcome = runner.invoke(app, ["plot", str(path)])

    assert outcome.exit_code == 2 and "layout_version 99" in outcome.output


def test_without_matplotlib_the_message_says_how_to_install_it(circle_path, tmp_path, uninstalled):
    uninstalled("matplotlib")

    outcome = runner.invoke(app, ["plot", str(circle_path), "-o", str(tmp_path / "figures")])

    assert outcome.exit_code == 2
    assert "plotting needs matplotlib, which is not installed; install the plot extra: pip install -e '.[plot]' in a " \
           "checkout (or pip install 'cablebot[plot]')" in " ".join(outcome.output.split())
    assert not (tmp_path / "figures").exists()


def test_help_does_not_import_matplotlib():
    program = (
        "import sys\n"
        "from cablebot_cli.cli import main\n"
        "sys.argv = ['cablebot', '--help']\n"
        "try:\n    main()\nexcept SystemExit:\n    pass\n"
        "import cablebot_cli.plots\n"
        "print('matplotlib' in sys.modules)\n"
    )
    completed = subprocess.run([sys.executable, "-c", program], capture_output=True, text=True, check=True)

    assert "plot" in completed.stdout
    assert completed.stdout.splitlines()[-1] == "False"
