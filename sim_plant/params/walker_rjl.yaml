# Walker parameters found by ankle-walkopt (generation 60, cost 6.6842).
# Reproduce: build/ankle-walkopt --init sim_plant/params/walker_pow.yaml --out sim_plant/params/walker_rjl.yaml --profile profiles/rjl.yaml --seed 5
#   --generations 60 --pop 15 --duration 10 --speed 1.2:1.35 --std-factor 0.1
#   --kin-weight 0.05 --w-effort 0 --w-knee-intact 0 --w-knee-residual 0.15
#   --w-wbam 0 (any --jobs)
state:
  stance_load_threshold: 0.010776048759952889
  swing_load_threshold: 0.3502548380280997
  late_stance_threshold: 0.00731220419709884
  liftoff_threshold: -1
  landing_threshold: -0.10839939437146377
init_offsets_rad:
  tilt: -0.00028288737937181424
  hip_r: 0.080433112442735641
  knee_r: 0.00088791199563738668
  ankle_r: 0.20936835231186496
  hip_l: 0.0060536892847762522
  knee_l: 0.030336746928763217
  ankle_l: 0.22322383608054372
reflexes:
  - {states: "11111", target: ta, delay_s: 0.020, KL: 0.57372532468333182, L0: 0.655957727277511}
  - {states: "11111", target: ta, source: sol, delay_s: 0.020, KF: -0.78407636057595775}
  - {states: "11100", target: sol, delay_s: 0.020, KF: 1.9771319976277133}
  - {states: "11100", target: gas, delay_s: 0.020, KF: 0.99194079381760514}
  - {states: "11000", target: vas, delay_s: 0.010, C0: 0.22618600280107526, KF: 2.5248962435013103, knee_max: -0.011098741870722899}
  - {states: "11000", target: hams, trunk: 1, delay_s: 0.005, C0: -0.050158213972591265, KV: 0.67214493651514007, KP: 3.7106856451666421, P0: -0.1503879944951482}
  - {states: "11000", target: gmax, trunk: 1, delay_s: 0.005, C0: -0.10907945395184224, KV: 0.30242046278614793, KP: 0.79874396413096704, P0: -0.021271397770191589}
  - {states: "11000", target: ilps, trunk: 1, delay_s: 0.005, C0: 0.16980107284749593, KV: -1.0446828174831144, KP: -1.5205777586458735, P0: -0.080024096856335936}
  - {states: "00100", target: ilps, delay_s: 0.005, C0: 1.7205013854326636}
  - {states: "00100", target: gmax, delay_s: 0.005, C0: -0.076789681168626223}
  - {states: "00011", target: ilps, delay_s: 0.005, KL: 0.27412791639354189, L0: 0.50548238412230906}
  - {states: "00011", target: ilps, trunk: 1, delay_s: 0.005, KV: -0.040175357256550484, KP: 3.495995959886141, P0: 0.072623804648666246}
  - {states: "00011", target: ilps, source: hams, delay_s: 0.005, KL: -2.3714191880277227, L0: 0.63092309445644257}
  - {states: "00011", target: hams, delay_s: 0.005, KF: 0.09232501084450416}
  - {states: "00011", target: gmax, delay_s: 0.005, KF: 1.4972802620369285}
