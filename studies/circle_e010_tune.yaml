# Tuning the sliding gains of the nominal-model circle for the largest DLCC under E = 0.1 m, from Table 2.
#
# Reproduces: the issue's circle question: with the controller's model the platform alone, the Table 2 gains
# (λ = 20 1/s, k = 200 m/s², Φ = 10) let the payload sag the platform inside the boundary layer, and the error
# bound E = 0.1 m binds at 3.905 kg (docs/model.md §7 check 14). A larger switching gain stiffens the in-band loop
# (k_p = λk/Φ), so the sag shrinks and the torque envelope binds instead.
# Base: scenarios/icasbot_circle_dlcc.yaml (batched grid refinement over 0–20 kg to 0.01 kg). Searched: λ and k,
# one value for every DOF, on log scales.
name: circle_e010_tune
description: Nominal-model circle DLCC (E = 0.1 m) tuned over the sliding gains, from the Table 2 gains.
base: ../scenarios/icasbot_circle_dlcc.yaml
parameters:
  - {name: lambda, fields: [controller.gains.sliding_slope], bounds: [2.0, 200.0], scale: log}
  - {name: k, fields: [controller.gains.switching_gain], bounds: [20.0, 5000.0], scale: log}
budget: {evaluations: 60, wall_time: 540}
optimizer: {popsize: 6}
seed: 2026
