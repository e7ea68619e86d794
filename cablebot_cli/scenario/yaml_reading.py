"""Reading YAML text for the scenario loader (and the other YAML inputs: study descriptions, baselines),
refusing hostile input before it is built.

A hostile document (too large, control characters, deep nesting, aliases that expand exponentially) is refused
with a `ScenarioError` naming the line, before PyYAML spends time or memory on it.
"""

from __future__ import annotations

import io
import re
import sys
from pathlib import Path
from typing import Any

import yaml

from cablebot_cli.files import NumberFriendlyYamlLoader
from cablebot_cli.scenario.errors import ScenarioError
from cablebot_cli.scenario.origins import DataPath, dotted

MAX_SCENARIO_BYTES = 1 << 20
"""Largest scenario file read, bytes (1 MiB; the shipped ones are about 2 kB)."""
MAX_YAML_NODES = 50_000
"""Most YAML nodes a document may expand to, counting every alias as a copy of what it names ("billion laughs")."""
MAX_YAML_DEPTH = 64
"""Deepest nesting of YAML collections a document may have."""
_HDF5_SIGNATURE = b"\x89HDF\r\n\x1a\n"
"""The first eight bytes of an HDF5 file (one written without a user block, as h5py writes them)."""
_CONTROL_CHARACTERS = re.compile(r"[\x00-\x08\x0b\x0c\x0e-\x1f\x7f-\x9f]")
"""Characters a scenario must not hold: C0 and C1 controls other than tab, line feed and carriage return."""


def read_input_text(path: Path, noun: str = "scenario file") -> str:
    """The UTF-8 text of the `noun` ("scenario file", "sweep file", "baseline", …) at `path`, refusing one larger
    than `MAX_SCENARIO_BYTES`: a regular file by its size, before reading it; anything else (a device, a pipe) once
    one byte more than the limit has been read, so that an endless input is never read whole."""
    try:
        size = path.stat().st_size
    except OSError:
        size = 0  # let the read below report the problem
    if size > MAX_SCENARIO_BYTES:
        raise ScenarioError(
            f"{path}: the file is {size} bytes; a {noun} may have at most {MAX_SCENARIO_BYTES} bytes (1 MiB)"
        )
    content = _read_at_most(path, MAX_SCENARIO_BYTES + 1, noun)
    if len(content) > MAX_SCENARIO_BYTES:
        raise ScenarioError(
            f"{path}: the input is longer than {MAX_SCENARIO_BYTES} bytes (it is not a regular file, whose size "
            f"would say so: a device or a pipe?); a {noun} may have at most {MAX_SCENARIO_BYTES} bytes (1 MiB)"
        )
    if content.startswith(_HDF5_SIGNATURE):
        raise ScenarioError(
            f"{path}: is an HDF5 file (a cablebot result or study?); expected a {noun} (YAML text). Results are "
            "read by cablebot plot, export and compare"
        )
    try:
        # Through a text stream, so that line ends are translated as when reading the file in text mode.
        return io.TextIOWrapper(io.BytesIO(content), encoding="utf-8").read()
    except UnicodeDecodeError as error:
        raise ScenarioError(f"{path}: expected UTF-8 text, found an undecodable byte at offset {error.start}") from None


def _read_at_most(path: Path, byte_count: int, noun: str) -> bytes:
    """The first `byte_count` bytes of the file at `path` (all of it when shorter); ScenarioError when it cannot
    be read."""
    try:
        with path.open("rb") as file:
            return file.read(byte_count)
    except FileNotFoundError:
        raise ScenarioError(f"{path}: no such file; expected a {noun} (YAML)") from None
    except IsADirectoryError:
        raise ScenarioError(f"{path}: is a directory; expected a {noun} (YAML)") from None
    except OSError as error:
        raise ScenarioError(f"{path}: cannot read the {noun}: {error.strerror}") from None


def read_yaml_document(text: str, source: str) -> Any:
    """The data of one YAML document, refusing hostile text like a scenario file (ScenarioError naming
    `source`): for YAML that is not a scenario, such as a baseline or a result file's `scenario_yaml`."""
    return parse_yaml(text, source)[0]


def _refuse_hostile_text(text: str, source: str) -> None:
    """Refuse text too long to be a scenario or a study description, or holding control characters (named with
    their line)."""
    if len(text) > MAX_SCENARIO_BYTES:
        raise ScenarioError(
            f"{source}: the text has {len(text)} characters; a scenario or study file may have at most {MAX_SCENARIO_BYTES}"
        )
    control = _CONTROL_CHARACTERS.search(text)
    if control is not None:
        line = text.count("\n", 0, control.start()) + 1
        column = control.start() - (text.rfind("\n", 0, control.start()) + 1) + 1
        raise ScenarioError(
            f"{source}:{line}: expected printable text, found the control character U+{ord(control.group()):04X} "
            f"at column {column}"
        )


_BRACKETS = re.compile(r"[\[\]{}\n#]")


def _refuse_deep_flow_nesting(text: str, source: str) -> None:
    """Refuse `[[[[...]]]]`-style nesting deeper than `MAX_YAML_DEPTH` before the parser sees it (PyYAML's
    scanner takes time quadratic in the flow depth). Brackets in comments are skipped; brackets inside quoted
    strings are counted, which errs towards refusing only absurd files."""
    depth, line, in_comment = 0, 1, False
    for match in _BRACKETS.finditer(text):
        character = match.group()
        if character == "\n":
            line, in_comment = line + 1, False
        elif in_comment:
            continue
        elif character == "#":
            in_comment = True
        elif character in "[{":
            depth += 1
            if depth > MAX_YAML_DEPTH:
                raise ScenarioError(f"{source}:{line}: invalid YAML: nested deeper than {MAX_YAML_DEPTH} levels")
        else:
            depth = max(0, depth - 1)


