"""LQR gain design and the Eq. 20 mapping: docs/model.md §4.2 and §7 checks 1–5.

Expected values come from the closed forms of docs/model.md §4.2 (k_p = √(q1/r), k_d = √(q2/r + 2√(q1/r)),
poles = roots of s² + k_d s + k_p), from independent solvers (scipy's CARE, per-DOF control.lqr), or from the
printed values of docs/model.md §7, as stated in each test.
"""

import control
import numpy as np
import pytest
import scipy.linalg

from cablebot_cli.controllers.lqr import (
    PAPER_SWITCHING_SLOPE,
    GainMappingError,
    GainSet,
    closed_loop_poles,
    design_linear_gains,
    double_integrator_gains_closed_form,
    error_system_matrices,
    linear_gains_from_sliding,
    sliding_gains_from_linear,
    solve_error_system_lqr,
)
from cablebot_cli.errors import InputError
from cablebot_cli.robot.classes import SPATIAL_DOF_NAMES

DOUBLE_INTEGRATOR_A = np.array([[0.0, 1.0], [0.0, 0.0]])
DOUBLE_INTEGRATOR_B = np.array([[0.0], [1.0]])

# docs/model.md [R10]: the weights that reproduce the paper's Eq. 24.
EQ24_POSITION_WEIGHT = np.array([10.0, 10.0, 700.0, 10.0, 10.0, 10.0])
EQ24_VELOCITY_WEIGHT = np.array([10.0, 50.0, 500.0, 10.0, 10.0, 10.0])
EQ24_INPUT_WEIGHT = np.full(6, 0.1)


def same_weights(q1, q2, r):
    """The same (q1, q2, r) for all six DOFs."""
    return np.full(6, q1), np.full(6, q2), np.full(6, r)


def test_error_system_matrices_are_six_double_integrators():
    """[R9]: A = blkdiag(6×[[0,1],[0,0]]), B = blkdiag(6×[0;1]); exact integer entries, compared exactly."""
    state_matrix, input_matrix = error_system_matrices()
    np.testing.assert_array_equal(state_matrix, scipy.linalg.block_diag(*[DOUBLE_INTEGRATOR_A] * 6))
    np.testing.assert_array_equal(input_matrix, scipy.linalg.block_diag(*[DOUBLE_INTEGRATOR_B] * 6))


def test_check1_gains_match_closed_form_control_lqr_and_care():
    """Check 1: Q = diag(10, 10), R = 0.1 → K = [10, √120 = 10.954451150], rtol 1e-9.

    The same gains must come from the closed form, from a 2-state control.lqr, and from K = R⁻¹BᵀP with P
    from scipy.linalg.solve_continuous_are (all exact up to rounding, hence rtol 1e-9).
    """
    stiffness, damping = design_linear_gains(*same_weights(10.0, 10.0, 0.1))
    np.testing.assert_allclose(stiffness, 10.0, rtol=1e-9)
    np.testing.assert_allclose(damping, 10.954451150, rtol=1e-9)

    state_weight, input_weight = np.diag([10.0, 10.0]), np.array([[0.1]])
    control_gain, _, _ = control.lqr(DOUBLE_INTEGRATOR_A, DOUBLE_INTEGRATOR_B, state_weight, input_weight)
    care_solution = scipy.linalg.solve_continuous_are(
        DOUBLE_INTEGRATOR_A, DOUBLE_INTEGRATOR_B, state_weight, input_weight
    )
    care_gain = DOUBLE_INTEGRATOR_B.T @ care_solution / 0.1
    for reference_gain in (control_gain, care_gain):
        np.testing.assert_allclose(stiffness, reference_gain[0, 0], rtol=1e-9)
        np.testing.assert_allclose(damping, reference_gain[0, 1], rtol=1e-9)


def test_check1_riccati_solution_matches_care():
    """Check 1: the 12-state Riccati solution is blkdiag of the 2-state CARE solution, rtol 1e-9 (exact)."""
    riccati_solution = solve_error_system_lqr(*same_weights(10.0, 10.0, 0.1)).riccati_solution
    care_solution = scipy.linalg.solve_continuous_are(
        DOUBLE_INTEGRATOR_A, DOUBLE_INTEGRATOR_B, np.diag([10.0, 10.0]), np.array([[0.1]])
    )
    np.testing.assert_allclose(
        riccati_solution, scipy.linalg.block_diag(*[care_solution] * 6), rtol=1e-9, atol=1e-12
    )


