# `cablebot check` baseline of scenario file icasbot_p2p_eq24_dlcc.yaml, written by `cablebot check --update`.
# A number holds when |now - value| <= max(abs, rel * |value|); a figure without abs/rel must be equal.
# --update rewrites the values and units and keeps the tolerances: edit them here to loosen or tighten a figure.
simulate:
  status: {value: completed, unit: ''}
  stopped before end time: {value: false, unit: ''}
  end time: {value: 15.0, unit: s, rel: 1.0e-06, abs: 1.0e-08}
  max position error: {value: 1.7229824627874613e-08, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  time of max position error: {value: 15.0, unit: s, rel: 1.0e-06, abs: 1.0e-08}
  final position error: {value: 1.7229824627874613e-08, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  max orientation error: {value: 1.0216983456982408e-15, unit: rad, rel: 1.0e-06, abs: 1.0e-09}
  RMS position error: {value: 0.060563513863194376, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  position error bound: {value: 0.01, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  motor 1 peak torque / envelope: {value: 0.237028118921928, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 2 peak torque / envelope: {value: 0.270974016849259, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 3 peak torque / envelope: {value: 0.2446717649455589, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 4 peak torque / envelope: {value: 0.23225033203585724, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 5 peak torque / envelope: {value: 0.2774847743982224, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 6 peak torque / envelope: {value: 0.2616504545761789, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  cable 1 min tension: {value: 2.9471935518215115, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 1 max tension: {value: 11.612516644176313, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 2 min tension: {value: 3.32922686909832, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 2 max tension: {value: 13.299533227611734, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 3 min tension: {value: 3.046642317234235, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 3 max tension: {value: 11.990445133307729, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 4 min tension: {value: 2.8404767243525217, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 4 max tension: {value: 11.61251655245878, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 5 min tension: {value: 3.3857284178437212, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 5 max tension: {value: 13.618935007600514, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 6 min tension: {value: 3.209580317616505, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 6 max tension: {value: 12.828324882373769, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  slack (any tension < 0): {value: false, unit: ''}
  max cond(S_j): {value: 155.17443017708922, unit: '', rel: 1.0e-06, abs: 1.0e-08}
dlcc:
  DLCC: {value: 2.9159318048206937, unit: kg, rel: 1.0e-06, abs: 1.0e-08}
  outcome: {value: found, unit: ''}
  method: {value: grid, unit: ''}
  tolerance: {value: 0.01, unit: kg, rel: 1.0e-06, abs: 1.0e-08}
  payload range searched: {value: 0 to 10, unit: kg}
  binding constraint: {value: torque_limit on motor 5 at t = 0 s, unit: ''}
  binding payload: {value: 2.917891436409955, unit: kg, rel: 1.0e-06, abs: 1.0e-08}
  feasibility monotone in payload: {value: true, unit: ''}
  'at capacity: motor 1 peak torque / envelope': {value: 0.8522414139851012, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  'at capacity: motor 2 peak torque / envelope': {value: 0.9760745973522159, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  'at capacity: motor 3 peak torque / envelope': {value: 0.8803684980031865, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  'at capacity: motor 4 peak torque / envelope': {value: 0.8479104497349552, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  'at capacity: motor 5 peak torque / envelope': {value: 0.999519060515464, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  'at capacity: motor 6 peak torque / envelope': {value: 0.9417690096141125, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  'at capacity: min torque margin': {value: 0.00036070461340198534, unit: N m, rel: 1.0e-06, abs: 1.0e-08}
  'at capacity: max position error': {value: 1.7229824628891225e-08, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  position error bound: {value: 0.01, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  'at capacity: error margin': {value: 0.00999998277017537, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  'at capacity: min tension': {value: 10.370146198345633, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  runs: {value: 34.0, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  simulated time: {value: 165.0, unit: s, rel: 1.0e-06, abs: 1.0e-08}