def _refuse_explosive_nodes(root: yaml.Node, source: str) -> None:
    """Refuse a document whose aliases expand it beyond `MAX_YAML_NODES` nodes, that nests deeper than
    `MAX_YAML_DEPTH`, or whose aliases refer to themselves; counted on the node graph, without expanding it."""
    expanded: dict[int, int] = {}

    def count(node: yaml.Node, depth: int, open_nodes: frozenset[int]) -> int:
        if id(node) in open_nodes:
            raise ScenarioError(f"{source}:{node.start_mark.line + 1}: invalid YAML: an alias refers to itself")
        if depth > MAX_YAML_DEPTH:
            raise ScenarioError(
                f"{source}:{node.start_mark.line + 1}: invalid YAML: nested deeper than {MAX_YAML_DEPTH} levels"
            )
        if id(node) in expanded:
            return expanded[id(node)]
        if isinstance(node, yaml.MappingNode):
            children = [child for pair in node.value for child in pair]
        elif isinstance(node, yaml.SequenceNode):
            children = list(node.value)
        else:
            children = []
        inner = open_nodes | {id(node)}
        total = 1 + sum(count(child, depth + 1, inner) for child in children)
        if total > MAX_YAML_NODES:
            raise ScenarioError(
                f"{source}:{node.start_mark.line + 1}: invalid YAML: the document expands to more than "
                f"{MAX_YAML_NODES} values (aliases repeating aliases?)"
            )
        expanded[id(node)] = total
        return total

    count(root, 0, frozenset())


def parse_yaml(text: str, source: str) -> tuple[Any, dict[DataPath, int]]:
    """The data of a YAML document, and the 1-based line of every mapping key and sequence item in it.

    Hostile documents are refused before they are built: see `_refuse_hostile_text` and
    `_refuse_explosive_nodes`."""
    _refuse_hostile_text(text, source)
    _refuse_deep_flow_nesting(text, source)
    loader = None
    recursion_limit = sys.getrecursionlimit()
    # The YAML composer recurses once per nesting level; a tight limit turns a 100 000-deep document into a
    # prompt RecursionError instead of seconds of recursion (the depth is then refused below).
    sys.setrecursionlimit(min(recursion_limit, _stack_depth() + _PARSER_STACK_HEADROOM))
    try:
        loader = NumberFriendlyYamlLoader(text)
        root = loader.get_single_node()
        if root is not None:
            _refuse_explosive_nodes(root, source)
        key_lines = _key_lines(root, source) if root is not None else {}
        data = loader.construct_document(root) if root is not None else None
    except yaml.MarkedYAMLError as error:
        mark = error.problem_mark or error.context_mark
        where = f"{source}:{mark.line + 1}" if mark else source
        detail = error.problem or error.context
        context_mark = error.context_mark
        if error.problem and error.context and context_mark is not None and context_mark.line != mark.line:
            # PyYAML notices an unclosed bracket or quote where it fails, often lines after the mistake.
            detail += f" ({error.context} that starts on line {context_mark.line + 1})"
        raise ScenarioError(f"{where}: invalid YAML: {detail}") from None
    except yaml.YAMLError as error:
        raise ScenarioError(f"{source}: invalid YAML: {error}") from None
    except RecursionError:
        raise ScenarioError(f"{source}: invalid YAML: nested deeper than {MAX_YAML_DEPTH} levels") from None
    except ValueError as error:
        # A number PyYAML cannot convert, e.g. an integer of more than 4300 digits.
        raise ScenarioError(f"{source}: invalid YAML: {error}") from None
    finally:
        sys.setrecursionlimit(recursion_limit)
        if loader is not None:
            loader.dispose()
    return data, key_lines


_PARSER_STACK_HEADROOM = 1000
"""Stack frames the YAML parser may use beyond the caller's: ample for `MAX_YAML_DEPTH` levels."""


def _stack_depth() -> int:
    """Frames on the current thread's stack."""
    frame, depth = sys._getframe(), 0
    while frame is not None:
        frame, depth = frame.f_back, depth + 1
    return depth


def _key_lines(node: yaml.Node, source: str, path: DataPath = (), open_nodes: frozenset = frozenset()) -> dict:
    """Line of each key and item below `node`, by data path; a key repeated in one mapping is an error."""
    lines: dict[DataPath, int] = {}
    if id(node) in open_nodes:  # a recursive alias: its lines are already recorded
        return lines
    open_nodes = open_nodes | {id(node)}
    if isinstance(node, yaml.MappingNode):
        # A key that is itself a list or mapping has no field path; construction will reject it anyway.
        children = [
            (key.value, key.start_mark.line + 1, value) for key, value in node.value if isinstance(key, yaml.ScalarNode)
        ]
    elif isinstance(node, yaml.SequenceNode):
        children = [(index, item.start_mark.line + 1, item) for index, item in enumerate(node.value)]
    else:
        children = []
    for key, line, child in children:
        child_path = (*path, key)
        if child_path in lines:
            first_line = lines[child_path]
            raise ScenarioError(f"{source}:{line}: {dotted(child_path)}: duplicate key (first at line {first_line})")
        lines[child_path] = line
        lines.update(_key_lines(child, source, child_path, open_nodes))
    return lines
