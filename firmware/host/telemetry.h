/* SPDX-License-Identifier: Apache-2.0 */
/*
 * The telemetry CSV: one row per controller cycle, the same columns and
 * units on the device (ankle-fw --telemetry) and in SIL (ankle-sil --out
 * DIR/log.csv), so that one report tool draws a trial on a person and a run
 * on the simulated patient alike. The units are the profiles': degrees,
 * percent of the gait cycle, N*m, N, seconds; faults by name.
 *
 * First line: "# ankle-ctl VERSION, SOURCE" (the program and what it ran);
 * then the header, then the rows. Columns:
 *   t_s           time since the first cycle
 *   cycle         the firmware's cycle count
 *   state         BOOT IDLE CALIBRATE STANDBY ACTIVE FAULT
 *   phase_pct     the gait phase the firmware estimates, 0 when not walking
 *   walking       1 while the firmware detects walking
 *   heel_strike   1 in the cycle of a detected heel strike
 *   angle_deg     the joint angle the drive reports, plantarflexion +
 *   velocity_deg_s
 *   load_n        the pylon load, compression +
 *   torque_ff_nm  the pattern torque requested
 *   torque_pd_nm  the PD torque requested
 *   torque_cmd_nm the torque commanded (after the supervisor)
 *   torque_meas_nm the drive's own torque estimate at the joint
 *   temp_c        the drive's temperature
 *   faults        latched faults, names joined by '+', empty when none
 * SIL adds, after these: phase_true_pct (the plant's), torque_delivered_nm
 * (at the joint, by the emulated actuator), vgrf_n (the prosthetic foot's
 * vertical ground force).
 */
#ifndef FIRMWARE_HOST_TELEMETRY_H
#define FIRMWARE_HOST_TELEMETRY_H

#include <stdint.h>
#include <stdio.h>

#include "firmware/fw.h"

#define TELEMETRY_COLUMNS                                                                          \
    "t_s,cycle,state,phase_pct,walking,heel_strike,angle_deg,velocity_deg_s,load_n,"               \
    "torque_ff_nm,torque_pd_nm,torque_cmd_nm,torque_meas_nm,temp_c,faults"
#define TELEMETRY_SIL_COLUMNS ",phase_true_pct,torque_delivered_nm,vgrf_n"

/* The comment line and the header; `extra` is appended to the header
 * (TELEMETRY_SIL_COLUMNS or ""). */
void telemetry_header(FILE *f, const char *source, const char *extra);

/* One row without its end of line; t0_us is the first cycle's time. */
void telemetry_row(FILE *f, const fw_record *r, uint64_t t0_us);

#endif
