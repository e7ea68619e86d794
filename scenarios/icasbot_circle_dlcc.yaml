# DLCC of the ICaSbot on the Table 1 circle when the controller does not know the payload, E = 0.1 m.
#
# Reproduces: the paper's circle DLCC (its Section 5, "DLCC ≈ 4.7 kg"), which needs an error bound the paper does not give.
# With the controller's model the platform alone (model_mass: nominal), the payload sags the platform inside the
# boundary layer, so the error bound binds long before the torque: DLCC(E) = 0.456 / 2.098 / 3.905 / 4.593 kg
# for E = 0.01 / 0.05 / 0.10 / 0.12 m (docs/model.md §7 check 14); the paper's 4.7 kg corresponds to E ≈ 0.123 m.
# Spec choices: Table 2 gains λ = 20, k = 200 with `sat` switching, Φ = 10 [R8]; the error bound is on the
# Euclidean norm of the translational error over the whole run (window `all`); the torque envelope is the
# linear DC-motor line [R6]; geometry and parameters as icasbot_circle.yaml ([R1], [R4], [A1], [R5], [A2]).
# Search: batched grid refinement (8 payloads per integration) over 0–20 kg to 0.01 kg.
name: icasbot_circle_dlcc
description: Circle DLCC, nominal controller model, E = 0.1 m, grid search.
robot: icasbot
controller:
  law: smc
  switching: sat
  boundary_layer: 10.0
  model_mass: nominal
  gains:
    design: sliding
    sliding_slope: 20.0
    switching_gain: 200.0
trajectory:
  kind: circle
  center: [0.0, 0.0, 0.45]
  radius: 0.05
  duration: 8.0
simulation:
  time_step: 0.001
limits:
  position_error: 0.1
  error_window: all
dlcc:
  method: grid
  payload_min: 0.0
  payload_max: 20.0
  tolerance: 0.01
  batch_size: 8
