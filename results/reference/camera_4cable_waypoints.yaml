# `cablebot check` baseline of scenario file camera_4cable_waypoints.yaml, written by `cablebot check --update`.
# A number holds when |now - value| <= max(abs, rel * |value|); a figure without abs/rel must be equal.
# --update rewrites the values and units and keeps the tolerances: edit them here to loosen or tighten a figure.
simulate:
  status: {value: completed, unit: ''}
  stopped before end time: {value: false, unit: ''}
  end time: {value: 12.0, unit: s, rel: 1.0e-06, abs: 1.0e-08}
  max position error: {value: 0.0063093902594834154, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  time of max position error: {value: 7.231, unit: s, rel: 1.0e-06, abs: 1.0e-08}
  final position error: {value: 0.006057775539974204, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  max orientation error: {value: 0.0, unit: rad, rel: 1.0e-06, abs: 1.0e-09}
  RMS position error: {value: 0.006054467711623413, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  position error bound: {value: 0.05, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  motor 1 peak torque / envelope: {value: 0.47079574050163453, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 2 peak torque / envelope: {value: 0.27752359258762066, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 3 peak torque / envelope: {value: 0.3221275742511636, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 4 peak torque / envelope: {value: 0.25924457728112793, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  cable 1 min tension: {value: 3.6363130381246753, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 1 max tension: {value: 22.845536890968518, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 2 min tension: {value: 7.540301205084198, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 2 max tension: {value: 12.810015116579116, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 3 min tension: {value: 7.308594848432636, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 3 max tension: {value: 16.10761587083482, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 4 min tension: {value: 8.12163629842219, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 4 max tension: {value: 12.335222622711322, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  slack (any tension < 0): {value: false, unit: ''}
  max cond(S_j): {value: 1.7583626448442866, unit: '', rel: 1.0e-06, abs: 1.0e-08}
dlcc:
  DLCC: {value: 3.707622966882226, unit: kg, rel: 1.0e-06, abs: 1.0e-08}
  outcome: {value: found, unit: ''}
  method: {value: grid, unit: ''}
  tolerance: {value: 0.01, unit: kg, rel: 1.0e-06, abs: 1.0e-08}
  payload range searched: {value: 0 to 20, unit: kg}
  binding constraint: {value: error_bound on DOF z at t = 0.325 s, unit: ''}
  binding payload: {value: 3.7115422300607483, unit: kg, rel: 1.0e-06, abs: 1.0e-08}
  feasibility monotone in payload: {value: true, unit: ''}
  'at capacity: motor 1 peak torque / envelope': {value: 1.0, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  'at capacity: motor 2 peak torque / envelope': {value: 0.6137337356285225, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  'at capacity: motor 3 peak torque / envelope': {value: 0.7306134034588513, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  'at capacity: motor 4 peak torque / envelope': {value: 0.6151615204569568, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  'at capacity: min torque margin': {value: 0.0, unit: N m, rel: 1.0e-06, abs: 1.0e-08}
  'at capacity: max position error': {value: 0.04995916656263627, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  position error bound: {value: 0.05, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  'at capacity: error margin': {value: 4.083343736373257e-05, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  'at capacity: min tension': {value: 8.035209970657185, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  runs: {value: 34.0, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  simulated time: {value: 160.793, unit: s, rel: 1.0e-06, abs: 1.0e-08}
