"""Which kind of cablebot input file a YAML document is, told by its top-level keys, and the command that runs it:
a file given to the wrong command is refused with the command it needs rather than with its first unknown key."""

from __future__ import annotations

from collections.abc import Mapping

SCENARIO, SWEEP, TUNE, MAP = "scenario", "sweep", "tune", "map"

_SCENARIO_SECTIONS = frozenset({"robot", "controller", "trajectory"})
_WHAT_RUNS_IT = {
    SCENARIO: "it has robot, controller or trajectory sections: run it with cablebot simulate, dlcc, statics, gains "
              "or validate, or name it as the base of a sweep, tune or map file",
    SWEEP: "it has a base and a grid or random section: run it with cablebot sweep",
    TUNE: "it has a base and parameters: run it with cablebot tune",
    MAP: "it has a base and a workspace section: run it with cablebot workspace",
}


def input_kind(document: Mapping) -> str | None:
    """SCENARIO, SWEEP, TUNE or MAP by the document's top-level keys, or None when they tell none of them."""
    keys = set(document)
    if "base" not in keys:
        return SCENARIO if keys & _SCENARIO_SECTIONS else None
    if keys & {"grid", "random"}:
        return SWEEP
    if "parameters" in keys:
        return TUNE
    return MAP if "workspace" in keys else None


def other_kind_message(document: object, source: str, expected: str) -> str | None:
    """The one-paragraph refusal of a document read from `source` that is plainly another kind of input file than
    `expected` (naming the command that runs it), or None when it is not."""
    if not isinstance(document, Mapping):
        return None
    kind = input_kind(document)
    if kind is None and expected == SCENARIO and "base" in document:
        # A sweep, tune or map file without the section that tells which: a scenario never has a base.
        return (f"{source}: this is not a scenario file: `base` names the scenario that a sweep, tune or map file "
                "runs (run those with cablebot sweep, tune or workspace)")
    if kind is None or kind == expected:
        return None
    return f"{source}: this is a {kind} file, not a {expected} file ({_WHAT_RUNS_IT[kind]})"
