"""Tests of the result files: HDF5 layout, summary tables (README "Outputs"), safety and the reader."""

from __future__ import annotations

import dataclasses
import math
import os
from datetime import datetime
from pathlib import Path

import h5py
import numpy as np
import pytest

from cablebot_cli import __version__, results
from cablebot_cli.errors import InputError
from cablebot_cli.outcome import Monitors, Recording, Run
from cablebot_cli.results import (
    DLCC_FIRST_INFEASIBLE,
    DLCC_LAST_FEASIBLE,
    atomic_h5_file,
    file_kind,
    read_result,
    write_run_group,
    write_simulation,
)
from cablebot_cli.studies.map_file import MAP_KIND
from cablebot_cli.studies.study_file import STUDY_KIND
from cablebot_cli.studies.tune_file import TUNE_KIND
from cablebot_cli.summary import (
    SummaryRow,
    format_table,
    read_summary_csv,
    simulation_summary,
    summary_table_paths,
    write_summary_tables,
)

SAMPLE_COUNT = 50
MOTOR_COUNT = 6
VIOLATING_MOTOR_INDEX = 1  # 0-based: "motor 2" for people
VIOLATION_TIME = 1.903  # s
VIOLATION_RATIO = 1.0213
ERROR_BOUND = 0.01  # m
SCENARIO_YAML = (
    "name: circle — Table 1 (ψ, θ, φ = 0)\n"
    "robot: icasbot\n"
    + "".join(f"# padding line {line} to exceed the 64 KiB compact attribute limit\n" for line in range(1500))
)
SCENARIO_SHA256 = "ab" * 32


@dataclasses.dataclass(frozen=True)
class FakeGains:
    """Duck-typed stand-in for controllers.lqr.GainSet."""

    stiffness: np.ndarray
    damping: np.ndarray
    sliding_slope: np.ndarray
    switching_gain: np.ndarray
    poles: np.ndarray


def make_recording(rng: np.random.Generator) -> Recording:
    def series(columns: int = MOTOR_COUNT) -> np.ndarray:
        return rng.normal(size=(SAMPLE_COUNT, columns))

    return Recording(
        time=np.linspace(0.0, VIOLATION_TIME, SAMPLE_COUNT),
        pose=series(),
        velocity=series(),
        reference_pose=series(),
        reference_velocity=series(),
        reference_acceleration=series(),
        error=series(),
        sliding_surface=series(),
        motor_torque=series(),
        motor_torque_applied=series(),
        motor_speed=series(),
        torque_upper=series() + 5.0,
        torque_lower=series() - 5.0,
        cable_tension=series() * 40.0 + 100.0,
        cable_length=rng.uniform(0.5, 1.5, size=(SAMPLE_COUNT, MOTOR_COUNT)),
        jacobian_condition=rng.uniform(2.0, 30.0, size=SAMPLE_COUNT),
    )


def make_monitors(rng: np.random.Generator) -> Monitors:
    max_torque_ratio = rng.uniform(0.2, 0.9, size=MOTOR_COUNT)
    max_torque_ratio[VIOLATING_MOTOR_INDEX] = VIOLATION_RATIO
    return Monitors(
        status="torque_limit",
        stopped=True,
        event_time=VIOLATION_TIME,
        event_index=VIOLATING_MOTOR_INDEX,
        event_value=VIOLATION_RATIO,
        event_bound="",
        end_time=VIOLATION_TIME,
        max_torque_ratio=max_torque_ratio,
        max_torque_ratio_time=rng.uniform(0.0, VIOLATION_TIME, size=MOTOR_COUNT),
        min_torque_margin=rng.normal(size=MOTOR_COUNT),
        max_position_error=0.004321,
        max_position_error_time=1.25,
        final_position_error=0.0012,
        max_orientation_error=0.0031,
        rms_position_error=0.0021,
        max_dof_error=rng.uniform(0.0, 0.01, size=MOTOR_COUNT),
        min_tension=np.array([-1.5, 12.0, 13.0, 14.0, 15.0, 16.0]),
        max_tension=np.array([110.0, 120.0, 130.0, 140.0, 150.0, 160.0]),
        slack=True,
        first_slack_time=0.75,
        max_condition=29.5,
        dof_names=("x", "y", "z", "roll", "pitch", "yaw"),
    )


