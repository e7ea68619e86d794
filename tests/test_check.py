"""`cablebot check` (regression runs against baselines) and the reproducibility it relies on.

The scenarios are short copies of the shipped circle (0.5 s at dt = 2 ms) in `tmp_path`, with their baselines in
a temporary directory, so the whole file runs in seconds. `jobs.dlcc_figures` is replaced by a stand-in where a
scenario has a `dlcc:` section, so these tests do not depend on the DLCC search itself.
"""

import itertools
import math
import re
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from cablebot_cli import jobs
from cablebot_cli.cli import app
from cablebot_cli.regression import BaselineFigure, Tolerance, baseline_path, default_tolerance, read_baseline
from cablebot_cli.results import read_result
from cablebot_cli.summary import SummaryRow
from cablebot_cli.scenario import load_scenario

runner = CliRunner()

SHIPPED_CIRCLE = Path(__file__).resolve().parents[1] / "scenarios" / "icasbot_circle.yaml"
PERTURBED_FIGURE = "max cond(S_j)"


def check(*arguments: object):
    """Run `cablebot check ARGUMENTS` in this process."""
    return runner.invoke(app, ["check", *map(str, arguments)])


def write_short_circle(directory, stem="icasbot_circle", **changes):
    """A copy of the shipped circle lasting 0.5 s at dt = 2 ms, as `directory/<stem>.yaml`; `changes` are
    further top-level sections. Its radius shrinks with the square of the duration, so the accelerations (and a
    cable's tension, which must stay positive) are those of the shipped circle."""
    scenario = yaml.safe_load(SHIPPED_CIRCLE.read_text(encoding="utf-8"))
    scenario["trajectory"]["duration"] = 0.5
    scenario["trajectory"]["radius"] *= (0.5 / 8.0) ** 2
    scenario["simulation"]["time_step"] = 0.002
    scenario.update(changes)
    directory.mkdir(parents=True, exist_ok=True)
    path = directory / f"{stem}.yaml"
    path.write_text(yaml.safe_dump(scenario, sort_keys=False), encoding="utf-8")
    return path


def edit_baseline(path, edit):
    """Load a baseline file as YAML, let `edit(document)` change it, write it back."""
    document = yaml.safe_load(path.read_text(encoding="utf-8"))
    edit(document)
    path.write_text(yaml.safe_dump(document, sort_keys=False), encoding="utf-8")


def scale_value(command, figure, factor):
    """An `edit_baseline` edit multiplying one figure's value by `factor`."""

    def edit(document):
        document[command][figure]["value"] *= factor

    return edit


@pytest.fixture
def scenario(tmp_path):
    return write_short_circle(tmp_path / "scenarios")


@pytest.fixture
def baselines(tmp_path, scenario):
    """The baseline directory, holding the baseline of `scenario` written by `check --update`."""
    directory = tmp_path / "reference"
    result = check("--update", "--baseline", directory, "--jobs", 1, scenario)
    assert result.exit_code == 0, result.output
    return directory


def test_update_creates_the_baseline_of_every_figure_but_wall_time(tmp_path, scenario):
    directory = tmp_path / "reference"
    result = check("--update", "--baseline", directory, "--jobs", 1, scenario)
    assert result.exit_code == 0, result.output
    path = baseline_path(scenario, directory)
    assert f"{path}: created" in result.stdout
    assert list(directory.iterdir()) == [path]  # written through a temporary file, renamed
    expected = {row.quantity: row for row in jobs.simulation_figures(load_scenario(scenario))}
    written = read_baseline(path)
    assert list(written) == ["simulate"]
    assert written["simulate"].keys() == expected.keys()
    assert written["simulate"]["max position error"] == BaselineFigure(
        expected["max position error"].value, "m", Tolerance(absolute=1e-9, relative=1e-6)
    )
    assert written["simulate"]["status"] == BaselineFigure("completed", "", None)


