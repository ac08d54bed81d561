# Walker parameters found by ankle-walkopt (generation 89, cost 5.3012).
# Reproduce: build/ankle-walkopt --init sim_plant/params/walker.yaml --out /tmp/opt/r1/walker_pow.yaml --profile profiles/pow.yaml --seed 1
#   --generations 500 --pop 15 --duration 10 --speed 1.2:1.35 --std-factor 0.1
#   --kin-weight 0.05 (any --jobs)
state:
  stance_load_threshold: 0.043421575702715653
  swing_load_threshold: 0.16556492611733442
  late_stance_threshold: -0.055475899594942729
  liftoff_threshold: -1
  landing_threshold: -0.08053962805976761
init_offsets_rad:
  tilt: -0.059823692224517083
  hip_r: 0.13513500884861848
  knee_r: 0.0057363263038817123
  ankle_r: 0.11682725497278557
  hip_l: -0.010190443145577897
  knee_l: 0.091830216466651557
  ankle_l: 0.10112535186359674
reflexes:
  - {states: "11111", target: ta, delay_s: 0.020, KL: 0.56304201399656795, L0: 0.59502553057215291}
  - {states: "11111", target: ta, source: sol, delay_s: 0.020, KF: -0.59865313244827023}
  - {states: "11100", target: sol, delay_s: 0.020, KF: 1.6634914648377193}
  - {states: "11100", target: gas, delay_s: 0.020, KF: 1.5152323161186636}
  - {states: "11000", target: vas, delay_s: 0.010, C0: 0.17955802417513084, KF: 1.5043720978923028, knee_max: -0.039657875905992235}
  - {states: "11000", target: hams, trunk: 1, delay_s: 0.005, C0: -0.044195110450209345, KV: 0.66800581650412716, KP: 3.537566440827836, P0: -0.19570112880283336}
  - {states: "11000", target: gmax, trunk: 1, delay_s: 0.005, C0: 0.002379023711483845, KV: 0.17317084929451668, KP: 2.0764518712743354, P0: -0.074890664958848774}
  - {states: "11000", target: ilps, trunk: 1, delay_s: 0.005, C0: 0.15303756590583817, KV: -0.73085949130025363, KP: -1.7546097742154121, P0: -0.012643172167815672}
  - {states: "00100", target: ilps, delay_s: 0.005, C0: 0.95289613749744739}
  - {states: "00100", target: gmax, delay_s: 0.005, C0: -0.074542183350997229}
  - {states: "00011", target: ilps, delay_s: 0.005, KL: 0.17714392666023174, L0: 0.50637018999275529}
  - {states: "00011", target: ilps, trunk: 1, delay_s: 0.005, KV: -0.06698916423719517, KP: 2.3739413973451216, P0: 0.049898611915231705}
  - {states: "00011", target: ilps, source: hams, delay_s: 0.005, KL: -1.4427949578964008, L0: 0.46699414062890776}
  - {states: "00011", target: hams, delay_s: 0.005, KF: 0.29279719680163196}
  - {states: "00011", target: gmax, delay_s: 0.005, KF: 1.0416732322043745}
