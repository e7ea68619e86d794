"""`cablebot tune`: the best is never worse than the start, the best scenario reproduces its DLCC, the same seed
gives the same search, `--resume` serves recorded evaluations instead of recomputing them, an evaluation that
cannot run is a DLCC of 0, and bad tune files exit 2 naming the field.

Searches here are tiny (a 4 s point-to-point move with the exact DLCC, 2 generations of 4) so that the file runs
in well under a minute on two cores; the library-level tests share one LocalCluster (`cluster_address`).
"""

from __future__ import annotations

import math
from pathlib import Path

import h5py
import numpy as np
import pytest
from typer.testing import CliRunner

from cablebot_cli.cli import app
from cablebot_cli.dlcc import find_dlcc
from cablebot_cli.scenario import load_scenario
from cablebot_cli.studies.tune import STATUS_ERROR, evaluate, run_tune, search
from cablebot_cli.studies.tune_description import Secondary, read_tune
from cablebot_cli.studies.tune_file import (
    EvaluationRecord,
    best_scenario_path,
    csv_path,
    read_tune_file,
    record_path,
)

from conftest import EQ24_DAMPING, EQ24_STIFFNESS, assert_alias_bomb_refused, decoupled_error

REPOSITORY = Path(__file__).resolve().parents[1]
P2P = REPOSITORY / "scenarios" / "icasbot_p2p_eq24_dlcc.yaml"
CIRCLE = REPOSITORY / "scenarios" / "icasbot_circle_dlcc.yaml"
runner = CliRunner()

SMALL_TUNE = f"""\
name: small
base: {P2P}
set: {{dlcc.method: exact, trajectory.duration: 4.0}}
parameters:
  - {{name: q1_z, fields: [controller.gains.position_weight.2], bounds: [1.0, 1000.0], scale: log}}
  - {{name: q2_z, fields: [controller.gains.velocity_weight.2], bounds: [1.0, 1000.0], scale: log}}
budget: {{evaluations: 10}}
optimizer: {{popsize: 2}}
seed: 1
"""
"""Start: Eq. 24 (q_z = 700, 500), whose DLCC on this 4 s move is 2.918 kg, bound at t = 0."""


