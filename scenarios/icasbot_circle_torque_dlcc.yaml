# DLCC of the ICaSbot on the Table 1 circle limited by the motors' torque alone (the controller knows the payload).
#
# Reproduces: docs/model.md §7 check 13: with a known payload and no disturbance the closed loop is exactly Ẍ = a,
# the motion does not depend on the payload and every torque is affine in it, so the closed form of docs/model.md §6
# (variant 3, method `exact`) gives the capacity from one pair of runs: 14.656 kg, binding on motor 2 at t ≈ 1.90 s.
# This is not the paper's 4.7 kg: no geometry compatible with the paper's Table 5 makes the torque bind there
# (docs/model.md §2); the paper's figure needs an error bound (see icasbot_circle_dlcc.yaml).
# Spec choices: no error bound (torque only); the linear torque–speed line without the stall cap [R6]; Table 2
# gains with `sat` switching [R8]; geometry and parameters as icasbot_circle.yaml. Also reports the paper's
# "DLCC at each time" profile.
name: icasbot_circle_torque_dlcc
description: Circle DLCC limited by torque alone, known payload, exact closed form.
robot: icasbot
controller:
  law: smc
  switching: sat
  boundary_layer: 10.0
  model_mass: known_payload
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
dlcc:
  method: exact
  payload_min: 0.0
  payload_max: 30.0
  tolerance: 0.01
