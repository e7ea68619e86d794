# `cablebot check` baseline of scenario file spatial_8cable_move_dlcc.yaml, written by `cablebot check --update`.
# A number holds when |now - value| <= max(abs, rel * |value|); a figure without abs/rel must be equal.
# --update rewrites the values and units and keeps the tolerances: edit them here to loosen or tighten a figure.
simulate:
  status: {value: completed, unit: ''}
  stopped before end time: {value: false, unit: ''}
  end time: {value: 8.0, unit: s, rel: 1.0e-06, abs: 1.0e-08}
  max position error: {value: 5.2343707515810076e-12, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  time of max position error: {value: 6.3100000000000005, unit: s, rel: 1.0e-06, abs: 1.0e-08}
  final position error: {value: 2.1964347270628354e-12, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  max orientation error: {value: 6.701583732393601e-13, unit: rad, rel: 1.0e-06, abs: 1.0e-09}
  RMS position error: {value: 3.1150707351527906e-12, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  position error bound: {value: 0.05, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  motor 1 peak torque / envelope: {value: 0.20868949335495138, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 2 peak torque / envelope: {value: 0.21230219442957263, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 3 peak torque / envelope: {value: 0.13224054261730742, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 4 peak torque / envelope: {value: 0.13861349152986613, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 5 peak torque / envelope: {value: 0.1542151608532115, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 6 peak torque / envelope: {value: 0.15409512232652656, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 7 peak torque / envelope: {value: 0.1577822428394281, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 8 peak torque / envelope: {value: 0.15176521017203248, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  cable 1 min tension: {value: 7.819853381611648, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 1 max tension: {value: 20.86894933544804, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 2 min tension: {value: 7.938575213499461, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 2 max tension: {value: 21.230219442909295, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 3 min tension: {value: 11.447808537243422, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 3 max tension: {value: 13.05265075384471, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 4 min tension: {value: 11.624895235472486, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 4 max tension: {value: 13.505696530153063, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 5 min tension: {value: 10.4521235302572, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 5 max tension: {value: 14.760049011504984, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 6 min tension: {value: 9.884480773058643, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 6 max tension: {value: 15.409512232626144, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 7 min tension: {value: 9.640501242933828, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 7 max tension: {value: 15.778224283946908, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 8 min tension: {value: 10.198249795472247, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 8 max tension: {value: 15.119184468574996, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  slack (any tension < 0): {value: false, unit: ''}
  max cond(S_j): {value: 6.685702623596295, unit: '', rel: 1.0e-06, abs: 1.0e-08}
dlcc:
  DLCC: {value: 21.684412219391643, unit: kg, rel: 1.0e-06, abs: 1.0e-08}
  outcome: {value: found, unit: ''}
  method: {value: grid, unit: ''}
  tolerance: {value: 0.01, unit: kg, rel: 1.0e-06, abs: 1.0e-08}
  payload range searched: {value: 0 to 100, unit: kg}
  binding constraint: {value: tension_infeasible on cable 1 (motor_upper bound) at t = 3 s, unit: ''}
  binding payload: {value: 21.686589587824155, unit: kg, rel: 1.0e-06, abs: 1.0e-08}
  feasibility monotone in payload: {value: true, unit: ''}
  'at capacity: motor 1 peak torque / envelope': {value: 1.0, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  'at capacity: motor 2 peak torque / envelope': {value: 1.0, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  'at capacity: motor 3 peak torque / envelope': {value: 0.7965681914927562, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  'at capacity: motor 4 peak torque / envelope': {value: 0.8666570714029954, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  'at capacity: motor 5 peak torque / envelope': {value: 0.7877264644049529, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  'at capacity: motor 6 peak torque / envelope': {value: 0.8223875530318547, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  'at capacity: motor 7 peak torque / envelope': {value: 0.9999737725821994, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  'at capacity: motor 8 peak torque / envelope': {value: 0.9759048681787985, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  'at capacity: min torque margin': {value: 0.0, unit: N m, rel: 1.0e-06, abs: 1.0e-08}
  'at capacity: max position error': {value: 5.2343707515810076e-12, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  position error bound: {value: 0.05, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  'at capacity: error margin': {value: 0.049999999994765634, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  'at capacity: min tension': {value: 30.267125358652176, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  runs: {value: 42.0, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  simulated time: {value: 233.26999999999998, unit: s, rel: 1.0e-06, abs: 1.0e-08}
