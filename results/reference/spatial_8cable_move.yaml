# `cablebot check` baseline of scenario file spatial_8cable_move.yaml, written by `cablebot check --update`.
# A number holds when |now - value| <= max(abs, rel * |value|); a figure without abs/rel must be equal.
# --update rewrites the values and units and keeps the tolerances: edit them here to loosen or tighten a figure.
simulate:
  status: {value: completed, unit: ''}
  stopped before end time: {value: false, unit: ''}
  end time: {value: 8.0, unit: s, rel: 1.0e-06, abs: 1.0e-08}
  max position error: {value: 5.2343707515810076e-12, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  time of max position error: {value: 6.3100000000000005, unit: s, rel: 1.0e-06, abs: 1.0e-08}
  final position error: {value: 2.196434449872726e-12, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  max orientation error: {value: 6.701583732393601e-13, unit: rad, rel: 1.0e-06, abs: 1.0e-09}
  RMS position error: {value: 3.1150746023228974e-12, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  position error bound: {value: 0.05, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  motor 1 peak torque / envelope: {value: 0.626068480064801, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 2 peak torque / envelope: {value: 0.6369065832889389, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 3 peak torque / envelope: {value: 0.3920291200945578, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 4 peak torque / envelope: {value: 0.4098277962157934, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 5 peak torque / envelope: {value: 0.44280147034630024, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 6 peak torque / envelope: {value: 0.46228536697964023, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 7 peak torque / envelope: {value: 0.47334672851817267, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 8 peak torque / envelope: {value: 0.453575534057523, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  cable 1 min tension: {value: 23.459560144855296, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 1 max tension: {value: 62.60684800632949, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 2 min tension: {value: 23.8157256404767, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 2 max tension: {value: 63.69065832874068, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 3 min tension: {value: 34.3434256117567, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 3 max tension: {value: 39.17418782483703, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 4 min tension: {value: 34.87468570639324, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 4 max tension: {value: 40.5064145669885, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 5 min tension: {value: 31.356370590757876, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 5 max tension: {value: 44.2801470345204, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 6 min tension: {value: 29.653442319187377, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 6 max tension: {value: 46.2285366978771, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 7 min tension: {value: 28.921503728803057, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 7 max tension: {value: 47.334672851830675, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 8 min tension: {value: 30.59474938641453, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 8 max tension: {value: 45.357553405732965, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  slack (any tension < 0): {value: false, unit: ''}
  max cond(S_j): {value: 6.685702623596295, unit: '', rel: 1.0e-06, abs: 1.0e-08}
