# `cablebot check` baseline of scenario file planar_4cable_circle.yaml, written by `cablebot check --update`.
# A number holds when |now - value| <= max(abs, rel * |value|); a figure without abs/rel must be equal.
# --update rewrites the values and units and keeps the tolerances: edit them here to loosen or tighten a figure.
simulate:
  status: {value: completed, unit: ''}
  stopped before end time: {value: false, unit: ''}
  end time: {value: 8.0, unit: s, rel: 1.0e-06, abs: 1.0e-08}
  max position error: {value: 1.2038863106510128e-07, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  time of max position error: {value: 4.05, unit: s, rel: 1.0e-06, abs: 1.0e-08}
  final position error: {value: 8.337850014725885e-14, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  max orientation error: {value: 2.7307031239239616e-18, unit: rad, rel: 1.0e-06, abs: 1.0e-09}
  RMS position error: {value: 1.2934907100181947e-08, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  position error bound: {value: 0.1, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  motor 1 peak torque / envelope: {value: 0.11260162327155963, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 2 peak torque / envelope: {value: 0.09644042497018691, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 3 peak torque / envelope: {value: 0.09902780371852843, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 4 peak torque / envelope: {value: 0.11571069971964545, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  cable 1 min tension: {value: 5.103454480156878, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 1 max tension: {value: 5.7131999639625946, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 2 min tension: {value: 4.386727581159766, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 2 max tension: {value: 4.888595710182111, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 3 min tension: {value: 4.404610248153239, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 3 max tension: {value: 4.8984551218436865, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 4 min tension: {value: 5.098966328519601, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 4 max tension: {value: 5.702836100352323, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  slack (any tension < 0): {value: false, unit: ''}
  max cond(S_j): {value: 11.460009036679802, unit: '', rel: 1.0e-06, abs: 1.0e-08}
