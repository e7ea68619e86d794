"""The scenario schema and loader: the shipped example, presets, defaults, strict typing, overrides, round trip."""

import copy
import hashlib
import math

import pytest
import yaml
from pydantic import ValidationError

from cablebot_cli.presets import ROBOT_PRESETS
from cablebot_cli.scenario import (
    Dlcc,
    Motor,
    Scenario,
    ScenarioError,
    broadcast,
    load_scenario,
    scenario_json_schema,
)

# A scenario that uses every kind of value the schema offers: per-DOF lists, per-motor lists, waypoints,
# an acceleration disturbance, per-DOF error bounds and a DLCC search.
RICH_SCENARIO_YAML = """\
name: rich-1.0
description: every kind of field
robot: icasbot
payload: {mass: 2, inertia_scaling: true}
controller:
  law: lqr
  switching: paper
  model_mass: known_payload
  gains:
    design: lqr
    position_weight: [10, 10, 700, 10, 10, 10]
    velocity_weight: [10, 50, 500, 10, 10, 10]
    input_weight: 0.1
trajectory:
  kind: waypoints
  waypoints:
  - {time: 0, pose: [0.05, 0, 0.45, 0, 0, 0]}
  - {time: 5, pose: [0, 0, 0.1, 0, 0.1, 0]}
disturbance:
  kind: acceleration
  amplitude: [0.5, 0.5, 0.5, 0, 0, 0]
simulation: {time_step: 2.0e-3, record_every: 10, initial_pose: [0.05, 0, 0.45, 0, 0, 0]}
limits: {position_error: 0.12, dof_error: [0.1, 0.1, 0.1, 0.2, 0.2, 0.2], error_window: final, min_tension: 0}
dlcc: {method: bisect, payload_min: 1, payload_max: 8, tolerance: 0.005}
"""


@pytest.fixture
def minimal_path(write_scenario, minimal_scenario_yaml):
    return write_scenario(minimal_scenario_yaml)


def test_the_shipped_example_loads_with_its_values(example_scenario_path):
    scenario = load_scenario(example_scenario_path)

    assert scenario.name == "icasbot_circle"
    assert scenario.trajectory.kind == "circle"
    assert scenario.trajectory.center == (0.0, 0.0, 0.45)
    assert scenario.trajectory.radius == 0.05
    assert scenario.controller.gains.sliding_slope == 20.0
    assert scenario.controller.gains.switching_gain == 200.0
    assert scenario.controller.model_mass == "known_payload"
    assert scenario.limits.position_error == 0.1
    assert scenario.duration == 8.0
    assert [motor.stall_torque for motor in scenario.robot.motor_list] == [0.75] * 6


def test_icasbot_preset_is_the_model_geometry(minimal_path):
    robot = load_scenario(minimal_path).robot

    # docs/model.md §2 table; cables 1..6 = V1–P2, V1–P3, V2–P3, V2–P1, V3–P1, V3–P2.
    v1, v2, v3 = (0, 0.681273, 0), (-0.59, -0.340637, 0), (0.59, -0.340637, 0)
    p1, p2, p3 = (0, -0.098150, 0), (0.085, 0.049075, 0), (-0.085, 0.049075, 0)
    expected_pairs = [(v1, p2), (v1, p3), (v2, p3), (v2, p1), (v3, p1), (v3, p2)]
    for cable, (base_point, platform_point) in zip(robot.cables, expected_pairs, strict=True):
        assert cable.base_point == pytest.approx(base_point, abs=1e-6)
        assert cable.platform_point == pytest.approx(platform_point, abs=1e-6)
    assert robot.frame_height == 1.2
    assert robot.platform.mass == 1.1
    assert robot.platform.inertia == pytest.approx((1.8478e-3, 1.8478e-3, 3.6956e-3), rel=1e-4)
    assert robot.motors == Motor(
        stall_torque=0.75, no_load_speed=286.47, drum_radius=0.015, rotor_inertia=3.30921e-6
    )


def test_overrides_apply_to_an_expanded_preset_without_changing_it(minimal_path):
    preset_before = copy.deepcopy(ROBOT_PRESETS)

    scenario = load_scenario(minimal_path, ["robot.platform.mass=2.0", "robot.cables.0.base_point=[0, 0.7, 0]"])

    assert scenario.robot.platform.mass == 2.0
    assert scenario.robot.cables[0].base_point == (0.0, 0.7, 0.0)
    assert scenario.robot.cables[1].base_point == pytest.approx((0, 0.681273, 0), abs=1e-6)
    assert ROBOT_PRESETS == preset_before


