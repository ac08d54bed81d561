# Walker parameters found by ankle-walkopt (generation 60, cost 5.9993).
# Reproduce: build/ankle-walkopt --init sim_plant/params/walker_pow.yaml --out sim_plant/params/walker_ijl.yaml --profile profiles/ijl.yaml --seed 4
#   --generations 60 --pop 15 --duration 10 --speed 1.2:1.35 --std-factor 0.1
#   --kin-weight 0.05 --w-effort 0 --w-knee-intact 0.25 --w-knee-residual 0
#   --w-wbam 0 (any --jobs)
state:
  stance_load_threshold: 0.083779556258825577
  swing_load_threshold: 0.16781446639716829
  late_stance_threshold: -0.096140304540572125
  liftoff_threshold: -1
  landing_threshold: -0.054067134803278072
init_offsets_rad:
  tilt: 0.007623351084919211
  hip_r: 0.098121871628779611
  knee_r: 0.012105409126664229
  ankle_r: 0.21852784310590351
  hip_l: -0.029037954725226175
  knee_l: -0.012527394688140066
  ankle_l: 0.1557019260586828
reflexes:
  - {states: "11111", target: ta, delay_s: 0.020, KL: 0.35296867382712571, L0: 0.50233900654803509}
  - {states: "11111", target: ta, source: sol, delay_s: 0.020, KF: -0.45788588132805252}
  - {states: "11100", target: sol, delay_s: 0.020, KF: 1.9113025475346848}
  - {states: "11100", target: gas, delay_s: 0.020, KF: 1.2476373624276265}
  - {states: "11000", target: vas, delay_s: 0.010, C0: 0.20144324579368952, KF: 1.7405991840062156, knee_max: -0.057603874837452648}
  - {states: "11000", target: hams, trunk: 1, delay_s: 0.005, C0: -0.054573426746814979, KV: 0.7251539034344523, KP: 2.8900043582247568, P0: -0.14221057349199356}
  - {states: "11000", target: gmax, trunk: 1, delay_s: 0.005, C0: -0.10743432595893941, KV: 0.5160450384411468, KP: 1.4397602274822092, P0: -0.1070715462265646}
  - {states: "11000", target: ilps, trunk: 1, delay_s: 0.005, C0: 0.24660719743454243, KV: -0.94155743268224457, KP: -1.8480952887352677, P0: -0.07328500486549909}
  - {states: "00100", target: ilps, delay_s: 0.005, C0: 1.2760818781235428}
  - {states: "00100", target: gmax, delay_s: 0.005, C0: -0.15382344302340201}
  - {states: "00011", target: ilps, delay_s: 0.005, KL: 0.39204103421763237, L0: 0.15989439218761314}
  - {states: "00011", target: ilps, trunk: 1, delay_s: 0.005, KV: -0.024383228638659493, KP: 2.1903021724131633, P0: 0.16113111439884345}
  - {states: "00011", target: ilps, source: hams, delay_s: 0.005, KL: -2.6387546943757609, L0: 0.56909439178605148}
  - {states: "00011", target: hams, delay_s: 0.005, KF: 0.15861078629446479}
  - {states: "00011", target: gmax, delay_s: 0.005, KF: 0.91612541303025219}
