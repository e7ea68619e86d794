"""The CLI's input-error contract: exit code 2 and one short message that names the file,
the line or `--set` override, the field path and what was expected; no traceback. Also the other exit codes,
the `validate` and `schema` commands, and the lazy imports."""

import json
import os
import resource
import subprocess
import sys
import threading
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

import cablebot_cli.scenario
from cablebot_cli.cli import app
from cablebot_cli.jobs import simulate_to_file
from cablebot_cli.presets import ROBOT_PRESETS
from cablebot_cli.scenario import MAX_SCENARIO_BYTES, load_scenario

from conftest import REPOSITORY

runner = CliRunner()
FIG9 = REPOSITORY / "scenarios" / "fig9_planar_point.yaml"
ICASBOT = REPOSITORY / "scenarios" / "icasbot_circle.yaml"


def line_of(text: str, fragment: str) -> int:
    """1-based number of the first line of `text` containing `fragment`."""
    return next(number for number, line in enumerate(text.splitlines(), start=1) if fragment in line)


def with_explicit_robot(scenario_yaml: str, edit_robot) -> str:
    """`scenario_yaml` with its preset robot written out explicitly, after `edit_robot(robot)` has changed it."""
    robot = yaml.safe_load(yaml.safe_dump(ROBOT_PRESETS["icasbot"]))
    edit_robot(robot)
    return scenario_yaml.replace("robot: icasbot\n", yaml.safe_dump({"robot": robot}, sort_keys=False))


def keep_five_cables(robot):
    del robot["cables"][5]


def put_base_points_on_a_line(robot):
    for index, cable in enumerate(robot["cables"]):
        cable["base_point"] = [0.1 * index, 0.0, 0.0]


def assert_input_error(result, *fragments):
    """Exit code 2, nothing on stdout, one `error:` line on stderr containing every fragment, no traceback."""
    assert result.exit_code == 2, result.output
    assert result.stdout == ""
    assert result.stderr.startswith("error: ")
    assert result.stderr.count("\n") == 1
    assert "Traceback" not in result.output
    for fragment in fragments:
        assert fragment in result.stderr


# (case, what to append to the minimal scenario or how to rewrite it, line marker, field path, expected words)
BAD_FILE_CASES = [
    ("wrong type", lambda text: text + "payload:\n  mass: heavy\n", "mass: heavy", "payload.mass",
     "expected a valid number, found 'heavy' (a string)"),
    ("unknown key", lambda text: text + "payload:\n  mas: 1.0\n", "mas: 1.0", "payload.mas",
     "unknown key 'mas'; did you mean 'mass'?"),
    ("negative mass", lambda text: text + "payload:\n  mass: -1\n", "mass: -1", "payload.mass",
     "expected a number greater than or equal to 0, found -1"),
    ("NaN", lambda text: text + "limits:\n  position_error: .nan\n", "position_error", "limits.position_error",
     "expected a finite number, found nan"),
    ("five cables", lambda text: with_explicit_robot(text, keep_five_cables), "cables:", "robot.cables",
     "expected at least 6 cables for a spatial robot (x, y, z, roll, pitch, yaw), got 5"),
    ("collinear anchors", lambda text: with_explicit_robot(text, put_base_points_on_a_line), "cables:",
     "robot.cables", "degenerate geometry: expected the base_point entries to span a plane"),
    ("start outside the workspace",
     lambda text: text.replace("kind: circle", "kind: set_point\n  start: [0, 0, 1.5, 0, 0, 0]\n"
                               "  target: [0, 0, 0.1, 0, 0, 0]\n  duration: 15"),
     "start:", "trajectory.start", "z = 1.5 m is outside the workspace (0 < z < 1.2 m)"),
    ("inverted DLCC range", lambda text: text + "dlcc:\n  payload_min: 5\n  payload_max: 2\n", "payload_max",
     "dlcc.payload_max", "expected payload_max greater than payload_min = 5.0 kg, found 2.0 kg"),
    ("zero tolerance", lambda text: text + "dlcc:\n  tolerance: 0\n", "tolerance", "dlcc.tolerance",
     "expected a number greater than 0, found 0"),
    ("zero error bound", lambda text: text + "limits:\n  position_error: 0\n", "position_error",
     "limits.position_error",
     "expected an error bound greater than 0 m, found 0; omit position_error (or set it to null) for no error "
     "constraint"),
    ("wrong length", lambda text: text.replace("sliding_slope: 20.0", "sliding_slope: [1, 2, 3]"),
     "sliding_slope", "controller.gains.sliding_slope",
     "expected 6 values (one per DOF of a spatial robot: x, y, z, roll, pitch, yaw), got 3"),
    ("bad list item", lambda text: text.replace("sliding_slope: 20.0", "sliding_slope: [1, 2, -3, 4, 5, 6]"),
     "sliding_slope", "controller.gains.sliding_slope[2]", "expected a number greater than 0, found -3"),
    ("unknown kind", lambda text: text.replace("kind: circle", "kind: spiral"), "kind: spiral", "trajectory.kind",
     "expected one of 'circle', 'set_point', 'waypoints', found 'spiral'"),
    ("unknown preset", lambda text: text.replace("robot: icasbot", "robot: icasbott"), "robot:", "robot",
     "unknown robot preset 'icasbott'; expected a mapping or one of: icasbot"),
    ("negative min_tension", lambda text: text + "limits:\n  min_tension: -1\n", "min_tension", "limits.min_tension",
     "expected a tension of at least 0 N (a cable cannot push, [R12]), found -1"),
    ("min_tension above the stall tension", lambda text: text + "limits:\n  min_tension: 60\n", "min_tension",
     "limits.min_tension", "expected at most 50 N, the stall tension of the shared motor (stall_torque / "
     "drum_radius = 0.75 N·m / 0.015 m, the largest tension it holds at rest), found 60 N"),
]


