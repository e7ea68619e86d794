"""Input the user is at fault for is exit 2, checked before any computation, naming the path or field; one
validation path for `validate`, `simulate` and `dlcc`; size estimates and their refusals; plausibility warnings;
DLCC searches that stop when their bracket stops shrinking; `--version`, short reprs, `export`."""

import csv
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest
from typer.testing import CliRunner

from cablebot_cli import budget
from cablebot_cli.cli import app
from cablebot_cli.dlcc import find_dlcc
from cablebot_cli.scenario import load_scenario

REPOSITORY = Path(__file__).resolve().parents[1]
SCENARIOS = REPOSITORY / "scenarios"
CIRCLE = str(SCENARIOS / "icasbot_circle.yaml")
SHORT = ["--set", "trajectory.duration=0.5", "--set", "trajectory.radius=0.000195", "--set", "simulation.time_step=0.002"]
"""Half a second of the circle; the radius scaled by (0.5/8)² keeps its accelerations and positive tensions."""
runner = CliRunner()


def assert_input_error(result, *fragments):
    assert result.exit_code == 2, result.output
    assert result.stderr.startswith("error: ") and result.stderr.count("\n") == 1, result.stderr
    assert "Traceback" not in result.output
    for fragment in fragments:
        assert fragment in result.stderr, result.stderr


