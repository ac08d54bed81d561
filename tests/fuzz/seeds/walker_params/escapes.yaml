# SPDX-License-Identifier: Apache-2.0
state: {stance_load_threshold: 0.1, swing_load_threshold: 0.1, late_stance_threshold: 0, liftoff_threshold: -1, landing_threshold: 0}
init_offsets_rad: {tilt: 0, hip_r: "\L\P", knee_r: 0, ankle_r: 0, hip_l: 0, knee_l: 0, ankle_l: 0}
reflexes:
  - {states: "11100", target: "s\x80ol", delay_s: 0.02, "KF\0": 1.2}
  - {states: "\u0031\u00311100", target: ta, delay_s: 6e-2, KL: -1e300, L0: 2}
