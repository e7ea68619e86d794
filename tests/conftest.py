"""Shared fixtures: the shipped example scenario, a writer of scenario files into `tmp_path`, a way to make an
optional dependency look uninstalled, and an alias bomb (`billion_laughs`) with the check that a command refuses it."""

import builtins
import os
import textwrap
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from cablebot_cli.cli import app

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


def billion_laughs(width: int, depth: int) -> str:
    """YAML whose aliases expand to width**depth strings ("billion laughs"), the last level under `name`."""
    lines = [f"l0: &l0 [{', '.join(['lol'] * width)}]"]
    for level in range(1, depth):
        lines.append(f"l{level}: &l{level} [{', '.join([f'*l{level - 1}'] * width)}]")
    return "\n".join(lines) + f"\nname: *l{depth - 1}\n"


def assert_alias_bomb_refused(tmp_path: Path, command: str) -> None:
    """`cablebot COMMAND FILE -o ...` on a billion-laughs FILE in the empty `tmp_path` exits 2 naming the file,
    its line and the expansion (refused before it expands: an expanded document would fail validation instead),
    and writes nothing."""
    path = tmp_path / "bomb.yaml"
    path.write_text(billion_laughs(10, 9), encoding="utf-8")
    result = CliRunner().invoke(app, [command, str(path), "-o", str(tmp_path / "out" / "bomb.h5"), "-q"])
    assert result.exit_code == 2, result.output
    message = " ".join(result.output.split())
    assert message.startswith(f"error: {path}:") and "invalid YAML: the document expands to more than" in message
    assert list(tmp_path.iterdir()) == [path]


EQ24_STIFFNESS = (10.0, 10.0, 83.666003)
EQ24_DAMPING = (10.954451, 22.803509, 71.884157)
"""The (k_p, k_d) of x, y, z that Eq. 24's LQR weights give (docs/model.md §4, and §7 check 3)."""


def decoupled_error(time: np.ndarray, initial_error: np.ndarray, stiffness, damping) -> np.ndarray:
    """Closed form of ë + k_d ė + k_p e = 0 with e(0) = e₀, ė(0) = 0, per DOF: shape (time, DOFs). With a known
    payload each DOF of the closed loop follows it exactly (docs/model.md §7, check 15)."""
    roots = np.stack([np.roots([1.0, d, k]) for k, d in zip(stiffness, damping)]).astype(complex)
    first, second = roots[:, 0], roots[:, 1]
    coefficient_first = -second * initial_error / (first - second)
    coefficient_second = first * initial_error / (first - second)
    return np.real(coefficient_first * np.exp(np.outer(time, first)) + coefficient_second * np.exp(np.outer(time, second)))


@contextmanager
def local_process_cluster(worker_count: int) -> Iterator[str]:
    """A Dask LocalCluster of `worker_count` single-threaded worker processes on 127.0.0.1 for the `with` block;
    yields its scheduler address. distributed's nanny writes the workers' environment (MALLOC_TRIM_THRESHOLD_,
    OMP_NUM_THREADS, PYTHONHASHSEED …) into this process's os.environ and leaves it there, where every later
    test's subprocess would inherit it (the memory test measured a third less growth under that malloc setting):
    the environment is put back as it was."""
    from distributed import LocalCluster

    environment = dict(os.environ)
    try:
        with LocalCluster(n_workers=worker_count, threads_per_worker=1, processes=True, host="127.0.0.1",
                          dashboard_address=None, scheduler_kwargs={"dashboard_address": "127.0.0.1:0"}) as cluster:
            yield cluster.scheduler_address
    finally:
        os.environ.clear()
        os.environ.update(environment)


@pytest.fixture(scope="module")
def cluster_address() -> Iterator[str]:
    """One cluster of two single-threaded worker processes for the library-level tests of a module."""
    with local_process_cluster(2) as address:
        yield address
