"""Generated malformed scenarios (hypothesis over the schema): wrong types, out-of-range values, unknown keys,
missing fields, wrong list lengths, broken YAML and hostile YAML (alias explosions, self-referring aliases, deep
nesting, control characters, oversized and non-UTF-8 files), in files and in `--set` overrides.

For every case: exit code 2, one `error:` line that names the file and the line or the field, no traceback, no
output file, and bounded time and memory. Driven in-process through the CLI runner for speed (`simulate -o`, so
that "no output file" is checked), and a handful through real subprocesses."""

from __future__ import annotations

import copy
import math
import re
import resource
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from cablebot_cli.cli import app
from cablebot_cli.scenario import MAX_SCENARIO_BYTES, load_scenario

from conftest import billion_laughs

REPOSITORY = Path(__file__).resolve().parents[1]
SHIPPED = sorted((REPOSITORY / "scenarios").glob("*.yaml"))
runner = CliRunner()

EXAMPLES = 150
"""Examples per strategy; `CASES` counts what the suite ran (printed by the last test)."""
MAX_CASE_SECONDS = 2.0
MAX_RSS_GROWTH_BYTES = 300 * 2**20
CASES: list[str] = []
_START_RSS: list[int] = []


def peak_rss_bytes() -> int:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


@pytest.fixture(scope="module", autouse=True)
def _peak_memory_before_the_suite():
    _START_RSS.append(peak_rss_bytes())


def resolved(path: Path) -> dict:
    """A shipped scenario fully resolved (preset expanded, every default written): every field is a leaf."""
    return yaml.safe_load(load_scenario(path).to_yaml())


BASES = [resolved(path) for path in SHIPPED]
FREE_TEXT = {("description",)}


def leaves(node, path=()):
    """(path, value) of every scalar or list-of-numbers leaf, and of every None."""
    if isinstance(node, dict):
        for key, value in node.items():
            yield from leaves(value, (*path, key))
    elif isinstance(node, list) and node and isinstance(node[0], (dict, list)):
        for index, value in enumerate(node):
            yield from leaves(value, (*path, index))
    else:
        yield path, node


def mappings(node, path=()):
    if isinstance(node, dict):
        yield path
        for key, value in node.items():
            yield from mappings(value, (*path, key))
    elif isinstance(node, list):
        for index, value in enumerate(node):
            yield from mappings(value, (*path, index))


def set_at(data, path, value):
    for step in path[:-1]:
        data = data[step]
    data[path[-1]] = value


def delete_at(data, path):
    for step in path[:-1]:
        data = data[step]
    del data[path[-1]]


def dotted(path) -> str:
    text = ""
    for step in path:
        text += f"[{step}]" if isinstance(step, int) else (f".{step}" if text else str(step))
    return text


def wrong_value(value, draw):
    """A value no field of the kind `value` holds can accept."""
    if isinstance(value, bool):
        return draw(st.sampled_from(["maybe", 2.5, [True], {"a": 1}]))
    if isinstance(value, (int, float)):
        return draw(st.sampled_from(["heavy", True, False, {"value": 1}, math.nan, math.inf, -math.inf, "1e-3 s"]))
    if isinstance(value, str):
        return draw(st.sampled_from(["no such choice!", 3, [value], {"kind": value}]))
    if value is None:
        return draw(st.sampled_from(["not a value", True]))
    if isinstance(value, list):
        return draw(st.sampled_from(["a list", [*value, "x"], [{"a": 1}] * len(value)]))
    raise AssertionError(value)


OUT_OF_RANGE = {
    ("simulation", "time_step"): [0, -1e-3, 0.06, 1.0],
    ("simulation", "record_every"): [0, -3, 1.5],
    ("payload", "mass"): [-1, -1e-9],
    ("controller", "boundary_layer"): [0, -10],
    ("limits", "max_pitch"): [0, 1.5708, 3.2, -0.1],
    ("limits", "max_condition"): [1, 0.5, -1],
    ("limits", "position_error"): [0, -0.1],
    ("robot", "frame_height"): [0, -1.2],
    ("robot", "gravity"): [0, -9.81],
    ("robot", "platform", "mass"): [0, -1.1],
    ("dlcc", "tolerance"): [0, -0.01],
    ("dlcc", "batch_size"): [2, 0, -8],
    ("dlcc", "payload_min"): [-1],
    ("dlcc", "payload_max"): [0, -5],
    ("trajectory", "duration"): [0, -8],
    ("trajectory", "radius"): [0, -0.05],
}


@st.composite
def wrong_type_cases(draw):
    data = copy.deepcopy(draw(st.sampled_from(BASES)))
    candidates = [(path, value) for path, value in leaves(data) if path not in FREE_TEXT]
    path, value = draw(st.sampled_from(candidates))
    set_at(data, path, wrong_value(value, draw))
    return data, [], path


