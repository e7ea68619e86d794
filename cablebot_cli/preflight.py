"""One validation path: every check `simulate` and `dlcc` make before they integrate, also run by `validate`.

`preflight(scenario, command, source)` refuses (InputError, the message naming the file and the field) what the
command would refuse, and returns the warnings and the size estimate. The checks run cheapest first:

1. the size of the work (`budget`), before anything is allocated;
2. what the DLCC search needs (a `dlcc` section; `exact` only where its closed form holds; a step the float
   spacing can resolve);
3. the checks of `simulator.prepare` itself — a whole number of steps, the gain mapping of Eq. 20, motors that
   agree on `cap_at_stall`, a start pose where the cable Jacobian is well conditioned — through the very
   functions `prepare` calls. They load the compiled kernel module (numba), so `validate` loads it too: one path
   for every check matters more than a lighter `validate`;
4. the statics of the start pose (what `cablebot statics` prints): a warning when the motors cannot hold the
   robot at rest there with its payload — a cable that would have to push, or a torque beyond stall — which
   usually means anchors in another frame or a start pose outside the workspace.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cablebot_cli.budget import WorkEstimate, check_fits
from cablebot_cli.errors import InputError
from cablebot_cli.plausibility import plausibility_warnings
from cablebot_cli.scenario import Scenario

COMMANDS = ("simulate", "dlcc")
_SPACINGS_PER_TOLERANCE = 4.0
"""A DLCC tolerance closer than this many float spacings of payload_max cannot be reached by halving."""


@dataclass(frozen=True)
class PreflightReport:
    """What a command will do: its warnings (each `field: ...`) and its size."""

    warnings: list[str]
    work: WorkEstimate


def _named(source: str, error: InputError) -> InputError:
    """The same refusal with the file named first (the library's messages name the field only)."""
    message = str(error)
    return InputError(message if message.startswith(source) else f"{source}: {message}")


def _dlcc_checks(scenario: Scenario, source: str) -> list[str]:
    """Refuse a DLCC search the `dlcc` command would refuse; warn about a tolerance the search cannot reach."""
    from cablebot_cli.dlcc import require_exact_conditions

    settings = scenario.dlcc
    if settings is None:
        raise InputError(
            f"{source}: dlcc: the scenario has no dlcc section; add one (e.g. `dlcc: {{method: grid}}`) or use "
            "--set dlcc.method=grid"
        )
    if settings.method == "exact":
        require_exact_conditions(scenario)
    spacing = float(np.spacing(settings.payload_max))
    if settings.method == "linear" and settings.linear_search_step < _SPACINGS_PER_TOLERANCE * spacing:
        field = "dlcc.step" if settings.step is not None else "dlcc.tolerance"
        raise InputError(
            f"{source}: {field}: a linear-search step of {settings.linear_search_step:g} kg is below the float "
            f"resolution of payloads near payload_max = {settings.payload_max:g} kg ({spacing:.3g} kg); use a "
            "larger step"
        )
    if settings.tolerance < _SPACINGS_PER_TOLERANCE * spacing:
        return [
            f"dlcc.tolerance: {settings.tolerance:g} kg is below the float resolution of payloads near "
            f"payload_max ({spacing:.3g} kg); the search stops when its bracket stops shrinking"
        ]
    return []


def _model_checks(scenario: Scenario) -> None:
    """The checks of `simulator.prepare`, through the functions it calls, without sampling the whole reference."""
    from cablebot_cli.controllers.design import design_gains
    from cablebot_cli.simulator import _check_start, _step_count, reference_samples, robot_arrays, start_pose

    _step_count(scenario.duration, scenario.simulation.time_step)
    try:
        design_gains(scenario.controller, scenario.robot_class)
    except InputError as error:
        # Some gain-mapping refusals name the quantity but not the scenario field it comes from.
        raise error if str(error).startswith("controller.") else InputError(f"controller.gains: {error}") from None
    robot = robot_arrays(scenario)
    _check_start(scenario, robot, start_pose(scenario, reference_samples(scenario, np.zeros(1))))


def _start_statics_warnings(scenario: Scenario) -> list[str]:
    """A warning when the robot cannot be held at rest at its start pose (docs/model.md §10, statics)."""
    from cablebot_cli.compile_ahead import compile_for_the_fork
    from cablebot_cli.statics import statics_of
    from cablebot_cli.summary import statics_verdict

    compile_for_the_fork(scenario.robot_class.dof_count, scenario.robot.cable_count)
    equilibrium = statics_of(scenario)
    if equilibrium.feasible:
        return []
    field = "simulation.initial_pose" if scenario.simulation.initial_pose is not None else "trajectory"
    return [
        f"{field}: at the start pose at rest {statics_verdict(equilibrium)}; check the anchors' frame (z down from "
        "the base plane) and the start pose (`cablebot statics` prints the tensions)"
    ]


def preflight(scenario: Scenario, command: str, source: str) -> PreflightReport:
    """Run every check `command` ("simulate" or "dlcc") makes before integrating; refuse like it would.

    `source` names the scenario (its file) in every message. Returns the warnings and the size estimate.
    """
    if command not in COMMANDS:
        raise ValueError(f"unknown command {command!r}; expected one of {COMMANDS}")
    work = check_fits(scenario, command, source)
    warnings = plausibility_warnings(scenario)
    try:
        if command == "dlcc":
            warnings += _dlcc_checks(scenario, source)
        _model_checks(scenario)
        warnings += _start_statics_warnings(scenario)
    except InputError as error:
        raise _named(source, error) from None
    return PreflightReport(warnings=warnings, work=work)