@pytest.fixture()
def run() -> Run:
    rng = np.random.default_rng(20240611)
    return Run(payload_mass=2.5, monitors=make_monitors(rng), recording=make_recording(rng))


@pytest.fixture()
def gains() -> FakeGains:
    stiffness = np.array([10.0, 10.0, 83.666003, 10.0, 10.0, 10.0])
    damping = np.array([10.954451, 22.803509, 71.884157, 10.954451, 10.954451, 10.954451])
    roots = np.stack([np.roots([1.0, kd, kp]) for kp, kd in zip(stiffness, damping)])
    return FakeGains(
        stiffness=stiffness,
        damping=damping,
        sliding_slope=np.array([np.nan, 20.0, 60.0, np.nan, 5.0, 5.0]),
        switching_gain=np.array([np.nan, 50.0, 120.0, np.nan, 25.0, 25.0]),
        poles=roots.astype(complex),
    )


def write(path: Path, run: Run, gains: FakeGains, **overrides) -> Path:
    arguments = dict(
        scenario_name="circle",
        scenario_yaml=SCENARIO_YAML,
        scenario_sha256=SCENARIO_SHA256,
        gains=gains,
        summary_rows=simulation_summary(run, position_error_bound=ERROR_BOUND),
        status=run.monitors.status,
        extra_root_attrs={"numpy_version": np.__version__, "record_every": 10},
    )
    arguments.update(overrides)
    return write_simulation(path, run, **arguments)


def expected_recording_datasets(recording: Recording) -> dict[str, np.ndarray]:
    """Layout path → the array that must be stored there."""
    return {
        "time": recording.time,
        "pose": recording.pose,
        "velocity": recording.velocity,
        "reference/pose": recording.reference_pose,
        "reference/velocity": recording.reference_velocity,
        "reference/acceleration": recording.reference_acceleration,
        "error": recording.error,
        "sliding_surface": recording.sliding_surface,
        "motor/torque": recording.motor_torque,
        "motor/torque_applied": recording.motor_torque_applied,
        "motor/speed": recording.motor_speed,
        "motor/torque_upper": recording.torque_upper,
        "motor/torque_lower": recording.torque_lower,
        "cable/tension": recording.cable_tension,
        "cable/length": recording.cable_length,
        "cable/jacobian_condition": recording.jacobian_condition,
    }


def assert_monitors_equal(actual: Monitors, expected: Monitors) -> None:
    for field in dataclasses.fields(Monitors):
        actual_value, expected_value = getattr(actual, field.name), getattr(expected, field.name)
        if isinstance(expected_value, np.ndarray):
            np.testing.assert_array_equal(actual_value, expected_value, err_msg=field.name)
        else:
            assert type(actual_value) is type(expected_value), field.name
            assert actual_value == expected_value or (
                math.isnan(actual_value) and math.isnan(expected_value)
            ), field.name


def assert_rows_equal(
    actual: list[SummaryRow], expected: list[SummaryRow], *, relative_tolerance: float = 0.0
) -> None:
    """Same quantities, units and value types in the same order; floats equal within the tolerance."""
    assert [row.quantity for row in actual] == [row.quantity for row in expected]
    for actual_row, expected_row in zip(actual, expected):
        assert actual_row.unit == expected_row.unit, actual_row.quantity
        assert type(actual_row.value) is type(expected_row.value), actual_row.quantity
        if isinstance(expected_row.value, float):
            assert actual_row.value == pytest.approx(
                expected_row.value, rel=relative_tolerance, abs=0.0, nan_ok=True
            ), actual_row.quantity
        else:
            assert actual_row.value == expected_row.value, actual_row.quantity


def summary_value(rows: list[SummaryRow], quantity: str) -> SummaryRow:
    matches = [row for row in rows if row.quantity == quantity]
    assert len(matches) == 1, quantity
    return matches[0]