@st.composite
def out_of_range_cases(draw):
    data = copy.deepcopy(draw(st.sampled_from(BASES)))
    present = [path for path in OUT_OF_RANGE if _has(data, path)]
    path = draw(st.sampled_from(present))
    set_at(data, path, draw(st.sampled_from(OUT_OF_RANGE[path])))
    return data, [], path


def _has(data, path) -> bool:
    for step in path:
        if not isinstance(data, dict) or data.get(step) is None:
            return False
        data = data[step]
    return True


@st.composite
def structure_cases(draw):
    """Unknown keys, missing required fields, lists of the wrong length."""
    data = copy.deepcopy(draw(st.sampled_from(BASES)))
    kind = draw(st.sampled_from(["unknown key", "missing", "length"]))
    if kind == "unknown key":
        path = draw(st.sampled_from(list(mappings(data))))
        key = draw(st.from_regex(r"[a-z_]{1,12}", fullmatch=True).filter(lambda key: key not in _at(data, path)))
        _at(data, path)[key] = 1
        return data, [], (*path, key)
    if kind == "missing":
        path = draw(st.sampled_from([("name",), ("robot",), ("controller",), ("trajectory",), ("controller", "gains"),
                                     ("robot", "cables"), ("robot", "platform"), ("robot", "motors")]))
        delete_at(data, path)
        return data, [], path
    lists = [(path, value) for path, value in leaves(data) if isinstance(value, list) and len(value) in (3, 6)]
    path, value = draw(st.sampled_from(lists))
    length = draw(st.sampled_from([0, 2, 4, 5, 7]).filter(lambda length: length != len(value)))
    set_at(data, path, (value * 3)[:length])
    return data, [], path


def _at(data, path):
    for step in path:
        data = data[step]
    return data


@st.composite
def override_cases(draw):
    """The same wrong values through `--set` on a valid file."""
    data = copy.deepcopy(draw(st.sampled_from(BASES)))
    candidates = [(path, value) for path, value in leaves(data) if path not in FREE_TEXT and value is not None]
    path, value = draw(st.sampled_from(candidates))
    wrong = wrong_value(value, draw)
    text = yaml.safe_dump(wrong, default_flow_style=True).strip().removesuffix("...").strip()
    override = ".".join(str(step) for step in path) + "=" + text
    return data, [override], path


BROKEN_YAML = [
    lambda text, n: text + "\nname: duplicate\n",
    lambda text, n: text.replace("\n", "\n  [unclosed\n", 1),
    lambda text, n: text + "controller: {gains: [1, 2}\n",
    lambda text, n: text + "limits: 'unterminated\n",
    lambda text, n: "\t" + text,
    lambda text, n: text + "a: b: c\n",
    lambda text, n: text + "- item\n",
    lambda text, n: "%YAML 9.9\n---\n" + text,
    lambda text, n: text + "--- \nname: second document\n",
    lambda text, n: "- just\n- a list\n",
    lambda text, n: "just a string",
    lambda text, n: "",
    lambda text, n: text + "? [complex, key]\n: value\n",
    lambda text, n: text + "payload: !!python/object:os.system {}\n",
    lambda text, n: text + "payload: &x\n  mass: *y\n",
]


