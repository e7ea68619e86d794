"""`cablebot simulate` and `cablebot gains` end to end, as a user runs them."""

import numpy as np
import pytest
from typer.testing import CliRunner

from cablebot_cli.cli import app
from cablebot_cli.results import read_result

SHORT_CIRCLE = ["scenarios/icasbot_circle.yaml", "--set", "trajectory.duration=1.0", "--set", "simulation.time_step=0.002"]


def test_a_second_simulate_refuses_and_force_gives_identical_datasets(tmp_path):
    output = tmp_path / "circle.h5"
    first = CliRunner().invoke(app, ["simulate", *SHORT_CIRCLE, "-o", str(output)])
    assert first.exit_code == 0, first.output
    assert "max position error" in first.output
    before = read_result(output)

    refused = CliRunner().invoke(app, ["simulate", *SHORT_CIRCLE, "-o", str(output)])
    assert refused.exit_code == 2 and "--force" in refused.output
    assert read_result(output).attrs["created_utc"] == before.attrs["created_utc"]

    forced = CliRunner().invoke(app, ["simulate", *SHORT_CIRCLE, "-o", str(output), "--force", "-q"])
    assert forced.exit_code == 0 and forced.output == ""
    after = read_result(output)
    assert after.datasets.keys() == before.datasets.keys()
    for path, values in before.datasets.items():
        np.testing.assert_array_equal(after.datasets[path], values, err_msg=path)


def test_the_result_echoes_every_resolved_choice_and_the_software_versions(tmp_path):
    output = tmp_path / "circle.h5"
    assert CliRunner().invoke(app, ["simulate", *SHORT_CIRCLE, "-o", str(output), "-q"]).exit_code == 0
    attributes = read_result(output).attrs
    for choice in ("viscous_friction", "cap_at_stall", "boundary_layer", "switching", "model_mass", "frame_height"):
        assert choice in attributes["scenario_yaml"]
    assert attributes["frame"] == "F: z down from the base plane"
    for package in ("python", "numpy", "scipy", "control", "numba"):
        assert attributes[f"version_{package}"]


def test_gains_prints_the_eq24_design_and_refuses_a_complex_mapping():
    """docs/model.md §7 check 3 through the CLI (k_d of z = 71.8842), and check 2: Table 3's x weights (Q = R = 1) have
    no real Eq. 20 roots, an input error for the smc law."""
    printed = CliRunner().invoke(app, ["gains", "scenarios/icasbot_p2p.yaml"])
    assert printed.exit_code == 0 and "71.8842" in printed.output and "83.666" in printed.output
    complex_roots = CliRunner().invoke(
        app, ["gains", "scenarios/icasbot_p2p_table3_dlcc.yaml", "--set", "controller.law=smc"]
    )
    assert complex_roots.exit_code == 2
    assert "No real sliding-mode gains (λ, k) for DOF x (k_p = 1 1/s², k_d = 1.73205 1/s)" in complex_roots.output
    assert "needs real roots of x² − k_d x + k_p = 0, i.e. k_d² ≥ 4 k_p" in complex_roots.output


def test_the_gains_header_and_notes_name_only_what_the_law_and_the_class_have():
    """The switching function and its boundary layer belong to the sliding-mode law; the rad/s^2 note to a class
    with rotational DOFs."""
    header_and_notes = {}
    for name in ("icasbot_circle", "fig9_fl", "fig9_planar_point"):
        printed = CliRunner().invoke(app, ["gains", f"scenarios/{name}.yaml"])
        assert printed.exit_code == 0
        lines = printed.output.splitlines()
        header_and_notes[name] = (lines[0], lines[-1])
    smc_header, spatial_note = header_and_notes["icasbot_circle"]
    assert "switching sat, boundary layer 10 m/s" in smc_header and spatial_note == "Rotational DOFs: k in rad/s^2."
    lqr_header, lqr_last = header_and_notes["fig9_fl"]
    assert lqr_header == (
        "gains of 'fig9_fl': law lqr (feedback linearisation: a = Xdd_d - k_d de - k_p e), design linear"
    )
    assert "Rotational DOFs" not in lqr_last  # the Fig. 9 point robot moves in x and z only
    point_header, point_last = header_and_notes["fig9_planar_point"]
    assert "switching sat" in point_header and "Rotational DOFs" not in point_last


@pytest.mark.parametrize("cached", [True, False])
def test_validate_says_when_the_first_run_will_compile_the_kernel(monkeypatch, cached):
    asked = []

    def cache_holds(specialisation: str) -> bool:
        asked.append(specialisation)
        return cached

    monkeypatch.setattr("cablebot_cli.jit.kernel_cache_is_warm", cache_holds)
    printed = CliRunner().invoke(app, ["validate", "scenarios/spatial_8cable_move.yaml"])
    assert printed.exit_code == 0, printed.output
    assert asked == ["6x8"]  # the 8-cable robot's own size: 6 DOFs on 8 cables
    assert ("its kernel compiles first" in printed.output) is not cached


def test_the_package_exposes_its_api_lazily():
    """load_scenario, simulate, find_dlcc, design_gains from the package, without importing numba
    until one of them is used."""
    import subprocess
    import sys

    probe = (
        "import sys, cablebot_cli as api; heavy = 'numba' in sys.modules; "
        "from cablebot_cli import dlcc, simulator; "
        "assert api.find_dlcc is dlcc.find_dlcc and api.simulate is simulator.simulate; print(heavy)"
    )
    assert subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True).stdout.strip() == "False"