# ---------------------------------------------------------------------------------------------------
# HDF5 content
# ---------------------------------------------------------------------------------------------------


def test_recording_datasets_round_trip_exactly(tmp_path, run, gains):
    result = read_result(write(tmp_path / "run.h5", run, gains))

    for path, written in expected_recording_datasets(run.recording).items():
        read_back = result.datasets[path]
        assert read_back.dtype == written.dtype, path
        assert read_back.shape == written.shape, path
        np.testing.assert_array_equal(read_back, written, err_msg=path)


def _filters(path: Path) -> dict[str, str | None]:
    """Dataset path → its compression filter."""
    filters: dict[str, str | None] = {}
    with h5py.File(path, "r") as file:
        file.visititems(lambda name, item: filters.__setitem__(name, item.compression) if isinstance(item, h5py.Dataset) else None)
    return filters


def test_time_series_are_uncompressed_unless_asked_and_read_back_the_same_either_way(tmp_path, run, gains):
    plain = write(tmp_path / "plain.h5", run, gains)
    packed = write(tmp_path / "packed.h5", run, gains, compress=True)

    assert set(_filters(plain).values()) == {None}
    recorded = expected_recording_datasets(run.recording)
    packed_filters = _filters(packed)
    assert {path: packed_filters[path] for path in recorded} == {path: "gzip" for path in recorded}
    assert {path for path, name in packed_filters.items() if name is not None} == set(recorded)
    first, second = read_result(plain), read_result(packed)
    assert first.datasets.keys() == second.datasets.keys()
    for name, values in first.datasets.items():
        np.testing.assert_array_equal(values, second.datasets[name], err_msg=name)


def test_every_dataset_has_units_and_description(tmp_path, run, gains):
    result = read_result(write(tmp_path / "run.h5", run, gains))

    assert len(result.datasets) > 40
    for path, attributes in result.dataset_attrs.items():
        assert isinstance(attributes.get("units"), str) and attributes["units"], path
        assert isinstance(attributes.get("description"), str) and attributes["description"], path


def test_column_names_and_mixed_units_are_stated(tmp_path, run, gains):
    attributes = read_result(write(tmp_path / "run.h5", run, gains)).dataset_attrs

    assert attributes["pose"]["columns"] == "x, y, z, roll, pitch, yaw"
    assert attributes["pose"]["units"] == "m (x, y, z), rad (roll, pitch, yaw)"
    assert attributes["velocity"]["units"] == "m/s (x, y, z), rad/s (roll, pitch, yaw)"
    assert attributes["motor/torque"]["columns"] == ", ".join(f"motor {i}" for i in range(1, 7))
    assert attributes["motor/torque"]["units"] == "N m"
    assert attributes["cable/tension"]["columns"] == ", ".join(f"cable {i}" for i in range(1, 7))
    assert attributes["cable/tension"]["units"] == "N"
    assert attributes["time"]["units"] == "s"
    assert "columns" not in attributes["time"]
    assert attributes["monitors/event_value"]["units"] == "1"  # a torque ratio for a torque_limit event
    assert attributes["monitors/min_tension"]["units"] == "N"
    assert attributes["payload_mass"]["units"] == "kg"


def test_root_attributes(tmp_path, run, gains):
    attrs = read_result(write(tmp_path / "run.h5", run, gains)).attrs

    assert attrs["cablebot_version"] == __version__
    assert attrs["kind"] == "simulation"
    assert attrs["scenario_name"] == "circle"
    assert attrs["scenario_sha256"] == SCENARIO_SHA256
    assert attrs["frame"] == "F: z down from the base plane"
    assert attrs["status"] == "torque_limit"
    assert attrs["layout_version"] == 2 and isinstance(attrs["layout_version"], int)
    assert attrs["numpy_version"] == np.__version__
    assert attrs["record_every"] == 10
    created = datetime.fromisoformat(attrs["created_utc"])
    assert created.utcoffset() is not None and created.utcoffset().total_seconds() == 0


def test_scenario_yaml_round_trips(tmp_path, run, gains):
    assert len(SCENARIO_YAML.encode()) > 65536
    result = read_result(write(tmp_path / "run.h5", run, gains))

    assert result.attrs["scenario_yaml"] == SCENARIO_YAML


