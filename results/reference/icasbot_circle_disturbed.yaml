# `cablebot check` baseline of scenario file icasbot_circle_disturbed.yaml, written by `cablebot check --update`.
# A number holds when |now - value| <= max(abs, rel * |value|); a figure without abs/rel must be equal.
# --update rewrites the values and units and keeps the tolerances: edit them here to loosen or tighten a figure.
simulate:
  status: {value: completed, unit: ''}
  stopped before end time: {value: false, unit: ''}
  end time: {value: 8.0, unit: s, rel: 1.0e-06, abs: 1.0e-08}
  max position error: {value: 0.025629321347886296, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  time of max position error: {value: 0.998, unit: s, rel: 1.0e-06, abs: 1.0e-08}
  final position error: {value: 0.02150041674325222, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  max orientation error: {value: 0.023874151102973702, unit: rad, rel: 1.0e-06, abs: 1.0e-09}
  RMS position error: {value: 0.01755820907383287, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  position error bound: {value: 0.1, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  motor 1 peak torque / envelope: {value: 0.7330516004167743, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 2 peak torque / envelope: {value: 0.7375389511540945, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 3 peak torque / envelope: {value: 0.7333579913728346, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 4 peak torque / envelope: {value: 0.7436828520362162, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 5 peak torque / envelope: {value: 0.7336137034565934, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 6 peak torque / envelope: {value: 0.7426467333124083, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  cable 1 min tension: {value: 2.704110395200119, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 1 max tension: {value: 3.547181368019662, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 2 min tension: {value: 2.75857963567834, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 2 max tension: {value: 4.004621752674756, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 3 min tension: {value: 2.717982609507757, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 3 max tension: {value: 3.5964565089405283, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 4 min tension: {value: 2.6653519494303004, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 4 max tension: {value: 3.548209630815359, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 5 min tension: {value: 2.718733439202207, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 5 max tension: {value: 4.104099110035549, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 6 min tension: {value: 2.711334010820774, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 6 max tension: {value: 3.868222372943035, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  slack (any tension < 0): {value: false, unit: ''}
  max cond(S_j): {value: 49.98634943381082, unit: '', rel: 1.0e-06, abs: 1.0e-08}
