# `cablebot check` baseline of scenario file fig19_open_loop.yaml, written by `cablebot check --update`.
# A number holds when |now - value| <= max(abs, rel * |value|); a figure without abs/rel must be equal.
# --update rewrites the values and units and keeps the tolerances: edit them here to loosen or tighten a figure.
simulate:
  status: {value: left_workspace, unit: ''}
  stopped before end time: {value: true, unit: ''}
  end time: {value: 0.858, unit: s, rel: 1.0e-06, abs: 1.0e-08}
  event: {value: left_workspace at t = 0.858 s, unit: ''}
  event z: {value: 1.2002492247996077, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  max position error: {value: 0.0, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  time of max position error: {value: .nan, unit: s, rel: 1.0e-06, abs: 1.0e-08}
  final position error: {value: 1.0997647166165645, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  max orientation error: {value: 0.06392240070580292, unit: rad, rel: 1.0e-06, abs: 1.0e-09}
  RMS position error: {value: 0.7115759632582349, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  position error bound: {value: 0.01, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  motor 1 peak torque / envelope: {value: 0.07901887186357383, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 2 peak torque / envelope: {value: 0.09173783689541615, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 3 peak torque / envelope: {value: 0.08161868219681202, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 4 peak torque / envelope: {value: 0.07486126805218599, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 5 peak torque / envelope: {value: 0.0944601840936044, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 6 peak torque / envelope: {value: 0.08852227141151064, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  cable 1 min tension: {value: 3.399721847320072, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 1 max tension: {value: 4.638631400256269, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 2 min tension: {value: 3.9079403941935253, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 2 max tension: {value: 5.174845868657214, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 3 min tension: {value: 3.500775710589667, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 3 max tension: {value: 4.770156153056373, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 4 min tension: {value: 3.2303705275419334, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 4 max tension: {value: 4.48447753655718, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 5 min tension: {value: 4.019900626907124, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 5 max tension: {value: 5.266118165785953, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 6 min tension: {value: 3.782816895968045, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 6 max tension: {value: 5.016657105018805, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  slack (any tension < 0): {value: false, unit: ''}
  max cond(S_j): {value: 47.61017891419609, unit: '', rel: 1.0e-06, abs: 1.0e-08}