def test_run_rebuilds_from_file(tmp_path, run, gains):
    rebuilt = read_result(write(tmp_path / "run.h5", run, gains)).run()

    assert rebuilt.payload_mass == run.payload_mass
    assert_monitors_equal(rebuilt.monitors, run.monitors)
    for field in dataclasses.fields(Recording):
        np.testing.assert_array_equal(
            getattr(rebuilt.recording, field.name), getattr(run.recording, field.name), err_msg=field.name
        )


def test_controller_gains_round_trip(tmp_path, run, gains):
    result = read_result(write(tmp_path / "run.h5", run, gains))

    for name in ("stiffness", "damping", "sliding_slope", "switching_gain", "poles"):
        np.testing.assert_array_equal(result.datasets[f"controller/{name}"], getattr(gains, name))
    assert result.datasets["controller/poles"].dtype == np.complex128
    assert result.dataset_attrs["controller/stiffness"]["units"] == "1/s^2"
    assert result.dataset_attrs["controller/damping"]["units"] == "1/s"
    assert result.dataset_attrs["controller/sliding_slope"]["units"] == "1/s"
    assert result.dataset_attrs["controller/switching_gain"]["units"].startswith("m/s^2")
    assert result.dataset_attrs["controller/poles"]["columns"] == "pole 1, pole 2"


def test_summary_group_round_trips(tmp_path, run, gains):
    rows = simulation_summary(run, position_error_bound=ERROR_BOUND)
    result = read_result(write(tmp_path / "run.h5", run, gains, summary_rows=rows))

    assert_rows_equal(result.summary(), rows)
    assert result.group_attrs["summary"]["max position error.unit"] == "m"


def test_run_without_recording_writes_monitors_only(tmp_path, run, gains):
    run_without_recording = dataclasses.replace(run, recording=None)
    result = read_result(write(tmp_path / "run.h5", run_without_recording, gains))

    groups = {path.split("/")[0] for path in result.datasets}
    assert groups == {"payload_mass", "monitors", "controller", "dof", "cable_number"}
    assert "summary" in result.group_attrs
    rebuilt = result.run()
    assert rebuilt.recording is None
    assert_monitors_equal(rebuilt.monitors, run.monitors)


def write_dlcc_runs(path: Path, runs: dict[str, Run], *, status: str = "found") -> Path:
    """A DLCC-kind file holding `runs` by group, written with the run writer and atomic file alone."""
    with atomic_h5_file(path, force=False) as file:
        results.write_root_attributes(
            file, kind="dlcc", scenario_name="circle", scenario_yaml=SCENARIO_YAML,
            scenario_sha256=SCENARIO_SHA256, status=status,
        )
        for group, group_run in runs.items():
            write_run_group(file.create_group(group), group_run)
    return path


def test_same_layout_in_subgroups_for_dlcc(tmp_path, run):
    """The run writer and atomic file are enough to store several runs, as a DLCC file will."""
    heavier = dataclasses.replace(run, payload_mass=3.0, recording=None)
    path = write_dlcc_runs(tmp_path / "search.h5", {DLCC_LAST_FEASIBLE: run, DLCC_FIRST_INFEASIBLE: heavier})

    result = read_result(path)
    assert result.kind == "dlcc"
    np.testing.assert_array_equal(result.run("dlcc/last_feasible").recording.pose, run.recording.pose)
    assert result.run("dlcc/first_infeasible").payload_mass == 3.0
    assert result.run("dlcc/first_infeasible").recording is None


@pytest.mark.parametrize("group", ["", "dlcc"])
def test_a_dlcc_file_asked_for_a_run_elsewhere_names_its_run_groups(tmp_path, run, group):
    result = read_result(write_dlcc_runs(tmp_path / "search.h5", {DLCC_LAST_FEASIBLE: run}))
    with pytest.raises(InputError) as raised:
        result.run(group)
    message = str(raised.value)
    assert message.startswith(f"{result.path} is a DLCC file: '{group or '/'}' holds no run")
    assert f"'{DLCC_LAST_FEASIBLE}'" in message and f"'{DLCC_FIRST_INFEASIBLE}'" in message
    assert f'run("{DLCC_LAST_FEASIBLE}")' in message
    assert "payload_mass" not in message


