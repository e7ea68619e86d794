# `cablebot check` baseline of scenario file spatial_8cable_hold.yaml, written by `cablebot check --update`.
# A number holds when |now - value| <= max(abs, rel * |value|); a figure without abs/rel must be equal.
# --update rewrites the values and units and keeps the tolerances: edit them here to loosen or tighten a figure.
simulate:
  status: {value: completed, unit: ''}
  stopped before end time: {value: false, unit: ''}
  end time: {value: 5.0, unit: s, rel: 1.0e-06, abs: 1.0e-08}
  max position error: {value: 0.014544731703932445, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  time of max position error: {value: 0.325, unit: s, rel: 1.0e-06, abs: 1.0e-08}
  final position error: {value: 0.014310043410000306, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  max orientation error: {value: 0.0002324352908864894, unit: rad, rel: 1.0e-06, abs: 1.0e-09}
  RMS position error: {value: 0.014121884840958852, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  position error bound: {value: 0.05, unit: m, rel: 1.0e-06, abs: 1.0e-09}
  motor 1 peak torque / envelope: {value: 0.21879867838347705, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 2 peak torque / envelope: {value: 0.2251551672318811, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 3 peak torque / envelope: {value: 0.21879867838347705, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 4 peak torque / envelope: {value: 0.2251551672318811, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 5 peak torque / envelope: {value: 0.21879867838347705, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 6 peak torque / envelope: {value: 0.2251551672318811, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 7 peak torque / envelope: {value: 0.21879867838347705, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  motor 8 peak torque / envelope: {value: 0.2251551672318811, unit: '', rel: 1.0e-06, abs: 1.0e-08}
  cable 1 min tension: {value: 13.08062280277679, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 1 max tension: {value: 21.98951031981392, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 2 min tension: {value: 13.473758223881177, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 2 max tension: {value: 22.637517545820938, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 3 min tension: {value: 13.08062280277679, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 3 max tension: {value: 21.98951031981392, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 4 min tension: {value: 13.473758223881177, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 4 max tension: {value: 22.637517545820938, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 5 min tension: {value: 13.080622802776789, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 5 max tension: {value: 21.98951031981392, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 6 min tension: {value: 13.473758223881177, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 6 max tension: {value: 22.63751754582093, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 7 min tension: {value: 13.080622802776789, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 7 max tension: {value: 21.98951031981392, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 8 min tension: {value: 13.473758223881177, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  cable 8 max tension: {value: 22.63751754582093, unit: N, rel: 1.0e-06, abs: 1.0e-06}
  slack (any tension < 0): {value: false, unit: ''}
  max cond(S_j): {value: 5.735514667593972, unit: '', rel: 1.0e-06, abs: 1.0e-08}