@pytest.mark.parametrize(
    ("rewrite", "line_marker", "field", "expected"),
    [case[1:] for case in BAD_FILE_CASES],
    ids=[case[0] for case in BAD_FILE_CASES],
)
def test_a_bad_scenario_file_is_an_input_error(
    write_scenario, minimal_scenario_yaml, rewrite, line_marker, field, expected
):
    text = rewrite(minimal_scenario_yaml)
    path = write_scenario(text)

    result = runner.invoke(app, ["validate", str(path)])

    assert_input_error(result, f"error: {path}:{line_of(text, line_marker)}: {field}: {expected}")


def test_a_missing_field_names_its_section(write_scenario, minimal_scenario_yaml):
    text = minimal_scenario_yaml.replace("    sliding_slope: 20.0\n", "")
    path = write_scenario(text)

    result = runner.invoke(app, ["validate", str(path)])

    assert_input_error(result, f"{path}:{line_of(text, 'gains:')}: controller.gains.sliding_slope: required field")


def test_a_missing_file(tmp_path):
    path = tmp_path / "absent.yaml"

    assert_input_error(runner.invoke(app, ["validate", str(path)]), f"error: {path}: no such file")


def test_a_directory(tmp_path):
    assert_input_error(runner.invoke(app, ["validate", str(tmp_path)]), f"error: {tmp_path}: is a directory")


def test_invalid_yaml_gives_the_line_of_the_problem(write_scenario):
    path = write_scenario("name: test\nrobot: icasbot\ncontroller: {gains: [1, 2}\n")

    assert_input_error(runner.invoke(app, ["validate", str(path)]), f"error: {path}:3: invalid YAML:")


def test_invalid_yaml_names_where_an_unclosed_bracket_or_quote_starts(write_scenario):
    """PyYAML fails on the line after an unclosed bracket; the message also names the line the bracket opens."""
    bracket = write_scenario("name: test\nrobot: icasbot\ntrajectory:\n  center: [0, 0, 0.45\n  radius: 0.05\n")
    assert_input_error(
        runner.invoke(app, ["validate", str(bracket)]),
        f"error: {bracket}:5: invalid YAML: expected ',' or ']', but got ':' (while parsing a flow sequence that "
        "starts on line 4)",
    )
    quote = write_scenario('name: "test\nrobot: icasbot\n')
    assert_input_error(runner.invoke(app, ["validate", str(quote)]), "(while scanning a quoted scalar that starts on line 1)")


def test_the_top_level_must_be_a_mapping(write_scenario):
    path = write_scenario("- name\n- robot\n")

    result = runner.invoke(app, ["validate", str(path)])

    assert_input_error(result, f"error: {path}: expected a mapping of sections", "found a list of 2 items")


