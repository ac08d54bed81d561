# SPDX-License-Identifier: Apache-2.0
# An ankle-fw device configuration for a CiA 402 drive in cyclic synchronous torque mode
# (a maxon EPOS4-class drive, node 1, a 1.5 N*m rated EC motor behind 100:1; ankle-cia402emu
# emulates this drive). The master sets 0x6060 = 10 by SDO, starts the node, sends SYNC each
# cycle and its heartbeat (node 127, every 100 ms) and consumes the drive's (300 ms).
# Check rated_torque_nm (0x6076) and the encoder's increments per revolution on your drive.
# Edit, then `ankle-fw config sign FILE` (it checks every value and writes the checksum line).
format: 1
name: "epos4"
drive:
  driver: cia402
  id: 1
  cia402:
    rated_torque_nm: 1.5
    max_torque_permille: 1000
    counts_per_rad: 2607.6
    velocity_units_per_rad_s: 9.5493
    heartbeat_period_ms: 100
    heartbeat_timeout_ms: 300
    host_node: 127
transmission:
  ratio: 100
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
# crc32: a2aaffac
