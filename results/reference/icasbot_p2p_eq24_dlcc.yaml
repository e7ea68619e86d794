# `cablebot check` baseline of scenario file icasbot_p2p_eq24_dlcc.yaml, written by `cablebot check --update`.
# A number holds when |now - value| <= max(abs, rel * |value|); a figure without abs/rel must be equal.
# --update rewrites the values and units and keeps the tolerances: edit them here to loosen or tighten a figure.
simulate:
  status: {value: completed, unit: ''}
  stopped before end time: {value: false, unit: ''}
  end time: {value: 15.0, unit: s, rel: 1.0e-06, abs: 1.0e-08}
  max position error: {value: 1.7229824628521435e-08, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  time of max position error: {value: 15.0, unit: s, rel: 1.0e-06, abs: 1.0e-08}
  final position error: {value: 1.7229824628521435e-08, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  max orientation error: {value: 8.071480491442887e-16, unit: rad, rel: 1.0e-06, abs: 1.0e-09}
  RMS position error: {value: 0.060563513863194376, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  position error bound: {value: 0.01, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  motor 1 peak torque / envelope: {value: 0.23702811892192824, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 2 peak torque / envelope: {value: 0.2709740168492587, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 3 peak torque / envelope: {value: 0.24467176494555862, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 4 peak torque / envelope: {value: 0.23225033203585727, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 5 peak torque / envelope: {value: 0.27748477439822195, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 6 peak torque / envelope: {value: 0.2616504545761794, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  cable 1 min tension: {value: 2.9471935518215155, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 1 max tension: {value: 11.612516644176289, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 2 min tension: {value: 3.329226869098315, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 2 max tension: {value: 13.299533227611722, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 3 min tension: {value: 3.0466423172342334, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 3 max tension: {value: 11.990445133307714, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 4 min tension: {value: 2.840476724352525, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 4 max tension: {value: 11.61251655245878, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 5 min tension: {value: 3.385728417843724, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 5 max tension: {value: 13.618935007600493, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 6 min tension: {value: 3.209580317616508, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 6 max tension: {value: 12.828324882373792, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  slack (any tension < 0): {value: false, unit: ''}
  max cond(S_j): {value: 155.17443017708928, unit: '', rel: 1.0e-06, abs: 1.0e-08}
dlcc:
  DLCC: {value: 2.915801614763552, unit: kg, rel: 1.0e-06, abs: 1.0e-08}
  outcome: {value: found, unit: ''}
  method: {value: grid, unit: ''}
  tolerance: {value: 0.01, unit: kg, rel: 1.0e-06, abs: 1.0e-08}
  payload range searched: {value: 0 to 10, unit: kg}
  binding constraint: {value: torque_limit on motor 5 at t = 0 s, unit: ''}
  binding payload: {value: 2.9181084198385236, unit: kg, rel: 1.0e-06, abs: 1.0e-08}
  feasibility monotone in payload: {value: true, unit: ''}
  'at capacity: motor 1 peak torque / envelope': {value: 0.852213946040238, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  'at capacity: motor 2 peak torque / envelope': {value: 0.9760431161342001, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  'at capacity: motor 3 peak torque / envelope': {value: 0.8803401155170566, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  'at capacity: motor 4 peak torque / envelope': {value: 0.8478829618404283, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  'at capacity: motor 5 peak torque / envelope': {value: 0.9994868232440649, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  'at capacity: motor 6 peak torque / envelope': {value: 0.9417386437895788, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  'at capacity: min torque margin': {value: 0.00038488256695135004, unit: N m, rel: 1.0e-06, abs: 1.0e-08}
  'at capacity: max position error': {value: 1.7229824628180316e-08, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  position error bound: {value: 0.01, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  'at capacity: error margin': {value: 0.009999982770175372, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  'at capacity: min tension': {value: 10.3698100148665, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  runs: {value: 50.0, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  simulated time: {value: 285.0, unit: s, rel: 1.0e-06, abs: 1.0e-08}
