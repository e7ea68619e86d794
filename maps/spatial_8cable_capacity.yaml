# The 8-cable spatial robot of scenarios/spatial_8cable_hold.yaml: static capacity and feasible workspace.
#
# What it gives: at each position of a 33 × 33 grid over the 4 m × 4 m frame (x, y ∈ [−1.6, 1.6] m) at
# z = 0.5, 1.0, …, 2.5 m, with the platform level and unrotated, the largest payload its eight motors
# (2.5 N·m on 25 mm drums: 100 N per cable) hold at rest, cond(S_j), and where 0, 10 and 30 kg can be held with the
# scenario's quadratic tension distribution (limits.min_tension = 0 N).
name: spatial_8cable_capacity
description: 8-cable spatial robot, static capacity and feasible workspace, level platform.
base: ../scenarios/spatial_8cable_hold.yaml
workspace:
  axes:
    x: {linspace: [-1.6, 1.6, 33]}
    y: {linspace: [-1.6, 1.6, 33]}
    z: {range: [0.5, 2.5, 0.5]}
  pose: [0.0, 0.0, 1.5, 0.0, 0.0, 0.0]
  payloads: [0.0, 10.0, 30.0]
