# Walker parameters found by ankle-walkopt (generation 150, cost 7.8417).
# Reproduce: build/ankle-walkopt --init sim_plant/params/walker_base.yaml --out sim_plant/params/walker_mc.yaml --profile profiles/mc.yaml --seed 13
#   --generations 150 --pop 15 --duration 20 --speed 1.2:1.35 --std-factor 0.1
#   --kin-weight 0.1 --grf-weight 5 --w-effort 0.29 --w-knee-intact 0 --w-knee-residual 0
#   --w-wbam 0 (any --jobs)
state:
  stance_load_threshold: 0.02473847725875912
  swing_load_threshold: 0.21202203537265329
  late_stance_threshold: -0.22326741488522736
  liftoff_threshold: -1
  landing_threshold: -0.11104473167317779
init_offsets_rad:
  tilt: -0.11060736615050658
  hip_r: 0.27102111578100435
  knee_r: 0.046560507185561886
  ankle_r: 0.36238386460935679
  hip_l: -0.08430368924496226
  knee_l: 0.11795665375967224
  ankle_l: 0.1750145799783154
reflexes:
  - {states: "11111", target: ta, delay_s: 0.020, KL: 0.40174542590542661, L0: 0.49919052676238035}
  - {states: "11111", target: ta, source: sol, delay_s: 0.020, KF: -0.72671820666457254}
  - {states: "11100", target: sol, delay_s: 0.020, KF: 1.5124787980551968}
  - {states: "11100", target: gas, delay_s: 0.020, KF: 1.0359035709746907}
  - {states: "11000", target: vas, delay_s: 0.010, C0: 0.12270298608951169, KF: 1.5346245038103172, knee_max: -0.086529267131561782}
  - {states: "11000", target: hams, trunk: 1, delay_s: 0.005, C0: 0.011258597169368612, KV: 0.68177567236273284, KP: 6.2511912375871415, P0: -0.17302332647817709}
  - {states: "11000", target: gmax, trunk: 1, delay_s: 0.005, C0: -0.10612154104407928, KV: 0.39161652698591082, KP: 1.2673852832108818, P0: -0.0926520684291538}
  - {states: "11000", target: ilps, trunk: 1, delay_s: 0.005, C0: 0.26059224161450895, KV: -0.95656274648010253, KP: -1.5903496718375427, P0: -0.077531318504554025}
  - {states: "00100", target: ilps, delay_s: 0.005, C0: 1.5910381340559492}
  - {states: "00100", target: gmax, delay_s: 0.005, C0: -0.2318810064237693}
  - {states: "00011", target: ilps, delay_s: 0.005, KL: 0.35141664609447087, L0: 0.61911181695651374}
  - {states: "00011", target: ilps, trunk: 1, delay_s: 0.005, KV: -0.018616453905656759, KP: 2.9935452850678965, P0: 0.081684394833527532}
  - {states: "00011", target: ilps, source: hams, delay_s: 0.005, KL: -2.3326948265588268, L0: 0.45395908193657708}
  - {states: "00011", target: hams, delay_s: 0.005, KF: 0.14238717857786798}
  - {states: "00011", target: gmax, delay_s: 0.005, KF: -0.14702776756630387}
