# `cablebot check` baseline of scenario file fig9_fl_disturbed.yaml, written by `cablebot check --update`.
# A number holds when |now - value| <= max(abs, rel * |value|); a figure without abs/rel must be equal.
# --update rewrites the values and units and keeps the tolerances: edit them here to loosen or tighten a figure.
simulate:
  status: {value: tension_infeasible, unit: ''}
  stopped before end time: {value: false, unit: ''}
  end time: {value: 8.0, unit: s, rel: 1.0e-06, abs: 1.0e-08}
  event: {value: tension_infeasible on cable 1 (min_tension bound) at t = 0.013 s, unit: ''}
  event distributed tension: {value: 0.0, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  max position error: {value: 0.11187103083537085, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  time of max position error: {value: 0.212, unit: s, rel: 1.0e-06, abs: 1.0e-08}
  final position error: {value: 0.08443122573206524, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  max orientation error: {value: 0.0, unit: rad, rel: 1.0e-06, abs: 1.0e-09}
  RMS position error: {value: 0.0632678151071507, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  position error bound: {value: 0.1, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  motor 1 peak torque / envelope: {value: 0.26120815997131386, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 2 peak torque / envelope: {value: 0.4092207196395949, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 3 peak torque / envelope: {value: 0.27599908765217074, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  cable 1 min tension: {value: -33.30819149714677, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 1 max tension: {value: 32.75676071659461, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 2 min tension: {value: -33.21526202893968, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 2 max tension: {value: 34.01512518351951, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 3 min tension: {value: -33.233238420957456, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 3 max tension: {value: 32.76058405235119, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  slack (any tension < 0): {value: true, unit: ''}
  first slack time: {value: 0.062, unit: s, rel: 1.0e-06, abs: 1.0e-08}
  max cond(S_j): {value: 1.227776577694596, unit: '', rel: 1.0e-06, abs: 1.0e-08}