@pytest.fixture(scope="module")
def result_file(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("result") / "run.h5"
    assert runner.invoke(app, ["simulate", CIRCLE, *SHORT, "-o", str(path), "-q"]).exit_code == 0
    return path


# ---- output paths ----------------------------------------------------------------------------------------


def test_an_output_that_is_a_directory(tmp_path):
    assert_input_error(runner.invoke(app, ["simulate", CIRCLE, *SHORT, "-o", str(tmp_path)]), "is a directory")


def test_an_output_below_a_file(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x", encoding="utf-8")
    result = runner.invoke(app, ["simulate", CIRCLE, *SHORT, "-o", str(blocker / "run.h5")])
    assert_input_error(result, f"{blocker}", "is a file, not a directory")


@pytest.mark.skipif(os.geteuid() == 0, reason="root may write into read-only directories")
def test_an_output_in_a_read_only_directory(tmp_path):
    locked = tmp_path / "locked"
    locked.mkdir(mode=0o555)
    result = runner.invoke(app, ["simulate", CIRCLE, *SHORT, "-o", str(locked / "run.h5")])
    assert_input_error(result, f"{locked}", "permission denied")


def test_an_output_in_a_missing_directory_is_created(tmp_path):
    output = tmp_path / "new" / "deeper" / "run.h5"
    assert runner.invoke(app, ["simulate", CIRCLE, *SHORT, "-o", str(output), "-q"]).exit_code == 0
    assert output.is_file()


def test_names_too_long_for_the_file_system(tmp_path):
    long_output = tmp_path / ("a" * 250 + ".h5")
    assert_input_error(runner.invoke(app, ["simulate", CIRCLE, *SHORT, "-o", str(long_output)]), "longer than the file system allows")
    long_name = ["--set", f"name={'n' * 300}"]
    result = runner.invoke(app, ["simulate", CIRCLE, *SHORT, *long_name], catch_exceptions=False)
    assert_input_error(result, "longer than the file system allows", "scenario `name`")


# ---- result files given to plot and export -----------------------------------------------------------------


def test_a_truncated_result_file(tmp_path, result_file):
    truncated = tmp_path / "truncated.h5"
    truncated.write_bytes(result_file.read_bytes()[:4000])
    for command in (["plot", str(truncated), "-o", str(tmp_path / "figures")], ["export", str(truncated), "--csv", str(tmp_path / "csv")]):
        assert_input_error(runner.invoke(app, command), f"{truncated}", "truncated or damaged")
    assert not (tmp_path / "figures").exists() and not (tmp_path / "csv").exists()


def test_a_foreign_hdf5_file(tmp_path):
    foreign = tmp_path / "foreign.h5"
    with h5py.File(foreign, "w") as file:
        file["x"] = 1
    assert_input_error(runner.invoke(app, ["plot", str(foreign)]), "not a cablebot result")
    assert_input_error(runner.invoke(app, ["export", str(foreign), "--csv", str(tmp_path / "csv")]), "not a cablebot result")


def test_a_study_file_given_to_export_or_compare_says_what_reads_it(tmp_path):
    study = tmp_path / "grid.study.h5"
    with h5py.File(study, "w") as file:  # the root attributes of a study file, which its own layout_version 1 has
        file.attrs["kind"] = "study"
        file.attrs["layout_version"] = np.int64(1)
    expected = (f"{study} is a cablebot study file (kind 'study')", "cablebot_cli.read_study(path)", "grid.study.csv")
    assert_input_error(runner.invoke(app, ["export", str(study), "--csv", str(tmp_path / "csv")]), *expected)
    assert_input_error(runner.invoke(app, ["compare", str(study), str(study), "-o", str(tmp_path / "out")]), *expected)
    assert not (tmp_path / "csv").exists() and not (tmp_path / "out").exists()


def test_a_result_with_a_missing_dataset_draws_nothing(tmp_path, result_file):
    pytest.importorskip("matplotlib")
    damaged = tmp_path / "damaged.h5"
    damaged.write_bytes(result_file.read_bytes())
    with h5py.File(damaged, "a") as file:
        del file["cable/tension"]
    figures = tmp_path / "figures"
    assert_input_error(runner.invoke(app, ["plot", str(damaged), "-o", str(figures)]), "missing dataset 'cable/tension'")
    assert not figures.exists() or not any(figures.iterdir())


def test_a_non_utf8_baseline(tmp_path):
    baseline = tmp_path / "baseline"
    baseline.mkdir()
    (baseline / "icasbot_circle.yaml").write_bytes(b"simulate:\n  status: {value: \xff}\n")
    result = runner.invoke(app, ["check", CIRCLE, "--baseline", str(baseline), "-q"])
    assert_input_error(result, "icasbot_circle.yaml", "expected UTF-8")


def test_control_characters_are_named_with_their_line(tmp_path):
    scenario = tmp_path / "nul.yaml"
    scenario.write_text("name: ok\nrobot: icasbot\ndescription: a\x00b\n", encoding="utf-8")
    assert_input_error(runner.invoke(app, ["validate", str(scenario)]), f"{scenario}:3:", "U+0000")


# ---- one validation path ---------------------------------------------------------------------------------


@pytest.mark.parametrize("scenario", sorted(SCENARIOS.glob("*.yaml")), ids=lambda path: path.stem)
def test_validate_accepts_every_shipped_scenario_without_warnings(scenario):
    result = runner.invoke(app, ["validate", str(scenario)])
    assert result.exit_code == 0, result.output
    assert result.stderr == ""


REFUSALS = [
    ("simulate", ["--set", "simulation.duration=8.0005"], "simulation.time_step", "whole number of time steps"),
    ("simulate", ["--set", "simulation.initial_pose=[0, 0, 0.000001, 0, 0, 0]"], "robot.cables", "ill-conditioned"),
    ("simulate", ["--set", "controller.gains.switching_gain=0"], "controller.gains", "switching gain"),
    ("simulate", ["--set", "controller.switching=sign", "--set", "controller.law=lqr"], "controller.gains", "lqr law"),
    ("dlcc", ["--set", "dlcc.method=exact", "--set", "controller.model_mass=nominal"], "dlcc.method", "'exact'"),
    ("dlcc", ["--set", "dlcc.method=exact", "--set", "controller.model_mass=known_payload", "--set",
              "disturbance.kind=motor_torque"], "dlcc.method", "disturbance.kind"),
    ("dlcc", ["--set", "dlcc.method=linear", "--set", "dlcc.tolerance=1e-300"], "dlcc.tolerance", "Use a larger dlcc.tolerance"),
    ("simulate", ["--set", "simulation.duration=1e5"], "simulation.duration", "What fits"),
]


@pytest.mark.parametrize(("command", "overrides", "field", "words"), REFUSALS, ids=[case[2] + ":" + case[3] for case in REFUSALS])
def test_validate_refuses_what_the_command_refuses_with_the_same_message(tmp_path, command, overrides, field, words):
    output = tmp_path / "out" / "run.h5"
    refused = runner.invoke(app, [command, CIRCLE, *overrides, "-o", str(output)])
    validated = runner.invoke(app, ["validate", CIRCLE, *overrides])
    assert_input_error(refused, f"error: {CIRCLE}: {field}: ", words)
    # The machine's available memory, quoted by the size refusals, moves between the two commands.
    available = re.compile(r"has [0-9.]+ [KMGT]?i?B available")
    assert available.sub("has … available", validated.stderr) == available.sub("has … available", refused.stderr)
    assert validated.exit_code == 2
    assert not output.parent.exists()


def test_dlcc_without_a_dlcc_section(tmp_path):
    result = runner.invoke(app, ["dlcc", CIRCLE, "-o", str(tmp_path / "x.h5")])
    assert_input_error(result, f"{CIRCLE}: dlcc: the scenario has no dlcc section")


# ---- size of a run ---------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("overrides", "field"),
    [(["simulation.duration=1e5"], "simulation.duration"), (["simulation.time_step=1e-9"], "trajectory.duration"),
     (["simulation.duration=1e308"], "simulation.duration"), (["simulation.duration=1e300", "simulation.record_every=1000000"], "simulation.duration")],
)
def test_runs_too_large_for_the_machine_are_refused_up_front(overrides, field):
    arguments = [argument for override in overrides for argument in ("--set", override)]
    for command in ("validate", "simulate"):
        assert_input_error(runner.invoke(app, [command, CIRCLE, *arguments]), f"{CIRCLE}: {field}: ", "What fits: a duration of at most")


def test_a_recording_too_large_names_record_every(monkeypatch):
    scenario = load_scenario(CIRCLE, ["simulation.duration=1000"])  # 1e6 steps
    grid = budget.estimate(scenario, "simulate").steps * budget.grid_bytes_per_step(6, 6)
    monkeypatch.setattr(budget, "available_memory_bytes", lambda: 3.0 * grid)  # budget 1.5 grid: the grid fits, not the trace
    with pytest.raises(Exception) as refusal:
        budget.check_fits(scenario, "simulate", "file.yaml")
    assert "file.yaml: simulation.record_every:" in str(refusal.value) and "record_every of at least" in str(refusal.value)
    fitting = int(str(refusal.value).rsplit(" ", 1)[1])
    budget.check_fits(load_scenario(CIRCLE, ["simulation.duration=1000", f"simulation.record_every={fitting}"]), "simulate", "f")


def test_the_estimate_counts_steps_runs_memory_and_time():
    work = budget.estimate(load_scenario(SCENARIOS / "icasbot_circle_dlcc.yaml"), "dlcc")
    assert work.steps == 8000 and work.kernel_runs >= 8 and work.recorded_runs == 2
    assert 1e6 < work.memory_bytes < 1e8 and 0 < work.seconds < 10
    assert "8000 steps" in work.describe()


ROBOT_CLASSES = ["icasbot_circle.yaml", "spatial_8cable_move.yaml", "camera_4cable_waypoints.yaml",
                 "planar_4cable_circle.yaml", "fig9_planar_point.yaml"]
"""A shipped scenario of each robot class (spatial with m = n and m > n, point mass, planar, planar point)."""


@pytest.mark.parametrize("file_name", ROBOT_CLASSES)
def test_the_memory_estimate_counts_the_arrays_of_the_robots_size(file_name):
    """What the estimate counts is what the run allocates: the half-step grid that `prepare` keeps (X_d, Ẋ_d, Ẍ_d
    and the two disturbances, n or m columns each), the kernel's trace row of n DOFs and m cables and what the
    recording makes of it."""
    from cablebot_cli.kernel_arrays import allocate_output
    from cablebot_cli.simulator import prepare

    scenario = load_scenario(SCENARIOS / file_name)
    dof_count, cable_count = scenario.robot_class.dof_count, scenario.robot.cable_count
    excitation = prepare(scenario).excitation
    kept_grid = sum(array.nbytes for array in excitation if isinstance(array, np.ndarray))
    steps = budget.estimate(scenario, "simulate").steps
    assert kept_grid / steps == pytest.approx(2 * 8 * (4 * dof_count + cable_count), rel=1e-3)  # 2N + 1 rows
    counted_grid = budget.grid_bytes_per_step(dof_count, cable_count) / budget.MEMORY_MARGIN
    temporaries = 2 * 8 * (1 + 3 * 6)  # the time, and X_d, Ẋ_d, Ẍ_d on all six coordinates before a class keeps its n
    assert counted_grid == pytest.approx(kept_grid / steps + temporaries, rel=1e-3)
    trace_row = allocate_output(1, 10, 1, dof_count, cable_count).trace[0, 0].nbytes
    # X, Ẋ, s and e (n each); τ_c, τ_c + d, T, q̇, q and the envelope's two bounds (m each); the condition number
    assert trace_row == 8 * (4 * dof_count + 7 * cable_count + 1)
    counted_sample = budget.record_bytes_per_sample(dof_count, cable_count) / budget.MEMORY_MARGIN
    # and what the recording adds: the times, X_d, Ẋ_d, Ẍ_d (n each), h5py's contiguous copy of a cable channel
    assert counted_sample == pytest.approx(trace_row + 8 * (1 + 3 * dof_count + cable_count), rel=1e-12)


_PEAK_SCRIPT = (
    "import sys\n"
    "from cablebot_cli.cli import main\n"
    "sys.argv = ['cablebot', *sys.argv[1:]]\n"
    "try:\n    main()\nexcept SystemExit as exit:\n    assert exit.code == 0, exit.code\n"
    "status = open('/proc/self/status').read()\n"
    "print(int(status.split('VmHWM:')[1].split()[0]) * 1024)\n"
)
"""Prints the peak resident memory of this process image: VmHWM, which starts afresh at exec, where ru_maxrss
would keep the peak of the process that forked it (here the test runner's)."""


def _peak_resident_bytes(scenario_path: Path, duration: float, output: Path) -> int:
    """Peak resident memory of a fresh `cablebot simulate` of `duration` seconds, recording every step."""
    command = [sys.executable, "-c", _PEAK_SCRIPT, "simulate", str(scenario_path), "-q", "-o", str(output),
               "--set", f"simulation.duration={duration}", "--set", "limits.position_error=1e3"]
    finished = subprocess.run(command, capture_output=True, text=True, timeout=300)
    assert finished.returncode == 0, finished.stderr
    return int(finished.stdout.strip().splitlines()[-1])


@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="reads the peak resident memory from /proc")
@pytest.mark.parametrize("file_name", ROBOT_CLASSES)
def test_the_memory_estimate_bounds_the_measured_peak_of_each_robot_class(file_name, tmp_path):
    """The estimate's growth from a 1-step to a 100 000-step recorded run lies between the growth of the peak
    resident memory and twice it, for every robot class: a refusal is neither lenient nor needlessly strict
    (measured 1.3–1.8 times; budget.py's docstring has the figures). The 1-step run takes out the interpreter
    and the loaded libraries."""
    scenario_path = SCENARIOS / file_name
    durations = (0.001, 100.0)
    peaks = [_peak_resident_bytes(scenario_path, duration, tmp_path / f"run{number}.h5")
             for number, duration in enumerate(durations)]
    estimates = [budget.estimate(load_scenario(scenario_path, [f"simulation.duration={duration}"]), "simulate").memory_bytes
                 for duration in durations]
    measured, estimated = peaks[1] - peaks[0], estimates[1] - estimates[0]
    # 100 000 steps of at least 480 B (the smallest robot's measured growth per step, budget.py): the long run's
    # arrays, not what the allocator does around them, set the figure.
    assert measured > 30e6
    assert measured <= estimated <= 2.0 * measured, (measured, estimated)