def test_check_passes_against_a_fresh_baseline(baselines, scenario):
    result = check("--baseline", baselines, "--jobs", 1, scenario)
    assert result.exit_code == 0, result.output
    lines = result.stdout.splitlines()
    header = ["scenario", "command", "figure", "baseline", "now", "difference", "tolerance", "verdict"]
    assert lines[0].split() == header
    figures = len(read_baseline(baseline_path(scenario, baselines))["simulate"])
    assert lines[-1] == f"{figures} passed, 0 failed"
    assert "[1/1] icasbot_circle: simulate in" in result.stderr


def test_a_figure_moved_beyond_its_tolerance_fails_with_exit_code_3(baselines, scenario):
    edit_baseline(baseline_path(scenario, baselines), scale_value("simulate", PERTURBED_FIGURE, 1 + 1e-4))
    result = check("--baseline", baselines, "--jobs", 1, scenario)
    assert result.exit_code == 3, result.output
    *_, failure, summary = result.stdout.splitlines()
    assert failure.startswith(f"REGRESSED icasbot_circle simulate '{PERTURBED_FIGURE}': moved beyond its tolerance")
    assert summary.endswith(" passed, 1 failed")
    (row,) = [line for line in result.stdout.splitlines() if line.startswith("icasbot_circle") and "REGRESSED" in line]
    assert PERTURBED_FIGURE in row


def test_a_figure_moved_within_its_tolerance_passes(baselines, scenario):
    edit_baseline(baseline_path(scenario, baselines), scale_value("simulate", PERTURBED_FIGURE, 1 + 1e-7))
    result = check("--baseline", baselines, "--jobs", 1, scenario)
    assert result.exit_code == 0, result.output


def test_quiet_prints_no_progress(baselines, scenario):
    result = check("--baseline", baselines, "--jobs", 1, "--quiet", scenario)
    assert result.exit_code == 0, result.output
    assert result.stderr == ""


@pytest.mark.parametrize(
    "edit, verdict",
    [
        (lambda document: document["simulate"].pop("status"), "new"),
        (lambda document: document["simulate"].update(gone={"value": 1.0, "unit": "m"}), "missing"),
        (lambda document: document["simulate"]["end time"].update(unit="ms"), "REGRESSED"),
        (lambda document: document["simulate"]["status"].update(value="torque_limit"), "REGRESSED"),
    ],
    ids=["figure not in the baseline", "figure not computed now", "unit changed", "text changed"],
)
def test_a_figure_on_one_side_only_or_changed_in_kind_fails(baselines, scenario, edit, verdict):
    edit_baseline(baseline_path(scenario, baselines), edit)
    result = check("--baseline", baselines, "--jobs", 1, scenario)
    assert result.exit_code == 3, result.output
    assert result.stdout.splitlines()[-2].startswith(f"{verdict} icasbot_circle simulate ")


def test_update_makes_a_failing_check_pass_reports_the_change_and_keeps_tolerances(baselines, scenario):
    path = baseline_path(scenario, baselines)

    def loosen_and_perturb(document):
        document["simulate"]["RMS position error"].update(rel=1e-3, abs=0.0)
        document["simulate"][PERTURBED_FIGURE]["value"] *= 1 + 1e-4

    edit_baseline(path, loosen_and_perturb)
    assert check("--baseline", baselines, "--jobs", 1, scenario).exit_code == 3
    result = check("--update", "--baseline", baselines, "--jobs", 1, scenario)
    assert result.exit_code == 0, result.output
    assert result.stdout.splitlines()[0] == f"{path}: 1 figure changed"
    assert result.stdout.splitlines()[1].startswith(f"  simulate '{PERTURBED_FIGURE}': ")
    assert result.stdout.splitlines()[1].endswith("beyond tolerance)")
    assert read_baseline(path)["simulate"]["RMS position error"].tolerance == Tolerance(absolute=0.0, relative=1e-3)
    assert check("--baseline", baselines, "--jobs", 1, scenario).exit_code == 0
    again = check("--update", "--baseline", baselines, "--jobs", 1, scenario)
    assert again.stdout == f"{path}: unchanged\n"


