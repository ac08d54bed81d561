# SPDX-License-Identifier: Apache-2.0
# Walker parameters found by ankle-walkopt: the generation-300 set of commit 19ec570 continued
# for 50 generations (cost 6.3411) once the SIL stopped reading a saturated velocity.
# Reproduce: git show 19ec570:sim_plant/walker/params/walker_pass.yaml >build/walker_pass_g300.yaml; build/ankle-walkopt --init build/walker_pass_g300.yaml --out sim_plant/walker/params/walker_pass.yaml --profile profiles/pass.yaml --seed 12
#   --generations 50 --pop 15 --duration 10 --speed 1.2:1.35 --std-factor 0.1
#   --kin-weight 0.1 --grf-weight 5 --w-effort 0 --w-knee-intact 0 --w-knee-residual 0
#   --w-wbam 0 (any --jobs)
state:
  stance_load_threshold: 0.024589687714787291
  swing_load_threshold: 0.27193937171977567
  late_stance_threshold: -0.14334476642833202
  liftoff_threshold: -1
  landing_threshold: 0.0027155562580650008
init_offsets_rad:
  tilt: -0.049176500453616087
  hip_r: 0.14552966107344603
  knee_r: 0.041826580543148285
  ankle_r: 0.25872331971048634
  hip_l: -0.020927582875231134
  knee_l: 0.073394291227424788
  ankle_l: 0.057642347570492372
reflexes:
  - {states: "11111", target: ta, delay_s: 0.020, KL: 0.80938152564873, L0: 0.41292903300573197}
  - {states: "11111", target: ta, source: sol, delay_s: 0.020, KF: -1.0101921844025064}
  - {states: "11100", target: sol, delay_s: 0.020, KF: 1.3113473096833055}
  - {states: "11100", target: gas, delay_s: 0.020, KF: 1.1304158944140736}
  - {states: "11000", target: vas, delay_s: 0.010, C0: 0.2587733442560875, KF: 0.9893886963510371, knee_max: -0.11316986982198188}
  - {states: "11000", target: hams, trunk: 1, delay_s: 0.005, C0: -0.056712035086507337, KV: 0.62306245356934142, KP: 3.5718356827532158, P0: -0.17248693163069295}
  - {states: "11000", target: gmax, trunk: 1, delay_s: 0.005, C0: -0.21506245489816253, KV: 0.68921487707851103, KP: 1.4020272018971436, P0: -0.060652554519355667}
  - {states: "11000", target: ilps, trunk: 1, delay_s: 0.005, C0: 0.15132842474690461, KV: -2.0040363291534353, KP: -2.6162780780759083, P0: 0.029785091531329636}
  - {states: "00100", target: ilps, delay_s: 0.005, C0: 1.1101382120416665}
  - {states: "00100", target: gmax, delay_s: 0.005, C0: -0.18867138902858221}
  - {states: "00011", target: ilps, delay_s: 0.005, KL: 0.56486047535883199, L0: 0.57739239161584366}
  - {states: "00011", target: ilps, trunk: 1, delay_s: 0.005, KV: -0.098830963726178597, KP: 1.2876460735702882, P0: -0.015753762807484771}
  - {states: "00011", target: ilps, source: hams, delay_s: 0.005, KL: -1.3417049008672799, L0: 0.79256194203789332}
  - {states: "00011", target: hams, delay_s: 0.005, KF: 0.13764809504564346}
  - {states: "00011", target: gmax, delay_s: 0.005, KF: 0.14875559404826488}
