"""`cablebot sweep`: rows equal the commands run one by one (bitwise), failing points are rows, interrupted sweeps
resume without recomputing, the readers give the file's values, and the same table comes from any executor.

Sweeps here are short (0.5 s of the circle) so that the whole file runs in well under a minute on two cores; the
library-level tests share one LocalCluster (`cluster_address`), the CLI tests start their own as users do.
"""

from __future__ import annotations

import csv
import math
import os
import shlex
import signal
import subprocess
import sys
import textwrap
import time
import warnings
from pathlib import Path

import h5py
import numpy as np
import pytest
import scipy.stats as scipy_stats
from typer.testing import CliRunner

from cablebot_cli.cli import app
from cablebot_cli.errors import InputError
from cablebot_cli.jobs import dlcc_figures, simulation_figures
from cablebot_cli.regression import UNCOMPARED_FIGURES
from cablebot_cli.scenario import load_scenario
from cablebot_cli.studies.description import SweepDescription, ZippedAxes, point_values, read_sweep
from cablebot_cli.studies.executor import plan_tasks
from cablebot_cli.studies.study_file import csv_path, parts_directory, read_columns, read_kept_runs, read_parts, read_study
from cablebot_cli.studies.sweep import run_sweep

from conftest import assert_alias_bomb_refused

REPOSITORY = Path(__file__).resolve().parents[1]
CIRCLE = REPOSITORY / "scenarios" / "icasbot_circle.yaml"
CIRCLE_DLCC = REPOSITORY / "scenarios" / "icasbot_circle_dlcc.yaml"
NOT_REPRODUCIBLE = {"point wall time", *UNCOMPARED_FIGURES}
runner = CliRunner()

GRID_SWEEP = f"""\
name: grid
base: {CIRCLE}
set: {{simulation.duration: 0.5, controller.model_mass: nominal}}
grid:
  - {{field: controller.gains.sliding_slope, values: [10, 20.5]}}
  - {{field: payload.mass, linspace: [0, 3, 4]}}
keep_recordings: [1]
batch_size: 3
"""

ZIPPED_SWEEP = f"""\
name: zipped
base: {CIRCLE}
set: {{simulation.duration: 0.5}}
grid:
  - zip:
      - {{field: controller.gains.sliding_slope, values: [10, 20]}}
      - {{field: controller.gains.switching_gain, values: [100, 200]}}
"""


@pytest.fixture
def write_sweep(tmp_path):
    def write(text: str, name: str = "sweep.yaml") -> Path:
        path = tmp_path / name
        path.write_text(textwrap.dedent(text), encoding="utf-8")
        return path

    return write


def read_sweep_text(text: str):
    """A sweep read from text (its base is an absolute path, so the file may live anywhere)."""
    import tempfile

    with tempfile.TemporaryDirectory() as directory:
        path = Path(directory) / "sweep.yaml"
        path.write_text(text, encoding="utf-8")
        return read_sweep(path)


def single_rows(sweep_path: Path, index: int) -> dict:
    """The summary figures of point `index` run alone, through the command's own library function."""
    sweep = read_sweep(sweep_path)
    point = sweep.points[index]
    fixed = [f"{field}={value}" for field, value in sweep.description.set.items()]
    scenario = load_scenario(sweep_path.parent / sweep.description.base, fixed + point.overrides)
    figures = simulation_figures(scenario) if sweep.description.command == "simulate" else dlcc_figures(scenario)
    return {row.quantity: row.value for row in figures}


def same(first, second) -> bool:
    if isinstance(first, float) and isinstance(second, float) and math.isnan(first) and math.isnan(second):
        return True
    return first == second and type(first) is type(second) or (isinstance(first, float) and first == second)


def assert_row_equals_single_run(frame, sweep_path: Path, index: int) -> None:
    expected = single_rows(sweep_path, index)
    row = frame.loc[index]
    for quantity, value in expected.items():
        if quantity in NOT_REPRODUCIBLE or quantity == "status":
            continue
        stored = row[quantity]
        stored = stored.item() if isinstance(stored, np.generic) else stored
        assert same(stored, value), (index, quantity, stored, value)
    for quantity in frame.attrs["roles"]:
        if frame.attrs["roles"][quantity] == "figure" and quantity not in expected:
            assert row[quantity] == "" or (isinstance(row[quantity], float) and math.isnan(row[quantity])), quantity


def comparable_table(path: Path) -> dict:
    """A study's table without its wall times, as {column: values}."""
    columns, _ = read_columns(path)
    return {column.name: column.values for column in columns if column.name not in NOT_REPRODUCIBLE}


def assert_same_tables(first: Path, second: Path) -> None:
    one, other = comparable_table(first), comparable_table(second)
    assert list(one) == list(other)
    for name in one:
        assert one[name].dtype == other[name].dtype, name
        if one[name].dtype.kind == "f":
            assert np.array_equal(one[name], other[name], equal_nan=True), name
        else:
            assert (one[name] == other[name]).all(), name


