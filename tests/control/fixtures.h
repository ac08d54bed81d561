/* SPDX-License-Identifier: Apache-2.0 */
/* A plausible profile and device configuration for control tests. */
#ifndef TESTS_CONTROL_FIXTURES_H
#define TESTS_CONTROL_FIXTURES_H

#include <string.h>

#include "control/controller.h"
#include "firmware/device.h"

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

/* The device's defaults (firmware/device.c, the one source of them) at
 * 1 kHz, with what the control rigs need otherwise: they hold the foot load
 * constant for seconds (no stuck-load check) and feed synthetic loads the
 * load-lever cap would clip (tests of the cap set it themselves). */
static inline ctl_config fixture_config(void)
{
    ctl_config c;
    device_default_config(&c, 1000.0f);
    c.safety.load_stuck_cycles = 0;
    c.ff_load_lever_m = 0.0f;
    return c;
}

#endif