# ---- warnings ---------------------------------------------------------------------------------------------


WARNINGS = [
    (["robot.frame_height=1200", "trajectory.center=[0, 0, 450]"], "robot.frame_height", "millimetres"),
    (["simulation.initial_pose=[0.05, 0, 0.45, 0, 0, 30]"], "simulation.initial_pose", "degrees"),
    (["controller.switching=sign"], "simulation.time_step", "switching: sign"),
    (["trajectory.center=[0.9, 0, 0.45]"], "trajectory.center", "outside every cable exit point"),
    ([f"robot.cables.{cable}.base_point=[{x}, {y}, 1.2]" for cable, (x, y) in enumerate(
        [(0, 0.681273), (0, 0.681273), (-0.59, -0.340637), (-0.59, -0.340637), (0.59, -0.340637), (0.59, -0.340637)])],
     "robot.cables", "z-up frame"),
]


@pytest.mark.parametrize(("overrides", "field", "words"), WARNINGS, ids=[case[1] for case in WARNINGS])
def test_implausible_values_are_warned_about_without_changing_the_exit_code(overrides, field, words):
    arguments = [argument for override in overrides for argument in ("--set", override)]
    result = runner.invoke(app, ["validate", CIRCLE, *arguments])
    warnings = [line for line in result.stderr.splitlines() if line.startswith(f"warning: {CIRCLE}: {field}: ")]
    assert warnings and words in warnings[0], result.stderr
    assert result.exit_code in (0, 2)
    if result.exit_code == 2:  # warned and then refused by a check of its own: both said
        assert "error: " in result.stderr