def test_points_differing_only_in_payload_share_a_kernel_call():
    sweep = read_sweep_text(GRID_SWEEP)
    # per gain, the payloads 0, 2, 3 kg in one call (batch_size 3); point 1 keeps its recording: a call of its own
    assert [(task.indices, task.payloads, task.record) for task in plan_tasks(sweep, sweep.points)] == [
        ((0, 2, 3), (0.0, 2.0, 3.0), False),
        ((1,), (1.0,), True),
        ((4, 5, 6), (0.0, 1.0, 2.0), False),
        ((7,), (3.0,), False),
    ]


def test_grid_rows_equal_each_point_simulated_alone_bitwise(write_sweep, tmp_path, cluster_address):
    sweep_path = write_sweep(GRID_SWEEP)
    report = run_sweep(read_sweep(sweep_path), tmp_path / "grid.h5", scheduler=cluster_address)

    frame = read_study(report.study_path)
    assert len(frame) == 8 and report.computed == 8 and report.reused == 0
    assert list(frame["payload.mass"]) == [0.0, 1.0, 2.0, 3.0] * 2
    for index in range(8):
        assert_row_equals_single_run(frame, sweep_path, index)
    assert frame.attrs["units"]["max position error"] == "m"
    with h5py.File(report.study_path, "r") as file:
        assert list(file["recordings"]) == ["1"]
        assert file["recordings/1/run/pose"].shape[1] == 6
        assert file.attrs["command"] == "simulate"
        assert load_scenario(CIRCLE, ["simulation.duration=0.5", "controller.model_mass=nominal"]).to_yaml() == file.attrs["scenario_yaml"]


def test_dlcc_rows_equal_each_search_run_alone(write_sweep, tmp_path, cluster_address):
    sweep_path = write_sweep(
        f"""\
        name: dlcc
        base: {CIRCLE_DLCC}
        set: {{simulation.duration: 1.0, dlcc.payload_max: 8.0, dlcc.tolerance: 0.05}}
        command: dlcc
        grid:
          - {{field: limits.position_error, values: [0.01, 0.05]}}
        """
    )
    frame = read_study(run_sweep(read_sweep(sweep_path), tmp_path / "dlcc.h5", scheduler=cluster_address).study_path)

    assert list(frame["status"]) == ["found", "found"]
    for index in range(2):
        assert_row_equals_single_run(frame, sweep_path, index)


def test_a_failing_point_is_a_row_and_the_others_are_intact(write_sweep, tmp_path, cluster_address):
    # 0.5 s is not a whole number of 0.0007 s steps: `prepare` refuses those points when they run.
    sweep_path = write_sweep(GRID_SWEEP.replace("controller.gains.sliding_slope, values: [10, 20.5]",
                                                "simulation.time_step, values: [0.001, 0.0007]"))
    frame = read_study(run_sweep(read_sweep(sweep_path), tmp_path / "failing.h5", scheduler=cluster_address).study_path)

    assert list(frame["status"][4:]) == ["error"] * 4
    assert all("whole number of time steps" in message for message in frame["message"][4:])
    assert (frame["max position error"][4:].isna()).all()
    for index in range(4):
        assert_row_equals_single_run(frame, sweep_path, index)


def test_readers_give_the_file_values(write_sweep, tmp_path, cluster_address):
    sweep_path = write_sweep(GRID_SWEEP)
    study = run_sweep(read_sweep(sweep_path), tmp_path / "readers.h5", scheduler=cluster_address).study_path

    frame = read_study(study)
    dataset = read_study(study, as_dataset=True)
    with h5py.File(study, "r") as file:
        stored = {file["table"][name].attrs["name"]: file["table"][name] for name in file["table"]}
        errors = stored["max position error"][()]
        statuses = stored["status"].asstr()[()]
    assert np.array_equal(frame["max position error"].to_numpy(), errors)
    assert list(frame["status"]) == list(statuses)
    assert dataset["max position error"].dims == ("controller.gains.sliding_slope", "payload.mass")
    assert list(dataset["controller.gains.sliding_slope"].values) == [10.0, 20.5]
    assert np.array_equal(dataset["max position error"].values, errors.reshape(2, 4))
    assert dataset["max position error"].sel({"controller.gains.sliding_slope": 20.5, "payload.mass": 2.0}).item() == errors[6]
    assert dataset["max position error"].attrs["units"] == "m"
    with open(csv_path(study), newline="", encoding="utf-8") as handle:
        rows = list(csv.DictReader(handle))
    assert [float(row["max position error [m]"]) for row in rows] == list(errors)


