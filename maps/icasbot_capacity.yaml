# The ICaSbot's static capacity and wrench-feasible workspace at the home orientation, z = 0.1 … 1.1 m.
#
# What it gives: at each position of a 41 × 41 grid over the base triangle (x, y ∈ [−0.4, 0.4] m) and at
# z = 0.1, 0.2, …, 1.1 m (z down from the base plane), the largest payload the six motors hold at rest (the
# static capacity, 3.636 kg at (0, 0, 0.1) and 16.528 kg at (0, 0, 0.45): the closed form 50·6z/(g₀√(z² + d_h²)) − 1.1),
# cond(S_j), and where 0, 2 and 5 kg can be held. The platform keeps zero roll, pitch and yaw.
name: icasbot_capacity
description: ICaSbot static capacity and feasible workspace, home orientation, z = 0.1 to 1.1 m.
base: ../scenarios/icasbot_p2p.yaml
workspace:
  axes:
    x: {linspace: [-0.4, 0.4, 41]}
    y: {linspace: [-0.4, 0.4, 41]}
    z: {range: [0.1, 1.1, 0.1]}
  pose: [0.0, 0.0, 0.45, 0.0, 0.0, 0.0]
  payloads: [0.0, 2.0, 5.0]
