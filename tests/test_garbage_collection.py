"""The command line's use of the cyclic garbage collector (cli.main): paused for a command, resumed by the commands
whose work allocates without bound, and what is alive at the end frozen so that the interpreter's exit skips it
(the collector itself runs again after the command)."""

import gc
import sys
from types import SimpleNamespace

import pytest

from cablebot_cli import cli, console
from cablebot_cli.errors import InputError
from cablebot_cli.scenario import load_scenario
from conftest import REPOSITORY


@pytest.fixture
def restore_collector():
    """main() changes the process-wide collector; give the test process back its own."""
    yield
    gc.unfreeze()
    gc.enable()


def _run_main(monkeypatch, arguments: list[str]) -> int:
    monkeypatch.setattr(sys, "argv", ["cablebot", *arguments])
    with pytest.raises(SystemExit) as exit_info:
        cli.main()
    return exit_info.value.code


def _collector_state_during(monkeypatch, module: str, function: str) -> list[bool]:
    """Replace `module.function` by one that records whether the collector runs, then fails as bad input."""
    seen: list[bool] = []

    def record_and_refuse(*args, **kwargs):
        seen.append(gc.isenabled())
        raise InputError("stop here")

    monkeypatch.setattr(f"{module}.{function}", record_and_refuse)
    return seen


def test_a_command_runs_with_the_collector_paused_and_leaves_its_objects_frozen_after_it(monkeypatch, restore_collector):
    seen = _collector_state_during(monkeypatch, "cablebot_cli.console", "read_scenario")
    code = _run_main(monkeypatch, ["simulate", "scenarios/icasbot_circle.yaml", "-q"])
    assert code == cli.EXIT_INPUT_ERROR
    assert seen == [False]
    assert gc.isenabled()
    assert gc.get_freeze_count() > 0


def test_a_sweep_collects_garbage_again_once_its_points_are_read(monkeypatch, restore_collector, tmp_path):
    monkeypatch.setattr("cablebot_cli.studies.description.read_sweep", lambda path: object())
    seen = _collector_state_during(monkeypatch, "cablebot_cli.studies.sweep", "run_sweep")
    code = _run_main(monkeypatch, ["sweep", str(tmp_path / "sweep.yaml"), "-q"])
    assert code == cli.EXIT_INPUT_ERROR
    assert seen == [True]


@pytest.mark.parametrize(
    "arguments, reader, worker",
    [
        (["tune", "tune.yaml", "-q"], "cablebot_cli.studies.tune_description.read_tune",
         "cablebot_cli.studies.tune.run_tune"),
        (["workspace", "map.yaml", "-q"], "cablebot_cli.studies.maps.read_map", "cablebot_cli.jobs.workspace_to_file"),
        (["compare", "a.h5", "b.h5", "-o", "out"], "cablebot_cli.compare.load_comparison",
         "cablebot_cli.compare.write_comparison"),
    ],
)
def test_the_other_unbounded_commands_collect_garbage_again(monkeypatch, restore_collector, tmp_path, arguments,
                                                            reader, worker):
    # What the reader returns stands for a read file; a map's command reads its robot (the statics notice).
    read = SimpleNamespace(scenario=load_scenario(REPOSITORY / "scenarios" / "icasbot_circle.yaml"))
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(reader, lambda *args, **kwargs: read)
    monkeypatch.setattr("cablebot_cli.compare.check_comparison_output", lambda *args, **kwargs: read)
    monkeypatch.setattr("cablebot_cli.compare.format_comparison", lambda comparison: "")
    seen = _collector_state_during(monkeypatch, *worker.rsplit(".", 1))
    assert _run_main(monkeypatch, arguments) == cli.EXIT_INPUT_ERROR
    assert seen == [True]


@pytest.mark.parametrize("command, job", [("simulate", "simulate_to_file"), ("dlcc", "dlcc_to_file")])
@pytest.mark.parametrize("plot", [False, True])
def test_a_run_collects_garbage_again_only_to_draw_its_figures(monkeypatch, restore_collector, command, job, plot):
    monkeypatch.setattr(console, "read_scenario", lambda *args: object())
    monkeypatch.setattr(console, "compile_kernel_ahead", lambda *args: None)
    monkeypatch.setattr(console, "run_preflight", lambda *args: None)
    seen = _collector_state_during(monkeypatch, "cablebot_cli.jobs", job)
    arguments = [command, "scenario.yaml", "-q"] + (["--plot"] if plot else [])
    assert _run_main(monkeypatch, arguments) == cli.EXIT_INPUT_ERROR
    assert seen == [plot]


def test_drawing_figures_collects_garbage_again(monkeypatch, restore_collector, tmp_path):
    seen = _collector_state_during(monkeypatch, "cablebot_cli.studies.map_file", "is_map_file")
    code = _run_main(monkeypatch, ["plot", str(tmp_path / "result.h5"), "-q"])
    assert code == cli.EXIT_INPUT_ERROR
    assert seen == [True]


def test_outside_the_command_line_resuming_changes_nothing(restore_collector):
    assert gc.isenabled() and gc.get_freeze_count() == 0
    cli._collect_garbage_from_here()
    assert gc.isenabled() and gc.get_freeze_count() == 0


def test_resuming_freezes_what_exists_and_collects_what_comes_after(restore_collector):
    gc.disable()
    cli._collect_garbage_from_here()
    assert gc.isenabled()
    assert gc.get_freeze_count() > 0
    cycle: list = []
    cycle.append(cycle)
    del cycle
    assert gc.collect() >= 1
