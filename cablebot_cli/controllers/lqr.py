"""LQR design of the error-system gains and their mapping to sliding-mode gains (docs/model.md §4.2).

The tracking error e = X − X_d of each of the n DOFs of the robot class (six for a spatial platform: x, y, z [m],
ψ, θ, φ [rad], frame F of docs/model.md §1.1) is a double integrator driven by the virtual acceleration u = ë (Eq. 17,
corrected in [R9]). With block-diagonal Q and diagonal R the 2n-state LQR (Eq. 14–16) decouples into n 2-state
problems, each giving the law u = −k_p e − k_d ė. The paper prints K_F = −[k_p, k_d]; this module returns the
positive gains. Per-DOF arrays below are (n,); the spatial DOF names are used where none are given.

Inside the boundary layer of the switching function the sliding-mode law a = Ẍ_d − λė − kσ(s), s = ė + λe,
with slope σ' = dσ/ds, is the same linear law when σ'kλ = k_p and σ'k + λ = k_d (Eq. 20, with 0.1 replaced
by σ').

Units per DOF: translation (rotation) k_p in 1/s², k_d and λ in 1/s, k in m/s² (rad/s²), σ' in s/m (s/rad).
Q weights e² and ė², R weights u², so only the ratios q1/r [1/s⁴] and q2/r [1/s²] matter.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from cablebot_cli.errors import InputError
from cablebot_cli.robot.classes import SPATIAL_DOF_NAMES

DOF_COUNT = len(SPATIAL_DOF_NAMES)
"""Number of generalised coordinates of a spatial platform, X = (x, y, z, ψ, θ, φ): the most a class has."""

PAPER_SWITCHING_SLOPE = 0.1
"""In-band slope of the paper's switching function, Eq. 19 (σ = 0.1 s), s/m; = 1/Φ for `sat` with Φ = 10."""

DISCRIMINANT_CLAMP_RELATIVE = 1e-9
"""A mapping discriminant k_d² − 4k_p in [−1e-9·k_d², 0) is rounding, clamped to 0 (docs/model.md §4.2)."""


class GainMappingError(InputError):
    """The linear gains (k_p, k_d) of some DOF have no real sliding-mode equivalent (λ, k) (Eq. 20)."""


class ErrorSystemLqr(NamedTuple):
    """Solution of the 12-state error-system LQR, state order [e₁, ė₁, …, e₆, ė₆] (docs/model.md [R9])."""

    gain_matrix: np.ndarray
    """(6, 12) K with u = −K x; the paper's K_F = −K (Eq. 16)."""
    riccati_solution: np.ndarray
    """(12, 12) stabilising solution of the algebraic Riccati equation (Eq. 15), the paper's S."""
    closed_loop_eigenvalues: np.ndarray
    """(12,) complex eigenvalues of A − BK, 1/s."""


class GainTableRow(NamedTuple):
    """One DOF of a gain table, in the units of the module docstring."""

    dof: str
    stiffness: float
    damping: float
    sliding_slope: float
    switching_gain: float
    slow_pole: complex
    fast_pole: complex


def error_system_matrices(dof_count: int = DOF_COUNT) -> tuple[np.ndarray, np.ndarray]:
    """State-space matrices of the n decoupled error double integrators (Eq. 17, corrected in [R9]).

    Returns
    -------
    state_matrix : (2n, 2n) ndarray
        A = blkdiag(n × [[0, 1], [0, 0]]), state order [e₁, ė₁, …, e_n, ė_n].
    input_matrix : (2n, n) ndarray
        B = blkdiag(n × [0; 1]); the input is the virtual acceleration u = ë (m/s², rad/s²).
    """
    identity = np.eye(dof_count)
    state_matrix = np.kron(identity, np.array([[0.0, 1.0], [0.0, 0.0]]))
    input_matrix = np.kron(identity, np.array([[0.0], [1.0]]))
    return state_matrix, input_matrix


def _dof_vector(values: ArrayLike, quantity: str, allow_zero: bool) -> np.ndarray:
    """`values` as an (n,) float array, 1 ≤ n ≤ 6; InputError unless all are finite and > 0 (≥ 0 if
    `allow_zero`)."""
    vector = np.asarray(values, dtype=float)
    if vector.ndim != 1 or not 1 <= vector.size <= DOF_COUNT:
        raise InputError(f"{quantity} needs one value per DOF (at most {DOF_COUNT}), got shape {vector.shape}.")
    lower_bound_met = vector >= 0.0 if allow_zero else vector > 0.0
    if not np.all(np.isfinite(vector) & lower_bound_met):
        expected = "finite and ≥ 0" if allow_zero else "finite and > 0"
        raise InputError(f"{quantity} must be {expected} for every DOF, got {vector.tolist()}.")
    return vector