def test_a_zipped_axis_is_stored_exactly_and_without_warnings(write_sweep, tmp_path, cluster_address):
    sweep = read_sweep(write_sweep(ZIPPED_SWEEP))
    assert isinstance(sweep.description.grid[0], ZippedAxes)

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        study = run_sweep(sweep, tmp_path / "zipped.h5", scheduler=cluster_address).study_path
        stored = read_study(study).attrs["sweep"]

    # pydantic warned ("PydanticSerializationUnexpectedValue") when the grid's type did not describe a zip entry
    assert not [str(warning.message) for warning in caught if "Pydantic" in str(warning.message)]
    assert SweepDescription.model_validate(stored) == sweep.description


def test_without_xarray_reading_a_dataset_says_how_to_install_it(write_sweep, tmp_path, cluster_address, uninstalled):
    study = run_sweep(read_sweep(write_sweep(ZIPPED_SWEEP)), tmp_path / "zipped.h5", scheduler=cluster_address).study_path
    uninstalled("xarray")

    with pytest.raises(InputError) as refused:
        read_study(study, as_dataset=True)

    assert str(refused.value) == (
        "reading a study as an xarray Dataset needs xarray, which is not installed; install the studies extra: "
        "pip install -e '.[studies]' in a checkout (or pip install 'cablebot[studies]')"
    )


def test_monte_carlo_samples_are_seeded_from_the_file(write_sweep, tmp_path):
    text = f"""\
        name: mc
        base: {CIRCLE}
        set: {{disturbance.kind: motor_torque}}
        grid:
          - zip:
              - {{field: controller.gains.sliding_slope, values: [10, 20]}}
              - {{field: controller.gains.switching_gain, logspace: [100, 400, 2]}}
        random:
          samples: 3
          seed: 7
          fields:
            payload.mass: {{distribution: uniform, low: 0.0, high: 2.0}}
            disturbance.phase: {{distribution: normal, mean: 0.0, std: 1.0}}
            robot.platform.inertia.0: {{distribution: lognormal, median: 0.002, sigma: 0.1}}
            controller.switching: {{distribution: choice, values: [sat, paper]}}
        """
    sweep = read_sweep(write_sweep(text))
    again = read_sweep(write_sweep(text, "again.yaml"))
    other_seed = read_sweep(write_sweep(text.replace("seed: 7", "seed: 8"), "other.yaml"))

    values = [point.values for point in sweep.points]
    assert values == [point.values for point in again.points]
    assert values != [point.values for point in other_seed.points]
    assert len(values) == 6 and [point["controller.gains.switching_gain"] for point in values] == [100.0] * 3 + [400.0] * 3
    assert values[0]["payload.mass"] == values[3]["payload.mass"]  # the same samples at every grid point
    assert all(0.0 <= point["payload.mass"] <= 2.0 and point["controller.switching"] in ("sat", "paper") for point in values)
    assert sweep.points[4].scenario.robot.platform.inertia[0] == values[4]["robot.platform.inertia.0"]
    assert point_values(sweep.description) == values


@pytest.mark.parametrize(
    "axis, expected",
    [
        ("payload.mass, values: [0, 1, 2, -1]", ["point 3 (controller.gains.sliding_slope = 10, payload.mass = -1)", "payload.mass"]),
        ("payload.mas, values: [0, 1]", ["point 0", "unknown key 'mas'"]),
    ],
    ids=["negative payload", "unknown field"],
)
def test_a_bad_point_exits_2_naming_the_file_point_and_field(write_sweep, tmp_path, axis, expected):
    sweep_path = write_sweep(GRID_SWEEP.replace("payload.mass, linspace: [0, 3, 4]", axis))
    output = tmp_path / "bad.h5"

    result = runner.invoke(app, ["sweep", str(sweep_path), "-o", str(output), "-q"])

    assert result.exit_code == 2, result.output
    message = " ".join(result.output.split())
    assert all(text in message for text in [str(sweep_path), *expected]), message
    assert not output.exists() and not parts_directory(output).exists()


@pytest.mark.parametrize(
    "change, expected",
    [
        (("values: [10, 20.5]}", "values: [10, 20.5], linspace: [0, 1, 2]}"), "grid[0]: axis 'controller.gains.sliding_slope': give exactly one of"),
        (("batch_size: 3", "batch_sise: 3"), "sweep.yaml:8: batch_sise: unknown key 'batch_sise'; did you mean 'batch_size'?"),
        (("keep_recordings: [1]", "keep_recordings: [8]"), "sweep.yaml:7: keep_recordings: point indices must be below 8"),
        (("grid:", "gird:"), "sweep.yaml:4: gird: unknown key 'gird'; did you mean 'grid'? valid keys here: name, description,"),
        (("batch_size: 3", "batch_size: 3\ncommand: simulat"),
         "sweep.yaml:9: command: expected 'simulate' or 'dlcc', found 'simulat' (a string)"),
        (("linspace: [0, 3, 4]", "linspace: [0, 3]"),
         "sweep.yaml:6: grid[1].linspace: expected exactly 3 values [start, stop, count], got 2"),
    ],
    ids=["two spacings", "unknown key", "kept point out of range", "misspelt top-level key", "wrong value", "short spacing"],
)
def test_a_bad_sweep_file_exits_2_naming_the_field(write_sweep, tmp_path, change, expected):
    old, new = change
    sweep_path = write_sweep(GRID_SWEEP.replace(old, new))
    output = tmp_path / "bad.h5"

    result = runner.invoke(app, ["sweep", str(sweep_path), "-o", str(output), "-q"])

    assert result.exit_code == 2 and expected in " ".join(result.output.split()), result.output
    assert not output.exists() and not parts_directory(output).exists()


