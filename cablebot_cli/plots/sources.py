"""What the figures read from a result file beyond its datasets: a run's recording, the robot's DOFs and cable
count, and the error bound E."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cablebot_cli.errors import InputError
from cablebot_cli.outcome import Recording, Run
from cablebot_cli.results import ResultFile
from cablebot_cli.scenario import read_yaml_document
from cablebot_cli.robot.classes import SPATIAL_DOF_NAMES

TRANSLATIONAL_DOF_NAMES: tuple[str, ...] = SPATIAL_DOF_NAMES[:3]
"""The position coordinates x, y, z; a class's DOFs named so come first, its angles after them."""


@dataclass(frozen=True)
class DofGroups:
    """A robot class's DOFs as the figures split them: the positions [m], then the angles [rad] (maybe none)."""

    translational: tuple[str, ...]  # e.g. ("x", "z") for a planar robot
    rotational: tuple[str, ...]  # e.g. ("pitch",), or () for a point mass

    @property
    def translation_columns(self) -> slice:
        """The columns of the positions in a per-DOF array (N, n)."""
        return slice(0, len(self.translational))

    @property
    def rotation_columns(self) -> slice:
        """The columns of the angles in a per-DOF array (N, n)."""
        return slice(len(self.translational), len(self.translational) + len(self.rotational))

    @property
    def error_norm_symbol(self) -> str:
        """"‖e_xyz‖", or "‖e_xz‖" for a planar robot: the translational error norm that E bounds."""
        return f"‖e_{''.join(self.translational)}‖"


def dof_groups(run: Run) -> DofGroups:
    """The DOFs of the robot class that made `run` (its monitors carry the class's DOF names)."""
    names = run.monitors.dof_names
    translational = tuple(name for name in names if name in TRANSLATIONAL_DOF_NAMES)
    return DofGroups(translational=translational, rotational=names[len(translational):])


def cable_count(result: ResultFile) -> int:
    """m, the robot's number of cables (and motors): the length of the file's `cable_number` scale."""
    return int(result.datasets["cable_number"].size)


@dataclass(frozen=True)
class ErrorBound:
    """The scenario's bound E on the translational error norm ‖e_xyz‖ and the time window in which it is checked
    (`limits` section)."""

    bound_m: float
    window: str  # "all": from window_start_s to the end (tracking); "final": at the end time only (point-to-point)
    window_start_s: float

    @property
    def label(self) -> str:
        """Legend text, e.g. "E = 0.1 m (error bound)" or "E = 0.01 m (checked at the end time only)"."""
        if self.window == "final":
            return f"E = {self.bound_m:g} m (checked at the end time only)"
        if self.window_start_s > 0.0:
            return f"E = {self.bound_m:g} m (error bound from t = {self.window_start_s:g} s)"
        return f"E = {self.bound_m:g} m (error bound)"


def error_bound(result: ResultFile) -> ErrorBound | None:
    """The error bound of the resolved scenario stored in the file (`limits.position_error`), None without one."""
    scenario = read_yaml_document(str(result.attrs.get("scenario_yaml") or ""), f"{result.path} (scenario_yaml)")
    limits = (scenario.get("limits") if isinstance(scenario, dict) else None) or {}
    if not isinstance(limits, dict):
        raise InputError(f"{result.path}: the scenario_yaml attribute has no limits mapping")
    bound = limits.get("position_error")
    if bound is None:
        return None
    return ErrorBound(
        bound_m=float(bound),
        window=str(limits.get("error_window", "all")),
        window_start_s=float(limits.get("error_window_start", 0.0)),
    )


def recorded_run(result: ResultFile, group: str = "") -> tuple[Run, Recording]:
    """The run stored in `group` ("" for a simulation file) and its recording; InputError when it has none."""
    run = result.run(group)
    if run.recording is None:
        raise InputError(f"{result.path}: the run in '{group or '/'}' has no recorded time series to plot")
    return run, run.recording


def has_recording(result: ResultFile, group: str) -> bool:
    """Whether `group` holds a run with a recorded time series."""
    return f"{group}/time" in result.datasets if group else "time" in result.datasets


def position_error_norm(recording: Recording, dofs: DofGroups) -> np.ndarray:
    """(N,) ‖e_xyz‖ (‖e_xz‖ for a planar robot) at every sample, m: the Euclidean norm of the translational error,
    the quantity E bounds."""
    return np.linalg.norm(recording.error[:, dofs.translation_columns], axis=1)


def envelope_usage(recording: Recording) -> np.ndarray:
    """(N, m) how much of its torque–speed envelope each motor uses: τ_c/τ_u where τ_c ≥ 0, τ_c/τ_l where
    τ_c < 0 (the ratio the monitors reduce; > 1 is outside the envelope)."""
    torque = recording.motor_torque
    limit = np.where(torque >= 0.0, recording.torque_upper, recording.torque_lower)
    return torque / limit


def run_description(group: str, run: Run) -> str:
    """"payload 4 kg" for a simulation file, "dlcc/first_infeasible, payload 14.66 kg" for a run inside a DLCC file."""
    payload = f"payload {run.payload_mass:.4g} kg"
    return f"{group}, {payload}" if group else payload