@st.composite
def hostile_cases(draw):
    """Text-level attacks on a valid file; returns (text or bytes, overrides)."""
    text = yaml.safe_dump(draw(st.sampled_from(BASES)), sort_keys=False)
    kind = draw(st.sampled_from(["broken", "laughs", "recursive", "deep", "control", "large", "bytes", "huge number"]))
    if kind == "broken":
        return draw(st.sampled_from(BROKEN_YAML))(text, 0), []
    if kind == "laughs":
        width, depth = draw(st.integers(6, 12)), draw(st.integers(6, 9))
        return billion_laughs(width, depth), []
    if kind == "recursive":
        return text + draw(st.sampled_from(["loop: &a [*a]\n", "loop: &a {x: *a}\n", "payload: &p {mass: *p}\n"])), []
    if kind == "deep":
        depth = draw(st.integers(65, 20000))
        opener, closer = draw(st.sampled_from([("[", "]"), ("{a: ", "}")]))
        return f"name: {opener * depth}1{closer * depth}\n", []
    if kind == "control":
        character = draw(st.sampled_from([chr(code) for code in [*range(0, 9), 11, 12, *range(14, 32), *range(127, 160)]]))
        position = draw(st.integers(0, len(text)))
        return text[:position] + character + text[position:], []
    if kind == "large":
        return text + "# padding\n" * (MAX_SCENARIO_BYTES // 10 + 1), []
    if kind == "bytes":
        raw = text.encode("utf-8")
        position = draw(st.integers(0, len(raw)))
        return raw[:position] + draw(st.sampled_from([b"\xff", b"\xc3\x28", b"\xed\xa0\x80"])) + raw[position:], []
    digits = "1" + "0" * draw(st.integers(310, 20000))
    return text.replace("mass: ", f"mass: {digits}  # ", 1).replace("time_step: ", "time_step: 1e999  # ", 1), []


def assert_refused(tmp_path: Path, content, overrides, field_path=None) -> None:
    """Write the case, run `simulate -o`, and check the whole contract."""
    CASES.append(str(field_path))
    scenario = tmp_path / "case.yaml"
    if isinstance(content, bytes):
        scenario.write_bytes(content)
    elif isinstance(content, str):
        scenario.write_text(content, encoding="utf-8", errors="surrogateescape")
    else:
        scenario.write_text(yaml.safe_dump(content, sort_keys=False), encoding="utf-8")
    output_directory = tmp_path / "out"
    arguments = ["simulate", str(scenario), "-o", str(output_directory / "run.h5"), "-q"]
    for override in overrides:
        arguments += ["--set", override]
    started = time.perf_counter()
    result = runner.invoke(app, arguments)
    elapsed = time.perf_counter() - started
    assert result.exit_code == 2, (result.exit_code, result.output, arguments)
    message = result.stderr
    assert message.startswith(f"error: {scenario}"), message
    assert message.count("\n") == 1, message
    assert "Traceback" not in result.output and result.stdout == ""
    located = re.match(rf"error: {re.escape(str(scenario))}(:\d+| \(--set [^)]*\)| \(after --set [^)]*\))?: ", message)
    assert located, message
    if field_path is not None and located.group(1) is None:
        # No line: then the field must be named (an override, or a field the file does not hold).
        assert dotted(field_path).split("[")[0].split(".")[0] in message, message
    assert not output_directory.exists()
    assert elapsed < MAX_CASE_SECONDS, (elapsed, arguments)


FUZZ = settings(
    max_examples=EXAMPLES, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
    database=None, phases=(Phase.explicit, Phase.generate),  # no shrinking: a failing case is shown as drawn
)


@FUZZ
@given(case=wrong_type_cases())
def test_wrong_types(tmp_path, case):
    data, overrides, path = case
    assert_refused(tmp_path, data, overrides, path)


@FUZZ
@given(case=out_of_range_cases())
def test_out_of_range_values(tmp_path, case):
    data, overrides, path = case
    assert_refused(tmp_path, data, overrides, path)


@FUZZ
@given(case=structure_cases())
def test_unknown_keys_missing_fields_and_wrong_lengths(tmp_path, case):
    data, overrides, path = case
    assert_refused(tmp_path, data, overrides, path)


@FUZZ
@given(case=override_cases())
def test_wrong_values_through_set(tmp_path, case):
    data, overrides, path = case
    assert_refused(tmp_path, data, overrides, path)


@settings(FUZZ, max_examples=2 * EXAMPLES)
@given(case=hostile_cases())
def test_broken_and_hostile_yaml(tmp_path, case):
    content, overrides = case
    assert_refused(tmp_path, content, overrides)


SUBPROCESS_CASES = {
    "billion laughs": billion_laughs(10, 9),
    "deep nesting": "name: " + "[" * 50000 + "]" * 50000 + "\n",
    "NUL byte": "name: a\x00b\nrobot: icasbot\n",
    "wrong type": "name: x\nrobot: icasbot\npayload:\n  mass: heavy\n",
    "recursive alias": "name: &a [*a]\n",
}


@pytest.mark.parametrize("name", sorted(SUBPROCESS_CASES))
def test_hostile_files_through_a_real_process(tmp_path, name):
    """The same contract in a fresh process, with its memory capped at 1 GiB (address space)."""
    CASES.append(name)
    scenario = tmp_path / "case.yaml"
    scenario.write_text(SUBPROCESS_CASES[name], encoding="utf-8")
    limit = "import resource; resource.setrlimit(resource.RLIMIT_AS, (2**30 * 3, 2**30 * 3)); "
    program = limit + "import sys, runpy; sys.argv = ['cablebot'] + sys.argv[1:]; runpy.run_module('cablebot_cli', run_name='__main__')"
    completed = subprocess.run(
        [sys.executable, "-c", program, "validate", str(scenario)], capture_output=True, text=True, timeout=60
    )
    assert completed.returncode == 2, completed.stderr
    assert completed.stderr.startswith(f"error: {scenario}") and completed.stderr.count("\n") == 1
    assert "Traceback" not in completed.stderr


def test_zz_the_fuzz_suite_stayed_within_its_memory(capsys):
    growth = peak_rss_bytes() - _START_RSS[0]
    assert growth < MAX_RSS_GROWTH_BYTES
    with capsys.disabled():
        print(f"\n{len(CASES)} malformed scenario cases ran")
