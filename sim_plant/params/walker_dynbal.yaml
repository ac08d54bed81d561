# Walker parameters found by ankle-walkopt (generation 150, cost 6.8784).
# Reproduce: build/ankle-walkopt --init sim_plant/params/walker_base.yaml --out sim_plant/params/walker_dynbal.yaml --profile profiles/dynbal.yaml --seed 17
#   --generations 150 --pop 15 --duration 10 --speed 1.2:1.35 --std-factor 0.1
#   --kin-weight 0.1 --grf-weight 5 --w-effort 0 --w-knee-intact 0 --w-knee-residual 0
#   --w-wbam 240 (any --jobs)
state:
  stance_load_threshold: 0.11360992775844742
  swing_load_threshold: 0.14255599322229962
  late_stance_threshold: -0.097586121715315166
  liftoff_threshold: -1
  landing_threshold: -0.13971893697507315
init_offsets_rad:
  tilt: -0.047695048818479094
  hip_r: 0.12217985303887163
  knee_r: 0.061160239705712646
  ankle_r: 0.27501653971062839
  hip_l: -0.037019375521823356
  knee_l: 0.004789293539842452
  ankle_l: 0.2370820614771818
reflexes:
  - {states: "11111", target: ta, delay_s: 0.020, KL: 0.36063159354928548, L0: 0.58616608276656335}
  - {states: "11111", target: ta, source: sol, delay_s: 0.020, KF: -0.62703604757508147}
  - {states: "11100", target: sol, delay_s: 0.020, KF: 1.7704825255767325}
  - {states: "11100", target: gas, delay_s: 0.020, KF: 1.1646860462059725}
  - {states: "11000", target: vas, delay_s: 0.010, C0: 0.11343464015469192, KF: 1.5910791822784012, knee_max: -0.024512160158307046}
  - {states: "11000", target: hams, trunk: 1, delay_s: 0.005, C0: -0.0073642436263563447, KV: 0.65036256501262857, KP: 3.786538673138296, P0: -0.20259693149084257}
  - {states: "11000", target: gmax, trunk: 1, delay_s: 0.005, C0: -0.11575159956082816, KV: 0.30617202896804518, KP: 1.1836277221887035, P0: -0.066528104038039049}
  - {states: "11000", target: ilps, trunk: 1, delay_s: 0.005, C0: 0.16488404816674407, KV: -1.0149493198692812, KP: -2.1979127017349538, P0: -0.071486975906039862}
  - {states: "00100", target: ilps, delay_s: 0.005, C0: 1.1424202986524468}
  - {states: "00100", target: gmax, delay_s: 0.005, C0: -0.11770169413199608}
  - {states: "00011", target: ilps, delay_s: 0.005, KL: 0.28315727441521787, L0: 0.57589392821294227}
  - {states: "00011", target: ilps, trunk: 1, delay_s: 0.005, KV: 0.014025091355180319, KP: 3.1208686324891355, P0: 0.1403132415471712}
  - {states: "00011", target: ilps, source: hams, delay_s: 0.005, KL: -2.5394925419672365, L0: 0.52522482242001545}
  - {states: "00011", target: hams, delay_s: 0.005, KF: 0.08512901559725615}
  - {states: "00011", target: gmax, delay_s: 0.005, KF: 1.2495769987078094}