def test_check1_closed_loop_poles():
    """Check 1: poles −1.00509, −9.94936 (docs/model.md §7, 6 significant digits → atol 5e-6).

    Also against the closed-form roots (−√120 ± √80)/2 and the eigenvalues control.lqr reports, rtol 1e-9.
    """
    poles = closed_loop_poles(*design_linear_gains(*same_weights(10.0, 10.0, 0.1)))
    assert poles.shape == (6, 2)
    np.testing.assert_allclose(poles, np.tile([-1.00509, -9.94936], (6, 1)), atol=5e-6)
    closed_form = np.array([-np.sqrt(120.0) + np.sqrt(80.0), -np.sqrt(120.0) - np.sqrt(80.0)]) / 2.0
    np.testing.assert_allclose(poles, np.tile(closed_form, (6, 1)), rtol=1e-9)
    eigenvalues = solve_error_system_lqr(*same_weights(10.0, 10.0, 0.1)).closed_loop_eigenvalues
    np.testing.assert_allclose(np.sort_complex(eigenvalues), np.sort_complex(poles.ravel()), rtol=1e-9)


def test_check2_unit_weights_give_one_and_sqrt3():
    """Check 2: Q = I, R = 1 → k_p = 1, k_d = √3 (closed form), atol 1e-12."""
    stiffness, damping = design_linear_gains(*same_weights(1.0, 1.0, 1.0))
    np.testing.assert_allclose(stiffness, 1.0, rtol=0.0, atol=1e-12)
    np.testing.assert_allclose(damping, np.sqrt(3.0), rtol=0.0, atol=1e-12)


def test_check2_complex_mapping_raises_and_names_the_dof():
    """Check 2: k_d² = 3 < 4 k_p = 4 has complex Eq. 20 roots → GainMappingError naming the DOF.

    Only pitch gets Q = R = 1; the other DOFs get the well-posed check 1 weights (k_d² = 120 ≥ 40).
    """
    q1, q2, r = same_weights(10.0, 10.0, 0.1)
    pitch = SPATIAL_DOF_NAMES.index("pitch")
    q1[pitch], q2[pitch], r[pitch] = 1.0, 1.0, 1.0
    stiffness, damping = design_linear_gains(q1, q2, r)
    with pytest.raises(GainMappingError) as raised:
        sliding_gains_from_linear(stiffness, damping, PAPER_SWITCHING_SLOPE)
    message = str(raised.value)
    assert isinstance(raised.value, InputError)
    assert "DOF pitch (" in message and "roll" not in message
    assert "k_d² ≥ 4 k_p" in message and "q2/r ≥ 2√(q1/r)" in message and "`lqr`" in message


def test_check3_eq24_gains():
    """Check 3: the [R10] weights reproduce the paper's Eq. 24 (printed to 4 decimals → atol 5e-5)."""
    stiffness, damping = design_linear_gains(EQ24_POSITION_WEIGHT, EQ24_VELOCITY_WEIGHT, EQ24_INPUT_WEIGHT)
    np.testing.assert_allclose(damping, [10.9545, 22.8035, 71.8842, 10.9545, 10.9545, 10.9545], atol=5e-5)
    np.testing.assert_allclose(stiffness, [10.0, 10.0, 83.6660, 10.0, 10.0, 10.0], atol=5e-5)


