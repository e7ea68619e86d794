# Fig. 9, feedback linearisation: the linear law a = Xdd_d - k_d de - k_p e through the same computed-torque
# map, with the SMC's in-band gains at Phi = 10 (k_p = 400 1/s^2, k_d = 40 1/s), under the disturbance.
#
# Assumptions (docs/model.md, "The Fig. 9 robot"): the paper gives no data for this robot, so it is a point mass
# of 1.1 kg on three cables from (-0.59, 0, 0), (0, 0, 0) and (0.59, 0, 0) m with the ICaSbot motors, following the
# Table 1 phase on a 0.05 m circle in the x-z plane about (0, 0.45) m. The controller knows the mass; the
# disturbance, when there is one, is the figure's d = 0.5 sin(50 t) N m added to every motor's torque (two thirds
# of the stall torque). Compare the pair with `cablebot compare` (README, "Comparisons").
name: fig9_fl_disturbed
description: Fig. 9 robot, feedback linearisation (k_p = 400, k_d = 40) under d = 0.5 sin 50t.
robot:
  kind: planar_point
  frame_height: 1.2
  gravity: 9.81
  cables:
    - {base_point: [-0.59, 0.0, 0.0], platform_point: [0.0, 0.0, 0.0]}
    - {base_point: [0.0, 0.0, 0.0], platform_point: [0.0, 0.0, 0.0]}
    - {base_point: [0.59, 0.0, 0.0], platform_point: [0.0, 0.0, 0.0]}
  platform:
    mass: 1.1
  motors:
    stall_torque: 0.75
    no_load_speed: 286.47
    drum_radius: 0.015
    rotor_inertia: 3.30921e-6
    viscous_friction: 1.0e-4
controller:
  law: lqr
  model_mass: known_payload
  gains:
    design: linear
    stiffness: 400.0
    damping: 40.0
trajectory:
  kind: circle
  plane: xz
  center: [0.0, 0.0, 0.45]
  radius: 0.05
  duration: 8.0
disturbance:
  kind: motor_torque
  amplitude: 0.5
  frequency: 50.0
  phase: 0.0
simulation:
  time_step: 0.001
limits:
  position_error: 0.1
