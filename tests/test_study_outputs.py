"""Where a study (`cablebot sweep`, `cablebot tune`) writes, and what it refuses before it computes anything: output
names that collide or name an input, a second writer of the same output, a scheduler that is not there, a point
too large for the machine, and partial results that are damaged or numbered with gaps."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from cablebot_cli.cli import app
from cablebot_cli.studies.description import read_sweep
from cablebot_cli.studies.executor import PointResult
from cablebot_cli.studies.study_file import PartWriter, parts_directory, read_parts
from cablebot_cli.summary import SummaryRow
from cablebot_cli.writer_lock import exclusive_writer, lock_path

from conftest import REPOSITORY

runner = CliRunner()
CIRCLE = REPOSITORY / "scenarios" / "icasbot_circle.yaml"
SWEEP = f"""\
name: outputs
base: {CIRCLE}
set: {{simulation.duration: 0.2}}
grid:
  - {{field: payload.mass, values: [0, 1]}}
"""
TUNE = REPOSITORY / "studies" / "circle_e010_tune.yaml"


@pytest.fixture
def sweep_file(tmp_path: Path) -> Path:
    path = tmp_path / "sweep.yaml"
    path.write_text(SWEEP, encoding="utf-8")
    return path


def files_in(directory: Path) -> set[str]:
    return {path.name for path in directory.iterdir()}


def test_an_output_named_like_its_csv_twin_is_refused_before_anything_runs(sweep_file, tmp_path):
    """`-o study.csv` made the study file and its CSV one file: the CSV replaced the study, and exit 0."""
    result = runner.invoke(app, ["sweep", str(sweep_file), "-o", str(tmp_path / "study.csv"), "-q"])
    assert result.exit_code == 2, result.output
    assert "study.csv" in result.output and "ending in .h5" in result.output
    assert files_in(tmp_path) == {"sweep.yaml"}


def test_an_output_that_is_the_sweep_file_itself_is_refused_even_with_force(sweep_file, tmp_path):
    result = runner.invoke(app, ["sweep", str(sweep_file), "-o", str(sweep_file), "--force", "-q"])
    assert result.exit_code == 2 and "overwrite the input file" in result.output
    assert sweep_file.read_text(encoding="utf-8") == SWEEP


def test_a_tune_output_that_is_its_base_scenario_is_refused(tmp_path):
    """The tune writes <stem>.best.yaml beside its file: `-o icasbot_circle_dlcc.best.h5` style names are fine, but
    naming the output after the base scenario's own YAML would replace it."""
    tune_text = TUNE.read_text(encoding="utf-8")
    base_name = next(line.split(":", 1)[1].split("#")[0].strip() for line in tune_text.splitlines()
                     if line.startswith("base:"))
    base = (TUNE.parent / base_name).resolve()
    copied_base = tmp_path / "base.yaml"
    copied_base.write_text(base.read_text(encoding="utf-8"), encoding="utf-8")
    tune_file = tmp_path / "tune.yaml"
    tune_file.write_text(tune_text.replace(f"base: {base_name}", "base: base.yaml"), encoding="utf-8")
    before = copied_base.read_bytes()
    # `-o base.best.h5` would be harmless; `-o base.yaml` makes the study file the base scenario.
    result = runner.invoke(app, ["tune", str(tune_file), "-o", str(copied_base), "--force", "-q"])
    assert result.exit_code == 2 and "overwrite the input file" in result.output, result.output
    assert copied_base.read_bytes() == before


def test_a_second_writer_of_the_same_output_is_refused_at_its_start(sweep_file, tmp_path):
    """Two sweeps to one output both failed halfway (each refusing the other's part files); now the second is
    refused before it computes, and the lock file goes with the first."""
    output = tmp_path / "shared.h5"
    with exclusive_writer(output, command="sweep"):
        assert lock_path(output).exists()
        result = runner.invoke(app, ["sweep", str(sweep_file), "-o", str(output), "-q"])
    assert result.exit_code == 2, result.output
    assert "another `cablebot sweep` is writing this output" in result.output
    assert not output.exists() and not parts_directory(output).exists() and not lock_path(output).exists()

    done = runner.invoke(app, ["sweep", str(sweep_file), "-o", str(output), "-q"])
    assert done.exit_code == 0, done.output
    assert files_in(tmp_path) == {"sweep.yaml", "shared.h5", "shared.csv"}


def test_a_lock_left_by_a_killed_writer_is_taken_over(sweep_file, tmp_path):
    output = tmp_path / "after_kill.h5"
    lock_path(output).write_text("", encoding="utf-8")  # what a SIGKILL leaves: the file, no lock on it
    result = runner.invoke(app, ["sweep", str(sweep_file), "-o", str(output), "-q"])
    assert result.exit_code == 0, result.output
    assert output.exists() and not lock_path(output).exists()


def test_the_lock_creates_no_directory_it_does_not_leave_something_in(sweep_file, tmp_path):
    output = tmp_path / "new" / "deeper" / "study.h5"
    result = runner.invoke(app, ["sweep", str(sweep_file), "-o", str(output), "-q", "--scheduler", "bogus"])
    assert result.exit_code == 2
    assert not (tmp_path / "new").exists()


