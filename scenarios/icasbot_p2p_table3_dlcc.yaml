# DLCC of the ICaSbot's point-to-point move (0.05, 0, 0.45) → (0, 0, 0.1) m with the paper's Table 3 gains.
#
# Reproduces: Section 6 of the paper, "DLCC ≈ 4 kg": here 3.635 kg by the grid search to 0.01 kg (−9%), bound by the
# torque at the final hold, where all six motors tie (docs/model.md §7 check 11) — the static limit at (0, 0, 0.1),
# 3.636 kg (check 10). z is down from the base [R1], so the move is upward, towards nearly horizontal cables where
# the torque per kg is 4× that at z = 0.45; with 4 kg the motors saturate "in the final moments" (first violation at
# t ≈ 3.8 s).
# Spec choices: Table 3 read as Q = R = 1 for x, y and the angles and Q = 10, R = 0.1 for z (docs/model.md §4.2);
# point-to-point control is the LQR law a = Ẍ_d − k_d ė − k_p e (§4.2: the optimal SMC equals it in every band;
# the x weights have no real Eq. 20 mapping); the controller knows the payload; the error bound (0.01 m) applies
# to the final pose only; 15 s move. Search: grid refinement over 0–10 kg to 0.01 kg.
name: icasbot_p2p_table3_dlcc
description: Point-to-point DLCC with the Table 3 LQR gains, known payload.
robot: icasbot
controller:
  law: lqr
  model_mass: known_payload
  gains:
    design: lqr
    position_weight: [1.0, 1.0, 10.0, 1.0, 1.0, 1.0]
    velocity_weight: [1.0, 1.0, 10.0, 1.0, 1.0, 1.0]
    input_weight: [1.0, 1.0, 0.1, 1.0, 1.0, 1.0]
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
