# SPDX-License-Identifier: Apache-2.0
# Walker parameters found by ankle-walkopt (generation 300, cost 7.2684).
# Reproduce: build/ankle-walkopt --init sim_plant/walker/params/walker_base.yaml --out sim_plant/walker/params/walker_ijl.yaml --profile profiles/ijl.yaml --seed 14
#   --generations 300 --pop 15 --duration 10 --speed 1.2:1.35 --std-factor 0.1
#   --kin-weight 0.1 --grf-weight 5 --w-effort 0 --w-knee-intact 0.33 --w-knee-residual 0
#   --w-wbam 0 (any --jobs)
state:
  stance_load_threshold: 0.046523642908843241
  swing_load_threshold: 0.19635565145727008
  late_stance_threshold: -0.10328715832862095
  liftoff_threshold: -1
  landing_threshold: -0.077888323691864783
init_offsets_rad:
  tilt: -0.069435922096634614
  hip_r: 0.12396695005683825
  knee_r: 0.11945498846534378
  ankle_r: 0.15508172709420745
  hip_l: -0.045008481242975192
  knee_l: 0.0021661103785257339
  ankle_l: 0.14428337208307029
reflexes:
  - {states: "11111", target: ta, delay_s: 0.020, KL: 0.24643515920082332, L0: 0.38792808307784715}
  - {states: "11111", target: ta, source: sol, delay_s: 0.020, KF: -0.61742387610658689}
  - {states: "11100", target: sol, delay_s: 0.020, KF: 1.6969508716009982}
  - {states: "11100", target: gas, delay_s: 0.020, KF: 1.1903994404332134}
  - {states: "11000", target: vas, delay_s: 0.010, C0: 0.098387306573611846, KF: 0.97785121316795021, knee_max: -0.062557215247728545}
  - {states: "11000", target: hams, trunk: 1, delay_s: 0.005, C0: -0.0061735453307080156, KV: 0.89990961624653953, KP: 3.935896499985911, P0: -0.16170165927684244}
  - {states: "11000", target: gmax, trunk: 1, delay_s: 0.005, C0: -0.037864486459197523, KV: 0.69161221405155371, KP: 1.2010330306630752, P0: -0.087237873998775847}
  - {states: "11000", target: ilps, trunk: 1, delay_s: 0.005, C0: 0.17097433158489944, KV: -0.93208329359104636, KP: -1.5084733230986676, P0: -0.13283532650764929}
  - {states: "00100", target: ilps, delay_s: 0.005, C0: 1.5388170702921917}
  - {states: "00100", target: gmax, delay_s: 0.005, C0: -0.090560103394875469}
  - {states: "00011", target: ilps, delay_s: 0.005, KL: 0.44969898445951506, L0: 0.60279576773733601}
  - {states: "00011", target: ilps, trunk: 1, delay_s: 0.005, KV: 0.0012986079887301084, KP: 1.7744638621190925, P0: 0.071994058685215467}
  - {states: "00011", target: ilps, source: hams, delay_s: 0.005, KL: -2.0996112735282235, L0: 0.68820448851136717}
  - {states: "00011", target: hams, delay_s: 0.005, KF: 0.035116121495717009}
  - {states: "00011", target: gmax, delay_s: 0.005, KF: 1.2737300338562543}