def test_a_dlcc_run_group_the_search_did_not_store_names_the_outcome(tmp_path, run):
    path = write_dlcc_runs(tmp_path / "search.h5", {DLCC_LAST_FEASIBLE: run}, status="feasible_over_range")
    with pytest.raises(InputError, match=f"holds no run in '{DLCC_FIRST_INFEASIBLE}'.*'feasible_over_range'"):
        read_result(path).run(DLCC_FIRST_INFEASIBLE)


def test_creates_missing_parent_directory(tmp_path, run, gains):
    path = write(tmp_path / "new" / "deeper" / "run.h5", run, gains)

    assert read_result(path).attrs["kind"] == "simulation"
    assert sorted(p.name for p in path.parent.iterdir()) == ["run.h5", "run.summary.csv", "run.summary.md"]


def test_extra_attribute_may_not_replace_a_standard_one(tmp_path, run, gains):
    with pytest.raises(ValueError, match="status"):
        write(tmp_path / "run.h5", run, gains, extra_root_attrs={"status": "completed"})
    assert list(tmp_path.iterdir()) == []


# ---------------------------------------------------------------------------------------------------
# Safety: no silent overwrite, determinism, atomicity
# ---------------------------------------------------------------------------------------------------


def test_refuses_to_overwrite_without_force(tmp_path, run, gains):
    path = write(tmp_path / "run.h5", run, gains)
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir()}

    with pytest.raises(InputError, match="--force") as raised:
        write(path, run, gains)

    assert str(path) in str(raised.value)
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir()} == before


def test_refuses_when_only_a_summary_table_exists(tmp_path, run, gains):
    path = tmp_path / "run.h5"
    csv_path, _ = summary_table_paths(path)
    csv_path.write_text("someone else's table\n")

    with pytest.raises(InputError, match="run.summary.csv"):
        write(path, run, gains)

    assert not path.exists()
    assert csv_path.read_text() == "someone else's table\n"


def test_force_rewrite_gives_identical_datasets(tmp_path, run, gains):
    path = write(tmp_path / "run.h5", run, gains)
    first = read_result(path)
    write(path, run, gains, force=True)
    second = read_result(path)

    assert first.datasets.keys() == second.datasets.keys()
    for name, values in first.datasets.items():
        assert values.dtype == second.datasets[name].dtype, name
        np.testing.assert_array_equal(values, second.datasets[name], err_msg=name)
    assert first.dataset_attrs == second.dataset_attrs
    assert first.group_attrs["summary"] == second.group_attrs["summary"]


def fail_on_tension(monkeypatch) -> None:
    """Make the HDF5 write of cable/tension raise, halfway through writing a run."""
    create_dataset = h5py.Group.create_dataset

    def failing_create_dataset(self, name, *args, **kwargs):
        if name == "cable/tension":
            raise RuntimeError("disk full (simulated)")
        return create_dataset(self, name, *args, **kwargs)

    monkeypatch.setattr(h5py.Group, "create_dataset", failing_create_dataset)


def test_failed_write_leaves_no_file_and_no_temporary(tmp_path, run, gains, monkeypatch):
    fail_on_tension(monkeypatch)

    with pytest.raises(RuntimeError, match="simulated"):
        write(tmp_path / "out" / "run.h5", run, gains)

    assert not (tmp_path / "out").exists()  # the directory the write created is gone with its staging


def test_failed_forced_write_keeps_the_previous_file(tmp_path, run, gains, monkeypatch):
    path = write(tmp_path / "run.h5", run, gains)
    previous = path.read_bytes()
    fail_on_tension(monkeypatch)

    with pytest.raises(RuntimeError, match="simulated"):
        write(path, run, gains, force=True)

    assert path.read_bytes() == previous
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.h5", "run.summary.csv", "run.summary.md"]