def test_overrides_set_values_create_sections_and_apply_in_order(minimal_path):
    scenario = load_scenario(minimal_path, ["payload.mass=2", "dlcc.method=bisect", "payload.mass=3.5"])

    assert scenario.payload.mass == 3.5
    assert scenario.dlcc == Dlcc(method="bisect")


def test_a_preset_can_be_selected_by_an_override(write_scenario, minimal_scenario_yaml):
    explicit = yaml.safe_dump({"robot": ROBOT_PRESETS["icasbot"]}, sort_keys=False)
    path = write_scenario(minimal_scenario_yaml.replace("robot: icasbot\n", explicit))

    scenario = load_scenario(path, ["robot.platform.mass=5", "robot=icasbot", "robot.gravity=9.8"])

    assert scenario.robot.platform.mass == 1.1  # the preset replaced the whole section
    assert scenario.robot.gravity == 9.8


@pytest.mark.parametrize(
    ("override", "expected"),
    [
        ("payload.mass", "expected PATH=VALUE"),
        ("payload..mass=1", "expected PATH=VALUE"),
        ("=1", "expected PATH=VALUE"),
        ("name.first=x", "cannot set 'first' inside name"),
        ("robot.cables.6.base_point=[0, 0, 0]", "expected an index 0..5 into robot.cables"),
        ("robot.cables.first.base_point=[0, 0, 0]", "found 'first'"),
        ("payload.mass=[1", "expected a YAML value"),
    ],
)
def test_a_malformed_override_is_an_error_naming_it(minimal_path, override, expected):
    with pytest.raises(ScenarioError) as raised:
        load_scenario(minimal_path, [override])

    assert f"--set {override}" in str(raised.value)
    assert expected in str(raised.value)


def test_a_schema_violation_from_an_override_names_the_override(minimal_path):
    with pytest.raises(ScenarioError) as raised:
        load_scenario(minimal_path, ["payload.mass=-1"])

    message = str(raised.value)
    assert f"{minimal_path} (--set payload.mass=-1): payload.mass: expected a number greater than or equal to 0" in (
        message
    )
    assert "found -1" in message


def test_the_resolved_yaml_is_explicit_and_complete(minimal_path):
    resolved = yaml.safe_load(load_scenario(minimal_path).to_yaml())

    assert len(resolved["robot"]["cables"]) == 6
    assert resolved["robot"]["motors"]["viscous_friction"] == 1e-4
    assert resolved["simulation"]["time_step"] == 1e-3
    assert resolved["disturbance"] == {"kind": "none"}
    assert resolved["limits"]["max_pitch"] == math.radians(80.0)
    assert resolved["dlcc"] is None


@pytest.mark.parametrize("text_name", ["minimal", "rich"])
def test_round_trip_through_the_resolved_yaml(write_scenario, minimal_scenario_yaml, text_name):
    text = {"minimal": minimal_scenario_yaml, "rich": RICH_SCENARIO_YAML}[text_name]
    original = load_scenario(write_scenario(text, "original.yaml"))

    reloaded = load_scenario(write_scenario(original.to_yaml(), "resolved.yaml"))

    assert reloaded == original
    assert reloaded.to_yaml() == original.to_yaml()
    assert reloaded.sha256() == original.sha256()
    assert Scenario.from_yaml(original.to_yaml()) == original


def test_sha256_is_the_digest_of_the_resolved_yaml(minimal_path):
    scenario = load_scenario(minimal_path)
    heavier = load_scenario(minimal_path, ["payload.mass=1"])

    assert scenario.sha256() == hashlib.sha256(scenario.to_yaml().encode("utf-8")).hexdigest()
    assert scenario.sha256() != heavier.sha256()


def test_rich_scenario_values(write_scenario):
    scenario = load_scenario(write_scenario(RICH_SCENARIO_YAML))

    assert scenario.controller.gains.position_weight == (10.0, 10.0, 700.0, 10.0, 10.0, 10.0)
    assert broadcast(scenario.controller.gains.input_weight, 6) == (0.1,) * 6
    assert scenario.trajectory.waypoints[1].pose == (0.0, 0.0, 0.1, 0.0, 0.1, 0.0)
    assert scenario.duration == 5.0  # the last waypoint's time
    assert scenario.simulation.time_step == 2e-3
    assert scenario.limits.error_window == "final"
    assert scenario.dlcc.linear_search_step == 0.005  # defaults to the tolerance