def solve_error_system_lqr(
    position_weight: ArrayLike, velocity_weight: ArrayLike, input_weight: ArrayLike
) -> ErrorSystemLqr:
    """Solve the 12-state error-system LQR with one `control.lqr` call (Eq. 14–16, docs/model.md §4.2).

    Parameters
    ----------
    position_weight : (6,) array_like
        q1 per DOF, the Q entry weighting e² (Q = blkdiag(diag(q1_i, q2_i))); > 0.
    velocity_weight : (6,) array_like
        q2 per DOF, the Q entry weighting ė²; ≥ 0.
    input_weight : (6,) array_like
        r per DOF, R = diag(r_i) weighting ë²; > 0.

    Returns
    -------
    ErrorSystemLqr
        Gain matrix (6, 12), Riccati solution (12, 12) and closed-loop eigenvalues (12,).

    Raises
    ------
    InputError
        If a weight vector does not have six entries or a weight is out of range.
    """
    q1 = _dof_vector(position_weight, "LQR position weight q1", allow_zero=False)
    q2 = _dof_vector(velocity_weight, "LQR velocity weight q2", allow_zero=True)
    r = _dof_vector(input_weight, "LQR input weight r", allow_zero=False)
    if not q1.size == q2.size == r.size:
        raise InputError(f"LQR weights need the same number of DOFs, got {q1.size}, {q2.size} and {r.size}.")
    state_matrix, input_matrix = error_system_matrices(q1.size)
    state_weight = np.diag(np.column_stack((q1, q2)).ravel())
    import control  # python-control pulls in matplotlib and scipy.signal (1.5 s): only when an LQR is designed

    gain_matrix, riccati_solution, closed_loop_eigenvalues = control.lqr(
        state_matrix, input_matrix, state_weight, np.diag(r)
    )
    return ErrorSystemLqr(
        np.asarray(gain_matrix), np.asarray(riccati_solution), np.asarray(closed_loop_eigenvalues)
    )


def design_linear_gains(
    position_weight: ArrayLike, velocity_weight: ArrayLike, input_weight: ArrayLike
) -> tuple[np.ndarray, np.ndarray]:
    """LQR gains of the law u = −k_p e − k_d ė for each DOF (Eq. 16, docs/model.md §4.2).

    Parameters are those of `solve_error_system_lqr`. Each DOF's gains are the diagonal 1×2 block of the
    12-state gain matrix; the off-diagonal blocks vanish because Q and R are block-diagonal ([R9]).

    Returns
    -------
    stiffness : (6,) ndarray
        k_p per DOF, 1/s² (positive; the paper prints −k_p).
    damping : (6,) ndarray
        k_d per DOF, 1/s (positive; the paper prints −k_d).
    """
    gain_matrix = solve_error_system_lqr(position_weight, velocity_weight, input_weight).gain_matrix
    dof_count = gain_matrix.shape[0]
    dof_index = np.arange(dof_count)
    diagonal_blocks = gain_matrix.reshape(dof_count, dof_count, 2)[dof_index, dof_index]
    return diagonal_blocks[:, 0].copy(), diagonal_blocks[:, 1].copy()


def double_integrator_gains_closed_form(
    q1: ArrayLike, q2: ArrayLike, r: ArrayLike
) -> tuple[np.ndarray, np.ndarray]:
    """Closed-form LQR gains of ë = u with Q = diag(q1, q2), R = r (docs/model.md §4.2).

    k_p = √(q1/r), k_d = √(q2/r + 2√(q1/r)). Vectorised: the inputs broadcast against each other.

    Returns
    -------
    stiffness : ndarray
        k_p, 1/s².
    damping : ndarray
        k_d, 1/s.
    """
    stiffness = np.sqrt(np.asarray(q1, dtype=float) / np.asarray(r, dtype=float))
    damping = np.sqrt(np.asarray(q2, dtype=float) / np.asarray(r, dtype=float) + 2.0 * stiffness)
    return stiffness, damping