def test_failed_table_write_leaves_no_temporary(tmp_path, run, monkeypatch):
    def failing_replace(source, target):
        raise OSError("rename refused (simulated)")

    monkeypatch.setattr(os, "replace", failing_replace)
    with pytest.raises(OSError, match="simulated"):
        write_summary_tables(tmp_path / "run.h5", simulation_summary(run, position_error_bound=None), force=False)

    assert list(tmp_path.iterdir()) == []


# ---------------------------------------------------------------------------------------------------
# Summary rows and tables
# ---------------------------------------------------------------------------------------------------


def test_summary_reports_the_torque_event_with_one_based_motor(run):
    rows = simulation_summary(run, position_error_bound=ERROR_BOUND)

    assert summary_value(rows, "status") == SummaryRow("status", "torque_limit", "")
    assert summary_value(rows, "stopped before end time").value is True
    assert summary_value(rows, "event").value == "torque_limit on motor 2 at t = 1.903 s"
    assert summary_value(rows, "event torque / envelope").value == VIOLATION_RATIO


def test_summary_figures_equal_the_monitors(run):
    monitors = run.monitors
    rows = simulation_summary(run, position_error_bound=ERROR_BOUND)

    assert summary_value(rows, "motor 2 peak torque / envelope") == SummaryRow(
        "motor 2 peak torque / envelope", float(monitors.max_torque_ratio[1]), ""
    )
    for motor in range(MOTOR_COUNT):
        row = summary_value(rows, f"motor {motor + 1} peak torque / envelope")
        assert row.value == monitors.max_torque_ratio[motor]
    assert summary_value(rows, "max position error") == SummaryRow("max position error", 0.004321, "m")
    assert summary_value(rows, "time of max position error") == SummaryRow("time of max position error", 1.25, "s")
    assert summary_value(rows, "final position error") == SummaryRow("final position error", 0.0012, "m")
    assert summary_value(rows, "max orientation error") == SummaryRow("max orientation error", 0.0031, "rad")
    assert summary_value(rows, "RMS position error") == SummaryRow("RMS position error", 0.0021, "m")
    assert summary_value(rows, "position error bound") == SummaryRow("position error bound", ERROR_BOUND, "m")
    assert summary_value(rows, "cable 1 min tension") == SummaryRow("cable 1 min tension", -1.5, "N")
    assert summary_value(rows, "cable 6 max tension") == SummaryRow("cable 6 max tension", 160.0, "N")
    assert summary_value(rows, "slack (any tension < 0)").value is True
    assert summary_value(rows, "first slack time") == SummaryRow("first slack time", 0.75, "s")
    assert summary_value(rows, "max cond(S_j)").value == 29.5
    assert not any("motor 0" in row.quantity or "cable 0" in row.quantity for row in rows)


def test_summary_of_a_clean_run_has_no_event_bound_or_slack_time(run):
    clean = dataclasses.replace(
        run.monitors, status="completed", stopped=False, event_time=math.nan, event_index=-1,
        event_value=math.nan, slack=False, first_slack_time=math.nan,
    )
    rows = simulation_summary(dataclasses.replace(run, monitors=clean), position_error_bound=None)
    quantities = {row.quantity for row in rows}

    assert summary_value(rows, "status").value == "completed"
    assert summary_value(rows, "slack (any tension < 0)").value is False
    assert not quantities & {"event", "event torque / envelope", "position error bound", "first slack time"}


@pytest.mark.parametrize(
    ("status", "index", "event_text", "value_quantity", "unit"),
    [
        ("min_tension", 4, "min_tension on cable 5 at t = 1.903 s", "event tension", "N"),
        ("error_bound", 2, "error_bound on DOF z at t = 1.903 s", "event position error", "m"),
        ("left_workspace", -1, "left_workspace at t = 1.903 s", "event z", "m"),
    ],
)
def test_event_text_names_what_failed(run, status, index, event_text, value_quantity, unit):
    monitors = dataclasses.replace(run.monitors, status=status, event_index=index, event_value=0.5)
    rows = simulation_summary(dataclasses.replace(run, monitors=monitors), position_error_bound=None)

    assert summary_value(rows, "event").value == event_text
    assert summary_value(rows, value_quantity) == SummaryRow(value_quantity, 0.5, unit)


