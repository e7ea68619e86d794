# A 4-cable camera robot of our own design: a 2 kg camera as a point mass under a 4 m x 3 m frame.
#
# Shows the `point_mass` class (x, y, z; every cable attaches at the camera's centre of mass) with one more
# cable than DOFs. Anchors at the frame's four top corners (+-2, +-1.5, 0) m, z down; frame height 3 m;
# ICaSbot motors and drums. The camera flies rest-to-rest quintic segments from (0, 0, 1.5) m over
# (1.2, 0.8, 1.0) m and (-1.0, -0.7, 2.0) m back to the start in 12 s. The controller models the camera
# alone (nominal), so carried equipment makes it sag; Table 2 gains; quadratic tension distribution
# (min_tension = 0, motor envelopes). The `dlcc` section asks how much equipment the camera can carry
# along this path with a 5 cm error bound: the binding constraint is reported by `cablebot dlcc`.
name: camera_4cable_waypoints
description: 4-cable point-mass camera robot on a waypoint path, nominal model, and its DLCC (E = 5 cm).
robot:
  kind: point_mass
  frame_height: 3.0
  gravity: 9.81
  cables:
    - {base_point: [2.0, 1.5, 0.0], platform_point: [0.0, 0.0, 0.0]}
    - {base_point: [-2.0, 1.5, 0.0], platform_point: [0.0, 0.0, 0.0]}
    - {base_point: [-2.0, -1.5, 0.0], platform_point: [0.0, 0.0, 0.0]}
    - {base_point: [2.0, -1.5, 0.0], platform_point: [0.0, 0.0, 0.0]}
  platform:
    mass: 2.0
  motors:
    stall_torque: 0.75
    no_load_speed: 286.47
    drum_radius: 0.015
    rotor_inertia: 3.30921e-6
    viscous_friction: 1.0e-4
payload:
  mass: 0.5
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
  kind: waypoints
  waypoints:
    - {time: 0.0, pose: [0.0, 0.0, 1.5]}
    - {time: 4.0, pose: [1.2, 0.8, 1.0]}
    - {time: 8.0, pose: [-1.0, -0.7, 2.0]}
    - {time: 12.0, pose: [0.0, 0.0, 1.5]}
simulation:
  time_step: 0.001
limits:
  position_error: 0.05
dlcc:
  method: grid
  payload_min: 0.0
  payload_max: 20.0
  tolerance: 0.01
