# SPDX-License-Identifier: Apache-2.0
# Walker parameters found by ankle-walkopt (generation 300, cost 6.2636).
# Reproduce: build/ankle-walkopt --init sim_plant/params/walker_base.yaml --out sim_plant/params/walker_pass.yaml --profile profiles/pass.yaml --seed 12
#   --generations 300 --pop 15 --duration 10 --speed 1.2:1.35 --std-factor 0.1
#   --kin-weight 0.1 --grf-weight 5 --w-effort 0 --w-knee-intact 0 --w-knee-residual 0
#   --w-wbam 0 (any --jobs)
state:
  stance_load_threshold: 0.0019891658533195133
  swing_load_threshold: 0.23990026021881272
  late_stance_threshold: -0.10241757603111712
  liftoff_threshold: -1
  landing_threshold: -0.020969319605312176
init_offsets_rad:
  tilt: -0.075654994470269424
  hip_r: 0.14643807398560399
  knee_r: 0.025315871213389695
  ankle_r: 0.42116975322615613
  hip_l: -0.026384453348730443
  knee_l: 0.073164589558214879
  ankle_l: 0.060836694876555505
reflexes:
  - {states: "11111", target: ta, delay_s: 0.020, KL: 0.85864413821911334, L0: 0.65428583293864995}
  - {states: "11111", target: ta, source: sol, delay_s: 0.020, KF: -0.91530544747640596}
  - {states: "11100", target: sol, delay_s: 0.020, KF: 1.3259102941684782}
  - {states: "11100", target: gas, delay_s: 0.020, KF: 1.1993338339561337}
  - {states: "11000", target: vas, delay_s: 0.010, C0: 0.16165914088156383, KF: 1.4344880469510477, knee_max: -0.054816738458669925}
  - {states: "11000", target: hams, trunk: 1, delay_s: 0.005, C0: -0.047496867941547873, KV: 0.80982177447198178, KP: 4.1650903114583482, P0: -0.19032985764352739}
  - {states: "11000", target: gmax, trunk: 1, delay_s: 0.005, C0: -0.24099335433356414, KV: 0.47639835211078307, KP: 1.5113609577839129, P0: -0.067841319647425888}
  - {states: "11000", target: ilps, trunk: 1, delay_s: 0.005, C0: 0.20101686556176218, KV: -1.7450895773690593, KP: -1.8589838104657508, P0: 0.038587136142316486}
  - {states: "00100", target: ilps, delay_s: 0.005, C0: 1.55838763610578}
  - {states: "00100", target: gmax, delay_s: 0.005, C0: -0.15077499359869459}
  - {states: "00011", target: ilps, delay_s: 0.005, KL: 0.63815021560975516, L0: 0.73769834232466869}
  - {states: "00011", target: ilps, trunk: 1, delay_s: 0.005, KV: -0.035228492898099525, KP: 1.5556150299577778, P0: -0.04133738100400694}
  - {states: "00011", target: ilps, source: hams, delay_s: 0.005, KL: -1.4744721023262433, L0: 0.76790752132337581}
  - {states: "00011", target: hams, delay_s: 0.005, KF: 0.13737814812239632}
  - {states: "00011", target: gmax, delay_s: 0.005, KF: 0.8639404322668236}