@pytest.fixture(scope="module")
def small_tune_file(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("tune") / "small.yaml"
    path.write_text(SMALL_TUNE, encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def finished(small_tune_file, cluster_address):
    """One uninterrupted small search, written to disk."""
    tuning = read_tune(small_tune_file)
    report = run_tune(tuning, small_tune_file.parent / "out" / "small.tune.h5", scheduler=cluster_address)
    return tuning, report


def test_the_best_is_never_worse_than_the_start_and_beats_eq24(finished):
    tuning, report = finished
    result = report.result
    assert result.start.values == (700.0, 500.0)  # the base scenario's own values, not a rounded log10
    assert result.start.dlcc == pytest.approx(2.918, abs=0.001)  # docs/model.md §7 check 12
    assert all(result.best.dlcc >= evaluation.dlcc for _, evaluation in result.evaluations)
    assert result.best.dlcc > result.start.dlcc + 0.3  # even two generations find a gentler z loop
    # The start, then 2 generations of max(5, popsize 2 × 2 parameters) members (fewer when a trial repeats one).
    assert [generation for generation, _ in result.evaluations[:2]] == [-1, 0] and len(result.evaluations) <= 11
    assert {generation for generation, _ in result.evaluations} == {-1, 0, 1}


def test_the_file_holds_every_evaluation_and_the_best_scenario_reproduces_it(finished):
    tuning, report = finished
    stored = read_tune_file(report.tune_path)
    assert stored["attrs"]["best_dlcc"] == report.result.best.dlcc
    assert stored["attrs"]["start_dlcc"] == report.result.start.dlcc
    assert list(stored["evaluations"]["DLCC"]) == [evaluation.dlcc for _, evaluation in report.result.evaluations]
    assert tuple(stored["parameters"]["best"]) == report.result.best.values
    assert set(stored["evaluations"]["binding constraint"]) <= {"torque_limit", "error_bound", "none"}
    assert csv_path(report.tune_path).read_text().startswith("evaluation,generation,q1_z,q2_z,DLCC [kg]")
    assert not record_path(report.tune_path).exists()  # removed once the set is written
    again = find_dlcc(load_scenario(best_scenario_path(report.tune_path)))
    assert again.capacity == report.result.best.dlcc  # bit for bit: every batch element is independent


def test_resume_serves_recorded_evaluations_and_follows_the_same_path(finished, small_tune_file, cluster_address):
    tuning, report = finished
    target = small_tune_file.parent / "resumed" / "small.tune.h5"
    record = EvaluationRecord(record_path(target), tuning.fingerprint())

    class Interrupted(Exception):
        pass

    def append_then_stop(evaluations):
        record.append(evaluations)
        if len(record.read()) >= 4:
            raise Interrupted

    with pytest.raises(Interrupted):
        search(tuning, {}, append_then_stop, scheduler=cluster_address)
    recorded = record.read()
    assert len(recorded) == 4
    refused = runner.invoke(app, ["tune", str(small_tune_file), "-o", str(target), "-q"])
    assert refused.exit_code == 2 and "--resume" in refused.output
    resumed = run_tune(tuning, target, scheduler=cluster_address, resume=True).result
    assert resumed.reused == 4 and resumed.computed == len(resumed.evaluations) - 4
    served = [evaluation for _, evaluation in resumed.evaluations if evaluation.key in recorded]
    assert served == [recorded[evaluation.key] for evaluation in served]  # wall times too: not recomputed
    same_seed = [(generation, evaluation.key, evaluation.dlcc) for generation, evaluation in report.result.evaluations]
    assert [(generation, evaluation.key, evaluation.dlcc) for generation, evaluation in resumed.evaluations] == same_seed
    assert resumed.best.dlcc == report.result.best.dlcc


def test_an_interrupted_search_says_how_to_finish_it_in_its_output(small_tune_file, tmp_path, monkeypatch):
    target = tmp_path / "small.tune.h5"

    def interrupted(*arguments, **options):
        raise KeyboardInterrupt

    monkeypatch.setattr("cablebot_cli.studies.tune.run_tune", interrupted)
    result = runner.invoke(app, ["tune", str(small_tune_file), "-o", str(target), "-q"])

    assert result.exit_code == 130
    again = f"cablebot tune {small_tune_file} -o {target} --resume"
    assert result.output.endswith(f"the finished evaluations are kept; run again with: {again}\n"), result.output


def test_gains_the_model_cannot_run_are_an_evaluation_of_dlcc_zero():
    # smc law from (k_p, k_d) = (1, 0.1): complex Eq. 20 roots, refused when the scenario is prepared.
    scenario = load_scenario(CIRCLE)
    overrides = ["controller.gains={design: linear, stiffness: 1.0, damping: 0.1}"]
    evaluation = evaluate(scenario.to_yaml(), overrides, (1.0,), "k", None)
    assert evaluation.outcome == STATUS_ERROR and evaluation.dlcc == 0.0 and "Eq. 20" in evaluation.message


def test_the_secondary_figure_adds_to_the_cost():
    scenario = load_scenario(P2P, ["dlcc.method=exact", "trajectory.duration=4.0"])
    secondary = Secondary(figure="rms_position_error", payload=1.0, weight=10.0)
    evaluation = evaluate(scenario.to_yaml(), [], (700.0,), "k", secondary)
    # With the payload known each DOF follows ë + k_d ė + k_p e = 0 (check 15, Eq. 24's gains): the RMS of ‖e_xyz‖
    # over the 4001 steps of 4 s, from the closed form (within 1e-6 m of the RK4 path: rel 1e-5 of a 0.117 m RMS).
    time = np.arange(4001) * 1e-3
    error = decoupled_error(time, np.array([0.05, 0.0, 0.35]), EQ24_STIFFNESS, EQ24_DAMPING)
    expected = math.sqrt(np.mean(np.sum(error**2, axis=1)))
    assert evaluation.secondary == pytest.approx(expected, rel=1e-5)
    assert evaluation.cost == pytest.approx(-evaluation.dlcc + 10.0 * evaluation.secondary, rel=1e-12)


@pytest.mark.parametrize(
    ("change", "expected"),
    [
        (("bounds: [1.0, 1000.0], scale: log}}\n  - {{name: q2_z", "bounds: [1000.0, 1.0], scale: log}}\n  - {{name: q2_z"),
         "parameters[0].bounds: expected finite values with low < high"),
        (("position_weight.2], bounds: [1.0, 1000.0], scale: log", "position_weight.2], bounds: [-1.0, 1000.0], scale: log"),
         "parameters[0].bounds: a log scale needs bounds > 0"),
        (("controller.gains.position_weight.2]", "controller.gains.position_wieght.2]"),
         "bad.yaml:5: parameters.0 (q1_z): field controller.gains.position_wieght.2: unknown key 'position_wieght'; did "
         "you mean 'position_weight'? valid keys here: design, position_weight, velocity_weight, input_weight"),
        (("controller.gains.position_weight.2]", "controller.gains.position_weight.2, controller.gains.position_weight.0]"),
         "bad.yaml:5: parameters.0 (q1_z): tied fields start from different values"),
        (("bounds: [1.0, 1000.0], scale: log}}\n  - {{name: q2_z", "bounds: [1.0, 100.0], scale: log}}\n  - {{name: q2_z"),
         "bad.yaml:5: parameters.0 (q1_z): bounds: the start value 700 (field controller.gains.position_weight.2) is outside"),
        (("budget: {{evaluations: 10}}", "budget: {{}}"), "budget: give evaluations, wall_time or both"),
        (("optimizer: {{popsize: 2}}", "optimizer: {{popsize: 2, speed: 3}}"), "optimizer.speed: unknown key 'speed'"),
        (("budget:", "budgte:"), "bad.yaml:7: budgte: unknown key 'budgte'; did you mean 'budget'? valid keys here: name,"),
        (("seed: 1", "seed: -1"), "bad.yaml:9: seed: expected a number greater than or equal to 0, found -1"),
        (("[1.0, 1000.0], scale: log}}\n  - {{name: q2_z", "[1.0], scale: log}}\n  - {{name: q2_z"),
         "bad.yaml:5: parameters[0].bounds: expected exactly 2 values [low, high], got 1"),
        (("optimizer: {{popsize: 2}}", "optimizer: {{popsize: 2, mutation: 2.5}}"),
         "bad.yaml:8: optimizer.mutation: expected a number less than 2, found 2.5"),
        (("optimizer: {{popsize: 2}}", "optimizer: {{popsize: 2, mutation: [0.5, .inf]}}"),
         "bad.yaml:8: optimizer.mutation[1]: expected a finite number, found inf"),
        (("optimizer: {{popsize: 2}}", "optimizer: {{popsize: 2, mutation: [1.0, 0.5]}}"),
         "bad.yaml:8: optimizer.mutation: expected [low, high] with low <= high, found [1.0, 0.5]"),
        (("optimizer: {{popsize: 2}}", "optimizer: {{popsize: 2, tol: .inf}}"),
         "bad.yaml:8: optimizer.tol: expected a finite number, found inf"),
        (("budget: {{evaluations: 10}}", "budget: {{evaluations: 4}}"),
         "bad.yaml:7: budget.evaluations: 4 evaluations do not fill one generation of 5 members (max(5, popsize 2 × 2 "
         "parameters)); give at least 5 (the start gains are one more evaluation, on top of the budget)"),
        (("budget: {{evaluations: 10}}", "budget: {{wall_time: .inf}}"),
         "bad.yaml:7: budget.wall_time: expected a finite number, found inf"),
        (("dlcc.method: exact, ", "dlcc.method: exact, payload.mass: .nan, "),
         "bad.yaml:3: set.payload.mass: nan is not finite (NaN and inf are not allowed as scenario values)"),
    ],
)
def test_a_bad_tune_file_exits_2_naming_the_field(tmp_path, change, expected):
    old, new = (text.replace("{{", "{").replace("}}", "}") for text in change)
    assert old in SMALL_TUNE
    path = tmp_path / "bad.yaml"
    path.write_text(SMALL_TUNE.replace(old, new), encoding="utf-8")
    output = tmp_path / "out" / "bad.tune.h5"
    result = runner.invoke(app, ["tune", str(path), "-o", str(output), "-q"])
    assert result.exit_code == 2, result.output
    message = " ".join(result.output.split())
    assert str(path) in message and expected in message, message
    assert not output.parent.exists()


@pytest.mark.parametrize(
    ("field", "expected"),
    [
        ("controller.gains.position_weight.2.1",
         "controller.gains.position_weight.2 is 700.0, which has no key '1'"),
        ("controller.gains.input_weight.2",
         "controller.gains.input_weight is one number (0.1) for all its entries (one per DOF, motor or cable), so it has "
         "no entry .2: search the whole field controller.gains.input_weight, or give one value per entry in set:"),
        ("controller.law", "expected a number in the base scenario, found 'lqr' (a string)"),
        ("controler.gains.position_weight.2", "unknown key 'controler'; did you mean 'controller'?"),
        ("controller.gains.position_weight.9",
         "expected an index 0..5 into controller.gains.position_weight (a list of 6 items), found '9'"),
        ("dlcc.step", "expected a number in the base scenario, found null (give the field a value in set:)"),
    ],
    ids=["inside a number", "per-DOF entry of one number", "string field", "unknown section", "index out of range",
         "null field"],
)
def test_a_field_that_is_not_a_number_says_what_it_is(tmp_path, field, expected):
    path = tmp_path / "bad.yaml"
    path.write_text(SMALL_TUNE.replace("controller.gains.position_weight.2]", f"{field}]"), encoding="utf-8")
    output = tmp_path / "out" / "bad.tune.h5"

    result = runner.invoke(app, ["tune", str(path), "-o", str(output), "-q"])

    message = " ".join(result.output.split())
    assert result.exit_code == 2 and f"bad.yaml:5: parameters.0 (q1_z): field {field}: {expected}" in message, message
    assert ("per entry" in message) == ("input_weight" in field)  # the per-DOF hint only where it applies
    assert not output.parent.exists()


def test_an_unknown_field_is_named_with_the_closest_valid_key(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(SMALL_TUNE.replace(str(P2P), str(CIRCLE)).replace(
        "  - {name: q1_z, fields: [controller.gains.position_weight.2], bounds: [1.0, 1000.0], scale: log}\n"
        "  - {name: q2_z, fields: [controller.gains.velocity_weight.2], bounds: [1.0, 1000.0], scale: log}\n",
        "  - {fields: [controller.gains.sliding_slop], bounds: [1.0, 100.0]}\n"), encoding="utf-8")
    output = tmp_path / "out" / "bad.tune.h5"

    result = runner.invoke(app, ["tune", str(path), "-o", str(output), "-q"])

    message = " ".join(result.output.split())
    assert result.exit_code == 2, message
    assert message == (
        f"error: {path}:5: parameters.0 (controller.gains.sliding_slop): field controller.gains.sliding_slop: unknown "
        "key 'sliding_slop'; did you mean 'sliding_slope'? valid keys here: design, sliding_slope, switching_gain"
    ), message
    assert not output.parent.exists()


def test_an_alias_bomb_in_a_tune_file_is_refused_before_it_expands(tmp_path):
    assert_alias_bomb_refused(tmp_path, "tune")


def test_a_bound_the_schema_refuses_exits_2_naming_the_parameter(tmp_path):
    text = SMALL_TUNE.replace("bounds: [1.0, 1000.0], scale: log}\n  - {name: q2_z", "bounds: [-5.0, 1000.0]}\n  - {name: q2_z")
    assert text != SMALL_TUNE
    path = tmp_path / "bad.yaml"
    path.write_text(text, encoding="utf-8")
    result = runner.invoke(app, ["tune", str(path), "-o", str(tmp_path / "bad.tune.h5"), "-q"])
    message = " ".join(result.output.split())
    assert result.exit_code == 2 and "parameters.0 (q1_z): bounds: -5 is not a valid value" in message, message
    assert "position_weight" in message


@pytest.mark.parametrize("study", sorted(path.name for path in (REPOSITORY / "studies").glob("*_tune.yaml")))
def test_every_shipped_tuning_study_is_valid_and_says_what_it_reproduces(study):
    tuning = read_tune(REPOSITORY / "studies" / study)
    assert tuning.text.startswith("# ") and "Reproduces:" in tuning.text
    assert tuning.description.budget.evaluations is not None  # a reproducible stop, not a wall-time one


def test_a_sweep_file_and_a_tune_file_are_told_apart(tmp_path):
    swept = runner.invoke(app, ["sweep", str(REPOSITORY / "studies" / "p2p_eq24_tune.yaml"), "-o", str(tmp_path / "s.h5")])
    assert swept.exit_code == 2 and "run it with cablebot tune" in swept.output, swept.output
    tuned = runner.invoke(app, ["tune", str(REPOSITORY / "studies" / "p2p_gain_qz.yaml"), "-o", str(tmp_path / "t.h5")])
    assert tuned.exit_code == 2 and "run it with cablebot sweep" in tuned.output, tuned.output


def test_a_base_scenario_without_a_dlcc_section_exits_2(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(SMALL_TUNE.replace(str(P2P), str(REPOSITORY / "scenarios" / "icasbot_p2p.yaml"))
                    .replace("dlcc.method: exact, ", ""), encoding="utf-8")
    result = runner.invoke(app, ["tune", str(path), "-o", str(tmp_path / "bad.tune.h5"), "-q"])
    assert result.exit_code == 2 and "no dlcc section" in result.output, result.output


def test_plot_draws_the_convergence_and_the_dlcc_over_the_parameters(finished, tmp_path):
    pytest.importorskip("matplotlib")
    _, report = finished
    result = runner.invoke(app, ["plot", str(report.tune_path), "-o", str(tmp_path / "figures"), "-q"])
    assert result.exit_code == 0, result.output
    assert sorted(path.name for path in (tmp_path / "figures").iterdir()) == ["convergence.png", "dlcc_over_parameters.png"]
    with h5py.File(report.tune_path) as file:
        assert file.attrs["kind"] == "tune" and not math.isnan(file.attrs["best_dlcc"])