def test_a_schema_violation_from_an_override_names_the_override(write_scenario, minimal_scenario_yaml):
    path = write_scenario(minimal_scenario_yaml)

    result = runner.invoke(app, ["validate", str(path), "--set", "payload.mass=-1"])

    assert_input_error(result, f"error: {path} (--set payload.mass=-1): payload.mass: expected a number greater")


@pytest.mark.parametrize(
    ("override", "expected"),
    [
        ("payload.mass", "expected PATH=VALUE"),
        ("payload.mass.grams=1", "cannot set 'grams' inside payload.mass"),
        ("robot.cables.x=1", "expected an index 0..5 into robot.cables"),
    ],
)
def test_a_malformed_override_is_an_input_error(write_scenario, minimal_scenario_yaml, override, expected):
    path = write_scenario(minimal_scenario_yaml)

    result = runner.invoke(app, ["validate", str(path), "--set", "payload.mass=2", "--set", override])

    assert_input_error(result, f"--set {override}: {expected}")


def test_several_problems_are_reported_briefly(write_scenario, minimal_scenario_yaml):
    text = minimal_scenario_yaml + "payload:\n  mass: -1\nsimulation:\n  time_step: 0\n  record_every: 0\n"
    path = write_scenario(text)

    result = runner.invoke(app, ["validate", str(path)])

    assert_input_error(result, "payload.mass: expected", "; also ", "simulation.time_step: expected", "(and 1 more)")


def test_validate_prints_a_summary(example_scenario_path):
    result = runner.invoke(app, ["validate", str(example_scenario_path), "--set", "dlcc.method=exact"])

    assert result.exit_code == 0, result.output
    first, *estimates = result.stdout.splitlines()
    assert first == f"ok: {example_scenario_path} (scenario 'icasbot_circle', circle, smc/sat, 8.0 s, DLCC search: exact)"
    assert [line.split(":")[0] for line in estimates] == ["  simulate", "  dlcc"]
    assert "8000 steps, 1 run, about" in estimates[0]


def test_a_usage_error_keeps_exit_code_2():
    result = runner.invoke(app, ["validate", "--no-such-option"])

    assert result.exit_code == 2
    assert "No such option" in result.output


def test_an_internal_error_is_exit_code_1_without_traceback(monkeypatch, example_scenario_path):
    def fail(*_):
        raise RuntimeError("boom")

    monkeypatch.setattr(cablebot_cli.scenario, "load_scenario", fail)

    result = runner.invoke(app, ["validate", str(example_scenario_path)])

    assert result.exit_code == 1
    assert result.stderr.startswith("internal error: RuntimeError: boom")
    assert "Traceback" not in result.output


def test_debug_reraises_an_internal_error(monkeypatch, example_scenario_path):
    def fail(*_):
        raise RuntimeError("boom")

    monkeypatch.setattr(cablebot_cli.scenario, "load_scenario", fail)

    result = runner.invoke(app, ["--debug", "validate", str(example_scenario_path)])

    assert result.exit_code == 1
    assert isinstance(result.exception, RuntimeError)
    assert str(result.exception) == "boom"


def test_schema_goes_to_stdout():
    result = runner.invoke(app, ["schema"])

    assert result.exit_code == 0
    schema = json.loads(result.stdout)
    assert schema["title"] == "Scenario"
    assert "controller" in schema["required"]


def test_schema_never_overwrites_without_force(tmp_path):
    output = tmp_path / "scenario.schema.json"
    output.write_text("keep me", encoding="utf-8")

    refused = runner.invoke(app, ["schema", "-o", str(output)])

    assert_input_error(refused, f"error: {output}: already exists; pass --force to overwrite it")
    assert output.read_text(encoding="utf-8") == "keep me"
    forced = runner.invoke(app, ["schema", "-o", str(output), "--force"])
    assert forced.exit_code == 0
    assert json.loads(output.read_text(encoding="utf-8"))["title"] == "Scenario"


def test_schema_refuses_a_directory(tmp_path):
    assert_input_error(runner.invoke(app, ["schema", "-o", str(tmp_path), "--force"]), "is a directory")


HEAVY_MODULES = ("numba", "scipy", "h5py", "control", "dask", "distributed", "pandas")

IMPORTED_HEAVY_MODULES = f"""
import sys
from cablebot_cli.cli import main
sys.argv = ["cablebot", *sys.argv[1:]]
try:
    main()
except SystemExit as exit:
    assert exit.code == 0, exit.code
print(sorted(name for name in {HEAVY_MODULES!r} if name in sys.modules))
"""


