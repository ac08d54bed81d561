# Walker parameters found by ankle-walkopt (generation 60, cost 5.7174).
# Reproduce: build/ankle-walkopt --init sim_plant/params/walker_pow.yaml --out sim_plant/params/walker_dynbal.yaml --profile profiles/dynbal.yaml --seed 7
#   --generations 60 --pop 15 --duration 10 --speed 1.2:1.35 --std-factor 0.1
#   --kin-weight 0.05 --w-effort 0 --w-knee-intact 0 --w-knee-residual 0
#   --w-wbam 200 (any --jobs)
state:
  stance_load_threshold: 0.012947141540164187
  swing_load_threshold: 0.21247818469030857
  late_stance_threshold: -0.076338427914477106
  liftoff_threshold: -1
  landing_threshold: -0.04386722460478
init_offsets_rad:
  tilt: -0.080422970025360099
  hip_r: 0.16587527341574082
  knee_r: -0.010404398167473652
  ankle_r: 0.2778153385194409
  hip_l: -0.038091119195133444
  knee_l: 0.027989619651302235
  ankle_l: 0.17100384696771184
reflexes:
  - {states: "11111", target: ta, delay_s: 0.020, KL: 0.56857197821041316, L0: 0.59548228856489438}
  - {states: "11111", target: ta, source: sol, delay_s: 0.020, KF: -0.65535083509179071}
  - {states: "11100", target: sol, delay_s: 0.020, KF: 1.3701797620802085}
  - {states: "11100", target: gas, delay_s: 0.020, KF: 1.4235855692087835}
  - {states: "11000", target: vas, delay_s: 0.010, C0: 0.27390364889020558, KF: 2.416744539423461, knee_max: -0.045673491938755868}
  - {states: "11000", target: hams, trunk: 1, delay_s: 0.005, C0: -0.027581621580892429, KV: 0.73949018236699038, KP: 3.8704373558275269, P0: -0.26615760933925159}
  - {states: "11000", target: gmax, trunk: 1, delay_s: 0.005, C0: -0.064737138018415144, KV: 0.49131544075534239, KP: 1.112446380694267, P0: -0.05246597237712923}
  - {states: "11000", target: ilps, trunk: 1, delay_s: 0.005, C0: 0.11900970627082483, KV: -0.7851634233157665, KP: -1.7958291475047237, P0: -0.020786137834474951}
  - {states: "00100", target: ilps, delay_s: 0.005, C0: 1.139909671185396}
  - {states: "00100", target: gmax, delay_s: 0.005, C0: -0.14075450614859347}
  - {states: "00011", target: ilps, delay_s: 0.005, KL: 0.23065630785228769, L0: 0.50499128337262411}
  - {states: "00011", target: ilps, trunk: 1, delay_s: 0.005, KV: -0.028115918282818873, KP: 2.4953670107382329, P0: 0.12144343680898206}
  - {states: "00011", target: ilps, source: hams, delay_s: 0.005, KL: -1.5984601581942117, L0: 0.58937644963664204}
  - {states: "00011", target: hams, delay_s: 0.005, KF: 0.13563077758064701}
  - {states: "00011", target: gmax, delay_s: 0.005, KF: 1.3408375279500975}
