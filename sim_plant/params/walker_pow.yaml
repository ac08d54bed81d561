# Walker parameters found by ankle-walkopt (generation 150, cost 5.8945).
# Reproduce: build/ankle-walkopt --init sim_plant/params/walker_base.yaml --out sim_plant/params/walker_pow.yaml --profile profiles/pow.yaml --seed 11
#   --generations 150 --pop 15 --duration 10 --speed 1.2:1.35 --std-factor 0.1
#   --kin-weight 0.1 --grf-weight 5 --w-effort 0 --w-knee-intact 0 --w-knee-residual 0
#   --w-wbam 0 (any --jobs)
state:
  stance_load_threshold: 0.092268692590377219
  swing_load_threshold: 0.20469908907907536
  late_stance_threshold: -0.070644327716381738
  liftoff_threshold: -1
  landing_threshold: -0.1577213773079913
init_offsets_rad:
  tilt: -0.050818807802733006
  hip_r: 0.1418960136691734
  knee_r: 0.076817777476757942
  ankle_r: 0.15407557940782415
  hip_l: -0.010345977348166127
  knee_l: 0.021698019128215323
  ankle_l: 0.083245276456982847
reflexes:
  - {states: "11111", target: ta, delay_s: 0.020, KL: 0.5843743053297672, L0: 0.61191327407510343}
  - {states: "11111", target: ta, source: sol, delay_s: 0.020, KF: -0.68311872417423247}
  - {states: "11100", target: sol, delay_s: 0.020, KF: 1.4953140289942479}
  - {states: "11100", target: gas, delay_s: 0.020, KF: 1.1632102407195064}
  - {states: "11000", target: vas, delay_s: 0.010, C0: 0.21683314807192955, KF: 1.2717014582367776, knee_max: -0.079122958320992032}
  - {states: "11000", target: hams, trunk: 1, delay_s: 0.005, C0: -0.030456416269788868, KV: 0.92600846686747018, KP: 2.6252057617660429, P0: -0.11846289813713767}
  - {states: "11000", target: gmax, trunk: 1, delay_s: 0.005, C0: -0.034127513176464806, KV: 0.42058207918522095, KP: 1.226762501812797, P0: -0.072408797465638608}
  - {states: "11000", target: ilps, trunk: 1, delay_s: 0.005, C0: 0.17290807849193443, KV: -0.90467585742549506, KP: -1.522832170501095, P0: -0.090249497145242913}
  - {states: "00100", target: ilps, delay_s: 0.005, C0: 1.1110750170929982}
  - {states: "00100", target: gmax, delay_s: 0.005, C0: -0.22113051126934924}
  - {states: "00011", target: ilps, delay_s: 0.005, KL: 0.31574032277840497, L0: 0.61506997015015674}
  - {states: "00011", target: ilps, trunk: 1, delay_s: 0.005, KV: -0.050545227900307951, KP: 2.6012339147645815, P0: 0.098688211288319935}
  - {states: "00011", target: ilps, source: hams, delay_s: 0.005, KL: -1.7968845788827992, L0: 0.45510686052057958}
  - {states: "00011", target: hams, delay_s: 0.005, KF: 0.13698562458648983}
  - {states: "00011", target: gmax, delay_s: 0.005, KF: 0.94394180711855524}
