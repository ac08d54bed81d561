/* SPDX-License-Identifier: Apache-2.0 */
/*
 * Able-bodied reference gait (Bovi et al. 2011, adult, natural speed; see
 * sim_plant/analysis/data/README.md), 101 samples at 0, 1, ..., 100 % of the cycle.
 * Fields follow the CSV columns; units are in the names.
 */
#ifndef SIM_PLANT_REFDATA_H
#define SIM_PLANT_REFDATA_H

#include <stddef.h>

#define REF_N                101
#define REF_STRIDE_S         1.101 /* mean stride time of the data set */
#define REF_SPEED_M_S        1.20
#define REF_ANKLE_OFFSET_DEG 20.0 /* added to the raw ankle angle (SCONE's norm offset) */

typedef struct {
    float pct;
    float ankle_angle_deg, ankle_angle_sd, knee_angle_deg, knee_angle_sd, hip_angle_deg,
        hip_angle_sd, shank_angle_deg, shank_angle_sd, foot_angle_deg, foot_angle_sd;
    float ankle_moment_nm_kg, ankle_moment_sd, knee_moment_nm_kg, knee_moment_sd, hip_moment_nm_kg,
        hip_moment_sd;
    float ankle_power_w_kg, ankle_power_sd, knee_power_w_kg, knee_power_sd, hip_power_w_kg,
        hip_power_sd;
    float vgrf_bw, vgrf_sd, mlgrf_bw, mlgrf_sd, apgrf_bw, apgrf_sd;
} ref_sample;

extern const ref_sample ref_bovi2011_natural[REF_N];

/* Offset into ref_sample of a float field, for ref_interp. */
#define REF_FIELD(name) offsetof(ref_sample, name)

/* Linear interpolation of one field at phase (fraction of the cycle, taken
 * modulo 1; sample 100 equals sample 0 of the next cycle). */
double ref_interp(size_t field_offset, double phase);

/* The project's ankle angle (plantarflexion positive, rad) at phase. */
double ref_ankle_pf_rad(double phase);

/* Its rate (rad/s) for a stride of stride_s seconds (central difference). */
double ref_ankle_pf_rate_rad_s(double phase, double stride_s);

/* Able-bodied ankle moment, plantarflexor positive, N*m/kg (mean, SD). */
double ref_ankle_moment_nm_kg(double phase);
double ref_ankle_moment_sd_nm_kg(double phase);

#endif