def test_defaults(minimal_path):
    scenario = load_scenario(minimal_path)

    assert scenario.description == ""
    assert (scenario.payload.mass, scenario.payload.inertia_scaling) == (0.0, False)
    assert scenario.controller.law == "smc"
    assert scenario.controller.switching == "sat"
    assert scenario.controller.boundary_layer == 10.0
    assert scenario.controller.model_mass == "nominal"
    assert scenario.trajectory.radius == 0.05
    assert scenario.trajectory.duration == 8.0
    assert scenario.disturbance.kind == "none"
    simulation = scenario.simulation
    assert (simulation.time_step, simulation.duration, simulation.initial_pose) == (1e-3, None, None)
    assert simulation.initial_velocity is None  # at rest
    assert simulation.record_every == 1
    limits = scenario.limits
    assert (limits.position_error, limits.dof_error, limits.min_tension) == (None, None, 0.0)  # [R12]
    assert (limits.error_window, limits.error_window_start) == ("all", 0.0)
    assert limits.max_condition == 1e6
    assert limits.max_pitch == pytest.approx(1.3963, abs=1e-4)
    assert scenario.dlcc is None
    dlcc = Dlcc()
    assert (dlcc.method, dlcc.payload_min, dlcc.payload_max, dlcc.tolerance, dlcc.batch_size) == (
        "grid", 0.0, 20.0, 0.01, 8
    )


def test_motor_torque_disturbance_defaults_are_eq23(minimal_path):
    disturbance = load_scenario(minimal_path, ["disturbance={kind: motor_torque}"]).disturbance

    assert (disturbance.amplitude, disturbance.frequency, disturbance.phase) == (0.5, 5.0, 0.0)


def test_simulation_duration_overrides_the_trajectory_duration(minimal_path):
    assert load_scenario(minimal_path, ["simulation.duration=3"]).duration == 3.0


def test_per_motor_parameters(minimal_path):
    motor = "{stall_torque: 0.75, no_load_speed: 286.47, drum_radius: 0.015, rotor_inertia: 0}"
    motors = [motor] * 5 + [motor.replace("0.75", "1.5")]

    robot = load_scenario(minimal_path, [f"robot.motors=[{', '.join(motors)}]"]).robot

    assert [m.stall_torque for m in robot.motor_list] == [0.75] * 5 + [1.5]
    with pytest.raises(ScenarioError, match=r"robot\.motors: expected a list of exactly 6 motors .*, got 5; one motor shared"):
        load_scenario(minimal_path, [f"robot.motors=[{', '.join(motors[:5])}]"])


def test_broadcast():
    assert broadcast(2, 6) == (2.0,) * 6
    assert broadcast(2, 3) == (2.0,) * 3
    assert broadcast([1, 2, 3, 4, 5, 6], 6) == (1.0, 2.0, 3.0, 4.0, 5.0, 6.0)
    assert all(isinstance(value, float) for value in broadcast(2, 6))
    with pytest.raises(ValueError, match="got 5"):
        broadcast([1, 2, 3, 4, 5], 6)


@pytest.mark.parametrize(
    ("override", "expected"),
    [
        ("payload.mass='0.5'", "expected a valid number, found '0.5' (a string)"),
        ("payload.mass=true", "expected a valid number, found true (a boolean)"),
        ("simulation.time_step=.inf", "expected a finite number"),
        ("controller.gains.sliding_slope=.nan", "expected a finite number"),
        ("payload.inertia_scaling=1", "expected a valid boolean"),
        ("simulation.record_every=2.0", "expected a valid integer"),
        ("name=5", "expected a valid string"),
        ("controller.gains.sliding_slope=[1, 2, '3', 4, 5, 6]", "sliding_slope[2]: expected a valid number"),
    ],
)
def test_typing_is_strict(minimal_path, override, expected):
    with pytest.raises(ScenarioError) as raised:
        load_scenario(minimal_path, [override])

    assert expected in str(raised.value)


def test_an_int_is_accepted_for_a_float(minimal_path):
    scenario = load_scenario(minimal_path, ["payload.mass=2", "controller.gains.sliding_slope=[1, 2, 3, 4, 5, 6]"])

    assert scenario.payload.mass == 2.0 and isinstance(scenario.payload.mass, float)
    assert all(isinstance(value, float) for value in scenario.controller.gains.sliding_slope)