def with_random(distribution: str, samples: int = 2) -> tuple[str, str]:
    """The change to GRID_SWEEP that adds a random section drawing robot.platform.mass from `distribution`."""
    section = f"random: {{samples: {samples}, seed: 1, fields: {{robot.platform.mass: {distribution}}}}}"
    return ("batch_size: 3", f"batch_size: 3\n{section}")


@pytest.mark.parametrize(
    "change, expected",
    [
        (with_random("{distribution: uniform, low: 2.0, high: 1.0}"),
         "sweep.yaml:9: random.fields.robot.platform.mass.high: expected a number greater than or equal to low = 2.0, "
         "found 1.0"),
        (with_random("{distribution: uniform, low: 0.0, high: .inf}"),
         "sweep.yaml:9: random.fields.robot.platform.mass.high: expected a finite number, found inf"),
        (with_random("{distribution: uniform, low: -1e308, high: 1e308}"),
         "random.fields.robot.platform.mass.high: high - low = 1e+308 - (-1e+308) is beyond the float range"),
        (with_random("{distribution: normal, mean: 1.0, std: .inf}"),
         "random.fields.robot.platform.mass.std: expected a finite number, found inf"),
        (with_random("{distribution: lognormal, median: .nan, sigma: 0.1}"),
         "random.fields.robot.platform.mass.median: expected a finite number, found nan"),
        (with_random("{distribution: choice, values: [1.0, 2.0], weights: [1, .nan]}"),
         "random.fields.robot.platform.mass.weights[1]: expected a finite number, found nan"),
        (with_random("{distribution: choice, values: [1.0, .inf]}"),
         "random.fields.robot.platform.mass.values[1]: inf is not finite (NaN and inf are not allowed as scenario values)"),
        (("values: [10, 20.5]", "values: [10, .nan]"),
         "sweep.yaml:5: grid[0].values[1]: nan is not finite (NaN and inf are not allowed as scenario values)"),
        (("controller.model_mass: nominal}", "controller.model_mass: nominal, robot.platform.mass: .inf}"),
         "sweep.yaml:3: set.robot.platform.mass: inf is not finite (NaN and inf are not allowed as scenario values)"),
        (("linspace: [0, 3, 4]", "linspace: [0, .inf, 4]"), "sweep.yaml:6: grid[1].linspace[1]: expected a finite number, found inf"),
        (("linspace: [0, 3, 4]", "logspace: [.nan, 3, 4]"), "sweep.yaml:6: grid[1].logspace[0]: expected a finite number, found nan"),
        (("linspace: [0, 3, 4]", "linspace: [0, 3, 100000000]"),
         "sweep.yaml:6: grid[1]: 200000000 points (2 × 100000000 grid points); at most 100000: use fewer values (or a "
         "smaller count) on an axis, or split the study into several sweep files"),
        (with_random("{distribution: uniform, low: 1.0, high: 2.0}", samples=10_000_000),
         "sweep.yaml:9: random.samples: 80000000 points (2 × 4 grid points × 10000000 samples); at most 100000: use "
         "fewer values (or a smaller count) on an axis or fewer samples"),
        (("batch_size: 3", "batch_size: 3\ncommand: dlcc"),
         "sweep.yaml:6: grid[1].field: payload.mass has no effect under command: dlcc, whose search sets the payload itself"),
    ],
    ids=["uniform low above high", "uniform infinite high", "uniform range beyond floats", "normal infinite std",
         "lognormal NaN median", "choice NaN weight", "choice infinite value", "NaN grid value", "infinite set value",
         "infinite linspace stop", "NaN logspace start", "too many grid points", "too many samples",
         "dlcc varying the payload"],
)
def test_a_bad_value_or_size_exits_2_before_any_point_is_made(write_sweep, tmp_path, change, expected):
    old, new = change
    assert old in GRID_SWEEP
    sweep_path = write_sweep(GRID_SWEEP.replace(old, new))
    output = tmp_path / "bad.h5"

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = runner.invoke(app, ["sweep", str(sweep_path), "-o", str(output), "-q"])

    message = " ".join(result.output.split())
    assert result.exit_code == 2 and str(sweep_path) in message and expected in message, message
    assert not [warning for warning in caught if issubclass(warning.category, RuntimeWarning)]  # numpy's, from NaN
    assert not output.exists() and not parts_directory(output).exists()