@pytest.mark.parametrize(
    ("arguments", "allowed"),
    [(["--help"], []), (["validate", "{example}"], ["numba", "scipy"])],
    ids=["help", "validate"],
)
def test_help_imports_no_heavy_module_and_validate_no_writer(example_scenario_path, arguments, allowed):
    """`--help` stays light; `validate` runs the kernel-side checks of `simulate` (one validation path), so it
    may load numba (which loads scipy), but never h5py or python-control."""
    arguments = [argument.format(example=example_scenario_path) for argument in arguments]

    completed = subprocess.run(
        [sys.executable, "-c", IMPORTED_HEAVY_MODULES, *arguments], capture_output=True, text=True, check=True
    )

    assert set(eval(completed.stdout.splitlines()[-1])) <= set(allowed)


@pytest.mark.parametrize(
    "rewrite",
    [case[1] for case in BAD_FILE_CASES],
    ids=[case[0] for case in BAD_FILE_CASES],
)
def test_simulate_refuses_bad_input_and_writes_nothing(tmp_path, write_scenario, minimal_scenario_yaml, rewrite):
    """The same bad files through `simulate`: exit 2, one message, and no result file or table anywhere."""
    path = write_scenario(rewrite(minimal_scenario_yaml))
    output_directory = tmp_path / "results"

    result = runner.invoke(app, ["simulate", str(path), "-o", str(output_directory / "run.h5")])

    assert_input_error(result, f"error: {path}:")
    assert not output_directory.exists()


def test_simulate_refuses_a_start_pose_the_cables_cannot_control(tmp_path, example_scenario_path):
    """Inside 0 < z < H but 1 mm below the base plane the cables are horizontal: S_j is ill-conditioned at X(0)."""
    output = tmp_path / "run.h5"
    start_at_the_base = ["--set", "simulation.initial_pose=[0, 0, 0.000001, 0, 0, 0]"]

    result = runner.invoke(app, ["simulate", str(example_scenario_path), "-o", str(output), *start_at_the_base])

    assert_input_error(result, "ill-conditioned at the start pose")
    assert not output.exists()


INPUT_FILES = {
    "scenario": ("scenarios/icasbot_circle.yaml", "cablebot simulate"),
    "sweep": ("studies/p2p_gain_qz.yaml", "cablebot sweep"),
    "tune": ("studies/circle_e010_tune.yaml", "cablebot tune"),
    "map": ("maps/icasbot_capacity.yaml", "cablebot workspace"),
}
COMMAND_READS = {"simulate": "scenario", "dlcc": "scenario", "validate": "scenario", "statics": "scenario",
                 "sweep": "sweep", "tune": "tune", "workspace": "map"}


@pytest.mark.parametrize(("command", "kind"), [(command, kind) for command, reads in sorted(COMMAND_READS.items())
                                               for kind in sorted(INPUT_FILES) if kind != reads])
def test_a_file_given_to_a_command_that_reads_another_kind_names_the_command_that_runs_it(tmp_path, command, kind):
    """Every shipped kind of input file through every command that reads another kind: exit 2, one message that
    says what the file is and which command runs it (not its first key the command does not know), no output."""
    expected_kind = COMMAND_READS[command]
    relative, runs_it = INPUT_FILES[kind]
    path = Path(__file__).resolve().parents[1] / relative
    output = [] if command in ("validate", "statics") else ["-o", str(tmp_path / "out.h5")]
    result = runner.invoke(app, [command, str(path), *output])
    assert_input_error(result, f"{path}: this is a {kind} file, not a {expected_kind} file", f"run it with {runs_it}")
    assert list(tmp_path.iterdir()) == []


def test_a_study_file_without_its_telling_section_is_still_not_taken_for_a_scenario(tmp_path):
    """A sweep file that lacks its grid: `simulate` says what `base` means rather than stopping at it."""
    sweep = tmp_path / "unfinished.yaml"
    sweep.write_text("name: unfinished\nbase: ../scenarios/icasbot_circle.yaml\ncommand: simulate\n", encoding="utf-8")
    result = runner.invoke(app, ["simulate", str(sweep), "-o", str(tmp_path / "out.h5")])
    assert_input_error(result, f"{sweep}: this is not a scenario file", "run those with cablebot sweep, tune or workspace")
    assert not (tmp_path / "out.h5").exists()


