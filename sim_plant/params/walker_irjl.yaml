# Walker parameters found by ankle-walkopt (generation 60, cost 7.4802).
# Reproduce: build/ankle-walkopt --init sim_plant/params/walker_pow.yaml --out sim_plant/params/walker_irjl.yaml --profile profiles/irjl.yaml --seed 6
#   --generations 60 --pop 15 --duration 10 --speed 1.2:1.35 --std-factor 0.1
#   --kin-weight 0.05 --w-effort 0 --w-knee-intact 0.25 --w-knee-residual 0.15
#   --w-wbam 0 (any --jobs)
state:
  stance_load_threshold: 0.098208734054441624
  swing_load_threshold: 0.005922663909462389
  late_stance_threshold: -0.11259261246633312
  liftoff_threshold: -1
  landing_threshold: -0.13688663481474897
init_offsets_rad:
  tilt: -0.043148113386538095
  hip_r: 0.17092326262000143
  knee_r: -0.0029165305608916357
  ankle_r: 0.22750253300872991
  hip_l: -0.013342423632999551
  knee_l: 0.016668457228616256
  ankle_l: 0.13343208862611416
reflexes:
  - {states: "11111", target: ta, delay_s: 0.020, KL: 0.63417847139347061, L0: 0.66276458528099946}
  - {states: "11111", target: ta, source: sol, delay_s: 0.020, KF: -0.27804434224793284}
  - {states: "11100", target: sol, delay_s: 0.020, KF: 1.6383190958613891}
  - {states: "11100", target: gas, delay_s: 0.020, KF: 1.36948414138956}
  - {states: "11000", target: vas, delay_s: 0.010, C0: 0.18339656502885865, KF: 1.9192698438649596, knee_max: 0.0039273078065041045}
  - {states: "11000", target: hams, trunk: 1, delay_s: 0.005, C0: -0.032702325255214486, KV: 0.73242883257547353, KP: 3.478649727692682, P0: -0.23716073079995642}
  - {states: "11000", target: gmax, trunk: 1, delay_s: 0.005, C0: -0.041803895466876163, KV: 0.25638288598954762, KP: 1.5625958627586454, P0: -0.10233423162712511}
  - {states: "11000", target: ilps, trunk: 1, delay_s: 0.005, C0: 0.082192791093264175, KV: -0.99367441097559939, KP: -1.4869247951940914, P0: -0.099065713321880078}
  - {states: "00100", target: ilps, delay_s: 0.005, C0: 0.38573480877871602}
  - {states: "00100", target: gmax, delay_s: 0.005, C0: -0.094231928419447997}
  - {states: "00011", target: ilps, delay_s: 0.005, KL: 0.28937688673251349, L0: 0.71607266057462526}
  - {states: "00011", target: ilps, trunk: 1, delay_s: 0.005, KV: -0.036963868555167874, KP: 3.5788727303533867, P0: 0.10478445278409101}
  - {states: "00011", target: ilps, source: hams, delay_s: 0.005, KL: -2.6059597297172461, L0: 0.48315702886755474}
  - {states: "00011", target: hams, delay_s: 0.005, KF: 0.10688395261481581}
  - {states: "00011", target: gmax, delay_s: 0.005, KF: 0.56765866639862983}
