# Walker parameters found by ankle-walkopt (generation 60, cost 6.2642).
# Reproduce: build/ankle-walkopt --init sim_plant/params/walker_pow.yaml --out sim_plant/params/walker_mc.yaml --profile profiles/mc.yaml --seed 3
#   --generations 60 --pop 15 --duration 10 --speed 1.2:1.35 --std-factor 0.1
#   --kin-weight 0.05 --w-effort 0.23 --w-knee-intact 0 --w-knee-residual 0
#   --w-wbam 0 (any --jobs)
state:
  stance_load_threshold: 0.070312762220249597
  swing_load_threshold: 0.13571863848079047
  late_stance_threshold: -0.18723412220145713
  liftoff_threshold: -1
  landing_threshold: -0.15110803789233004
init_offsets_rad:
  tilt: -0.00074560079277102148
  hip_r: 0.10211594472195729
  knee_r: 0.050773461203862613
  ankle_r: 0.2336078569092305
  hip_l: -0.027027075613281271
  knee_l: 0.10042201325104058
  ankle_l: 0.19949073080356325
reflexes:
  - {states: "11111", target: ta, delay_s: 0.020, KL: 0.5499492079577214, L0: 0.57534928435600663}
  - {states: "11111", target: ta, source: sol, delay_s: 0.020, KF: -0.7580278914946148}
  - {states: "11100", target: sol, delay_s: 0.020, KF: 1.8020207881291457}
  - {states: "11100", target: gas, delay_s: 0.020, KF: 1.1897797354171009}
  - {states: "11000", target: vas, delay_s: 0.010, C0: 0.23735320175251268, KF: 1.4372156968607066, knee_max: -0.08542500945481997}
  - {states: "11000", target: hams, trunk: 1, delay_s: 0.005, C0: 0.017603571027202156, KV: 0.79873933063949731, KP: 3.8959711915602675, P0: -0.17085828751350807}
  - {states: "11000", target: gmax, trunk: 1, delay_s: 0.005, C0: -0.13574295838868947, KV: 0.51429538709051026, KP: 1.3739786985785374, P0: -0.098643109958564609}
  - {states: "11000", target: ilps, trunk: 1, delay_s: 0.005, C0: 0.25224245080656782, KV: -0.97260754314405706, KP: -1.9852640869610205, P0: -0.097294541070961416}
  - {states: "00100", target: ilps, delay_s: 0.005, C0: 1.5208675692079523}
  - {states: "00100", target: gmax, delay_s: 0.005, C0: -0.16101747468595864}
  - {states: "00011", target: ilps, delay_s: 0.005, KL: 0.099551836195181653, L0: 0.50790320252636412}
  - {states: "00011", target: ilps, trunk: 1, delay_s: 0.005, KV: 0.035495790537602823, KP: 3.246791368995622, P0: -0.061850619022747522}
  - {states: "00011", target: ilps, source: hams, delay_s: 0.005, KL: -1.4146340423179842, L0: 0.61617082642434939}
  - {states: "00011", target: hams, delay_s: 0.005, KF: 0.10711711302365536}
  - {states: "00011", target: gmax, delay_s: 0.005, KF: 0.87396872596263853}