# ---- inputs that are not regular files ------------------------------------------------------------------------


def _limit_memory() -> None:
    """In the child: at most 3 GB of address space, so that reading without bound fails instead of filling the
    machine."""
    resource.setrlimit(resource.RLIMIT_AS, (3_000_000_000, 3_000_000_000))


def test_an_endless_device_is_refused_after_the_limit():
    completed = subprocess.run([sys.executable, "-m", "cablebot_cli", "validate", "/dev/zero"], capture_output=True,
                               text=True, preexec_fn=_limit_memory, timeout=120, cwd=REPOSITORY,
                               env={**os.environ, "PYTHONPATH": str(REPOSITORY)})
    assert completed.returncode == 2, completed.stderr
    assert completed.stderr.startswith("error: /dev/zero: the input is longer than 1048576 bytes")
    assert "not a regular file" in completed.stderr and "at most 1048576 bytes" in completed.stderr


def _feed(fifo: Path, byte_count: int, written: list[int]) -> None:
    """Write `byte_count` bytes of YAML comment into `fifo` until its reader closes it; count them in `written`."""
    chunk = b"#" * 65536
    with open(fifo, "wb", buffering=0) as stream:
        try:
            while written[0] < byte_count:
                written[0] += stream.write(chunk)
        except BrokenPipeError:
            pass


def test_a_pipe_is_read_no_further_than_one_byte_past_the_limit(tmp_path):
    """A FIFO fed 4 MiB: refused once 1 MiB + 1 byte are read, so its writer is cut off at about that (plus what
    the pipe buffers), not drained."""
    fifo = tmp_path / "scenario.yaml"
    os.mkfifo(fifo)
    written = [0]
    feeder = threading.Thread(target=_feed, args=(fifo, 4 * MAX_SCENARIO_BYTES, written), daemon=True)
    feeder.start()
    try:
        result = runner.invoke(app, ["validate", str(fifo)])
    finally:
        os.close(os.open(fifo, os.O_RDONLY | os.O_NONBLOCK))  # releases a writer still waiting for a reader
        feeder.join(timeout=30)
    assert_input_error(result, f"{fifo}: the input is longer than {MAX_SCENARIO_BYTES} bytes")
    assert written[0] < 2 * MAX_SCENARIO_BYTES


# ---- --pose and --payload --------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("scenario", "arguments", "expected"),
    [
        (FIG9, ["--pose", "nan,0.45"], "--pose: expected a finite number for x, found nan"),
        (FIG9, ["--pose", "0,inf"], "--pose: expected a finite number for z, found inf"),
        (ICASBOT, ["--pose", "0,0,1.5,nan,0,0"], "--pose: expected a finite number for roll, found nan"),
        (FIG9, ["--pose", "1e300,0.45"], "--pose: the cable Jacobian S_j is rank-deficient or ill-conditioned at this pose"),
        (FIG9, ["--pose", "0,1.5"], "--pose: z = 1.5 m is outside the workspace (0 < z < 1.2 m)"),
        (FIG9, ["--pose", "0,,0.45"], "--pose: expected numbers separated by commas or spaces, found an empty entry (value 2)"),
        (FIG9, ["--pose", ",0,0.45"], "found an empty entry (value 1) in ',0,0.45'"),
        (FIG9, ["--pose", "0,0.45,"], "found an empty entry (value 3) in '0,0.45,'"),
        (FIG9, ["--pose", "0_1,0.45"], "--pose: expected numbers separated by commas or spaces, found '0_1' (value 1)"),
        (FIG9, ["--payload", "inf"], "--payload: expected a finite mass of at least 0 kg, found inf"),
    ],
    ids=["nan x", "inf z", "nan roll", "far outside", "z below the floor", "empty entry", "leading comma",
         "trailing comma", "underscore", "infinite payload"],
)
def test_statics_refuses_a_pose_or_payload_it_cannot_mean(scenario, arguments, expected):
    assert_input_error(runner.invoke(app, ["statics", str(scenario), *arguments]), expected)


