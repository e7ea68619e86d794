# `cablebot check` baseline of scenario file fig9_smc.yaml, written by `cablebot check --update`.
# A number holds when |now - value| <= max(abs, rel * |value|); a figure without abs/rel must be equal.
# --update rewrites the values and units and keeps the tolerances: edit them here to loosen or tighten a figure.
simulate:
  status: {value: completed, unit: ''}
  stopped before end time: {value: false, unit: ''}
  end time: {value: 8.0, unit: s, rel: 1.0e-06, abs: 1.0e-08}
  max position error: {value: 2.533934821359089e-08, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  time of max position error: {value: 4.013, unit: s, rel: 1.0e-06, abs: 1.0e-08}
  final position error: {value: 9.113821697747234e-13, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  max orientation error: {value: 0.0, unit: rad, rel: 1.0e-06, abs: 1.0e-09}
  RMS position error: {value: 1.7445129689477874e-09, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  position error bound: {value: 0.1, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  motor 1 peak torque / envelope: {value: 0.08724121233512326, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 2 peak torque / envelope: {value: 0.13173885460948176, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 3 peak torque / envelope: {value: 0.08709536844980727, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  cable 1 min tension: {value: 3.2406354351855, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 1 max tension: {value: 4.275422136802442, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 2 min tension: {value: 5.911734672291688, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 2 max tension: {value: 6.581201904381233, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 3 min tension: {value: 3.298143729653674, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 3 max tension: {value: 4.354583548278348, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  slack (any tension < 0): {value: false, unit: ''}
  max cond(S_j): {value: 1.273435402497502, unit: '', rel: 1.0e-06, abs: 1.0e-08}