def closed_loop_poles(stiffness: ArrayLike, damping: ArrayLike) -> np.ndarray:
    """Roots of s² + k_d s + k_p, the error dynamics ë = −k_p e − k_d ė of each DOF.

    The fast root is −(k_d + √(k_d² − 4k_p))/2 and the slow root is k_p divided by it (their product is
    k_p), which avoids cancellation when k_d² ≫ k_p.

    Parameters
    ----------
    stiffness : (6,) array_like
        k_p, 1/s²; > 0.
    damping : (6,) array_like
        k_d, 1/s; ≥ 0.

    Returns
    -------
    (6, 2) complex ndarray
        Column 0 the slow pole, column 1 the fast pole, 1/s. A complex pair has equal magnitudes; then
        column 0 holds the root with the positive imaginary part. With the Eq. 20 mapping the poles are
        −σ'k (slow) and −λ (fast).
    """
    stiffness = np.asarray(stiffness, dtype=float)
    damping = np.asarray(damping, dtype=float)
    discriminant_root = np.sqrt((damping**2 - 4.0 * stiffness).astype(complex))
    fast_pole = -0.5 * (damping + discriminant_root)
    return np.stack((stiffness / fast_pole, fast_pole), axis=-1)


def _mapping_failure_message(
    stiffness: np.ndarray, damping: np.ndarray, failing: np.ndarray, dof_names: tuple[str, ...]
) -> str:
    """One-paragraph explanation of why the DOFs flagged in `failing` have no Eq. 20 mapping."""
    listed = ", ".join(
        f"{dof_names[i]} (k_p = {stiffness[i]:.6g} 1/s², k_d = {damping[i]:.6g} 1/s)"
        for i in np.flatnonzero(failing)
    )
    return (
        f"No real sliding-mode gains (λ, k) for DOF {listed}: the in-band mapping of Eq. 20 needs real roots "
        "of x² − k_d x + k_p = 0, i.e. k_d² ≥ 4 k_p (q2/r ≥ 2√(q1/r) in LQR weights). "
        "Choose other weights, or use the `lqr` control law, which needs no mapping."
    )


def sliding_gains_from_linear(
    stiffness: ArrayLike, damping: ArrayLike, switching_slope: float, dof_names: tuple[str, ...] = SPATIAL_DOF_NAMES
) -> tuple[np.ndarray, np.ndarray]:
    """Sliding-mode gains equivalent in the boundary layer to u = −k_p e − k_d ė (Eq. 20, docs/model.md §4.2).

    Solves σ'kλ = k_p and σ'k + λ = k_d: λ and σ'k are the roots of x² − k_d x + k_p = 0, and λ is taken
    as the larger root. A discriminant k_d² − 4k_p within 1e-9·k_d² below zero is clamped to zero
    (a repeated root, as for the Table 2 gains).

    Parameters
    ----------
    stiffness : (6,) array_like
        k_p per DOF, 1/s²; > 0.
    damping : (6,) array_like
        k_d per DOF, 1/s; > 0.
    switching_slope : float
        σ' = dσ/ds inside the band: 1/Φ for `sat` (s/m), 0.1 for the paper's Eq. 19; > 0.
    dof_names : the DOFs' names, for the error message.

    Returns
    -------
    sliding_slope : (6,) ndarray
        λ per DOF, 1/s.
    switching_gain : (6,) ndarray
        k per DOF, m/s² (translation) or rad/s² (rotation).

    Raises
    ------
    GainMappingError
        If k_d² < 4 k_p beyond the clamp tolerance for some DOF; the message names the DOFs.
    InputError
        If a gain or the switching slope is not finite and positive.
    """
    stiffness = _dof_vector(stiffness, "stiffness k_p", allow_zero=False)
    damping = _dof_vector(damping, "damping k_d", allow_zero=False)
    if not (np.isfinite(switching_slope) and switching_slope > 0.0):
        raise InputError(f"The switching-function slope must be finite and > 0, got {switching_slope}.")
    discriminant = damping**2 - 4.0 * stiffness
    failing = discriminant < -DISCRIMINANT_CLAMP_RELATIVE * damping**2
    if np.any(failing):
        raise GainMappingError(_mapping_failure_message(stiffness, damping, failing, dof_names))
    sliding_slope = 0.5 * (damping + np.sqrt(np.maximum(discriminant, 0.0)))
    switching_gain = stiffness / (sliding_slope * switching_slope)
    return sliding_slope, switching_gain


