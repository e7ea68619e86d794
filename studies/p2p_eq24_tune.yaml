# Tuning the point-to-point move's LQR weights for the largest DLCC, from the paper's Eq. 24 gains.
#
# Reproduces: the issue's question on the point-to-point move: the Eq. 24 gains carry 2.918 kg (docs/model.md §7
# check 12), bound by the torque at t = 0, where the stiff z loop (Q_z = diag(700, 500), k_p = 83.67 1/s²) asks
# the most; the static limit at the final hold, 3.636 kg (check 10), bounds every gain that arrives there. A
# gentler z approach reaches it.
# Base: scenarios/icasbot_p2p_eq24_dlcc.yaml with the exact known-payload search (`dlcc.method: exact`: the
# closed form over two runs, confirmed by two more; about 1 s per evaluation) and the final-pose error bound
# tightened from 1 cm to 1 mm: with 1 cm the search finds gains so gentle that the platform is still 9.6 mm short of
# z = 0.1 m when the run ends (4.076 kg, the README's Tuning section), a loophole of the bound, not a faster robot.
# Searched: the z weights q1, q2 and, tied, the position weights q1 of x, y and the angles (all 10 in Eq. 24);
# r = 0.1 stays (only q/r matters).
name: p2p_eq24_tune
description: Point-to-point DLCC tuned over the LQR weights, from the Eq. 24 gains.
base: ../scenarios/icasbot_p2p_eq24_dlcc.yaml
set: {dlcc.method: exact, limits.position_error: 0.001}
parameters:
  - {name: q1_z, fields: [controller.gains.position_weight.2], bounds: [0.1, 1000.0], scale: log}
  - {name: q2_z, fields: [controller.gains.velocity_weight.2], bounds: [0.1, 1000.0], scale: log}
  - name: q1_x_y_angles
    fields: [controller.gains.position_weight.0, controller.gains.position_weight.1, controller.gains.position_weight.3,
             controller.gains.position_weight.4, controller.gains.position_weight.5]
    bounds: [0.1, 1000.0]
    scale: log
budget: {evaluations: 180, wall_time: 540}
optimizer: {popsize: 6}
seed: 2026