def test_a_scenario_without_a_baseline_is_an_input_error(tmp_path, scenario):
    result = check("--baseline", tmp_path / "reference", "--jobs", 1, scenario)
    assert result.exit_code == 2, result.output
    expected = tmp_path / "reference" / "icasbot_circle.yaml"
    assert result.stderr.startswith(f"error: no baseline for {scenario} (expected {expected}); ")
    assert f"create it with `cablebot check --update --baseline {tmp_path / 'reference'} {scenario}`" in result.stderr


def test_the_hint_for_missing_baselines_writes_where_the_check_reads(tmp_path, scenario, monkeypatch):
    monkeypatch.chdir(tmp_path)  # the default baseline directory, results/reference, is empty here
    other = write_short_circle(tmp_path / "scenarios", "other_circle")

    one = check("--jobs", 1, scenario)
    both = check("--baseline", "elsewhere", "--jobs", 1, scenario, other)

    assert one.exit_code == 2, one.output
    assert one.stderr.startswith(f"error: no baseline for {scenario} (expected results/reference/icasbot_circle.yaml); ")
    assert f"create it with `cablebot check --update {scenario}`" in one.stderr
    assert both.exit_code == 2, both.output
    assert "error: no baseline in elsewhere for 2 scenarios" in both.stderr
    assert "create them with `cablebot check --update --baseline elsewhere SCENARIO ...`" in both.stderr


def test_a_baseline_without_a_scenario_is_an_input_error(tmp_path, baselines, monkeypatch):
    (baselines / "renamed_away.yaml").write_text("simulate: {}\n", encoding="utf-8")
    monkeypatch.chdir(tmp_path)  # the default scenarios: every scenarios/*.yaml
    result = check("--baseline", "reference", "--jobs", 1)
    assert result.exit_code == 2, result.output
    assert "error: baseline with no scenario: reference/renamed_away.yaml" in result.stderr


@pytest.mark.parametrize(
    "text, problem",
    [
        ("simulate: {status: [completed\n", "invalid YAML"),
        ("- simulate\n", "expected a mapping of command (simulate, dlcc) to figures, found ['simulate'] (a list)"),
        ("simulat: {}\n", "unknown command 'simulat'; expected simulate or dlcc"),
        ("simulate: {status: {value: completed}}\n", "simulate.status: missing key 'unit'"),
        ("simulate: {end time: {value: 8.0, unit: s, abs: loose}}\n",
         "simulate.end time.abs: expected a number >= 0, found 'loose' (a str)"),
        ("simulate: {end time: {value: [8.0], unit: s}}\n", "simulate.end time.value: expected a number, text or"),
    ],
    ids=["bad YAML", "not a mapping", "unknown command", "missing key", "wrong tolerance type", "wrong value type"],
)
def test_a_malformed_baseline_is_an_input_error_naming_the_file(baselines, scenario, text, problem):
    path = baseline_path(scenario, baselines)
    path.write_text(text, encoding="utf-8")
    result = check("--baseline", baselines, "--jobs", 1, scenario)
    assert result.exit_code == 2, result.output
    assert re.match(rf"error: {re.escape(str(path))}(:\d+)?: malformed baseline", result.stderr), result.stderr
    assert problem in result.stderr


_wall_clock = itertools.count(1)


def fake_dlcc_figures(scenario):
    """A stand-in for `jobs.dlcc_figures`: fixed figures, and a wall time that differs on every call."""
    return [
        SummaryRow("DLCC", 2.918, "kg"),
        SummaryRow("outcome", "found", ""),
        SummaryRow("capacity when infeasible", math.nan, "kg"),
        SummaryRow("runs", 12, ""),
        SummaryRow("wall time", float(next(_wall_clock)), "s"),
    ]


