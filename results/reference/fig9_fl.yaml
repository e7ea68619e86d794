# `cablebot check` baseline of scenario file fig9_fl.yaml, written by `cablebot check --update`.
# A number holds when |now - value| <= max(abs, rel * |value|); a figure without abs/rel must be equal.
# --update rewrites the values and units and keeps the tolerances: edit them here to loosen or tighten a figure.
simulate:
  status: {value: completed, unit: ''}
  stopped before end time: {value: false, unit: ''}
  end time: {value: 8.0, unit: s, rel: 1.0e-06, abs: 1.0e-08}
  max position error: {value: 1.2038863123163473e-07, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  time of max position error: {value: 4.05, unit: s, rel: 1.0e-06, abs: 1.0e-08}
  final position error: {value: 8.376707472215444e-14, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  max orientation error: {value: 0.0, unit: rad, rel: 1.0e-06, abs: 1.0e-09}
  RMS position error: {value: 1.2934907111403202e-08, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  position error bound: {value: 0.1, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  motor 1 peak torque / envelope: {value: 0.08724120983382762, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 2 peak torque / envelope: {value: 0.13173885266183477, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 3 peak torque / envelope: {value: 0.08709536880804837, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  cable 1 min tension: {value: 3.2406354351855, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 1 max tension: {value: 4.275421995259517, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 2 min tension: {value: 5.9117347397902735, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 2 max tension: {value: 6.581201831483369, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 3 min tension: {value: 3.2981449507382434, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 3 max tension: {value: 4.3545835659963, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  slack (any tension < 0): {value: false, unit: ''}
  max cond(S_j): {value: 1.2734354024939418, unit: '', rel: 1.0e-06, abs: 1.0e-08}
