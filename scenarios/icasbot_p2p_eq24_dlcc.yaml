# DLCC of the ICaSbot's point-to-point move (0.05, 0, 0.45) → (0, 0, 0.1) m with the paper's Eq. 24 LQR gains.
#
# Reproduces: docs/model.md §7 check 12: 2.918 kg (2.916 kg by this grid search to 0.01 kg), bound at t = 0, where the large initial z command
# k_p e = 83.67 × 0.35 ≈ 29 m/s² asks the most torque — the stiffer Eq. 24 gains carry less than Table 3's.
# Spec choices: Eq. 24 from r = 0.1 with Q_x = Q_ψ = Q_θ = Q_φ = diag(10, 10), Q_y = diag(10, 50),
# Q_z = diag(700, 500) [R10]; the LQR law a = Ẍ_d − k_d ė − k_p e for point-to-point (§4.2); the controller knows
# the payload; the error bound (0.01 m) applies to the final pose only; 15 s move; z down [R1].
# Search: grid refinement over 0–10 kg to 0.01 kg.
name: icasbot_p2p_eq24_dlcc
description: Point-to-point DLCC with the Eq. 24 LQR gains, known payload.
robot: icasbot
controller:
  law: lqr
  model_mass: known_payload
  gains:
    design: lqr
    position_weight: [10.0, 10.0, 700.0, 10.0, 10.0, 10.0]
    velocity_weight: [10.0, 50.0, 500.0, 10.0, 10.0, 10.0]
    input_weight: 0.1
trajectory:
  kind: set_point
  start: [0.05, 0.0, 0.45, 0.0, 0.0, 0.0]
  target: [0.0, 0.0, 0.1, 0.0, 0.0, 0.0]
  duration: 15.0
simulation:
  time_step: 0.001
limits:
  position_error: 0.01
  error_window: final
dlcc:
  method: grid
  payload_min: 0.0
  payload_max: 10.0
  tolerance: 0.01
  batch_size: 8
