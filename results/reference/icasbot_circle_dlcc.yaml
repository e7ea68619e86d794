# `cablebot check` baseline of scenario file icasbot_circle_dlcc.yaml, written by `cablebot check --update`.
# A number holds when |now - value| <= max(abs, rel * |value|); a figure without abs/rel must be equal.
# --update rewrites the values and units and keeps the tolerances: edit them here to loosen or tighten a figure.
simulate:
  status: {value: completed, unit: ''}
  stopped before end time: {value: false, unit: ''}
  end time: {value: 8.0, unit: s, rel: 1.0e-06, abs: 1.0e-08}
  max position error: {value: 1.2038863132574348e-07, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  time of max position error: {value: 4.05, unit: s, rel: 1.0e-06, abs: 1.0e-08}
  final position error: {value: 8.345914389560317e-14, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  max orientation error: {value: 7.176111370414219e-17, unit: rad, rel: 1.0e-06, abs: 1.0e-09}
  RMS position error: {value: 1.2934907121060347e-08, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  position error bound: {value: 0.1, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  motor 1 peak torque / envelope: {value: 0.06822631886433397, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 2 peak torque / envelope: {value: 0.06999072142462301, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 3 peak torque / envelope: {value: 0.06831277793560277, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 4 peak torque / envelope: {value: 0.06984350353120987, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 5 peak torque / envelope: {value: 0.0695120450953254, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 6 peak torque / envelope: {value: 0.06983398654863089, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  cable 1 min tension: {value: 2.732124675492803, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 1 max tension: {value: 3.4415265811989397, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 2 min tension: {value: 2.76011674853649, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 2 max tension: {value: 3.4731612244986216, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 3 min tension: {value: 2.739228901150453, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 3 max tension: {value: 3.454968341609628, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 4 min tension: {value: 2.7183360886232153, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 4 max tension: {value: 3.4368688031679864, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 5 min tension: {value: 2.772959117314604, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 5 max tension: {value: 3.479212646553476, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 6 min tension: {value: 2.7525697756955996, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 6 max tension: {value: 3.460359971424753, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  slack (any tension < 0): {value: false, unit: ''}
  max cond(S_j): {value: 48.51785094491141, unit: '', rel: 1.0e-06, abs: 1.0e-08}
dlcc:
  DLCC: {value: 3.9075053889868703, unit: kg, rel: 1.0e-06, abs: 1.0e-08}
  outcome: {value: found, unit: ''}
  method: {value: grid, unit: ''}
  tolerance: {value: 0.01, unit: kg, rel: 1.0e-06, abs: 1.0e-08}
  payload range searched: {value: 0 to 20, unit: kg}
  binding constraint: {value: error_bound on DOF z at t = 0.369 s, unit: ''}
  binding payload: {value: 3.9114246521653926, unit: kg, rel: 1.0e-06, abs: 1.0e-08}
  feasibility monotone in payload: {value: true, unit: ''}
  'at capacity: motor 1 peak torque / envelope': {value: 0.2832835872689699, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  'at capacity: motor 2 peak torque / envelope': {value: 0.33021534578533934, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  'at capacity: motor 3 peak torque / envelope': {value: 0.2877783724647957, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  'at capacity: motor 4 peak torque / envelope': {value: 0.28484372111377143, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  'at capacity: motor 5 peak torque / envelope': {value: 0.3410790704620935, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  'at capacity: motor 6 peak torque / envelope': {value: 0.3173828924653673, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  'at capacity: min torque margin': {value: 0.5060273031375702, unit: N m, rel: 1.0e-06, abs: 1.0e-08}
  'at capacity: max position error': {value: 0.09991312547333446, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  position error bound: {value: 0.1, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  'at capacity: error margin': {value: 8.687452666554518e-05, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  'at capacity: min tension': {value: 2.78015537145453, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  runs: {value: 34.0, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  simulated time: {value: 132.66699999999997, unit: s, rel: 1.0e-06, abs: 1.0e-08}