def test_check4_twelve_state_lqr_equals_six_two_state_lqrs():
    """Check 4 ([R9]): the 12-state gain matrix is blkdiag of six 2-state control.lqr gains, atol 1e-10.

    Uses the Eq. 24 weights (three distinct per-DOF designs). The extracted gains also equal the closed form.
    """
    solution = solve_error_system_lqr(EQ24_POSITION_WEIGHT, EQ24_VELOCITY_WEIGHT, EQ24_INPUT_WEIGHT)
    per_dof_gains = [
        control.lqr(DOUBLE_INTEGRATOR_A, DOUBLE_INTEGRATOR_B, np.diag([q1, q2]), np.array([[r]]))[0]
        for q1, q2, r in zip(EQ24_POSITION_WEIGHT, EQ24_VELOCITY_WEIGHT, EQ24_INPUT_WEIGHT)
    ]
    expected_gain_matrix = scipy.linalg.block_diag(*per_dof_gains)
    np.testing.assert_allclose(solution.gain_matrix, expected_gain_matrix, rtol=0, atol=1e-10)

    stiffness, damping = design_linear_gains(EQ24_POSITION_WEIGHT, EQ24_VELOCITY_WEIGHT, EQ24_INPUT_WEIGHT)
    closed_stiffness, closed_damping = double_integrator_gains_closed_form(
        EQ24_POSITION_WEIGHT, EQ24_VELOCITY_WEIGHT, EQ24_INPUT_WEIGHT
    )
    np.testing.assert_allclose(stiffness, closed_stiffness, rtol=0, atol=1e-10)
    np.testing.assert_allclose(damping, closed_damping, rtol=0, atol=1e-10)


def test_check5_table2_sliding_gains_give_critically_damped_linear_gains():
    """Check 5: λ = 20, k = 200, Φ = 10 → k_p = 400, k_d = 40, poles {−20, −20} (exact), atol 1e-6."""
    stiffness, damping = linear_gains_from_sliding(np.full(6, 20.0), np.full(6, 200.0), 1.0 / 10.0)
    np.testing.assert_allclose(stiffness, 400.0, rtol=0, atol=1e-6)
    np.testing.assert_allclose(damping, 40.0, rtol=0, atol=1e-6)
    np.testing.assert_allclose(closed_loop_poles(stiffness, damping), -20.0, rtol=0, atol=1e-6)


def test_check5_inverse_from_equivalent_lqr_weights():
    """Check 5: Q = diag(1.6e5, 800), R = 1 → λ = 0.1k = 20.

    The root is repeated, so a rounding-level discriminant δ moves it by √δ: tolerance 1e-3.
    """
    stiffness, damping = design_linear_gains(*same_weights(1.6e5, 800.0, 1.0))
    sliding_slope, switching_gain = sliding_gains_from_linear(stiffness, damping, PAPER_SWITCHING_SLOPE)
    np.testing.assert_allclose(sliding_slope, 20.0, rtol=0, atol=1e-3)
    np.testing.assert_allclose(PAPER_SWITCHING_SLOPE * switching_gain, 20.0, rtol=0, atol=1e-3)


def test_discriminant_within_tolerance_is_clamped():
    """A discriminant of −1e-12·k_d² (inside the 1e-9·k_d² clamp of §4.2) maps to the repeated root k_d/2.

    k_d = 40, k_p = 400(1 + 1e-12): clamped, λ = 20 exactly and σ'k = k_p/λ; rtol 1e-14 (rounding only).
    """
    stiffness = np.full(6, 400.0 * (1.0 + 1e-12))
    sliding_slope, switching_gain = sliding_gains_from_linear(stiffness, np.full(6, 40.0), 0.1)
    np.testing.assert_allclose(sliding_slope, 20.0, rtol=1e-14)
    np.testing.assert_allclose(0.1 * switching_gain, stiffness / 20.0, rtol=1e-14)


def test_discriminant_beyond_tolerance_raises():
    """A discriminant of −1e-6·k_d² (1000× the clamp tolerance) has no real mapping: GainMappingError."""
    with pytest.raises(GainMappingError):
        sliding_gains_from_linear(np.full(6, 400.0 * (1.0 + 1e-6)), np.full(6, 40.0), 0.1)


