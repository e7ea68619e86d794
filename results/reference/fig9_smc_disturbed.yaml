# `cablebot check` baseline of scenario file fig9_smc_disturbed.yaml, written by `cablebot check --update`.
# A number holds when |now - value| <= max(abs, rel * |value|); a figure without abs/rel must be equal.
# --update rewrites the values and units and keeps the tolerances: edit them here to loosen or tighten a figure.
simulate:
  status: {value: tension_infeasible, unit: ''}
  stopped before end time: {value: false, unit: ''}
  end time: {value: 8.0, unit: s, rel: 1.0e-06, abs: 1.0e-08}
  event: {value: tension_infeasible on cable 2 (min_tension bound) at t = 0.007 s, unit: ''}
  event distributed tension: {value: 0.0, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  max position error: {value: 0.09640934126220471, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  time of max position error: {value: 0.096, unit: s, rel: 1.0e-06, abs: 1.0e-08}
  final position error: {value: 0.07349439046749945, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  max orientation error: {value: 0.0, unit: rad, rel: 1.0e-06, abs: 1.0e-09}
  RMS position error: {value: 0.051974466727494326, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  position error bound: {value: 0.1, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  motor 1 peak torque / envelope: {value: 0.5243780594206318, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 2 peak torque / envelope: {value: 0.8734181654888727, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 3 peak torque / envelope: {value: 0.5737790208531153, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  cable 1 min tension: {value: -34.67408368635116, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 1 max tension: {value: 31.698175111331196, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 2 min tension: {value: -35.27758571060372, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 2 max tension: {value: 31.27727384686185, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 3 min tension: {value: -34.34336059366842, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 3 max tension: {value: 31.880383055644216, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  slack (any tension < 0): {value: true, unit: ''}
  first slack time: {value: 0.061, unit: s, rel: 1.0e-06, abs: 1.0e-08}
  max cond(S_j): {value: 1.227776577694596, unit: '', rel: 1.0e-06, abs: 1.0e-08}
