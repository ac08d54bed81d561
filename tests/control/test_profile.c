/* SPDX-License-Identifier: Apache-2.0 */
#include "tests/control/fixtures.h"
#include "tests/test_util.h"

static void test_fixture_is_valid(void **state)
{
    (void)state;
    const prof_profile p = fixture_profile();
    int where = 99;
    assert_int_equal(prof_validate(&p, 140.0f, &where), PROF_OK);
    assert_int_equal(where, -1);
}

static void test_per_kg_scaling(void **state)
{
    (void)state;
    prof_profile p = fixture_profile();
    const float per_kg = rf_sum(p.patterns, 0.45f);
    assert_near(prof_ff_torque_nm(&p, 0.45f), 72.2 * (double)per_kg, 1e-3);
    p.units = PROF_UNITS_NM;
    p.body_mass_kg = 0.0f;
    assert_near(prof_ff_torque_nm(&p, 0.45f), per_kg, 1e-6);
}

typedef struct {
    const char *what;
    void (*mutate)(prof_profile *p);
    prof_error want;
    int where;
} bad_case;

static void m_name_empty(prof_profile *p)
{
    p->name[0] = '\0';
}
static void m_name_ctrl(prof_profile *p)
{
    p->name[1] = '\n';
}
static void m_name_del(prof_profile *p)
{
    p->name[2] = 0x7f; /* DEL */
}
static void m_name_utf8(prof_profile *p)
{
    p->name[2] = (char)0xc3; /* above 0x7e whether char is signed or not */
}
static void m_mode(prof_profile *p)
{
    p->mode = (prof_mode)7;
}
static void m_units(prof_profile *p)
{
    p->units = (prof_units)3;
}
static void m_mass_zero(prof_profile *p)
{
    p->body_mass_kg = 0.0f;
}
static void m_mass_nan(prof_profile *p)
{
    p->body_mass_kg = NAN;
}
static void m_mass_with_nm(prof_profile *p)
{
    p->units = PROF_UNITS_NM;
}
static void m_pattern_rise(prof_profile *p)
{
    p->patterns[4].rise = -0.1f;
}
static void m_pattern_long(prof_profile *p)
{
    p->patterns[2] = (rf_pattern){0.1f, 0.6f, 0.5f, 0.1f};
}
static void m_pattern_peak(prof_profile *p)
{
    p->patterns[10].peak = 2.0f;
} /* 144 N*m > 130 */
static void m_pattern_peak_negative(prof_profile *p)
{
    p->patterns[10].peak = -2.0f;
} /* -144 N*m: beyond the limit in dorsiflexion */
static void m_walk_order(prof_profile *p)
{
    p->walk.seg[2].phase_start = 0.2f;
}
static void m_walk_gain(prof_profile *p)
{
    p->walk.seg[1].kp_nm_per_rad = -1.0f;
}
static void m_walk_count(prof_profile *p)
{
    p->walk.n = 0;
}
static void m_stand(prof_profile *p)
{
    p->stand.kd_nm_s_per_rad = INFINITY;
}
static void m_limit_hw(prof_profile *p)
{
    p->limits.torque_max_nm = 150.0f;
}
static void m_limit_angle(prof_profile *p)
{
    p->limits.angle_max_rad = p->limits.angle_min_rad;
}
static void m_limit_rate(prof_profile *p)
{
    p->limits.torque_rate_nm_per_s = 0.0f;
}

static void m_name_unterminated(prof_profile *p)
{
    memset(p->name, 'a', sizeof p->name);
}
static void m_walk_nine(prof_profile *p)
{
    p->walk.n = PD_MAX_SEGMENTS + 1;
}
static void m_walk_phase_one(prof_profile *p)
{
    p->walk.seg[2].phase_start = 1.0f;
}
static void m_stand_phase(prof_profile *p)
{
    p->stand.phase_start = 0.5f;
}
static void m_mass_above(prof_profile *p)
{
    p->body_mass_kg = 250.5f;
}
static void m_hw_zero(prof_profile *p)
{
    (void)p; /* the hardware limit itself is given as 0 below */
}
/* A passive profile: zero peaks, one spring, only kd varies. */
static void make_passive(prof_profile *p)
{
    p->mode = PROF_MODE_PASSIVE;
    for (int i = 0; i < RF_NUM_PATTERNS; i++)
        p->patterns[i].peak = 0.0f;
    for (int i = 0; i < p->walk.n; i++) {
        p->walk.seg[i].kp_nm_per_rad = 150.0f;
        p->walk.seg[i].theta_ref_rad = 0.0f;
        p->walk.seg[i].omega_ref_rad_s = 0.0f;
        p->walk.seg[i].kd_nm_s_per_rad = 0.5f + 0.5f * (float)i;
    }
    p->stand.kp_nm_per_rad = 150.0f;
    p->stand.theta_ref_rad = 0.0f;
}
static void m_passive_peak(prof_profile *p)
{
    make_passive(p);
    p->patterns[6].peak = 0.01f;
}
static void m_passive_kp(prof_profile *p)
{
    make_passive(p);
    p->walk.seg[1].kp_nm_per_rad = 151.0f;
}
static void m_passive_theta(prof_profile *p)
{
    make_passive(p);
    p->walk.seg[2].theta_ref_rad = 0.01f;
}
static void m_passive_omega(prof_profile *p)
{
    make_passive(p);
    p->walk.seg[0].omega_ref_rad_s = 0.1f;
}
static void m_passive_stand(prof_profile *p)
{
    make_passive(p);
    p->stand.kp_nm_per_rad = 100.0f;
}