def linear_gains_from_sliding(
    sliding_slope: ArrayLike, switching_gain: ArrayLike, switching_slope: float
) -> tuple[np.ndarray, np.ndarray]:
    """In-band linear gains of the sliding-mode law (inverse of Eq. 20): k_p = σ'kλ, k_d = λ + σ'k.

    Parameters
    ----------
    sliding_slope : (6,) array_like
        λ per DOF, 1/s.
    switching_gain : (6,) array_like
        k per DOF, m/s² or rad/s².
    switching_slope : float
        σ' = dσ/ds inside the band, s/m (1/Φ for `sat`, 0.1 for Eq. 19).

    Returns
    -------
    stiffness : (6,) ndarray
        k_p, 1/s².
    damping : (6,) ndarray
        k_d, 1/s.
    """
    sliding_slope = np.asarray(sliding_slope, dtype=float)
    band_gain = switching_slope * np.asarray(switching_gain, dtype=float)
    return band_gain * sliding_slope, sliding_slope + band_gain


@dataclass(frozen=True, eq=False)
class GainSet:
    """Controller gains of the n DOFs, in the units of the module docstring (docs/model.md §4.2); arrays are (n,).

    Attributes
    ----------
    stiffness : (6,) ndarray
        k_p, 1/s².
    damping : (6,) ndarray
        k_d, 1/s.
    sliding_slope : (6,) ndarray
        λ, 1/s. All NaN when no in-band mapping was made (the `lqr` law needs none).
    switching_gain : (6,) ndarray
        k, m/s² or rad/s². All NaN when `sliding_slope` is.
    poles : (6, 2) complex ndarray
        Closed-loop error poles per DOF, slow then fast (see `closed_loop_poles`), 1/s.
    """

    stiffness: np.ndarray
    damping: np.ndarray
    sliding_slope: np.ndarray
    switching_gain: np.ndarray
    poles: np.ndarray

    @classmethod
    def from_linear_gains(
        cls,
        stiffness: ArrayLike,
        damping: ArrayLike,
        switching_slope: float | None,
        dof_names: tuple[str, ...] = SPATIAL_DOF_NAMES,
    ) -> GainSet:
        """Gain set from (k_p, k_d); map them to (λ, k) by Eq. 20 unless `switching_slope` is None.

        Raises GainMappingError (naming the DOFs by `dof_names`) when a mapping is asked for and does not exist.
        """
        stiffness = _dof_vector(stiffness, "stiffness k_p", allow_zero=False)
        damping = _dof_vector(damping, "damping k_d", allow_zero=False)
        if switching_slope is None:
            sliding_slope, switching_gain = np.full(stiffness.size, np.nan), np.full(stiffness.size, np.nan)
        else:
            sliding_slope, switching_gain = sliding_gains_from_linear(stiffness, damping, switching_slope, dof_names)
        return cls(stiffness, damping, sliding_slope, switching_gain, closed_loop_poles(stiffness, damping))

    @classmethod
    def from_sliding_gains(
        cls, sliding_slope: ArrayLike, switching_gain: ArrayLike, switching_slope: float
    ) -> GainSet:
        """Gain set from (λ, k) given directly, with the in-band (k_p, k_d) of σ' = `switching_slope`."""
        sliding_slope = _dof_vector(sliding_slope, "sliding-surface slope λ", allow_zero=False)
        switching_gain = _dof_vector(switching_gain, "switching gain k", allow_zero=False)
        stiffness, damping = linear_gains_from_sliding(sliding_slope, switching_gain, switching_slope)
        return cls(stiffness, damping, sliding_slope, switching_gain, closed_loop_poles(stiffness, damping))

    def table_rows(self, dof_names: tuple[str, ...] = SPATIAL_DOF_NAMES) -> list[GainTableRow]:
        """One row per DOF, named by `dof_names`: name, k_p, k_d, λ, k, slow pole, fast pole."""
        return [
            GainTableRow(
                name,
                float(self.stiffness[i]),
                float(self.damping[i]),
                float(self.sliding_slope[i]),
                float(self.switching_gain[i]),
                complex(self.poles[i, 0]),
                complex(self.poles[i, 1]),
            )
            for i, name in enumerate(dof_names[: self.stiffness.size])
        ]
