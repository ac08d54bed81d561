/* SPDX-License-Identifier: Apache-2.0 */
#include "profile.h"

#include <math.h>

static const char *const error_text[] = {
    [PROF_OK] = "ok",
    [PROF_E_NAME] = "name must be 1 to 31 printable characters",
    [PROF_E_MODE] = "mode must be powered or passive",
    [PROF_E_UNITS] = "torque units must be N*m or N*m/kg",
    [PROF_E_MASS] = "body mass must be in (0, 250] kg with N*m/kg and absent with N*m",
    [PROF_E_PATTERN] =
        "pattern out of range (start in [0,1), rise and fall >= 0, rise + fall <= 1)",
    [PROF_E_PATTERN_PEAK] = "pattern peak above the profile's torque limit",
    [PROF_E_WALK] = "walk schedule invalid (1 to 8 segments, phase_start increasing in [0,1), "
                    "gains >= 0)",
    [PROF_E_STAND] = "stand schedule invalid (gains >= 0, finite)",
    [PROF_E_LIMITS] = "limits invalid (torque in (0, hardware limit], rate > 0, angle_min < "
                      "angle_max)",
    [PROF_E_PASSIVE] = "passive profile could add energy (pattern peaks must be 0; one kp and "
                       "theta_ref for all segments, omega_ref 0)",
};

const char *prof_error_text(prof_error e)
{
    if ((unsigned)e < sizeof error_text / sizeof error_text[0])
        return error_text[e];
    return "unknown error";
}

float prof_torque_scale(const prof_profile *p)
{
    return p->units == PROF_UNITS_NM_PER_KG ? p->body_mass_kg : 1.0f;
}

float prof_ff_torque_nm(const prof_profile *p, float phase)
{
    return prof_torque_scale(p) * rf_sum(p->patterns, phase);
}

static bool name_ok(const char *name)
{
    int n = 0;
    while (n < PROF_NAME_LEN && name[n] != '\0') {
        if (name[n] < 0x20 || name[n] > 0x7e)
            return false;
        n++;
    }
    return n >= 1 && n < PROF_NAME_LEN;
}

static bool same_spring(const pd_segment *a, const pd_segment *b)
{
    return a->kp_nm_per_rad == b->kp_nm_per_rad && a->theta_ref_rad == b->theta_ref_rad &&
           a->omega_ref_rad_s == 0.0f && b->omega_ref_rad_s == 0.0f;
}

static bool passive_ok(const prof_profile *p, int *where)
{
    for (int i = 0; i < RF_NUM_PATTERNS; i++) {
        *where = i;
        if (p->patterns[i].peak != 0.0f)
            return false;
    }
    *where = -1;
    for (int i = 0; i < p->walk.n; i++)
        if (!same_spring(&p->walk.seg[i], &p->walk.seg[0]))
            return false;
    return same_spring(&p->stand, &p->walk.seg[0]);
}

prof_error prof_validate(const prof_profile *p, float hw_torque_max_nm, int *where)
{
    *where = -1;
    if (!name_ok(p->name))
        return PROF_E_NAME;
    if (p->mode != PROF_MODE_POWERED && p->mode != PROF_MODE_PASSIVE)
        return PROF_E_MODE;
    if (p->units != PROF_UNITS_NM && p->units != PROF_UNITS_NM_PER_KG)
        return PROF_E_UNITS;
    if (p->units == PROF_UNITS_NM_PER_KG) {
        if (!isfinite(p->body_mass_kg) || !(p->body_mass_kg > 0.0f) ||
            p->body_mass_kg > PROF_MASS_MAX_KG)
            return PROF_E_MASS;
    } else if (p->body_mass_kg != 0.0f) {
        return PROF_E_MASS;
    }
    if (!(hw_torque_max_nm > 0.0f) || !safe_limits_valid(&p->limits, hw_torque_max_nm))
        return PROF_E_LIMITS;
    const float scale = prof_torque_scale(p);
    for (int i = 0; i < RF_NUM_PATTERNS; i++) {
        *where = i;
        if (!rf_pattern_valid(&p->patterns[i]))
            return PROF_E_PATTERN;
        if (fabsf(p->patterns[i].peak) * scale > p->limits.torque_max_nm)
            return PROF_E_PATTERN_PEAK;
    }
    *where = -1;
    if (!pd_schedule_valid(&p->walk)) {
        for (int i = 0; i < p->walk.n && i < PD_MAX_SEGMENTS && *where < 0; i++)
            if (!pd_segment_valid(&p->walk.seg[i]))
                *where = i;
        return PROF_E_WALK;
    }
    if (!pd_segment_valid(&p->stand) || p->stand.phase_start != 0.0f)
        return PROF_E_STAND;
    if (p->mode == PROF_MODE_PASSIVE && !passive_ok(p, where))
        return PROF_E_PASSIVE;
    return PROF_OK;
}
