# DLCC of the point-to-point move for the paper's gain study: Q_z = 10 (Table 3) against Q_z = 50.
#
# Reproduces: the DLCC half of the paper's gain study (§6, with Figs. 12–14 in `p2p_gain_qz.yaml`). Q_z = 10 gives
# the Table 3 DLCC, 3.635 kg, bound by the torque of the final hold at z = 0.1 m (t ≈ 9.8 s); the stiffer
# Q_z = 50 loop arrives sooner, with a torque peak on the way (motor 5 at t ≈ 2.7 s), and carries 3.604 kg.
# Base: scenarios/icasbot_p2p_table3_dlcc.yaml (grid refinement over 0–10 kg to 0.01 kg, E = 0.01 m on the final
# pose); the varied field is the position weight q1 of z (`controller.gains.position_weight.2`).
name: p2p_gain_qz_dlcc
description: Point-to-point DLCC, Table 3 gains, Q_z = 10 against 50.
base: ../scenarios/icasbot_p2p_table3_dlcc.yaml
command: dlcc
grid:
  - {field: controller.gains.position_weight.2, values: [10.0, 50.0]}
keep_recordings: all