static const bad_case bad[] = {
    {"unterminated name", m_name_unterminated, PROF_E_NAME, -1},
    {"nine walk segments", m_walk_nine, PROF_E_WALK, -1},
    {"walk phase_start 1", m_walk_phase_one, PROF_E_WALK, 2},
    {"stand phase_start", m_stand_phase, PROF_E_STAND, -1},
    {"mass above 250 kg", m_mass_above, PROF_E_MASS, -1},
    {"passive with a peak", m_passive_peak, PROF_E_PASSIVE, 6},
    {"passive with two springs", m_passive_kp, PROF_E_PASSIVE, -1},
    {"passive with two rest angles", m_passive_theta, PROF_E_PASSIVE, -1},
    {"passive with omega_ref", m_passive_omega, PROF_E_PASSIVE, -1},
    {"passive stand spring", m_passive_stand, PROF_E_PASSIVE, -1},
    {"empty name", m_name_empty, PROF_E_NAME, -1},
    {"control char in name", m_name_ctrl, PROF_E_NAME, -1},
    {"DEL in name", m_name_del, PROF_E_NAME, -1},
    {"non-ASCII byte in name", m_name_utf8, PROF_E_NAME, -1},
    {"mode", m_mode, PROF_E_MODE, -1},
    {"units", m_units, PROF_E_UNITS, -1},
    {"mass zero", m_mass_zero, PROF_E_MASS, -1},
    {"mass nan", m_mass_nan, PROF_E_MASS, -1},
    {"mass with N*m", m_mass_with_nm, PROF_E_MASS, -1},
    {"negative rise", m_pattern_rise, PROF_E_PATTERN, 4},
    {"pattern longer than a stride", m_pattern_long, PROF_E_PATTERN, 2},
    {"peak above the limit", m_pattern_peak, PROF_E_PATTERN_PEAK, 10},
    {"negative peak beyond the limit", m_pattern_peak_negative, PROF_E_PATTERN_PEAK, 10},
    {"walk order", m_walk_order, PROF_E_WALK, -1},
    {"walk gain", m_walk_gain, PROF_E_WALK, 1},
    {"walk count", m_walk_count, PROF_E_WALK, -1},
    {"stand", m_stand, PROF_E_STAND, -1},
    {"limit above hardware", m_limit_hw, PROF_E_LIMITS, -1},
    {"angle range empty", m_limit_angle, PROF_E_LIMITS, -1},
    {"rate zero", m_limit_rate, PROF_E_LIMITS, -1},
};

static void test_each_rule_rejects(void **state)
{
    (void)state;
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        prof_profile p = fixture_profile();
        bad[i].mutate(&p);
        int where = 99;
        const prof_error e = prof_validate(&p, 140.0f, &where);
        if (e != bad[i].want || where != bad[i].where)
            fail_msg("%s: got error %d at %d (%s), want %d at %d", bad[i].what, e, where,
                     prof_error_text(e), bad[i].want, bad[i].where);
        assert_string_not_equal(prof_error_text(e), "unknown error");
    }
}

static void m_peak_at_limit(prof_profile *p)
{
    p->patterns[10].peak = p->limits.torque_max_nm / p->body_mass_kg;
}
static void m_mass_250(prof_profile *p)
{
    p->body_mass_kg = 250.0f;
    for (int i = 0; i < RF_NUM_PATTERNS; i++)
        p->patterns[i].peak *= 72.2f / 250.0f;
}
static void m_eight_segments(prof_profile *p)
{
    p->walk.n = PD_MAX_SEGMENTS;
    for (int i = 0; i < PD_MAX_SEGMENTS; i++)
        p->walk.seg[i] = (pd_segment){0.1f * (float)i, 10.0f, 0.5f, 0.0f, 0.0f};
}

/* The edges of each rule are inside it. */
static void test_boundaries_accepted(void **state)
{
    (void)state;
    void (*const good[])(prof_profile *) = {m_peak_at_limit, m_mass_250, m_eight_segments,
                                            make_passive};
    for (size_t i = 0; i < sizeof good / sizeof good[0]; i++) {
        prof_profile p = fixture_profile();
        good[i](&p);
        int where = 99;
        const prof_error e = prof_validate(&p, 140.0f, &where);
        if (e != PROF_OK)
            fail_msg("case %zu refused: %s at %d", i, prof_error_text(e), where);
    }
    prof_profile p = fixture_profile();
    m_hw_zero(&p);
    int where;
    assert_int_equal(prof_validate(&p, 0.0f, &where), PROF_E_LIMITS);
    assert_int_equal(prof_validate(&p, NAN, &where), PROF_E_LIMITS);
    assert_string_equal(prof_error_text((prof_error)99), "unknown error");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fixture_is_valid),
        cmocka_unit_test(test_per_kg_scaling),
        cmocka_unit_test(test_each_rule_rejects),
        cmocka_unit_test(test_boundaries_accepted),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
