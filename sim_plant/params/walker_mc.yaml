# SPDX-License-Identifier: Apache-2.0
# Walker parameters found by ankle-walkopt (generation 300, cost 7.5575).
# Reproduce: build/ankle-walkopt --init sim_plant/params/walker_base.yaml --out sim_plant/params/walker_mc.yaml --profile profiles/mc.yaml --seed 13
#   --generations 300 --pop 15 --duration 20 --speed 1.2:1.35 --std-factor 0.1
#   --kin-weight 0.1 --grf-weight 5 --w-effort 0.29 --w-knee-intact 0 --w-knee-residual 0
#   --w-wbam 0 (any --jobs)
state:
  stance_load_threshold: 0.0058655361940409129
  swing_load_threshold: 0.083649271895618355
  late_stance_threshold: -0.24319085560725026
  liftoff_threshold: -1
  landing_threshold: -0.11624588548921932
init_offsets_rad:
  tilt: -0.13531401284983058
  hip_r: 0.28633091442462022
  knee_r: 0.021629875589590064
  ankle_r: 0.38538735755815401
  hip_l: -0.093915935620119545
  knee_l: 0.10591020542226466
  ankle_l: 0.15946257826237048
reflexes:
  - {states: "11111", target: ta, delay_s: 0.020, KL: 0.47991155644197259, L0: 0.54037663689539261}
  - {states: "11111", target: ta, source: sol, delay_s: 0.020, KF: -0.49314883199393289}
  - {states: "11100", target: sol, delay_s: 0.020, KF: 1.5408159261722449}
  - {states: "11100", target: gas, delay_s: 0.020, KF: 1.0894112189915073}
  - {states: "11000", target: vas, delay_s: 0.010, C0: 0.1750529300082907, KF: 1.1771848017125532, knee_max: -0.10278556809469647}
  - {states: "11000", target: hams, trunk: 1, delay_s: 0.005, C0: 0.018006446940536935, KV: 0.8927969858871232, KP: 4.4364336440154197, P0: -0.15948726907638905}
  - {states: "11000", target: gmax, trunk: 1, delay_s: 0.005, C0: -0.15545312655245197, KV: 0.67996179801698153, KP: 1.4239710554708385, P0: -0.11119813912503623}
  - {states: "11000", target: ilps, trunk: 1, delay_s: 0.005, C0: 0.27853418147192788, KV: -0.95702740881928161, KP: -1.5291532701933892, P0: -0.053731861980405506}
  - {states: "00100", target: ilps, delay_s: 0.005, C0: 1.1394787638031949}
  - {states: "00100", target: gmax, delay_s: 0.005, C0: -0.25674470979417563}
  - {states: "00011", target: ilps, delay_s: 0.005, KL: 0.44686727124521042, L0: 0.6658369471727249}
  - {states: "00011", target: ilps, trunk: 1, delay_s: 0.005, KV: -0.0043009212955865198, KP: 2.9651282442219289, P0: 0.042582130841936433}
  - {states: "00011", target: ilps, source: hams, delay_s: 0.005, KL: -2.1913125950818286, L0: 0.50210644963946593}
  - {states: "00011", target: hams, delay_s: 0.005, KF: 0.14523056269144186}
  - {states: "00011", target: gmax, delay_s: 0.005, KF: 0.23154307611093916}