def test_a_scenario_with_a_dlcc_section_is_checked_as_dlcc_too_without_its_wall_time(tmp_path, monkeypatch):
    monkeypatch.setattr(jobs, "dlcc_figures", fake_dlcc_figures, raising=False)
    scenario = write_short_circle(tmp_path / "scenarios", dlcc={"method": "bisect"})
    directory = tmp_path / "reference"
    assert check("--update", "--baseline", directory, "--jobs", 1, scenario).exit_code == 0
    dlcc = read_baseline(baseline_path(scenario, directory))["dlcc"]
    assert list(dlcc) == ["DLCC", "outcome", "capacity when infeasible", "runs"]
    assert dlcc["runs"] == BaselineFigure(12, "", None)
    assert dlcc["DLCC"].tolerance == Tolerance(absolute=1e-8, relative=1e-6)
    result = check("--baseline", directory, "--jobs", 1, scenario)
    assert result.exit_code == 0, result.output
    assert "wall time" not in result.stdout
    assert "[1/1] icasbot_circle: simulate, dlcc in" in result.stderr


def test_two_jobs_check_scenarios_in_parallel_and_report_them_in_order(tmp_path):
    directory = tmp_path / "scenarios"
    paths = [write_short_circle(directory, stem) for stem in ("b_circle", "a_circle")]
    assert check("--update", "--baseline", tmp_path / "reference", "--jobs", 1, *paths).exit_code == 0
    result = check("--baseline", tmp_path / "reference", "--jobs", 2, *paths)
    assert result.exit_code == 0, result.output
    scenarios_in_table = [line.split()[0] for line in result.stdout.splitlines()[1:-2]]
    assert scenarios_in_table == sorted(scenarios_in_table)
    assert set(scenarios_in_table) == {"a_circle", "b_circle"}


@pytest.mark.parametrize(
    "baseline, now, holds",
    [
        (1.0, 1.0 + 0.9e-6, True),
        (1.0, 1.0 + 1.1e-6, False),
        (1e-12, 5e-10, True),  # near zero, the absolute floor decides
        (1e-12, 2e-9, False),
        (math.nan, math.nan, True),
        (math.nan, 1.0, False),
        (math.inf, math.inf, True),
        (math.inf, -math.inf, False),
    ],
)
def test_tolerance_is_the_larger_of_absolute_and_relative(baseline, now, holds):
    assert Tolerance(absolute=1e-9, relative=1e-6).allows(baseline, now) is holds


def test_default_tolerances_are_relative_with_a_floor_per_unit_and_none_for_exact_figures():
    assert default_tolerance(0.02, "m") == Tolerance(absolute=1e-9, relative=1e-6)
    assert default_tolerance(30.0, "N") == Tolerance(absolute=1e-6, relative=1e-6)
    assert default_tolerance(1.0, "furlong") == Tolerance(absolute=1e-8, relative=1e-6)
    assert default_tolerance("completed", "") is None
    assert default_tolerance(True, "") is None
    assert default_tolerance(12, "") is None


def test_exact_figures_compare_type_and_value():
    assert BaselineFigure(True, "", None).holds(True, "")
    assert not BaselineFigure(True, "", None).holds(1, "")
    assert BaselineFigure(12, "", None).holds(12, "")
    assert BaselineFigure(math.nan, "kg", None).holds(math.nan, "kg")


def test_the_same_scenario_gives_bitwise_identical_figures():
    scenario = load_scenario(SHIPPED_CIRCLE, ["trajectory.duration=1.0"])
    first, second = jobs.simulation_figures(scenario), jobs.simulation_figures(scenario)
    assert [(row.quantity, repr(row.value), row.unit) for row in first] == [
        (row.quantity, repr(row.value), row.unit) for row in second
    ]


def test_a_simulation_result_file_records_the_versions_of_the_numerical_software(tmp_path):
    scenario = load_scenario(SHIPPED_CIRCLE, ["trajectory.duration=0.5", "simulation.time_step=0.002"])
    attributes = read_result(jobs.simulate_to_file(scenario, tmp_path / "run.h5").result_path).attrs
    for package in ("python", "numpy", "scipy", "control", "numba"):
        assert attributes[f"version_{package}"] not in ("", "not installed")
