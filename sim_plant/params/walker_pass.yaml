# Walker parameters found by ankle-walkopt (generation 100, cost 5.0481).
# Reproduce: build/ankle-walkopt --init sim_plant/params/walker_pow.yaml --out sim_plant/params/walker_pass.yaml --profile profiles/pass.yaml --seed 2
#   --generations 100 --pop 15 --duration 10 --speed 1.2:1.35 --std-factor 0.1
#   --kin-weight 0.05 --w-effort 0 --w-knee-intact 0 --w-knee-residual 0
#   --w-wbam 0 (any --jobs)
state:
  stance_load_threshold: 0.027056228324023955
  swing_load_threshold: 0.31146945938217624
  late_stance_threshold: -0.17050920825246499
  liftoff_threshold: -1
  landing_threshold: -0.074925338991240154
init_offsets_rad:
  tilt: -0.019714872867700281
  hip_r: 0.092891831513860434
  knee_r: -0.044751381135770776
  ankle_r: 0.17379594854169461
  hip_l: 0.024297658995492522
  knee_l: 0.025780571844809332
  ankle_l: 0.12240466443325086
reflexes:
  - {states: "11111", target: ta, delay_s: 0.020, KL: 0.75905529825379636, L0: 0.66529548644324077}
  - {states: "11111", target: ta, source: sol, delay_s: 0.020, KF: -0.65492495788554683}
  - {states: "11100", target: sol, delay_s: 0.020, KF: 1.2960116668143682}
  - {states: "11100", target: gas, delay_s: 0.020, KF: 1.1574377124579249}
  - {states: "11000", target: vas, delay_s: 0.010, C0: 0.22984355674072698, KF: 1.8214218426296052, knee_max: -0.063809990382402149}
  - {states: "11000", target: hams, trunk: 1, delay_s: 0.005, C0: -0.049864449331692526, KV: 0.84213099119262458, KP: 4.402739155919452, P0: -0.18914367989398281}
  - {states: "11000", target: gmax, trunk: 1, delay_s: 0.005, C0: -0.13178696819898938, KV: 0.35187525851450557, KP: 1.9600069321967517, P0: -0.1413326833537577}
  - {states: "11000", target: ilps, trunk: 1, delay_s: 0.005, C0: 0.18000897885151343, KV: -1.0975903740614867, KP: -1.6574376462469413, P0: -0.073269845307384743}
  - {states: "00100", target: ilps, delay_s: 0.005, C0: 1.3001995032861824}
  - {states: "00100", target: gmax, delay_s: 0.005, C0: -0.094941228012918044}
  - {states: "00011", target: ilps, delay_s: 0.005, KL: 0.19404318531114967, L0: 0.47190318989937913}
  - {states: "00011", target: ilps, trunk: 1, delay_s: 0.005, KV: -0.00094515671772904541, KP: 1.3330219733875719, P0: 0.0065038646885019619}
  - {states: "00011", target: ilps, source: hams, delay_s: 0.005, KL: -1.3120265303707488, L0: 0.70589687246190402}
  - {states: "00011", target: hams, delay_s: 0.005, KF: 0.11494187432590977}
  - {states: "00011", target: gmax, delay_s: 0.005, KF: 1.0908166305086593}
