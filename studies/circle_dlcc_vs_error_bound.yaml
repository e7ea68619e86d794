# DLCC of the Table 1 circle against the error bound E, with the controller unaware of the payload.
#
# Reproduces: docs/model.md §7 check 14 as a curve: E from 0.01 to 0.15 m in steps of 0.01 m, through
# E = 0.01 / 0.05 / 0.10 / 0.12 m, which give DLCC = 0.456 / 2.098 / 3.905 / 4.593 kg (to the 0.01 kg search
# tolerance); the paper's circle DLCC of 4.7 kg corresponds to E ≈ 0.123 m. Base:
# scenarios/icasbot_circle_dlcc.yaml (Table 2 gains, sat switching with Φ = 10, model_mass nominal, error bound
# on ‖e_xyz‖ over the whole run, grid refinement over 0–20 kg to 0.01 kg). linspace values are rounded to 12
# significant digits, so the axis holds exactly 0.05, 0.1 and 0.12.
name: circle_dlcc_vs_error_bound
description: Circle DLCC against the error bound E = 0.01 … 0.15 m, nominal controller model.
base: ../scenarios/icasbot_circle_dlcc.yaml
command: dlcc
grid:
  - {field: limits.position_error, linspace: [0.01, 0.15, 15]}
