# Walker parameters found by ankle-walkopt (generation 150, cost 6.4236).
# Reproduce: build/ankle-walkopt --init sim_plant/params/walker_base.yaml --out sim_plant/params/walker_pass.yaml --profile profiles/pass.yaml --seed 12
#   --generations 150 --pop 15 --duration 10 --speed 1.2:1.35 --std-factor 0.1
#   --kin-weight 0.1 --grf-weight 5 --w-effort 0 --w-knee-intact 0 --w-knee-residual 0
#   --w-wbam 0 (any --jobs)
state:
  stance_load_threshold: 0.020779983730863719
  swing_load_threshold: 0.24150785620302689
  late_stance_threshold: -0.1168218029792976
  liftoff_threshold: -1
  landing_threshold: -0.058403580604955332
init_offsets_rad:
  tilt: -0.069307100685939871
  hip_r: 0.13289057247771152
  knee_r: 0.049245994849530517
  ankle_r: 0.40609400592816364
  hip_l: -0.023877282645530667
  knee_l: 0.059564491079809503
  ankle_l: 0.056071334621302468
reflexes:
  - {states: "11111", target: ta, delay_s: 0.020, KL: 0.94252295759680882, L0: 0.6348905906162009}
  - {states: "11111", target: ta, source: sol, delay_s: 0.020, KF: -0.87955627442540896}
  - {states: "11100", target: sol, delay_s: 0.020, KF: 1.2814014027105607}
  - {states: "11100", target: gas, delay_s: 0.020, KF: 1.0844010958870705}
  - {states: "11000", target: vas, delay_s: 0.010, C0: 0.18732549239193111, KF: 1.4983808408861716, knee_max: -0.067336455597977338}
  - {states: "11000", target: hams, trunk: 1, delay_s: 0.005, C0: -0.03302706171132095, KV: 0.50181454478063281, KP: 3.8750930083651109, P0: -0.19436616119824573}
  - {states: "11000", target: gmax, trunk: 1, delay_s: 0.005, C0: -0.21281155037510374, KV: 0.29969871364438788, KP: 1.5097164732771262, P0: -0.059833150071333115}
  - {states: "11000", target: ilps, trunk: 1, delay_s: 0.005, C0: 0.262298726005047, KV: -1.2787100116253951, KP: -2.1241461629719005, P0: 0.038627137991668059}
  - {states: "00100", target: ilps, delay_s: 0.005, C0: 1.3014944852833767}
  - {states: "00100", target: gmax, delay_s: 0.005, C0: -0.13632932157263045}
  - {states: "00011", target: ilps, delay_s: 0.005, KL: 0.50580352133414608, L0: 0.81194254699649193}
  - {states: "00011", target: ilps, trunk: 1, delay_s: 0.005, KV: -0.05586685043467822, KP: 1.9501984027380526, P0: -0.009170031472343243}
  - {states: "00011", target: ilps, source: hams, delay_s: 0.005, KL: -1.405516559290068, L0: 0.7713322359607695}
  - {states: "00011", target: hams, delay_s: 0.005, KF: 0.1629065211008926}
  - {states: "00011", target: gmax, delay_s: 0.005, KF: 0.69118932976644465}
