# Monte Carlo of the disturbed Table 1 circle: how likely is the position error to leave E = 0.03 m?
#
# Reproduces: no figure of the paper; it asks of the §5 disturbance-rejection result how robust it is when the
# payload, the disturbance and the platform are not known. 600 runs, each drawing (seed 2026):
#   payload.mass                 uniform 0–6 kg (the controller's model is the platform alone: model_mass nominal)
#   disturbance.amplitude        uniform 0–0.5 N·m (Eq. 23 on every motor, 5 rad/s)
#   disturbance.phase            uniform 0–2π rad
#   robot.platform.inertia.0..2  lognormal around the [R5] values (median), spread e^0.2 (about ±20%)
# Base: scenarios/icasbot_circle_disturbed.yaml (Table 2 gains, sat switching with a thin layer Φ = 1, motor-torque
# disturbance [R6]) with the error bound tightened to 0.03 m. `cablebot plot` draws the histogram of every figure
# and the probability of each status and of ‖e‖ > E.
name: circle_monte_carlo
description: Disturbed circle, random payload, disturbance amplitude and phase, platform inertia; P(‖e‖ > 0.03 m).
base: ../scenarios/icasbot_circle_disturbed.yaml
set:
  controller.model_mass: nominal
  limits.position_error: 0.03
command: simulate
random:
  samples: 600
  seed: 2026
  fields:
    payload.mass: {distribution: uniform, low: 0.0, high: 6.0}
    disturbance.amplitude: {distribution: uniform, low: 0.0, high: 0.5}
    disturbance.phase: {distribution: uniform, low: 0.0, high: 6.283185307179586}
    robot.platform.inertia.0: {distribution: lognormal, median: 1.8477915e-3, sigma: 0.2}
    robot.platform.inertia.1: {distribution: lognormal, median: 1.8477915e-3, sigma: 0.2}
    robot.platform.inertia.2: {distribution: lognormal, median: 3.695583e-3, sigma: 0.2}
