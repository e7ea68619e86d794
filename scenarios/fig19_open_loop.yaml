# Fig. 19, open loop: the same move replaying the Table 3 controller's feed-forward torques, with 1 kg the
# feed-forward does not know.
#
# The assumption: the feed-forward is the torque history that the Table 3 feedback-linearisation controller
# commands on the nominal plant (the platform alone, no disturbance), from the same start; replayed on the
# true plant with no feedback, it reproduces the closed-loop move exactly when nothing is unknown and drifts
# when the payload is (docs/model.md §11). Run the other payloads with --set payload.mass=2 (or 3).
name: fig19_open_loop
description: Fig. 19, open loop (the Table 3 controller's nominal feed-forward) with 1 kg unknown.
robot: icasbot
payload:
  mass: 1.0
controller:
  law: open_loop
  open_loop_law: lqr
  model_mass: nominal
  gains:
    design: lqr
    position_weight: [1.0, 1.0, 10.0, 1.0, 1.0, 1.0]
    velocity_weight: [1.0, 1.0, 10.0, 1.0, 1.0, 1.0]
    input_weight: [1.0, 1.0, 0.1, 1.0, 1.0, 1.0]
trajectory:
  kind: set_point
  start: [0.05, 0.0, 0.45, 0.0, 0.0, 0.0]
  target: [0.0, 0.0, 0.1, 0.0, 0.0, 0.0]
  duration: 15.0
simulation:
  time_step: 0.001
limits:
  position_error: 0.01
  error_window: final
