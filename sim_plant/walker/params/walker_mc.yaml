# SPDX-License-Identifier: Apache-2.0
# Walker parameters found by ankle-walkopt: the generation-300 set of commit 19ec570 continued
# for 50 generations (cost 7.5417) once the SIL stopped reading a saturated velocity.
# Reproduce: git show 19ec570:sim_plant/walker/params/walker_mc.yaml >build/walker_mc_g300.yaml; build/ankle-walkopt --init build/walker_mc_g300.yaml --out sim_plant/walker/params/walker_mc.yaml --profile profiles/mc.yaml --seed 13
#   --generations 50 --pop 15 --duration 20 --speed 1.2:1.35 --std-factor 0.1
#   --kin-weight 0.1 --grf-weight 5 --w-effort 0.29 --w-knee-intact 0 --w-knee-residual 0
#   --w-wbam 0 (any --jobs)
state:
  stance_load_threshold: 0.036140316357104185
  swing_load_threshold: 0.050621054561640254
  late_stance_threshold: -0.13455203951558978
  liftoff_threshold: -1
  landing_threshold: -0.1219690880933753
init_offsets_rad:
  tilt: -0.13047402700300975
  hip_r: 0.27609782966426671
  knee_r: 0.06206655081672223
  ankle_r: 0.4595434448405375
  hip_l: -0.035061176934803914
  knee_l: 0.19417474577831301
  ankle_l: 0.15414554543747802
reflexes:
  - {states: "11111", target: ta, delay_s: 0.020, KL: 0.43978526481569186, L0: 0.51784515614222215}
  - {states: "11111", target: ta, source: sol, delay_s: 0.020, KF: -0.67429749111982373}
  - {states: "11100", target: sol, delay_s: 0.020, KF: 1.5113516120227934}
  - {states: "11100", target: gas, delay_s: 0.020, KF: 1.017319057022863}
  - {states: "11000", target: vas, delay_s: 0.010, C0: 0.17324099739422499, KF: 1.1856874702499223, knee_max: -0.069358742825140457}
  - {states: "11000", target: hams, trunk: 1, delay_s: 0.005, C0: 0.0043053916126083117, KV: 1.0588493087447146, KP: 2.7079383965534021, P0: -0.10252721039398299}
  - {states: "11000", target: gmax, trunk: 1, delay_s: 0.005, C0: -0.12562409469619626, KV: 0.85469361709888048, KP: 1.9676982961279212, P0: -0.17131471126709732}
  - {states: "11000", target: ilps, trunk: 1, delay_s: 0.005, C0: 0.36060791724895708, KV: -0.96666415413576856, KP: -1.8189526820116748, P0: -0.032201048845238778}
  - {states: "00100", target: ilps, delay_s: 0.005, C0: 1.1999800887337801}
  - {states: "00100", target: gmax, delay_s: 0.005, C0: -0.23922367748926876}
  - {states: "00011", target: ilps, delay_s: 0.005, KL: 0.35117676048755458, L0: 0.61052268622583283}
  - {states: "00011", target: ilps, trunk: 1, delay_s: 0.005, KV: -0.025996608332029186, KP: 3.6609083162035589, P0: 0.028194067054777894}
  - {states: "00011", target: ilps, source: hams, delay_s: 0.005, KL: -1.5254714660631197, L0: 0.35825973674759887}
  - {states: "00011", target: hams, delay_s: 0.005, KF: 0.24625577080362848}
  - {states: "00011", target: gmax, delay_s: 0.005, KF: 0.14723826989422331}
