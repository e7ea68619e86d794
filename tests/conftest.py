"""Shared fixtures: the shipped example scenario, a writer of scenario files into `tmp_path`, and a way to make an
optional dependency look uninstalled."""

import builtins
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


@pytest.fixture
def uninstalled(monkeypatch):
    """Make the package `name` (and its submodules) fail to import, as if its extra were not installed, for the
    rest of the test: `uninstalled("xarray")`."""

    def hide(name: str) -> None:
        real_import = builtins.__import__

        def import_without(module, *args, **kwargs):
            if module == name or module.startswith(f"{name}."):
                raise ModuleNotFoundError(f"No module named {module!r}")
            return real_import(module, *args, **kwargs)

        monkeypatch.setattr(builtins, "__import__", import_without)

    return hide
