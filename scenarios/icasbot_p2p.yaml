# ICaSbot point-to-point move, upward from (0.05, 0, 0.45) to (0, 0, 0.1) m, with the paper's Eq. 24 gains.
#
# Reproduces: Section 6 of the paper (Table 3 boundary conditions, Table 4 motors, 4 kg added mass) with the LQR gains
# of Eq. 24. Spec choices (docs/model.md): Eq. 24 comes from r = 0.1 and Q_x = Q_ψ = Q_θ = Q_φ = diag(10, 10),
# Q_y = diag(10, 50), Q_z = diag(700, 500) [R10]; point-to-point control is the LQR law a = Ẍ_d − k_d ė − k_p e,
# which the optimal SMC equals in every band (§4.2); the controller knows the payload, so the regulation path is
# the LQR-optimal response of the error double integrators (§8 item 1) and settles in 3.3 s (§7 check 15).
# With 4 kg the motors leave their torque envelope at the start (the p2p DLCC with these gains is 2.918 kg,
# §7 check 12) and again for the whole final hold at z = 0.1 m, from t ≈ 3.2 s on (4 kg is above the static
# limit there, 3.636 kg, check 10): the run reports the first violation and goes on. z is down from the base [R1], so z = 0.1 is near the base plane
# where the cables are nearly horizontal. The error bound applies to the final pose only.
name: icasbot_p2p
description: Point-to-point (0.05, 0, 0.45) → (0, 0, 0.1), Eq. 24 LQR gains, 4 kg known payload.
robot: icasbot
payload:
  mass: 4.0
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
disturbance:
  kind: none
simulation:
  time_step: 0.001
limits:
  position_error: 0.01
  error_window: final
