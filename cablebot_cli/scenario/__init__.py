"""The scenario file: a pydantic schema of the YAML, and the loader that turns a file into a `Scenario`.

A `Scenario` is frozen, fully validated and in SI units; it is the only thing that crosses from input to
computation. Poses are X = (x, y, z [m], ψ, θ, φ [rad]) in frame F of docs/model.md §1.1: origin at
the base centroid, z pointing DOWN from the base plane [R1], so the floor lies at z = robot.frame_height; a file
with `frame: z_up` is converted to F while it is validated.

The modules, by job: `fields` (field types and the base section), `robot`, `controller`, `trajectory`,
`disturbance` and `simulation` (the sections), `model` (the top-level `Scenario`, its echo and JSON Schema),
`frames` (a `frame: z_up` file converted to frame F), `yaml_reading` (YAML text with its defences against hostile
input), `overrides` (`--set`), `origins` and `messages` (where a bad value is and the one-paragraph message about
it), and `loader` (`load_scenario`).

Defaults live in the section models, once. This package stays light (pydantic, PyYAML, numpy; never numba, scipy
or h5py), so that `cablebot schema` and reading a scenario never pay for the kernel.
"""

from cablebot_cli.scenario.controller import Controller, Gains, LinearGains, LqrWeights, SlidingGains
from cablebot_cli.scenario.disturbance import (
    AccelerationDisturbance,
    Disturbance,
    MotorTorqueDisturbance,
    NoDisturbance,
)
from cablebot_cli.scenario.errors import ScenarioError
from cablebot_cli.scenario.fields import MAX_CABLES, MAX_DOFS, broadcast
from cablebot_cli.scenario.loader import load_scenario
from cablebot_cli.scenario.model import Scenario, scenario_json_schema, workspace_problem
from cablebot_cli.scenario.robot import Cable, Motor, Payload, Platform, Robot
from cablebot_cli.scenario.simulation import Dlcc, Limits, Simulation
from cablebot_cli.scenario.trajectory import (
    CircleTrajectory,
    SetPointTrajectory,
    Trajectory,
    Waypoint,
    WaypointTrajectory,
)
from cablebot_cli.scenario.yaml_reading import (
    MAX_SCENARIO_BYTES,
    MAX_YAML_DEPTH,
    MAX_YAML_NODES,
    read_input_text,
    read_yaml_document,
)

__all__ = [
    "MAX_CABLES",
    "MAX_DOFS",
    "MAX_SCENARIO_BYTES",
    "MAX_YAML_DEPTH",
    "MAX_YAML_NODES",
    "AccelerationDisturbance",
    "Cable",
    "CircleTrajectory",
    "Controller",
    "Disturbance",
    "Dlcc",
    "Gains",
    "Limits",
    "LinearGains",
    "LqrWeights",
    "Motor",
    "MotorTorqueDisturbance",
    "NoDisturbance",
    "Payload",
    "Platform",
    "Robot",
    "Scenario",
    "ScenarioError",
    "SetPointTrajectory",
    "Simulation",
    "SlidingGains",
    "Trajectory",
    "Waypoint",
    "WaypointTrajectory",
    "broadcast",
    "load_scenario",
    "read_input_text",
    "read_yaml_document",
    "scenario_json_schema",
    "workspace_problem",
]
