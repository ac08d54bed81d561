/* SPDX-License-Identifier: Apache-2.0 */
/* A plausible profile and device configuration for control tests. */
#ifndef TESTS_CONTROL_FIXTURES_H
#define TESTS_CONTROL_FIXTURES_H

#include <string.h>

#include "control/controller.h"

static inline prof_profile fixture_profile(void)
{
    prof_profile p;
    memset(&p, 0, sizeof p);
    strcpy(p.name, "fixture");
    strcpy(p.description, "test profile");
    p.mode = PROF_MODE_POWERED;
    p.units = PROF_UNITS_NM_PER_KG;
    p.body_mass_kg = 72.2f;
    p.patterns[0] = (rf_pattern){0.147f, 0.330f, 0.139f, 1.204f};
    p.patterns[1] = (rf_pattern){0.0f, 0.03f, 0.05f, -0.05f};
    p.walk.n = 3;
    p.walk.seg[0] = (pd_segment){0.0f, 20.0f, 0.5f, 0.0f, 0.0f};
    p.walk.seg[1] = (pd_segment){0.30f, 40.0f, 0.8f, 0.1f, 0.0f};
    p.walk.seg[2] = (pd_segment){0.62f, 5.0f, 0.3f, 0.0f, 0.0f};
    p.stand = (pd_segment){0.0f, 150.0f, 3.0f, 0.0f, 0.0f};
    p.limits = (safe_limits){.torque_max_nm = 130.0f,
                             .torque_rate_nm_per_s = 5000.0f,
                             .angle_min_rad = -0.6f,
                             .angle_max_rad = 0.45f};
    return p;
}

static inline ctl_config fixture_config(void)
{
    ctl_config c = {
        .gait = {.load_on_n = 150.0f,
                 .load_off_n = 80.0f,
                 .debounce_s = 0.01f,
                 .min_stride_s = 0.4f,
                 .period_min_s = 0.6f,
                 .period_max_s = 2.5f,
                 .outlier_frac = 0.35f,
                 .stop_factor = 1.5f,
                 .walk_strides = 2},
        .safety = {.hw_torque_max_nm = 140.0f,
                   .velocity_max_rad_s = 15.0f,
                   .temp_max_c = 90.0f,
                   .kd_safe_nm_s_per_rad = 3.0f,
                   .safe_torque_max_nm = 30.0f,
                   .soft_start_s = 0.5f,
                   .max_dt_s = 0.005f,
                   .max_driver_age_cycles = 2,
                   .max_load_age_cycles = 5,
                   .glitch_cycles = 1,
                   .glitch_window_cycles = 16,
                   .load_stuck_cycles = 0,
                   .driver_stuck_torque_nm = 5.0f,
                   .driver_stuck_replies = 20},
        .dt_nominal_s = 0.001f,
        .toe_off_ramp_s = 0.02f,
    };
    return c;
}

#endif
