# ICaSbot on the Table 1 circle under the paper's Eq. 23 disturbance, d_i = 0.5 sin(5t) N·m on every motor.
#
# Reproduces: Section 5 of the paper (disturbance rejection) with the Table 2 gains λ = 20, k = 200.
# Spec choices (docs/model.md): the disturbance acts on the motor torque, on top of the commanded torque, and the
# torque envelope bounds only the commanded part [R6]; 0.5 N·m is 67% of the stall torque on every motor, a
# net force of about 10× the platform weight (docs/model.md §8 item 8). With the default boundary layer Φ = 10 the
# platform leaves the workspace (docs/model.md §7 check 16: try `--set controller.boundary_layer=10.0`); the paper's
# "disturbance filtered, acceptable error" holds with a thin layer, Φ = 1, used here: ‖e‖ ≤ 0.026 m, T > 0.
# The reading as an acceleration disturbance is `--set disturbance.kind=acceleration` (‖e‖ ≤ 0.21 mm;
# 2.04 mm with Φ = 10).
# Otherwise as icasbot_circle.yaml: [R1] z down, [R4]/[A1] geometry, [R5] inertia, [A2] friction, [R8] sat.
name: icasbot_circle_disturbed
description: Table 1 circle, Table 2 gains, Eq. 23 torque disturbance, boundary layer 1 m/s.
robot: icasbot
payload:
  mass: 0.0
controller:
  law: smc
  switching: sat
  boundary_layer: 1.0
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
  kind: motor_torque
  amplitude: 0.5
  frequency: 5.0
  phase: 0.0
simulation:
  time_step: 0.001
limits:
  position_error: 0.1
