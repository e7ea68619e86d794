# The paper's gain study on the point-to-point move (Figs. 12–14): the z weight of the Table 3 LQR design,
# Q_z = 10 (Table 3) against Q_z = 50, with their paths, errors and torques.
#
# Reproduces: §6 of the paper, Figs. 12 (path), 13 (errors) and 14 (motor torques) for the two z weights; their
# DLCC is `p2p_gain_qz_dlcc.yaml`. Base: scenarios/icasbot_p2p_table3_dlcc.yaml (Table 3 read as Q = R = 1 for
# x, y and the angles, Q = 10, R = 0.1 for z; LQR law, the controller knows the payload; 15 s move from
# (0.05, 0, 0.45) to (0, 0, 0.1) m, z down [R1]) with a 3 kg payload, below both capacities, so that the
# pictures compare the gains and not the saturation. The varied field is the position weight q1 of z
# (`controller.gains.position_weight.2`); both points keep their full recordings (every 10th step), which
# `cablebot plot` draws as the paper's figures, one set per point.
name: p2p_gain_qz
description: Point-to-point move, Table 3 gains, Q_z = 10 against 50, 3 kg, recordings kept.
base: ../scenarios/icasbot_p2p_table3_dlcc.yaml
set:
  payload.mass: 3.0
  simulation.record_every: 10
command: simulate
grid:
  - {field: controller.gains.position_weight.2, values: [10.0, 50.0]}
keep_recordings: all