@pytest.mark.parametrize(
    "scheduler, expected",
    [
        ("bogus", "missing port number"),
        ("nothere.json", "no such scheduler file"),
        ("tcp://127.0.0.1:8799x", "cannot connect to a Dask scheduler at tcp://127.0.0.1:8799x"),
        ("not_a_scheduler_file.yaml", "cannot connect to a Dask scheduler at"),
    ],
)
def test_a_scheduler_that_is_not_there_exits_2_naming_the_option(sweep_file, tmp_path, monkeypatch, scheduler, expected):
    monkeypatch.chdir(tmp_path)
    Path("not_a_scheduler_file.yaml").write_text("a: 1\n", encoding="utf-8")
    result = runner.invoke(app, ["sweep", str(sweep_file), "-o", "study.h5", "-q", "--scheduler", scheduler])
    assert result.exit_code == 2, result.output
    assert "--scheduler" in result.output and expected in result.output and "internal error" not in result.output
    assert files_in(tmp_path) == {"sweep.yaml", "not_a_scheduler_file.yaml"}


def test_a_point_too_large_for_the_machine_is_refused_as_simulate_refuses_it(tmp_path):
    """A 200 000 s point (2e8 steps: a 160 GiB reference grid) filled the machine's memory until the kernel killed
    the sweep; `cablebot simulate` refuses the same scenario, and now so does the sweep, naming the point."""
    sweep_file = tmp_path / "long.yaml"
    sweep_file.write_text(SWEEP.replace("0.2}", "200000.0}"), encoding="utf-8")
    result = runner.invoke(app, ["sweep", str(sweep_file), "-o", str(tmp_path / "long.h5"), "-q"])
    assert result.exit_code == 2, result.output
    assert "point 0: simulation.duration" in result.output and "What fits" in result.output
    assert files_in(tmp_path) == {"long.yaml"}


def _result(index: int) -> PointResult:
    return PointResult(index, "completed", "", 0.5, [SummaryRow("max position error", 1e-3 * index, "m")])


def test_new_parts_are_numbered_after_the_highest_one_on_disk(sweep_file, tmp_path):
    """A kill while the parts were removed left part 3 without part 2; numbering by the count of parts then
    wrote part 3 again, refused it, and no --resume could finish."""
    directory = tmp_path / "parts"
    fingerprint = read_sweep(sweep_file).fingerprint()
    writer = PartWriter(directory, fingerprint)
    for index in range(3):
        writer.write([_result(index)])
    (directory / "part-00002.h5").unlink()

    PartWriter(directory, fingerprint).write([_result(7)])

    assert files_in(directory) == {"part-00001.h5", "part-00003.h5", "part-00004.h5"}
    assert sorted(read_parts(directory, fingerprint)) == [0, 2, 7]


def test_a_damaged_part_is_named_with_the_ways_on(sweep_file, tmp_path):
    output = tmp_path / "damaged.h5"
    parts = parts_directory(output)
    PartWriter(parts, read_sweep(sweep_file).fingerprint()).write([_result(0)])
    part = parts / "part-00001.h5"
    part.write_bytes(part.read_bytes()[:100])

    result = runner.invoke(app, ["sweep", str(sweep_file), "-o", str(output), "-q", "--resume"])

    assert result.exit_code == 2 and "internal error" not in result.output, result.output
    assert "part-00001.h5: a file of partial results is damaged" in result.output
    assert "delete it" in result.output and "--force" in result.output and not output.exists()


def test_a_grid_with_random_samples_reads_as_a_dataset_with_a_sample_dimension(tmp_path):
    """It was refused as "a Monte Carlo study has no grid". Every grid point draws the same samples, so the
    table's rows (grid point by grid point, the samples in order) fill (grid axis, sample), and each value of
    the Dataset is the table's value of its point."""
    pytest.importorskip("xarray")
    from cablebot_cli.studies.study_file import read_study
    from cablebot_cli.studies.sweep import run_sweep

    sweep_file = tmp_path / "mixed.yaml"
    sweep_file.write_text(
        SWEEP.replace("payload.mass, values: [0, 1]", "controller.gains.sliding_slope, values: [10, 20]")
        + "random:\n  samples: 3\n  seed: 5\n  fields:\n"
        + "    payload.mass: {distribution: uniform, low: 0.0, high: 2.0}\n",
        encoding="utf-8",
    )
    study = run_sweep(read_sweep(sweep_file), tmp_path / "mixed.h5", workers=1).study_path
    frame = read_study(study)
    dataset = read_study(study, as_dataset=True)

    assert dict(dataset.sizes) == {"controller.gains.sliding_slope": 2, "sample": 3}
    np.testing.assert_array_equal(dataset["payload.mass"].values, frame["payload.mass"].values[:3])
    np.testing.assert_array_equal(dataset["controller.gains.sliding_slope"].values, [10.0, 20.0])
    for point, row in frame.iterrows():
        cell = dataset["max position error"].sel(
            {"controller.gains.sliding_slope": row["controller.gains.sliding_slope"]}
        ).isel(sample=point % 3)
        assert float(cell) == row["max position error"]


def test_an_hdf5_file_given_as_a_sweep_file_or_a_study_of_another_kind_is_named_for_what_it_is(sweep_file, tmp_path):
    """A study file given to `sweep` was "expected UTF-8 text, found an undecodable byte at offset 0", and a
    simulation file given to read_study "not a cablebot study file of layout_version 1"."""
    from cablebot_cli.errors import InputError
    from cablebot_cli.studies.study_file import read_study

    simulation = tmp_path / "run.h5"
    simulated = runner.invoke(app, ["simulate", str(CIRCLE), "--set", "simulation.duration=0.1", "-o", str(simulation), "-q"])
    assert simulated.exit_code == 0, simulated.output
    result = runner.invoke(app, ["sweep", str(simulation), "-q"])
    assert result.exit_code == 2 and "is an HDF5 file" in result.output and "expected a sweep file" in result.output
    with pytest.raises(InputError, match="is a cablebot simulation file, not a study"):
        read_study(simulation)