def test_an_exponent_without_a_dot_is_a_number(write_scenario, minimal_scenario_yaml):
    path = write_scenario(minimal_scenario_yaml + "simulation:\n  time_step: 1e-4\n")

    assert load_scenario(path).simulation.time_step == 1e-4


def test_models_are_frozen(minimal_path):
    scenario = load_scenario(minimal_path)

    with pytest.raises(ValidationError):
        scenario.payload.mass = 3.0


@pytest.mark.parametrize(
    ("override", "field", "expected"),
    [
        ("trajectory.center=[0, 0, 0]", "trajectory.center", "z = 0 m is outside the workspace (0 < z < 1.2 m)"),
        (  # the circle's lowest point, named as such (not its centre)
            "trajectory={kind: circle, center: [0, 0, 1.18], radius: 0.05, duration: 8, plane: xz}",
            "trajectory.center",
            "on the circle about this centre (radius 0.05 m, plane xz), z = 1.23 m is outside the workspace "
            "(0 < z < 1.2 m)",
        ),
        (  # the start pose of a circle run is a pose of its own
            "simulation.initial_pose=[0, 0, 1.5, 0, 0, 0]",
            "simulation.initial_pose",
            "simulation.initial_pose: z = 1.5 m is outside the workspace (0 < z < 1.2 m)",
        ),
        (
            "simulation.initial_pose=[0, 0, 0.5, 0, 1.4, 0]",
            "simulation.initial_pose",
            "pitch θ = 1.4 rad is outside the workspace",
        ),
        (
            "trajectory={kind: waypoints, waypoints: [{time: 0, pose: [0, 0, 0.5, 0, 0, 0]}, "
            "{time: 2, pose: [0, 0, 1.3, 0, 0, 0]}]}",
            "trajectory.waypoints[1].pose",
            "z = 1.3 m is outside the workspace (0 < z < 1.2 m)",
        ),
        (
            "trajectory={kind: waypoints, waypoints: [{time: 0.5, pose: [0, 0, 0.5, 0, 0, 0]}, "
            "{time: 2, pose: [0, 0, 0.4, 0, 0, 0]}]}",
            "trajectory.waypoints[0].time",
            "expected the first waypoint at time 0 s, found 0.5 s",
        ),
        (
            "robot.cables.1.platform_point=[0.085, 0.049074772881118195, 0]",
            "robot.cables[1]",
            "cables[0] and cables[1] share both",
        ),
        (
            "limits={error_window: final, error_window_start: 2}",
            "limits.error_window_start",
            "expected 0 with error_window 'final'",
        ),
        (  # a window opening after the run ends bounds no step: the run reported a max error of 0 m
            "limits.error_window_start=1000",
            "limits.error_window_start",
            "expected a time before the run ends",
        ),
    ],
)
def test_cross_field_checks(minimal_path, override, field, expected):
    with pytest.raises(ScenarioError) as raised:
        load_scenario(minimal_path, [override])

    assert f"{field}: " in str(raised.value)
    assert expected in str(raised.value)


def test_collinear_platform_points_are_degenerate(minimal_path):
    overrides = [f"robot.cables.{index}.platform_point=[{0.01 * index}, 0, 0]" for index in range(6)]

    with pytest.raises(ScenarioError, match="platform_point entries to span a plane, found them all on one line"):
        load_scenario(minimal_path, overrides)


def test_a_duplicate_key_is_an_error(write_scenario, minimal_scenario_yaml):
    path = write_scenario(minimal_scenario_yaml + "payload:\n  mass: 1\n  mass: 2\n")

    with pytest.raises(ScenarioError, match=r":12: payload\.mass: duplicate key \(first at line 11\)"):
        load_scenario(path)


def test_json_schema_documents_every_field():
    schema = scenario_json_schema()
    models = {"Scenario": schema, **schema["$defs"]}

    undocumented = [
        f"{model}.{name}"
        for model, definition in models.items()
        for name, field in definition.get("properties", {}).items()
        if not field.get("description")
    ]
    assert undocumented == []
    assert all(definition["additionalProperties"] is False for definition in models.values())
    assert {"type": "string", "enum": ["icasbot"], "description": "Name of a robot preset."} in schema["properties"][
        "robot"
    ]["anyOf"]
    motor = schema["$defs"]["Motor"]["properties"]
    assert "[A2]" in motor["viscous_friction"]["description"]
    assert "N·m·s/rad" in motor["viscous_friction"]["description"]
    assert "[R6]" in motor["cap_at_stall"]["description"]
    assert "[R8]" in schema["$defs"]["Controller"]["properties"]["switching"]["description"]
