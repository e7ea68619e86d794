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
  max orientation error: {value: 0.02387415110297372, unit: rad, rel: 1.0e-06, abs: 1.0e-09}
  RMS position error: {value: 0.017558209073832872, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  position error bound: {value: 0.1, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  motor 1 peak torque / envelope: {value: 0.7330516004167759, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 2 peak torque / envelope: {value: 0.7375389511540931, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 3 peak torque / envelope: {value: 0.7333579913728343, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 4 peak torque / envelope: {value: 0.7436828520362168, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 5 peak torque / envelope: {value: 0.7336137034565942, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 6 peak torque / envelope: {value: 0.7426467333124082, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  cable 1 min tension: {value: 2.704110395200119, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 1 max tension: {value: 3.5471813680196616, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 2 min tension: {value: 2.758579635678338, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 2 max tension: {value: 4.004621752674758, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 3 min tension: {value: 2.7179826095077777, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 3 max tension: {value: 3.5964565089405296, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 4 min tension: {value: 2.6653519494302955, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 4 max tension: {value: 3.54820963081538, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 5 min tension: {value: 2.718733439202168, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 5 max tension: {value: 4.10409911003555, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 6 min tension: {value: 2.7113340108207535, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 6 max tension: {value: 3.8682223729430354, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  slack (any tension < 0): {value: false, unit: ''}
  max cond(S_j): {value: 49.986349433810815, unit: '', rel: 1.0e-06, abs: 1.0e-08}