def test_csv_and_markdown_tables_parse_back_to_the_rows(tmp_path, run, gains):
    rows = simulation_summary(run, position_error_bound=ERROR_BOUND)
    path = write(tmp_path / "run.h5", run, gains, summary_rows=rows)
    csv_path, markdown_path = summary_table_paths(path)

    assert (csv_path.name, markdown_path.name) == ("run.summary.csv", "run.summary.md")
    assert csv_path.read_text().splitlines()[0] == "quantity,value,unit"
    assert_rows_equal(read_summary_csv(csv_path), rows)
    assert_rows_equal(parse_markdown_table(markdown_path), rows, relative_tolerance=5e-6)


def parse_markdown_table(path: Path) -> list[SummaryRow]:
    """Parse a summary .md back into rows (values as the 6-significant-digit display allows)."""
    lines = path.read_text().splitlines()
    assert lines[0].startswith("# ") and "run.h5" in lines[0]
    table = [line for line in lines if line.startswith("|")]
    assert table[0] == "| quantity | value | unit |"
    parsed = []
    for line in table[2:]:
        quantity, value, unit = (cell.strip() for cell in line.strip("|").split(" | "))
        parsed.append(SummaryRow(quantity, parse_display_value(value), unit))
    return parsed


def parse_display_value(text: str) -> float | str | bool:
    if text in ("yes", "no"):
        return text == "yes"
    try:
        return float(text)
    except ValueError:
        return text


def test_markdown_values_are_six_significant_digits(tmp_path, run):
    rows = [SummaryRow("max position error", 0.00432109876, "m"), SummaryRow("slack", False, "")]
    _, markdown_path = write_summary_tables(tmp_path / "run.h5", rows, force=False)

    text = markdown_path.read_text()
    assert "| max position error | 0.0043211 | m |" in text
    assert "| slack | no |  |" in text


def test_format_table_aligns_columns(run):
    rows = simulation_summary(run, position_error_bound=ERROR_BOUND)
    lines = format_table(rows).splitlines()

    assert lines[0].split() == ["quantity", "value", "unit"]
    assert set(lines[1].replace(" ", "")) == {"-"}
    assert len(lines) == len(rows) + 2
    value_column = lines[0].index("value")
    for line, row in zip(lines[2:], rows):
        assert line.startswith(row.quantity)
        assert line[value_column - 2 : value_column] == "  "
        assert line[value_column] != " "
    motor_line = next(line for line in lines if line.startswith("motor 2 peak torque / envelope"))
    assert motor_line[value_column:].split()[0] == "1.0213"
    max_error_line = next(line for line in lines if line.startswith("max position error "))
    assert max_error_line.split()[-2:] == ["0.004321", "m"]


def test_summary_tables_refuse_to_overwrite(tmp_path, run):
    rows = simulation_summary(run, position_error_bound=None)
    csv_path, _ = write_summary_tables(tmp_path / "run.h5", rows, force=False)
    before = csv_path.read_text()

    with pytest.raises(InputError, match="--force"):
        write_summary_tables(tmp_path / "run.h5", rows[:3], force=False)
    assert csv_path.read_text() == before

    write_summary_tables(tmp_path / "run.h5", rows[:3], force=True)
    assert_rows_equal(read_summary_csv(csv_path), rows[:3])


# ---------------------------------------------------------------------------------------------------
# Reader errors
# ---------------------------------------------------------------------------------------------------


def test_reader_rejects_a_missing_file(tmp_path):
    with pytest.raises(InputError, match="no such result file"):
        read_result(tmp_path / "absent.h5")


def test_reader_rejects_a_file_that_is_not_hdf5(tmp_path):
    path = tmp_path / "notes.h5"
    path.write_text("name: not an hdf5 file\n")

    with pytest.raises(InputError, match="not an HDF5 file"):
        read_result(path)


