# An 8-cable spatial suspended robot holding a pose while carrying a payload its controller does not know.
#
# The robot (our own design): a 4 m x 4 m frame, 3 m high, with two cables leaving each top corner
# (z = 0, z down); a 0.4 m x 0.4 m x 0.2 m box platform of 5 kg (box inertia 0.0833, 0.0833, 0.1333 kg m^2)
# with attachment points on two levels: from each corner one cable goes to the top face (z = -0.1 m in the body
# frame) at the neighbouring corner counter-clockwise, the other to the bottom face (z = +0.1 m) at the
# neighbouring corner clockwise, so that the cables can twist the box both ways about every axis. Motors of
# 2.5 N m stall torque on drums of 25 mm radius (100 N of tension at stall).
# The scenario: hold (0, 0, 1.5) m, level, for 5 s with a 3 kg payload and the nominal controller model; the
# sag settles at about m_p g0 / (m k_p) = 3 x 9.81 / (5 x 400) = 1.5 cm. Eight cables for six DOFs: the
# tensions come from the quadratic distribution, bounded by min_tension = 0 and by each motor's envelope.
name: spatial_8cable_hold
description: 8-cable suspended robot holding (0, 0, 1.5) m with an unknown 3 kg payload.
robot:
  kind: spatial
  frame_height: 3.0
  gravity: 9.81
  cables:
    - {base_point: [2.0, 2.0, 0.0], platform_point: [-0.2, 0.2, -0.1]}
    - {base_point: [2.0, 2.0, 0.0], platform_point: [0.2, -0.2, 0.1]}
    - {base_point: [-2.0, 2.0, 0.0], platform_point: [-0.2, -0.2, -0.1]}
    - {base_point: [-2.0, 2.0, 0.0], platform_point: [0.2, 0.2, 0.1]}
    - {base_point: [-2.0, -2.0, 0.0], platform_point: [0.2, -0.2, -0.1]}
    - {base_point: [-2.0, -2.0, 0.0], platform_point: [-0.2, 0.2, 0.1]}
    - {base_point: [2.0, -2.0, 0.0], platform_point: [0.2, 0.2, -0.1]}
    - {base_point: [2.0, -2.0, 0.0], platform_point: [-0.2, -0.2, 0.1]}
  platform:
    mass: 5.0
    inertia: [0.0833, 0.0833, 0.1333]
  motors:
    stall_torque: 2.5
    no_load_speed: 300.0
    drum_radius: 0.025
    rotor_inertia: 5.0e-5
    viscous_friction: 1.0e-3
payload:
  mass: 3.0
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
  kind: set_point
  start: [0.0, 0.0, 1.5, 0.0, 0.0, 0.0]
  target: [0.0, 0.0, 1.5, 0.0, 0.0, 0.0]
  duration: 5.0
simulation:
  time_step: 0.001
limits:
  position_error: 0.05
