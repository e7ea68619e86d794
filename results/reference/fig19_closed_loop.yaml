# `cablebot check` baseline of scenario file fig19_closed_loop.yaml, written by `cablebot check --update`.
# A number holds when |now - value| <= max(abs, rel * |value|); a figure without abs/rel must be equal.
# --update rewrites the values and units and keeps the tolerances: edit them here to loosen or tighten a figure.
simulate:
  status: {value: error_bound, unit: ''}
  stopped before end time: {value: false, unit: ''}
  end time: {value: 15.0, unit: s, rel: 1.0e-06, abs: 1.0e-08}
  event: {value: error_bound on DOF z at t = 15 s, unit: ''}
  event position error: {value: 0.8452289018030794, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  max position error: {value: 0.8452289018030794, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  time of max position error: {value: 15.0, unit: s, rel: 1.0e-06, abs: 1.0e-08}
  final position error: {value: 0.8452289018030794, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  max orientation error: {value: 0.05129128676246345, unit: rad, rel: 1.0e-06, abs: 1.0e-09}
  RMS position error: {value: 0.815909085982734, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  position error bound: {value: 0.01, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  motor 1 peak torque / envelope: {value: 0.09182700497730603, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 2 peak torque / envelope: {value: 0.10593121418443822, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 3 peak torque / envelope: {value: 0.09419958234942033, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 4 peak torque / envelope: {value: 0.0868345856977136, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 5 peak torque / envelope: {value: 0.10946188005490609, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 6 peak torque / envelope: {value: 0.10273833348634998, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  cable 1 min tension: {value: 3.973869408434721, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 1 max tension: {value: 4.92095028012322, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 2 min tension: {value: 4.114459953831974, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 2 max tension: {value: 5.661450618042364, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 3 min tension: {value: 4.103127976290083, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 3 max tension: {value: 5.023875499593514, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 4 min tension: {value: 3.7649325414811066, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 4 max tension: {value: 4.641369273667098, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 5 min tension: {value: 4.079270459783576, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 5 max tension: {value: 5.873669285347259, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 6 min tension: {value: 4.11098533889512, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 6 max tension: {value: 5.516231269537848, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  slack (any tension < 0): {value: false, unit: ''}
  max cond(S_j): {value: 47.61017891419609, unit: '', rel: 1.0e-06, abs: 1.0e-08}