def test_simulate_warns_too_and_still_succeeds(tmp_path):
    result = runner.invoke(app, ["simulate", CIRCLE, *SHORT, "--set", "controller.switching=sign", "-o", str(tmp_path / "r.h5")])
    assert result.exit_code == 0, result.output
    assert result.stderr.startswith(f"warning: {CIRCLE}: simulation.time_step: ")


# ---- DLCC searches stop when their bracket stops shrinking ------------------------------------------------


@pytest.mark.parametrize("method", ["bisect", "grid"])
def test_a_tolerance_below_the_float_spacing_ends(method):
    scenario = load_scenario(
        SCENARIOS / "icasbot_circle_torque_dlcc.yaml",
        [f"dlcc.method={method}", "dlcc.tolerance=1e-300", "simulation.time_step=0.005", "controller.model_mass=nominal"],
    )
    result = find_dlcc(scenario)
    assert any("stopped shrinking" in warning for warning in result.warnings), result.warnings
    bracket = result.binding.payload_mass - result.capacity
    assert 0 < bracket <= 4 * np.spacing(result.capacity)


# ---- first hour -------------------------------------------------------------------------------------------


def test_a_reader_that_closes_the_pipe_ends_the_command_quietly():
    """`cablebot gains ... | head -0`: standard output is a pipe nobody reads. The command stops with the shell's
    code for it, 128 + SIGPIPE, without an "internal error" (Python ignores SIGPIPE and raises BrokenPipeError)."""
    import subprocess
    import sys

    read_end, write_end = os.pipe()
    os.close(read_end)  # the reader is gone before the first line is written
    try:
        finished = subprocess.run([sys.executable, "-m", "cablebot_cli", "gains", CIRCLE], stdout=write_end,
                                  stderr=subprocess.PIPE, text=True, timeout=120)
    finally:
        os.close(write_end)
    assert finished.returncode == 141 and finished.stderr == ""


