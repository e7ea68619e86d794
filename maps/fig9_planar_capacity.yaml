# The Fig. 9 planar robot of scenarios/fig9_planar_point.yaml (a point mass in the x–z plane on three cables, docs/model.md §12).
#
# What it gives: over the x–z plane below the anchors (x ∈ [−0.55, 0.55] m, z ∈ [0.05, 1.15] m, 45 × 45), the largest
# payload the three motors hold at rest, cond(S_j), and where 0, 2 and 5 kg can be held with the scenario's
# quadratic tension distribution.
name: fig9_planar_capacity
description: Fig. 9 planar point robot, static capacity and feasible workspace in the x-z plane.
base: ../scenarios/fig9_planar_point.yaml
workspace:
  axes:
    x: {linspace: [-0.55, 0.55, 45]}
    z: {linspace: [0.05, 1.15, 45]}
  payloads: [0.0, 2.0, 5.0]