def test_reader_rejects_a_foreign_hdf5_file(tmp_path):
    path = tmp_path / "foreign.h5"
    with h5py.File(path, "w") as file:
        file.create_dataset("data", data=np.arange(3))

    with pytest.raises(InputError, match="not a cablebot result"):
        read_result(path)


def test_reader_rejects_another_layout_version(tmp_path, run, gains):
    path = write(tmp_path / "run.h5", run, gains)
    with h5py.File(path, "a") as file:
        file.attrs["layout_version"] = 99

    with pytest.raises(InputError, match="layout_version 99"):
        read_result(path)


@pytest.mark.parametrize(
    ("kind", "reader", "table"),
    [
        (STUDY_KIND, "cablebot_cli.read_study(path)", "grid.csv"),
        (TUNE_KIND, "cablebot_cli.studies.tune_file.read_tune_file(path)", "grid.csv"),
        (MAP_KIND, "cablebot_cli.studies.map_file.read_map_file(path)", "grid.summary.csv"),
    ],
)
def test_reader_names_what_reads_a_study_tune_or_map_file(tmp_path, kind, reader, table):
    """Their own layout_version 1 is not an old result layout: the kind, read first, says what the file is."""
    path = tmp_path / "grid.h5"
    with h5py.File(path, "w") as file:  # the reader looks at the root attributes alone before refusing
        file.attrs["kind"] = kind
        file.attrs["layout_version"] = np.int64(1)

    with pytest.raises(InputError) as raised:
        read_result(path)
    message = str(raised.value)
    assert message.startswith(f"{path} is a cablebot {kind} file (kind '{kind}'), not a simulation or DLCC result")
    assert reader in message and table in message and "`cablebot plot`" in message
    assert "layout_version" not in message


def test_file_kind_is_the_root_kind_of_a_cablebot_file_and_none_for_anything_else(tmp_path, run, gains):
    """What `cablebot plot` dispatches on: a result's kind, a study's (written by hand here), and None for a file
    that is not HDF5, an HDF5 file without a kind, a truncated file and a path that is no file."""
    result = write(tmp_path / "run.h5", run, gains)
    study = tmp_path / "grid.h5"
    with h5py.File(study, "w") as file:
        file.attrs["kind"] = STUDY_KIND
    no_kind = tmp_path / "plain.h5"
    with h5py.File(no_kind, "w") as file:
        file.create_dataset("x", data=np.zeros(3))
    text = tmp_path / "notes.txt"
    text.write_text("not a result\n")
    truncated = tmp_path / "truncated.h5"
    truncated.write_bytes(result.read_bytes()[:4096])

    assert file_kind(result) == "simulation"
    assert file_kind(str(study)) == STUDY_KIND
    assert [file_kind(path) for path in (no_kind, text, truncated, tmp_path, tmp_path / "missing.h5")] == [None] * 5


def test_dof_and_cable_axes_are_dimension_scales_that_xarray_labels(tmp_path, run, gains):
    """README "Outputs": the time, DOF and cable axes are HDF5 dimension scales, so a netCDF reader labels them."""
    xarray = pytest.importorskip("xarray")
    pytest.importorskip("h5netcdf")
    path = write(tmp_path / "run.h5", run, gains)
    with h5py.File(path, "r") as file:
        assert [scale.name for scale in file["pose"].dims[1].values()] == ["/dof"]
        assert [scale.name for scale in file["motor/torque"].dims[1].values()] == ["/cable_number"]
        assert [scale.name for scale in file["cable/tension"].dims[0].values()] == ["/time"]
    with xarray.open_dataset(path, engine="h5netcdf", phony_dims="access") as dataset:
        pose = dataset["pose"]
        assert pose.dims == ("time", "dof")
        assert list(pose["dof"].values) == list(run.monitors.dof_names)
        np.testing.assert_array_equal(pose.values, run.recording.pose)
        np.testing.assert_array_equal(dataset["cable_number"].values, np.arange(1, MOTOR_COUNT + 1))
    with xarray.open_dataset(path, engine="h5netcdf", group="motor", phony_dims="access") as motor:
        np.testing.assert_array_equal(motor["torque"].values, run.recording.motor_torque)
