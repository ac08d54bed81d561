# Walker parameters found by ankle-walkopt (generation 150, cost 7.9317).
# Reproduce: build/ankle-walkopt --init sim_plant/params/walker_base.yaml --out sim_plant/params/walker_rjl.yaml --profile profiles/rjl.yaml --seed 15
#   --generations 150 --pop 15 --duration 10 --speed 1.2:1.35 --std-factor 0.1
#   --kin-weight 0.1 --grf-weight 5 --w-effort 0 --w-knee-intact 0 --w-knee-residual 0.2
#   --w-wbam 0 (any --jobs)
state:
  stance_load_threshold: 0.097524261764404041
  swing_load_threshold: 0.2757277640769315
  late_stance_threshold: -0.14876684244282282
  liftoff_threshold: -1
  landing_threshold: -0.020985199046039432
init_offsets_rad:
  tilt: -0.053605564662092757
  hip_r: 0.055852179752117551
  knee_r: -0.014969495062920484
  ankle_r: 0.26536210688027106
  hip_l: 0.039966341730675981
  knee_l: 0.0093425700121277169
  ankle_l: 0.11485748320927193
reflexes:
  - {states: "11111", target: ta, delay_s: 0.020, KL: 0.40720414065206501, L0: 0.63286019957768958}
  - {states: "11111", target: ta, source: sol, delay_s: 0.020, KF: -0.79948619064497384}
  - {states: "11100", target: sol, delay_s: 0.020, KF: 1.9467633360922432}
  - {states: "11100", target: gas, delay_s: 0.020, KF: 1.2082754024273281}
  - {states: "11000", target: vas, delay_s: 0.010, C0: 0.10685677979143296, KF: 1.9002549796257422, knee_max: -0.050105808329926553}
  - {states: "11000", target: hams, trunk: 1, delay_s: 0.005, C0: -0.039509039791897953, KV: 0.92560408136710004, KP: 3.7853512542896128, P0: -0.19703397943024267}
  - {states: "11000", target: gmax, trunk: 1, delay_s: 0.005, C0: -0.077823438245217147, KV: 0.47261420567516171, KP: 0.70674398580139297, P0: -0.014763710327473881}
  - {states: "11000", target: ilps, trunk: 1, delay_s: 0.005, C0: 0.018275014379852017, KV: -1.1544216550103794, KP: -1.3004053581307027, P0: -0.029858303538775367}
  - {states: "00100", target: ilps, delay_s: 0.005, C0: 1.1176176732498837}
  - {states: "00100", target: gmax, delay_s: 0.005, C0: -0.14841757821288684}
  - {states: "00011", target: ilps, delay_s: 0.005, KL: 0.39072871755547922, L0: 0.5736216503892434}
  - {states: "00011", target: ilps, trunk: 1, delay_s: 0.005, KV: -0.061292219038069584, KP: 2.2504224293274455, P0: 0.14425630794425431}
  - {states: "00011", target: ilps, source: hams, delay_s: 0.005, KL: -2.2533280711804924, L0: 0.64225396724490857}
  - {states: "00011", target: hams, delay_s: 0.005, KF: 0.042157524910131541}
  - {states: "00011", target: gmax, delay_s: 0.005, KF: 1.4090158256868694}
