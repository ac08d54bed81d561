# Walker parameters found by ankle-walkopt (generation 150, cost 8.8661).
# Reproduce: build/ankle-walkopt --init sim_plant/params/walker_base.yaml --out sim_plant/params/walker_irjl.yaml --profile profiles/irjl.yaml --seed 16
#   --generations 150 --pop 15 --duration 10 --speed 1.2:1.35 --std-factor 0.1
#   --kin-weight 0.1 --grf-weight 5 --w-effort 0 --w-knee-intact 0.33 --w-knee-residual 0.2
#   --w-wbam 0 (any --jobs)
state:
  stance_load_threshold: 0.11488021087954821
  swing_load_threshold: 0.088640510026046532
  late_stance_threshold: -0.14695231218659416
  liftoff_threshold: -1
  landing_threshold: -0.039021931068664938
init_offsets_rad:
  tilt: -0.10439081850652762
  hip_r: 0.12921489950294729
  knee_r: -0.00049915704737168304
  ankle_r: 0.071486991878552647
  hip_l: 0.019954264177179284
  knee_l: -0.017047494447774741
  ankle_l: 0.016533705193282539
reflexes:
  - {states: "11111", target: ta, delay_s: 0.020, KL: 0.96220743648337881, L0: 0.67536500163496582}
  - {states: "11111", target: ta, source: sol, delay_s: 0.020, KF: -1.2665146874500288}
  - {states: "11100", target: sol, delay_s: 0.020, KF: 1.9626841409277338}
  - {states: "11100", target: gas, delay_s: 0.020, KF: 1.1919317323631051}
  - {states: "11000", target: vas, delay_s: 0.010, C0: 0.098975754839416535, KF: 1.3595560152940322, knee_max: -0.057622416447907353}
  - {states: "11000", target: hams, trunk: 1, delay_s: 0.005, C0: -0.07975201254154525, KV: 0.81724983310628707, KP: 2.2679770429432011, P0: -0.14837205518822996}
  - {states: "11000", target: gmax, trunk: 1, delay_s: 0.005, C0: -0.035334153419691421, KV: 0.38223510775045255, KP: 1.1362501777964937, P0: -0.031880131308127467}
  - {states: "11000", target: ilps, trunk: 1, delay_s: 0.005, C0: 0.25153267012629699, KV: -0.58462848720710903, KP: -1.9466452966869707, P0: -0.10097113095232625}
  - {states: "00100", target: ilps, delay_s: 0.005, C0: 1.0524853191678285}
  - {states: "00100", target: gmax, delay_s: 0.005, C0: -0.14454486798425151}
  - {states: "00011", target: ilps, delay_s: 0.005, KL: 0.40592343815613152, L0: 0.25916124319585249}
  - {states: "00011", target: ilps, trunk: 1, delay_s: 0.005, KV: -0.072918285432598318, KP: 3.2547156819946177, P0: 0.03528635795154645}
  - {states: "00011", target: ilps, source: hams, delay_s: 0.005, KL: -2.5250835644274479, L0: 0.64108893812060308}
  - {states: "00011", target: hams, delay_s: 0.005, KF: 0.01101778837122315}
  - {states: "00011", target: gmax, delay_s: 0.005, KF: 1.4211462115715654}
