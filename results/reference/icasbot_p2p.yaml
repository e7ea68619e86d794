# `cablebot check` baseline of scenario file icasbot_p2p.yaml, written by `cablebot check --update`.
# A number holds when |now - value| <= max(abs, rel * |value|); a figure without abs/rel must be equal.
# --update rewrites the values and units and keeps the tolerances: edit them here to loosen or tighten a figure.
simulate:
  status: {value: torque_limit, unit: ''}
  stopped before end time: {value: false, unit: ''}
  end time: {value: 15.0, unit: s, rel: 1.0e-06, abs: 1.0e-08}
  event: {value: torque_limit on motor 5 at t = 0 s, unit: ''}
  event torque / envelope: {value: 1.2679527749509876, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  max position error: {value: 1.722982462656835e-08, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  time of max position error: {value: 15.0, unit: s, rel: 1.0e-06, abs: 1.0e-08}
  final position error: {value: 1.722982462656835e-08, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  max orientation error: {value: 2.5373457852235037e-15, unit: rad, rel: 1.0e-06, abs: 1.0e-09}
  RMS position error: {value: 0.060563513863194376, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  position error bound: {value: 0.01, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  motor 1 peak torque / envelope: {value: 1.080961840617457, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 2 peak torque / envelope: {value: 1.238212797039203, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 3 peak torque / envelope: {value: 1.1167041382770306, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 4 peak torque / envelope: {value: 1.076796993492446, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 5 peak torque / envelope: {value: 1.2679527749509876, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 6 peak torque / envelope: {value: 1.1946195369306334, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  cable 1 min tension: {value: 13.664261012990632, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 1 max tension: {value: 53.839849895726466, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 2 min tension: {value: 15.435506393092215, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 2 max tension: {value: 61.66147223710894, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 3 min tension: {value: 14.12534165263146, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 3 max tension: {value: 55.59206379988131, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 4 min tension: {value: 13.16948299472532, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 4 max tension: {value: 53.83984947049072, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 5 min tension: {value: 15.697468119093612, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 5 max tension: {value: 63.14233503523877, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 6 min tension: {value: 14.880781472585614, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 6 max tension: {value: 59.476779000096506, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  slack (any tension < 0): {value: false, unit: ''}
  max cond(S_j): {value: 155.17443017708925, unit: '', rel: 1.0e-06, abs: 1.0e-08}
