# A 3-DOF planar robot of our own design: a 0.3 m bar on four cables in the vertical x-z plane.
#
# Shows the `planar` class (x, z and the pitch about y) with one more cable than DOFs. Four anchors on the
# base line z = 0 at x = -1.0, -0.9, 0.9 and 1.0 m; cables 1 and 3 go to the bar's left end, 2 and 4 to its
# right end, so the inner pair crosses and the cables can turn the bar both ways. Bar: 1.1 kg, Iyy = 0.01
# kg m^2; ICaSbot motors and drums. The path is the Table 1 circle turned into the x-z plane (radius 0.05 m
# about (x, z) = (0, 0.6) m, 8 s) with the bar level; Table 2 gains, the controller knowing the mass, and the
# quadratic tension distribution bounded below by min_tension = 0 and above by each motor's envelope.
name: planar_4cable_circle
description: Planar bar (x, z, pitch) on four cables tracking the x-z circle, Table 2 gains.
robot:
  kind: planar
  frame_height: 1.2
  gravity: 9.81
  cables:
    - {base_point: [-1.0, 0.0, 0.0], platform_point: [-0.15, 0.0, 0.0]}
    - {base_point: [-0.9, 0.0, 0.0], platform_point: [0.15, 0.0, 0.0]}
    - {base_point: [0.9, 0.0, 0.0], platform_point: [-0.15, 0.0, 0.0]}
    - {base_point: [1.0, 0.0, 0.0], platform_point: [0.15, 0.0, 0.0]}
  platform:
    mass: 1.1
    inertia: [0.01, 0.01, 0.01]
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
  center: [0.0, 0.0, 0.6]
  radius: 0.05
  duration: 8.0
simulation:
  time_step: 0.001
limits:
  position_error: 0.1
