# `cablebot check` baseline of scenario file icasbot_p2p.yaml, written by `cablebot check --update`.
# A number holds when |now - value| <= max(abs, rel * |value|); a figure without abs/rel must be equal.
# --update rewrites the values and units and keeps the tolerances: edit them here to loosen or tighten a figure.
simulate:
  status: {value: torque_limit, unit: ''}
  stopped before end time: {value: false, unit: ''}
  end time: {value: 15.0, unit: s, rel: 1.0e-06, abs: 1.0e-08}
  event: {value: torque_limit on motor 5 at t = 0 s, unit: ''}
  event torque / envelope: {value: 1.2679527749509847, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  max position error: {value: 1.7229824631352325e-08, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  time of max position error: {value: 15.0, unit: s, rel: 1.0e-06, abs: 1.0e-08}
  final position error: {value: 1.7229824631352325e-08, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  max orientation error: {value: 2.7405821515995082e-15, unit: rad, rel: 1.0e-06, abs: 1.0e-09}
  RMS position error: {value: 0.060563513863194376, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  position error bound: {value: 0.01, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  motor 1 peak torque / envelope: {value: 1.0809618406174577, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 2 peak torque / envelope: {value: 1.2382127970392023, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 3 peak torque / envelope: {value: 1.1167041382770286, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 4 peak torque / envelope: {value: 1.0767969934924453, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 5 peak torque / envelope: {value: 1.2679527749509847, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 6 peak torque / envelope: {value: 1.194619536930637, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  cable 1 min tension: {value: 13.664261012990659, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 1 max tension: {value: 53.839849895726516, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 2 min tension: {value: 15.435506393092183, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 2 max tension: {value: 61.6614722371089, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 3 min tension: {value: 14.125341652631429, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 3 max tension: {value: 55.59206379988122, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 4 min tension: {value: 13.169482994725344, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 4 max tension: {value: 53.83984947049069, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 5 min tension: {value: 15.697468119093603, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 5 max tension: {value: 63.14233503523864, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 6 min tension: {value: 14.880781472585623, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 6 max tension: {value: 59.47677900009666, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  slack (any tension < 0): {value: false, unit: ''}
  max cond(S_j): {value: 155.17443017708922, unit: '', rel: 1.0e-06, abs: 1.0e-08}
