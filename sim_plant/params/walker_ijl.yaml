# Walker parameters found by ankle-walkopt (generation 150, cost 7.4392).
# Reproduce: build/ankle-walkopt --init sim_plant/params/walker_base.yaml --out sim_plant/params/walker_ijl.yaml --profile profiles/ijl.yaml --seed 14
#   --generations 150 --pop 15 --duration 10 --speed 1.2:1.35 --std-factor 0.1
#   --kin-weight 0.1 --grf-weight 5 --w-effort 0 --w-knee-intact 0.33 --w-knee-residual 0
#   --w-wbam 0 (any --jobs)
state:
  stance_load_threshold: 0.05423831885275382
  swing_load_threshold: 0.16632027225896387
  late_stance_threshold: -0.093734476049691512
  liftoff_threshold: -1
  landing_threshold: -0.045856493607125723
init_offsets_rad:
  tilt: -0.058912023890427621
  hip_r: 0.095145415409564643
  knee_r: 0.12459789752228813
  ankle_r: 0.16095978799455868
  hip_l: -0.038124773467772634
  knee_l: 0.0060277727494470398
  ankle_l: 0.16903669214224998
reflexes:
  - {states: "11111", target: ta, delay_s: 0.020, KL: 0.28970490172335078, L0: 0.44181931422515003}
  - {states: "11111", target: ta, source: sol, delay_s: 0.020, KF: -0.54281684631580773}
  - {states: "11100", target: sol, delay_s: 0.020, KF: 1.6972426939211633}
  - {states: "11100", target: gas, delay_s: 0.020, KF: 1.13541951663429}
  - {states: "11000", target: vas, delay_s: 0.010, C0: 0.1169855400789897, KF: 0.97161449836979885, knee_max: -0.10210145512458768}
  - {states: "11000", target: hams, trunk: 1, delay_s: 0.005, C0: -0.02653097695451723, KV: 0.76768786922938825, KP: 3.6808674056775601, P0: -0.1377078183278122}
  - {states: "11000", target: gmax, trunk: 1, delay_s: 0.005, C0: -0.028634189040387989, KV: 0.7017045630671076, KP: 1.2045199772581241, P0: -0.11432357780524466}
  - {states: "11000", target: ilps, trunk: 1, delay_s: 0.005, C0: 0.18894240885238492, KV: -0.85931266852258215, KP: -1.4055350864924252, P0: -0.13969175682621543}
  - {states: "00100", target: ilps, delay_s: 0.005, C0: 1.4421345333265263}
  - {states: "00100", target: gmax, delay_s: 0.005, C0: -0.099012170392104068}
  - {states: "00011", target: ilps, delay_s: 0.005, KL: 0.44070397249274285, L0: 0.65492188652604821}
  - {states: "00011", target: ilps, trunk: 1, delay_s: 0.005, KV: -0.015677895240717825, KP: 2.4774928455209739, P0: 0.064646367490237763}
  - {states: "00011", target: ilps, source: hams, delay_s: 0.005, KL: -2.4259869854914893, L0: 0.66162613821281224}
  - {states: "00011", target: hams, delay_s: 0.005, KF: 0.017495774434749187}
  - {states: "00011", target: gmax, delay_s: 0.005, KF: 1.4681048923695226}
