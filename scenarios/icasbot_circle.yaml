# ICaSbot tracking the paper's Table 1 circle with the Table 2 sliding-mode gains.
#
# Reproduces: Table 1 (circle of radius 0.05 m at z = 0.45 m below the base, one turn in 8 s, rest to rest)
# and Table 2 (λ = 20, k = 200, drum radius 0.015 m, rotor inertia 3309.21 g·mm²), no disturbance.
# Spec choices (docs/model.md): z down from the base plane [R1]; half side lengths a = 0.59, b = 0.085 m [R4]
# in the 3-3 octahedral layout [A1]; Ixx = Iyy = 1.8478e-3 kg·m² [R5]; viscous friction 1e-4 N·m·s/rad [A2];
# torque–speed line τ_u = k1 − k2 β̇ without the stall cap [R6]; continuous `sat` switching with Φ = 10 [R8];
# the controller's model knows the payload (here none), so tracking is exact (docs/model.md §7 check 9).
name: icasbot_circle
description: Table 1 circle, Table 2 gains, no payload, no disturbance.
robot: icasbot
payload:
  mass: 0.0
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
disturbance:
  kind: none
simulation:
  time_step: 0.001
limits:
  position_error: 0.1