@pytest.fixture(scope="module")
def fig9_map(tmp_path_factory) -> Path:
    """A 2 × 2 map of the Fig. 9 robot."""
    directory = tmp_path_factory.mktemp("map")
    description = directory / "map.yaml"
    description.write_text(f"name: fig9_map\nbase: {FIG9}\nworkspace:\n  axes: {{x: {{values: [-0.1, 0.1]}}, z: "
                           "{values: [0.4, 0.5]}}\n", encoding="utf-8")
    path = directory / "fig9.map.h5"
    assert runner.invoke(app, ["workspace", str(description), "-o", str(path), "-q"]).exit_code == 0
    return path


@pytest.mark.parametrize(
    ("pose", "expected"),
    [("nan,0.45", "--pose: expected a finite number for x"), ("1e300,0.45", "ill-conditioned at this pose"),
     ("0,1.5", "--pose: z = 1.5 m is outside the workspace"), ("0,,0.45", "found an empty entry")],
    ids=["nan", "far outside", "below the floor", "empty entry"],
)
def test_plot_of_a_map_checks_its_pose_as_statics_does(fig9_map, tmp_path, pose, expected):
    pytest.importorskip("matplotlib")
    output = tmp_path / "figures"
    assert_input_error(runner.invoke(app, ["plot", str(fig9_map), "-o", str(output), "--pose", pose]), expected)
    assert not output.exists()


# ---- paths with a name too long for the file system ---------------------------------------------------------


@pytest.fixture(scope="module")
def fig9_result(tmp_path_factory) -> Path:
    """Half a second of the Fig. 9 circle."""
    scenario = load_scenario(FIG9, ["simulation.duration=0.5", "simulation.time_step=0.002"])
    return simulate_to_file(scenario, tmp_path_factory.mktemp("fig9") / "fig9.h5").result_path


LONG_NAME = "a" * 300


@pytest.mark.parametrize(
    "arguments",
    [
        ["simulate", str(FIG9), "-o", "{long}/x.h5"],
        ["plot", "{result}", "-o", "{long}"],
        ["compare", "{result}", "{result}", "-o", "{long}"],
        ["export", "{result}", "--csv", "{long}"],
        ["schema", "-o", "{long}/s.json"],
        ["export", "{long}.h5", "--csv", "{directory}/csv"],
        ["compare", "{long}.h5", "{result}"],
        ["plot", "{long}.h5", "-o", "{directory}/figures"],
    ],
    ids=["simulate -o", "plot -o", "compare -o", "export --csv", "schema -o", "export input", "compare input",
         "plot input"],
)
def test_a_path_component_too_long_for_the_file_system_is_named(fig9_result, tmp_path, arguments):
    values = {"long": str(tmp_path / LONG_NAME), "result": str(fig9_result), "directory": str(tmp_path)}
    result = runner.invoke(app, [argument.format(**values) for argument in arguments])
    assert_input_error(result, f"path component '{LONG_NAME[:20]}…' of 30", "characters is longer than the file "
                               "system allows (255)")
    assert list(tmp_path.iterdir()) == []


# ---- messages ---------------------------------------------------------------------------------------------


def test_no_cables_names_the_classs_minimum():
    result = runner.invoke(app, ["validate", str(FIG9), "--set", "robot.cables=[]"])
    assert_input_error(result, "robot.cables: expected at least 2 cables for a planar_point robot (x, z), got 0")


def test_a_one_motor_list_says_that_a_shared_motor_is_a_mapping():
    motor = "{stall_torque: 0.75, no_load_speed: 286.47, drum_radius: 0.015, rotor_inertia: 3.3e-6}"
    result = runner.invoke(app, ["validate", str(FIG9), "--set", f"robot.motors=[{motor}]"])
    assert_input_error(result, "robot.motors: expected a list of exactly 3 motors (one per cable, in cable order), "
                               "got 1; one motor shared by all cables is written as a mapping, not a list")


@pytest.mark.parametrize(("make_input", "expected"), [
    (lambda directory: directory, "is a directory; expected a result file (.h5)"),
    (lambda directory: Path("/dev/zero"), "is not a regular file (a device or a pipe?); expected a result file (.h5)"),
], ids=["directory", "device"])
def test_plot_says_what_an_input_that_is_not_a_file_is(tmp_path, make_input, expected):
    path = make_input(tmp_path / "results")
    (tmp_path / "results").mkdir()
    assert_input_error(runner.invoke(app, ["plot", str(path), "-o", str(tmp_path / "figures")]), f"{path}: {expected}")
    assert not (tmp_path / "figures").exists()
