# SPDX-License-Identifier: Apache-2.0
# Walker parameters found by ankle-walkopt (generation 163, cost 4.9481).
# Reproduce: build/ankle-walkopt --init sim_plant/walker/params/walker.yaml --out sim_plant/walker/params/walker_base.yaml --profile profiles/pow.yaml --seed 1
#   --generations 163 --pop 15 --duration 10 --speed 1.2:1.35 --std-factor 0.1
#   --kin-weight 0.05 (any --jobs)
state:
  stance_load_threshold: 0.089451790977450277
  swing_load_threshold: 0.22102700537081893
  late_stance_threshold: -0.092784314179610861
  liftoff_threshold: -1
  landing_threshold: -0.083899773789697263
init_offsets_rad:
  tilt: -0.061410021680644036
  hip_r: 0.14724283931722271
  knee_r: 0.022886904547111103
  ankle_r: 0.2158954238759076
  hip_l: -0.044463305185898735
  knee_l: 0.02228016862683652
  ankle_l: 0.14036468999783178
reflexes:
  - {states: "11111", target: ta, delay_s: 0.020, KL: 0.58646791933725217, L0: 0.64566594201757743}
  - {states: "11111", target: ta, source: sol, delay_s: 0.020, KF: -0.63954711560345967}
  - {states: "11100", target: sol, delay_s: 0.020, KF: 1.3843175582952196}
  - {states: "11100", target: gas, delay_s: 0.020, KF: 1.2017301627656496}
  - {states: "11000", target: vas, delay_s: 0.010, C0: 0.17728182924760594, KF: 1.744116725547135, knee_max: -0.061868143525030506}
  - {states: "11000", target: hams, trunk: 1, delay_s: 0.005, C0: -0.033898412530864487, KV: 0.76441063257334263, KP: 3.6040512659157762, P0: -0.19469166130115062}
  - {states: "11000", target: gmax, trunk: 1, delay_s: 0.005, C0: -0.081378043045023718, KV: 0.3481844313451703, KP: 1.2077550981921297, P0: -0.06011095303418075}
  - {states: "11000", target: ilps, trunk: 1, delay_s: 0.005, C0: 0.17319031217982206, KV: -0.80013944962434369, KP: -1.5350593809873554, P0: -0.068578023768640334}
  - {states: "00100", target: ilps, delay_s: 0.005, C0: 1.0296276950516243}
  - {states: "00100", target: gmax, delay_s: 0.005, C0: -0.1305434581747128}
  - {states: "00011", target: ilps, delay_s: 0.005, KL: 0.33996618669596756, L0: 0.4989474472161331}
  - {states: "00011", target: ilps, trunk: 1, delay_s: 0.005, KV: -0.023769169025315999, KP: 2.6064983408929789, P0: 0.081920729641564882}
  - {states: "00011", target: ilps, source: hams, delay_s: 0.005, KL: -1.9587896549327284, L0: 0.55496596830761746}
  - {states: "00011", target: hams, delay_s: 0.005, KF: 0.10430329504374058}
  - {states: "00011", target: gmax, delay_s: 0.005, KF: 1.2550386418846708}