def test_a_draw_beyond_the_float_range_is_named_not_finite(write_sweep, tmp_path):
    sweep_path = write_sweep(GRID_SWEEP.replace(*with_random("{distribution: lognormal, median: 1.0, sigma: 1000.0}")))
    output = tmp_path / "bad.h5"

    result = runner.invoke(app, ["sweep", str(sweep_path), "-o", str(output), "-q"])

    message = " ".join(result.output.split())
    assert result.exit_code == 2 and "robot.platform.mass = inf) is invalid" in message, message
    assert "robot.platform.mass: expected a finite number, found inf" in message, message
    assert not output.exists() and not parts_directory(output).exists()


def test_logspace_spaces_the_values_themselves_not_exponents():
    description = SweepDescription.model_validate(
        {"name": "log", "base": "x.yaml", "grid": [{"field": "payload.mass", "logspace": [0.01, 1, 3]}]}
    )
    assert point_values(description) == [{"payload.mass": 0.01}, {"payload.mass": 0.1}, {"payload.mass": 1.0}]


def test_the_readme_example_sweep_file_is_valid():
    readme = (REPOSITORY / "README.md").read_text(encoding="utf-8")
    start = readme.index("name: circle_error_bound")
    example = readme[start : readme.index("```", start)]
    assert "base: ../scenarios/icasbot_circle_dlcc.yaml" in example  # relative to studies/, where the README saves it

    sweep = read_sweep_text(example.replace("../scenarios/", f"{REPOSITORY}/scenarios/"))

    assert len(sweep.points) == 15 * 2 * 20
    assert sweep.points[0].scenario.disturbance.kind == "motor_torque"


@pytest.mark.parametrize(
    "text, expected",
    [
        (ZIPPED_SWEEP.replace("values: [100, 200]", "linspace: [100, 200, two]"),
         "7: grid[0].zip[1].linspace[2]: expected a valid integer, found 'two' (a string)"),
        (ZIPPED_SWEEP.replace("values: [100, 200]", "value: [100, 200]"),
         "7: grid[0].zip[1].value: unknown key 'value'; did you mean 'values'?"),
        (ZIPPED_SWEEP.replace("values: [10, 20]}", "values: [10, 20, 30]}"), "5: grid[0]: zipped axes must have equal lengths"),
        (GRID_SWEEP.replace("grid:", "random: {samples: 2, seed: 1, fields: {payload.mass: {distribution: uniform, low: 0}}}\n"
                            "grid:"),
         "4: random.fields.payload.mass.high: required field is missing"),
        (ZIPPED_SWEEP.replace("values: [100, 200]", "linspace: [100, 200, 2.5]"),
         "7: grid[0].zip[1].linspace[2]: expected a valid integer, found 2.5"),
    ],
    ids=["zipped axis value", "zipped axis key", "zip group", "distribution", "fractional count"],
)
def test_an_error_in_a_grid_or_random_entry_names_the_field_without_union_tags(write_sweep, text, expected):
    sweep_path = write_sweep(text)

    with pytest.raises(InputError) as raised:
        read_sweep(sweep_path)

    assert str(raised.value).startswith(f"{sweep_path}:{expected}"), raised.value


def test_a_sweep_file_that_is_not_utf8_exits_2_naming_the_byte(tmp_path):
    sweep_path = tmp_path / "sweep.yaml"
    sweep_path.write_bytes(b"name: gr\xffid\n")

    result = runner.invoke(app, ["sweep", str(sweep_path), "-q"])

    assert result.exit_code == 2, result.output
    assert " ".join(result.output.split()) == f"error: {sweep_path}: expected UTF-8 text, found an undecodable byte at offset 8"


def test_an_alias_bomb_in_a_sweep_file_is_refused_before_it_expands(tmp_path):
    assert_alias_bomb_refused(tmp_path, "sweep")


def cli(*arguments: str, **options) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "cablebot_cli", *arguments],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,  # its own process group: the test can kill it with its workers
        **options,
    )


def stop_group(process: subprocess.Popen, sig: int = signal.SIGKILL) -> None:
    try:
        os.killpg(process.pid, sig)
    except ProcessLookupError:
        pass
    process.wait(timeout=30)


def wait_for(condition, timeout: float, what: str) -> None:
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out waiting for {what}")
        time.sleep(0.02)


LONG_SWEEP = f"""\
name: long
base: {CIRCLE}
set: {{simulation.duration: 3.0}}
grid:
  - {{field: payload.mass, linspace: [0, 2, 60]}}
batch_size: 1
"""