def test_version():
    from cablebot_cli import __version__

    result = runner.invoke(app, ["--version"])
    assert result.exit_code == 0 and result.stdout == f"cablebot {__version__}\n"


def test_result_objects_print_briefly(result_file):
    from cablebot_cli.results import read_result

    text = repr(read_result(result_file).run())
    assert len(text) < 3000 and "array(shape=(251, 6), dtype=float64)" in text and "status='completed'" in text


def test_a_result_file_prints_briefly_naming_its_kind_and_scenario(result_file):
    from cablebot_cli.results import read_result

    stored = read_result(result_file)
    text = repr(stored)
    assert len(stored.attrs["scenario_yaml"]) > 1000  # the attribute that made the repr tens of thousands long
    assert len(text) < 1000, text
    assert text.startswith("ResultFile(") and f"path='{result_file}'" in text
    assert "kind='simulation'" in text and "scenario_name='icasbot_circle'" in text and "status='completed'" in text


def test_exported_index_columns_say_they_count_from_zero(tmp_path):
    """The HDF5 descriptions say the DLCC's motor and round indices are 0-based; the CSV headers say so too, since
    the printed tables number motors from 1."""
    from cablebot_cli.results import read_result

    result = tmp_path / "torque.h5"
    torque_dlcc = str(SCENARIOS / "icasbot_circle_torque_dlcc.yaml")
    assert runner.invoke(app, ["dlcc", torque_dlcc, *SHORT, "-o", str(result), "-q"]).exit_code == 0
    assert runner.invoke(app, ["export", str(result), "--csv", str(tmp_path / "csv"), "-q"]).exit_code == 0
    with open(tmp_path / "csv" / "profile.csv", encoding="utf-8") as table:
        rows = list(csv.DictReader(table))
    stored = read_result(result).datasets["dlcc/profile/binding_motor"]
    assert [int(row["binding_motor (0-based)"]) for row in rows] == stored.tolist()
    history = (tmp_path / "csv" / "history.csv").read_text(encoding="utf-8").splitlines()[0].split(",")
    assert "index (0-based)" in history and "search_round (0-based)" in history and "payload_mass [kg]" in history


