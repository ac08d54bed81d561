# SPDX-License-Identifier: Apache-2.0
# The device configuration of ankle-fw (firmware/host/device_config.h): an AK80-9 in MIT
# mode behind 8:1, the pylon load cell on 0x120, a 72.2 kg participant, 1 kHz. Edit, then
# `ankle-fw config sign FILE` (it checks every value and writes the checksum line).
format: 1
name: "default"
drive:
  driver: mit
  model: ak80-9
  id: 1
  reply_id: 0x000
  ranges: {p_rad: 12.5, v_rad_s: 50, t_nm: 18, kp_max: 500, kd_max: 5}
transmission:
  ratio: 8
  direction: 1
  zero_deg: 0
loadcell:
  id: 0x120
  extended: false
  byte_offset: 0
  width: 4
  byte_order: little
  scale_n_per_count: 0.01
  offset_counts: 0
participant:
  body_mass_kg: 72.2
gait:
  load_on_n: 150
  load_off_n: 80
  debounce_s: 0.01
  min_stride_s: 0.4
  period_min_s: 0.6
  period_max_s: 2.5
  outlier_frac: 0.35
  stop_factor: 1.5
  walk_strides: 2
limits:
  hw_torque_max_nm: 150
  velocity_max_rad_s: 6
  temp_max_c: 85
  kd_safe_nm_s_per_rad: 4
  safe_torque_max_nm: 40
  soft_start_s: 0.5
  toe_off_ramp_s: 0.02
  ff_load_lever_m: 0.2
timing:
  rate_hz: 1000
  driver_stuck_torque_nm: 5
  calibrate_timeout_s: 2
  max_driver_age_cycles: 2
  max_load_age_cycles: 5
  glitch_cycles: 1
  glitch_window_cycles: 16
  max_tx_full: 3
  driver_stuck_replies: 20
  calibrate_replies: 20
  bus_errors_per_s: 10
  max_dt_periods: 5
  load_stuck_s: 2
  zero_on_calibrate: false
# crc32: e7645042
