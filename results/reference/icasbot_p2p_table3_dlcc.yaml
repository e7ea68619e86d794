# `cablebot check` baseline of scenario file icasbot_p2p_table3_dlcc.yaml, written by `cablebot check --update`.
# A number holds when |now - value| <= max(abs, rel * |value|); a figure without abs/rel must be equal.
# --update rewrites the values and units and keeps the tolerances: edit them here to loosen or tighten a figure.
simulate:
  status: {value: completed, unit: ''}
  stopped before end time: {value: false, unit: ''}
  end time: {value: 15.0, unit: s, rel: 1.0e-06, abs: 1.0e-08}
  max position error: {value: 2.505489232386923e-07, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  time of max position error: {value: 15.0, unit: s, rel: 1.0e-06, abs: 1.0e-08}
  final position error: {value: 2.505489232386923e-07, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  max orientation error: {value: 5.3512554662951204e-15, unit: rad, rel: 1.0e-06, abs: 1.0e-09}
  RMS position error: {value: 0.07100777280342252, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  position error bound: {value: 0.01, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  motor 1 peak torque / envelope: {value: 0.23225002600364372, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 2 peak torque / envelope: {value: 0.23225017942955117, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 3 peak torque / envelope: {value: 0.23225008737097644, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 4 peak torque / envelope: {value: 0.23225001065798392, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 5 peak torque / envelope: {value: 0.23225019477506958, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 6 peak torque / envelope: {value: 0.23225011806215418, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  cable 1 min tension: {value: 3.1353251857280076, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 1 max tension: {value: 11.612501157983935, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 2 min tension: {value: 3.6334154108354366, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 2 max tension: {value: 11.612509006078481, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 3 min tension: {value: 3.2434933076153705, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 3 max tension: {value: 11.61250378955267, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 4 min tension: {value: 2.9779683641120216, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 4 max tension: {value: 11.61249986550369, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 5 min tension: {value: 3.7311128950075116, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 5 max tension: {value: 11.61251029855241, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 6 min tension: {value: 3.499556473416651, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 6 max tension: {value: 11.612506374506818, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  slack (any tension < 0): {value: false, unit: ''}
  max cond(S_j): {value: 155.17429418949592, unit: '', rel: 1.0e-06, abs: 1.0e-08}
dlcc:
  DLCC: {value: 3.635116598079561, unit: kg, rel: 1.0e-06, abs: 1.0e-08}
  outcome: {value: found, unit: ''}
  method: {value: grid, unit: ''}
  tolerance: {value: 0.01, unit: kg, rel: 1.0e-06, abs: 1.0e-08}
  payload range searched: {value: 0 to 10, unit: kg}
  binding constraint: {value: torque_limit on motor 4 at t = 9.826 s, unit: ''}
  binding payload: {value: 3.637076229668822, unit: kg, rel: 1.0e-06, abs: 1.0e-08}
  feasibility monotone in payload: {value: true, unit: ''}
  'at capacity: motor 1 peak torque / envelope': {value: 0.9997554105523931, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  'at capacity: motor 2 peak torque / envelope': {value: 0.9997560726157784, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  'at capacity: motor 3 peak torque / envelope': {value: 0.9997556707193003, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  'at capacity: motor 4 peak torque / envelope': {value: 0.9997553396874105, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  'at capacity: motor 5 peak torque / envelope': {value: 0.9997561434801137, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  'at capacity: motor 6 peak torque / envelope': {value: 0.9997558124486233, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  'at capacity: min torque margin': {value: 0.0001828923975092378, unit: N m, rel: 1.0e-06, abs: 1.0e-08}
  'at capacity: max position error': {value: 2.505489232566962e-07, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  position error bound: {value: 0.01, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  'at capacity: error margin': {value: 0.009999749451076744, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  'at capacity: min tension': {value: 12.819115844966065, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  runs: {value: 34.0, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  simulated time: {value: 353.82, unit: s, rel: 1.0e-06, abs: 1.0e-08}