def test_resume_after_a_kill_recomputes_only_the_missing_points(write_sweep, tmp_path, cluster_address):
    sweep_path = write_sweep(LONG_SWEEP)
    output = tmp_path / "killed.h5"
    process = cli("sweep", str(sweep_path), "-o", str(output), "-q", "--workers", "2")
    try:
        wait_for(lambda: any(parts_directory(output).glob("part-*.h5")) or process.poll() is not None, 120, "a first part")
    finally:
        stop_group(process)
    sweep = read_sweep(sweep_path)
    recorded = len(read_parts(parts_directory(output), sweep.fingerprint()))
    assert 0 < recorded < 60 and not output.exists()

    refused = runner.invoke(app, ["sweep", str(sweep_path), "-o", str(output), "-q"])
    assert refused.exit_code == 2 and "--resume" in refused.output

    report = run_sweep(sweep, output, scheduler=cluster_address, resume=True)
    assert (report.reused, report.computed) == (recorded, 60 - recorded)
    assert not parts_directory(output).exists()
    uninterrupted = run_sweep(sweep, tmp_path / "whole.h5", scheduler=cluster_address)
    assert_same_tables(output, uninterrupted.study_path)


def test_parts_of_another_layout_are_refused_and_named(write_sweep, tmp_path):
    sweep_path = write_sweep(GRID_SWEEP)
    output = tmp_path / "resumed.h5"
    parts = parts_directory(output)
    parts.mkdir()
    with h5py.File(parts / "part-00001.h5", "w") as part:  # the layout before the rows were one attribute
        part.attrs["sweep_sha256"] = read_sweep(sweep_path).fingerprint()
        part.create_group("points/0").attrs["status"] = "completed"

    result = runner.invoke(app, ["sweep", str(sweep_path), "-o", str(output), "-q", "--resume"])

    assert result.exit_code == 2 and "Traceback" not in result.output
    assert "part-00001.h5" in result.output and "another version" in result.output and "--force" in result.output
    assert not output.exists()


def test_ctrl_c_keeps_the_finished_points_and_exits_130(write_sweep, tmp_path):
    sweep_path = write_sweep(LONG_SWEEP)
    output = tmp_path / "interrupted.h5"
    process = cli("sweep", str(sweep_path), "-o", str(output), "-q", "--workers", "1")
    try:
        wait_for(lambda: any(parts_directory(output).glob("part-*.h5")) or process.poll() is not None, 120, "a first part")
        os.killpg(process.pid, signal.SIGINT)  # what a terminal's Ctrl-C does: the whole foreground group
        _, errors = process.communicate(timeout=60)
    finally:
        stop_group(process)
    again = shlex.join(["cablebot", "sweep", str(sweep_path), "-o", str(output), "--resume"])
    assert process.returncode == 130 and f"run again with: {again}\n" in errors and "Traceback" not in errors, errors
    assert "output set" not in errors  # its parts are not the study's output set, which it did not write
    assert any(parts_directory(output).glob("part-*.h5")) and not output.exists()


def test_an_interrupted_sweep_without_output_says_to_run_the_file_again(write_sweep, monkeypatch):
    sweep_path = write_sweep(GRID_SWEEP)

    def interrupted(*arguments, **options):
        raise KeyboardInterrupt

    monkeypatch.setattr("cablebot_cli.studies.sweep.run_sweep", interrupted)
    result = runner.invoke(app, ["sweep", str(sweep_path), "-q"])

    assert result.exit_code == 130
    assert result.output.endswith(f"the finished points are kept; run again with: cablebot sweep {sweep_path} --resume\n")


def test_the_local_cli_run_refuses_to_overwrite_and_reports(write_sweep, tmp_path):
    sweep_path = write_sweep(GRID_SWEEP)
    output = tmp_path / "local.h5"

    first = runner.invoke(app, ["sweep", str(sweep_path), "-o", str(output), "--workers", "2"])
    again = runner.invoke(app, ["sweep", str(sweep_path), "-o", str(output)])

    assert first.exit_code == 0, first.output
    assert "8 points (8 computed, 0 resumed)" in first.output and "7 completed, 1 error_bound" in first.output
    assert again.exit_code == 2 and "refusing to overwrite" in again.output


@pytest.fixture
def dask_cluster(tmp_path):
    """A real cluster on 127.0.0.1: `dask scheduler` and two `dask worker` processes (one thread each), as a
    user starts them; yields (scheduler file, worker processes) and stops every process it started."""
    scheduler_file = tmp_path / "scheduler.json"
    processes: list[subprocess.Popen] = []
    logs = tmp_path / "dask-logs"
    logs.mkdir()

    def start(name: str, *arguments: str) -> subprocess.Popen:
        process = subprocess.Popen(
            [sys.executable, "-m", "dask", *arguments],
            stdout=subprocess.DEVNULL,
            stderr=open(logs / f"{name}.log", "w"),
            start_new_session=True,  # a process group per command: its nanny and worker die together
            env=dict(os.environ),  # workers import cablebot from where this test does (PYTHONPATH included)
        )
        processes.append(process)
        return process

    try:
        start("scheduler", "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
              "--scheduler-file", str(scheduler_file))
        wait_for(scheduler_file.exists, 60, "the scheduler file")
        workers = [
            start(f"worker-{number}", "worker", "--scheduler-file", str(scheduler_file), "--host", "127.0.0.1",
                  "--nthreads", "1", "--nworkers", "1", "--no-dashboard")
            for number in range(2)
        ]
        from distributed import Client

        with Client(scheduler_file=str(scheduler_file), timeout="30s") as client:
            client.wait_for_workers(2, timeout=60)
        yield scheduler_file, workers
    finally:
        for process in reversed(processes):
            stop_group(process, signal.SIGTERM)