def test_mapping_round_trip_sliding_linear_sliding():
    """Random well-posed (λ, k, σ'), λ > σ'k (λ is the larger root): sliding → linear → sliding, rtol 1e-9.

    Roots at least 5% apart keep the root-finding condition number below ~40, so rounding stays ≪ 1e-9.
    Seed fixed for reproducibility.
    """
    rng = np.random.default_rng(20240611)
    for _ in range(20):
        sliding_slope = rng.uniform(1.0, 50.0, 6)
        band_gain = sliding_slope * rng.uniform(0.05, 0.95, 6)
        switching_slope = rng.uniform(0.05, 2.0)
        switching_gain = band_gain / switching_slope
        stiffness, damping = linear_gains_from_sliding(sliding_slope, switching_gain, switching_slope)
        mapped_slope, mapped_gain = sliding_gains_from_linear(stiffness, damping, switching_slope)
        np.testing.assert_allclose(mapped_slope, sliding_slope, rtol=1e-9)
        np.testing.assert_allclose(mapped_gain, switching_gain, rtol=1e-9)


def test_mapped_gains_reproduce_the_poles():
    """Eq. 20: s² + k_d s + k_p = (s + λ)(s + σ'k), so the poles are −σ'k (slow) and −λ (fast); rtol 1e-9."""
    stiffness, damping = design_linear_gains(EQ24_POSITION_WEIGHT, EQ24_VELOCITY_WEIGHT, EQ24_INPUT_WEIGHT)
    sliding_slope, switching_gain = sliding_gains_from_linear(stiffness, damping, 0.1)
    expected = np.column_stack((-0.1 * switching_gain, -sliding_slope))
    np.testing.assert_allclose(closed_loop_poles(stiffness, damping), expected, rtol=1e-9)


def test_underdamped_poles_are_a_conjugate_pair():
    """k_p = 1, k_d = √3: poles (−√3 ± i)/2 (closed form), positive imaginary part first; rtol 1e-12."""
    poles = closed_loop_poles(np.ones(6), np.full(6, np.sqrt(3.0)))
    expected = np.array([(-np.sqrt(3.0) + 1j) / 2.0, (-np.sqrt(3.0) - 1j) / 2.0])
    np.testing.assert_allclose(poles, np.tile(expected, (6, 1)), rtol=1e-12)


@pytest.mark.parametrize(
    "weights",
    [
        (np.zeros(6), np.ones(6), np.ones(6)),  # q1 = 0: no position feedback, LQR undetectable
        (np.ones(6), -np.ones(6), np.ones(6)),  # q2 < 0: Q not positive semidefinite
        (np.ones(6), np.ones(6), np.zeros(6)),  # r = 0: R singular
        (np.ones(5), np.ones(6), np.ones(6)),  # five DOFs instead of six
    ],
)
def test_design_rejects_invalid_weights(weights):
    """Out-of-range or misshapen weights are the user's to fix: InputError, not a solver failure."""
    with pytest.raises(InputError):
        design_linear_gains(*weights)


def test_gain_set_from_linear_without_mapping_has_nan_sliding_gains():
    """The `lqr` law needs no mapping: switching_slope=None gives NaN λ, k, even for unmappable Q = R = 1."""
    gains = GainSet.from_linear_gains(np.ones(6), np.full(6, np.sqrt(3.0)), switching_slope=None)
    assert np.all(np.isnan(gains.sliding_slope)) and np.all(np.isnan(gains.switching_gain))
    np.testing.assert_allclose(gains.poles[:, 0], (-np.sqrt(3.0) + 1j) / 2.0, rtol=1e-12)


def test_gain_set_from_linear_with_mapping_raises_when_unmappable():
    """Asking for the Eq. 20 mapping of Q = R = 1 gains (complex roots) raises GainMappingError."""
    with pytest.raises(GainMappingError):
        GainSet.from_linear_gains(np.ones(6), np.full(6, np.sqrt(3.0)), switching_slope=0.1)


def test_gain_set_table_rows_for_table2_gains():
    """Table 2 (λ = 20, k = 200, Φ = 10): rows (DOF, 400, 40, 20, 200, −20, −20) by check 5; atol 1e-9."""
    rows = GainSet.from_sliding_gains(np.full(6, 20.0), np.full(6, 200.0), 0.1).table_rows()
    assert [row.dof for row in rows] == list(SPATIAL_DOF_NAMES)
    numbers = np.array([row[1:] for row in rows], dtype=complex)
    np.testing.assert_allclose(numbers, np.tile([400.0, 40.0, 20.0, 200.0, -20.0, -20.0], (6, 1)), atol=1e-9)
