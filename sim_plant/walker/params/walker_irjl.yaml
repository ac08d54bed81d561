# SPDX-License-Identifier: Apache-2.0
# Walker parameters found by ankle-walkopt (generation 300, cost 8.4339).
# Reproduce: build/ankle-walkopt --init sim_plant/walker/params/walker_base.yaml --out sim_plant/walker/params/walker_irjl.yaml --profile profiles/irjl.yaml --seed 16
#   --generations 300 --pop 15 --duration 10 --speed 1.2:1.35 --std-factor 0.1
#   --kin-weight 0.1 --grf-weight 5 --w-effort 0 --w-knee-intact 0.33 --w-knee-residual 0.2
#   --w-wbam 0 (any --jobs)
state:
  stance_load_threshold: 0.1584871285278345
  swing_load_threshold: 0.12084213599924414
  late_stance_threshold: -0.14185052590586891
  liftoff_threshold: -1
  landing_threshold: -0.084282042059851833
init_offsets_rad:
  tilt: -0.090370986315835344
  hip_r: 0.13409001609943047
  knee_r: 0.031158795668436289
  ankle_r: 0.035884210635880653
  hip_l: 0.018208390079437989
  knee_l: -0.010970393554511775
  ankle_l: 0.066041301559869564
reflexes:
  - {states: "11111", target: ta, delay_s: 0.020, KL: 0.70303397435927528, L0: 0.64800487960494113}
  - {states: "11111", target: ta, source: sol, delay_s: 0.020, KF: -1.2520785833970984}
  - {states: "11100", target: sol, delay_s: 0.020, KF: 2.0020046324302778}
  - {states: "11100", target: gas, delay_s: 0.020, KF: 1.2113682575228473}
  - {states: "11000", target: vas, delay_s: 0.010, C0: 0.14130235486282933, KF: 0.84318727356376222, knee_max: -0.1275304968135762}
  - {states: "11000", target: hams, trunk: 1, delay_s: 0.005, C0: -0.090407434099954886, KV: 0.7067756747066386, KP: 2.3900003980913, P0: -0.12169534961069381}
  - {states: "11000", target: gmax, trunk: 1, delay_s: 0.005, C0: -0.019222598742957508, KV: 0.42681037462143456, KP: 1.2964432210177066, P0: -0.037617879034201954}
  - {states: "11000", target: ilps, trunk: 1, delay_s: 0.005, C0: 0.21838056875550416, KV: -0.81135853237820688, KP: -2.0343941428985648, P0: -0.099010894474551345}
  - {states: "00100", target: ilps, delay_s: 0.005, C0: 0.85744381932280112}
  - {states: "00100", target: gmax, delay_s: 0.005, C0: -0.18170454518444942}
  - {states: "00011", target: ilps, delay_s: 0.005, KL: 0.28485096220616529, L0: 0.26132726961456765}
  - {states: "00011", target: ilps, trunk: 1, delay_s: 0.005, KV: -0.037008877445796284, KP: 2.775319444630918, P0: 0.024329327026412155}
  - {states: "00011", target: ilps, source: hams, delay_s: 0.005, KL: -2.2665403432671432, L0: 0.6171097371483879}
  - {states: "00011", target: hams, delay_s: 0.005, KF: 0.0053021778130241254}
  - {states: "00011", target: gmax, delay_s: 0.005, KF: 1.5761803525045719}