def test_a_real_cluster_gives_the_local_table_and_survives_a_lost_worker(
    write_sweep, tmp_path, dask_cluster, cluster_address
):
    scheduler_file, workers = dask_cluster
    sweep_path = write_sweep(GRID_SWEEP)
    local = run_sweep(read_sweep(sweep_path), tmp_path / "local.h5", scheduler=cluster_address)
    remote = runner.invoke(app, ["sweep", str(sweep_path), "-o", str(tmp_path / "remote.h5"), "-q",
                                 "--scheduler", str(scheduler_file)])
    assert remote.exit_code == 0, remote.output
    assert_same_tables(local.study_path, tmp_path / "remote.h5")

    output = tmp_path / "lost_worker.h5"
    sweep = cli("sweep", write_sweep(LONG_SWEEP, "long.yaml").as_posix(), "-o", str(output), "-q",
                "--scheduler", str(scheduler_file))
    try:
        wait_for(lambda: any(parts_directory(output).glob("part-*.h5")) or sweep.poll() is not None, 120, "a first part")
        stop_group(workers[0])
        _, errors = sweep.communicate(timeout=120)
    finally:
        stop_group(sweep)
    assert sweep.returncode == 0, errors
    frame = read_study(output)
    assert len(frame) == 60 and set(frame["status"]) == {"completed"}
    assert_same_tables(output, run_sweep(read_sweep(write_sweep(LONG_SWEEP, "long.yaml")), tmp_path / "long.h5",
                                         scheduler=cluster_address).study_path)


STUDIES = REPOSITORY / "studies"


@pytest.mark.parametrize("study", sorted(path.name for path in STUDIES.glob("*.yaml") if not path.stem.endswith("_tune")))
def test_every_shipped_study_is_valid_and_says_what_it_reproduces(study):
    sweep = read_sweep(STUDIES / study)
    assert sweep.text.startswith("# ") and "Reproduces:" in sweep.text
    assert sweep.points


def test_the_error_bound_study_passes_through_the_four_checked_capacities(tmp_path, cluster_address):
    """docs/model.md §7 check 14: DLCC(E) = 0.456 / 2.098 / 3.905 / 4.593 kg at E = 0.01 / 0.05 / 0.10 / 0.12 m. The
    shipped axis holds those four values exactly; the study restricted to them gives the capacities."""
    shipped = STUDIES / "circle_dlcc_vs_error_bound.yaml"
    checked = {0.01: 0.456, 0.05: 2.098, 0.1: 3.905, 0.12: 4.593}
    axis = [point.values["limits.position_error"] for point in read_sweep(shipped).points]
    assert set(checked) <= set(axis) and axis[0] == 0.01 and axis[-1] == 0.15
    restricted = tmp_path / "four.yaml"
    restricted.write_text(
        shipped.read_text(encoding="utf-8")
        .replace("base: ../scenarios/", f"base: {REPOSITORY / 'scenarios'}/")
        .replace("linspace: [0.01, 0.15, 15]", "values: [0.01, 0.05, 0.1, 0.12]"),
        encoding="utf-8",
    )

    frame = read_study(run_sweep(read_sweep(restricted), tmp_path / "four.h5", scheduler=cluster_address).study_path)

    for bound, capacity in checked.items():
        (row,) = frame[frame["limits.position_error"] == bound].itertuples()
        assert abs(getattr(row, "DLCC") - capacity) <= 0.01, (bound, getattr(row, "DLCC"))
        assert row.status == "found"


def test_plot_draws_a_study_against_its_axes_and_its_kept_runs(write_sweep, tmp_path, cluster_address):
    two_axes = run_sweep(read_sweep(write_sweep(GRID_SWEEP)), tmp_path / "two.h5", scheduler=cluster_address)
    one_axis = run_sweep(
        read_sweep(write_sweep(GRID_SWEEP.replace("  - {field: controller.gains.sliding_slope, values: [10, 20.5]}\n", ""),
                               "one.yaml")),
        tmp_path / "one.h5", scheduler=cluster_address,
    )

    drawn = runner.invoke(app, ["plot", str(two_axes.study_path), "-q"])
    assert drawn.exit_code == 0, drawn.output
    names = sorted(path.name for path in (tmp_path / "two_plots").iterdir())
    assert names == ["heatmaps.png", "point1_run_errors.png", "point1_run_path.png", "point1_run_torques.png"]
    assert runner.invoke(app, ["plot", str(one_axis.study_path), "-q"]).exit_code == 0
    assert (tmp_path / "one_plots" / "against_payload.mass.png").is_file()
    assert runner.invoke(app, ["plot", str(two_axes.study_path), "-q"]).exit_code == 2  # no silent overwrite


