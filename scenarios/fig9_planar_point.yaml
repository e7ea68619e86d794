# The paper's Fig. 9 comparison robot: a point mass in the vertical x-z plane on three cables.
#
# The paper gives no data for its 2-DOF, 3-cable robot, so this scenario assumes one (docs/model.md, "The
# Fig. 9 robot"): anchors on the base line z = 0 at x = -0.59, 0 and +0.59 m, a 1.1 kg point mass, the
# ICaSbot motors and drums, frame height 1.2 m (z down from the base). The path is the Table 1 phase on a
# circle of radius 0.05 m in the x-z plane about (x, z) = (0, 0.45) m, 8 s; Table 2 gains (lambda = 20,
# k = 200) with the continuous sat switching and boundary layer 10, the controller knowing the mass: the
# tracking is exact and every tension stays positive. With three cables for two DOFs the tensions come from
# the quadratic tension distribution; at rest at (0, 0.45) they are 3.771, 6.218 and 3.771 N
# (`cablebot statics scenarios/fig9_planar_point.yaml`).
name: fig9_planar_point
description: Fig. 9 robot (planar point mass, 3 cables) on the x-z circle, Table 2 gains, no disturbance.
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
  plane: xz
  center: [0.0, 0.0, 0.45]
  radius: 0.05
  duration: 8.0
simulation:
  time_step: 0.001
limits:
  position_error: 0.1
