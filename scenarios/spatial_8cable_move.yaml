# An 8-cable spatial suspended robot moving through four waypoints in 8 s.
#
# The robot (our own design): a 4 m x 4 m frame, 3 m high, with two cables leaving each top corner
# (z = 0, z down); a 0.4 m x 0.4 m x 0.2 m box platform of 5 kg (box inertia 0.0833, 0.0833, 0.1333 kg m^2)
# with attachment points on two levels: from each corner one cable goes to the top face (z = -0.1 m in the body
# frame) at the neighbouring corner counter-clockwise, the other to the bottom face (z = +0.1 m) at the
# neighbouring corner clockwise, so that the cables can twist the box both ways about every axis. Motors of
# 2.5 N m stall torque on drums of 25 mm radius (100 N of tension at stall).
# The scenario: rest-to-rest quintic segments from (0, 0, 1.5) m to (0.8, 0.5, 1.2) m with a 0.2 rad yaw, to
# (-0.6, -0.4, 1.8) m tilted by 0.1 rad in roll and -0.1 rad in pitch, and back, carrying 10 kg that the
# controller knows. The tensions come from the quadratic distribution (min_tension = 0, motor envelopes).
name: spatial_8cable_move
description: 8-cable suspended robot moving through four waypoints with a known 10 kg payload.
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
  mass: 10.0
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
  kind: waypoints
  waypoints:
    - {time: 0.0, pose: [0.0, 0.0, 1.5, 0.0, 0.0, 0.0]}
    - {time: 3.0, pose: [0.8, 0.5, 1.2, 0.0, 0.0, 0.2]}
    - {time: 6.0, pose: [-0.6, -0.4, 1.8, 0.1, -0.1, 0.0]}
    - {time: 8.0, pose: [0.0, 0.0, 1.5, 0.0, 0.0, 0.0]}
simulation:
  time_step: 0.001
limits:
  position_error: 0.05