def test_the_kept_runs_of_a_study_are_overlaid_and_exported_with_the_numbers_of_each_point_run_alone(
    write_sweep, tmp_path, cluster_address
):
    """Two kept points (the paper's Figs. 12–14 set two gains side by side): `kept_*` draw each point's run, its
    lines bit for bit the recording of the same point run alone through `simulate_to_file`, and `export` writes
    each kept run as the same CSV text as that run's own file gives."""
    pytest.importorskip("matplotlib")
    from cablebot_cli.export import export_csv
    from cablebot_cli.jobs import simulate_to_file
    from cablebot_cli.plots.overlay_figures import RUN_COLORS
    from cablebot_cli.results import read_result
    from cablebot_cli.studies.figures import plot_study

    gains = GRID_SWEEP.replace("  - {field: payload.mass, linspace: [0, 3, 4]}\n", "").replace("[1]", "all")
    sweep_path = write_sweep(gains)
    study = run_sweep(read_sweep(sweep_path), tmp_path / "gains.h5", scheduler=cluster_address).study_path
    written = {path.name for path in plot_study(study)}
    assert {"kept_path.png", "kept_error_norm.png", "kept_torques.png"} <= written

    from cablebot_cli.studies import figures

    columns = read_columns(study)[0]
    labels = figures._point_labels(columns)
    kept = read_kept_runs(study)
    views = figures._overlay_views(Path(study), "grid", kept, labels)
    sweep = read_sweep(sweep_path)
    fixed = [f"{field}={value}" for field, value in sweep.description.set.items()]
    exported = runner.invoke(app, ["export", str(study), "--csv", str(tmp_path / "csv"), "-q"])
    assert exported.exit_code == 0, exported.output
    assert sorted(path.name for path in (tmp_path / "csv").iterdir()) == ["point0_run.csv", "point1_run.csv"]
    norm_lines = {line.get_label(): line for line in views["kept_error_norm"]().axes[0].get_lines()}
    torque_lines = {line.get_label(): line for line in views["kept_torques"]().axes[0].get_lines()}
    assert len(norm_lines) == 2 <= len(RUN_COLORS)
    for index, point in enumerate(sweep.points):
        scenario = load_scenario(sweep_path.parent / sweep.description.base, fixed + point.overrides)
        alone = read_result(simulate_to_file(scenario, tmp_path / f"alone{index}.h5").result_path).run()
        np.testing.assert_array_equal(norm_lines[labels[index]].get_ydata(),
                                      np.linalg.norm(alone.recording.error[:, :3], axis=1))
        np.testing.assert_array_equal(torque_lines[labels[index]].get_ydata(), alone.recording.motor_torque[:, 0])
        export_csv(tmp_path / f"alone{index}.h5", tmp_path / f"alone{index}_csv")
        assert (tmp_path / f"alone{index}_csv" / f"alone{index}.csv").read_text(encoding="utf-8") == \
            (tmp_path / "csv" / f"point{index}_run.csv").read_text(encoding="utf-8")


def test_monte_carlo_pictures_and_violation_probabilities(write_sweep, tmp_path, cluster_address):
    from cablebot_cli.studies.figures import violation_probabilities

    sweep_path = write_sweep(
        f"""\
        name: mc
        base: {CIRCLE}
        set: {{simulation.duration: 0.5, controller.model_mass: nominal, limits.position_error: 0.05}}
        random:
          samples: 12
          seed: 3
          fields:
            payload.mass: {{distribution: uniform, low: 0.0, high: 3.0}}
        """
    )
    study = run_sweep(read_sweep(sweep_path), tmp_path / "mc.h5", scheduler=cluster_address).study_path
    frame = read_study(study)

    probabilities = violation_probabilities(read_columns(study)[0])
    exceeded = float(np.mean(frame["max position error"] > 0.05))
    share, low, high = probabilities["‖e‖ > E (or diverged)"]
    assert share == exceeded and 0.0 < share < 1.0
    # The 95 % Wilson score interval, against scipy's (the same closed form: agreement to round-off).
    wilson = scipy_stats.binomtest(round(share * len(frame)), len(frame)).proportion_ci(0.95, method="wilson")
    assert (low, high) == pytest.approx((wilson.low, wilson.high), rel=1e-12)
    assert probabilities["status completed"][0] == float(np.mean(frame["status"] == "completed"))
    assert runner.invoke(app, ["plot", str(study), "-q"]).exit_code == 0
    assert sorted(path.name for path in (tmp_path / "mc_plots").iterdir()) == ["histograms.png", "violations.png"]
    dataset = read_study(study, as_dataset=True)  # a Monte Carlo alone: the `sample` dimension
    assert dict(dataset.sizes) == {"sample": 12}
    np.testing.assert_array_equal(dataset["payload.mass"].values, frame["payload.mass"].values)
    np.testing.assert_array_equal(dataset["max position error"].values, frame["max position error"].values)
