"""Shared fixtures: the shipped example scenario, and a writer of scenario files into `tmp_path`."""

import textwrap
from pathlib import Path

import pytest

REPOSITORY = Path(__file__).resolve().parents[1]

MINIMAL_SCENARIO_YAML = """\
name: minimal
robot: icasbot
controller:
  gains:
    design: sliding
    sliding_slope: 20.0
    switching_gain: 200.0
trajectory:
  kind: circle
"""
"""The smallest valid scenario: a preset robot, Table 2 gains, the Table 1 circle; everything else defaulted."""


@pytest.fixture
def example_scenario_path() -> Path:
    """The shipped example, scenarios/icasbot_circle.yaml."""
    return REPOSITORY / "scenarios" / "icasbot_circle.yaml"


@pytest.fixture
def minimal_scenario_yaml() -> str:
    return MINIMAL_SCENARIO_YAML


@pytest.fixture
def write_scenario(tmp_path):
    """Write YAML text (dedented) to a new file in `tmp_path` and return its path."""

    def write(text: str, name: str = "scenario.yaml") -> Path:
        path = tmp_path / name
        path.write_text(textwrap.dedent(text), encoding="utf-8")
        return path

    return write