def test_export_writes_one_wide_table_with_units_and_refuses_to_overwrite(tmp_path, result_file):
    directory = tmp_path / "csv"
    assert runner.invoke(app, ["export", str(result_file), "--csv", str(directory), "-q"]).exit_code == 0
    lines = (directory / "run.csv").read_text(encoding="utf-8").splitlines()
    header = lines[0].split(",")
    assert header[0] == "time [s]" and "pose x [m]" in header and "pose roll [rad]" in header
    assert "motor/torque motor 1 [N m]" in header and "cable/tension cable 6 [N]" in header
    assert len(lines) == 1 + 251
    assert_input_error(runner.invoke(app, ["export", str(result_file), "--csv", str(directory)]), "refusing to overwrite")
    assert runner.invoke(app, ["export", str(result_file), "--csv", str(directory), "--force", "-q"]).exit_code == 0


@pytest.mark.parametrize(
    "scenario, expected",
    [
        ("planar_4cable_circle.yaml", {"pose x": "m", "pose pitch": "rad", "velocity pitch": "rad/s", "error z": "m"}),
        ("camera_4cable_waypoints.yaml", {"pose x": "m", "pose z": "m", "velocity y": "m/s"}),
        ("fig9_planar_point.yaml", {"pose x": "m", "error z": "m", "velocity z": "m/s"}),
    ],
)
def test_exported_per_dof_columns_of_every_robot_class_carry_their_own_unit(tmp_path, scenario, expected):
    """A planar robot's datasets say "m (x, z), rad (pitch)": its columns were headed with that whole text, a
    spatial robot's alone with their own unit."""
    result = tmp_path / "run.h5"
    simulated = runner.invoke(app, ["simulate", str(SCENARIOS / scenario), "--set", "simulation.duration=0.2",
                                    "-o", str(result), "-q"])
    assert simulated.exit_code == 0, simulated.output
    assert runner.invoke(app, ["export", str(result), "--csv", str(tmp_path / "csv"), "-q"]).exit_code == 0
    header = (tmp_path / "csv" / "run.csv").read_text(encoding="utf-8").splitlines()[0].split(",")
    for column, unit in expected.items():
        assert f"{column} [{unit}]" in header, (column, [name for name in header if name.startswith(column)])


@pytest.mark.parametrize(
    "damage, expected",
    [
        (lambda file: file.__delitem__("cable/tension"), "missing dataset 'cable/tension'"),
        (lambda file: (file.__delitem__("pose"), file.create_dataset("pose", data=np.zeros((1, 6)))),
         "dataset 'pose' has 1 rows where the run has"),
    ],
)
def test_export_refuses_a_result_missing_or_misshaping_a_dataset_instead_of_dropping_its_columns(
    tmp_path, result_file, damage, expected
):
    damaged = tmp_path / "damaged.h5"
    shutil.copy(result_file, damaged)
    with h5py.File(damaged, "a") as file:
        damage(file)
    assert_input_error(runner.invoke(app, ["export", str(damaged), "--csv", str(tmp_path / "csv")]), expected)
    assert not (tmp_path / "csv").exists()
