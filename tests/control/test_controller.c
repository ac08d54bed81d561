/* SPDX-License-Identifier: Apache-2.0 */
#include "tests/control/fixtures.h"
#include "tests/test_util.h"

typedef struct {
    ctl_state st;
    ctl_config cfg;
    prof_profile prof;
    ctl_input in;
    double t_in_stride_s;
    double stride_s;
} rig;

static double load_at(double s, double T)
{
    const double st = 0.62 * T;
    if (s < 0.02)
        return 630.0 * s / 0.02;
    if (s < st - 0.06)
        return 700.0;
    if (s < st)
        return 630.0 * (st - s) / 0.06;
    return 0.0;
}

static void rig_init(rig *r)
{
    ctl_init(&r->st);
    r->cfg = fixture_config();
    r->prof = fixture_profile();
    r->in = (ctl_input){.t_us = 1000000u, .temp_c = 35.0f, .enable = true};
    r->t_in_stride_s = 0.0;
    r->stride_s = 1.1;
}

static ctl_output rig_step(rig *r, const prof_profile *prof)
{
    r->in.load_n = (float)load_at(r->t_in_stride_s, r->stride_s);
    ctl_output out;
    ctl_step(&r->st, &r->cfg, prof, &r->in, &out);
    const float lim = fminf(r->prof.limits.torque_max_nm, r->cfg.safety.hw_torque_max_nm);
    assert_true(isfinite(out.cmd.torque_nm) && fabsf(out.cmd.torque_nm) <= lim);
    r->in.t_us += 1000u;
    r->t_in_stride_s += 0.001;
    if (r->t_in_stride_s >= r->stride_s - 1e-9)
        r->t_in_stride_s = 0.0;
    return out;
}

static void test_walking_torque_is_patterns_plus_pd(void **state)
{
    (void)state;
    rig r;
    rig_init(&r);
    r.in.angle_rad = 0.05f;
    r.in.velocity_rad_s = 0.2f;
    int walking_cycles = 0;
    float peak_ff = 0.0f;
    for (int i = 0; i < 11000; i++) {
        const ctl_output out = rig_step(&r, &r.prof);
        if (i < 4000 || !out.walking)
            continue;
        walking_cycles++;
        const pd_segment *g = pd_lookup(&r.prof.walk, out.phase);
        const double pd = g->kp_nm_per_rad * (g->theta_ref_rad - 0.05) +
                          g->kd_nm_s_per_rad * (g->omega_ref_rad_s - 0.2);
        double ff = 72.2 * (double)rf_sum(r.prof.patterns, out.phase);
        if (!out.stance) /* after toe-off the pattern torque fades out over 20 ms */
            ff *=
                fmax(0.0, 1.0 - (double)(r.in.t_us - 1000u - r.st.gait.t_toe_off_us) * 1e-6 / 0.02);
        assert_near(out.torque_ff_nm, ff, 1e-3);
        assert_near(out.cmd.torque_nm, ff + pd, 1e-2);
        assert_false(out.cmd.safe);
        /* The PD split sent to a driver gives the same torque at this state. */
        const double split = out.cmd.torque_ff_nm +
                             out.cmd.kp_nm_per_rad * (out.cmd.theta_ref_rad - 0.05) +
                             out.cmd.kd_nm_s_per_rad * (out.cmd.omega_ref_rad_s - 0.2);
        assert_near(split, out.cmd.torque_nm, 1e-3);
        peak_ff = fmaxf(peak_ff, out.torque_ff_nm);
    }
    assert_true(walking_cycles > 6000);
    assert_near(peak_ff, 72.2 * 1.204, 0.5);
    assert_int_equal(r.st.safe.latched, 0);
}

static void test_no_pattern_torque_after_toe_off(void **state)
{
    (void)state;
    rig r;
    rig_init(&r);
    /* a pattern that would push hard through swing */
    r.prof.patterns[2] = (rf_pattern){0.55f, 0.2f, 0.2f, 1.0f};
    int swing_cycles = 0, ramp_cycles = 0;
    for (int i = 0; i < 8800; i++) {
        const ctl_output out = rig_step(&r, &r.prof);
        if (!out.walking || out.stance)
            continue;
        const float since = (float)(r.in.t_us - 1000u - r.st.gait.t_toe_off_us) * 1e-6f;
        if (since >= 0.02f) {
            assert_near(out.torque_ff_nm, 0.0, 0.0);
            swing_cycles++;
        } else {
            ramp_cycles++;
        }
    }
    assert_true(swing_cycles > 1000);
    assert_true(ramp_cycles > 50 && ramp_cycles < 200);
}

static void test_standing_has_no_pattern_torque(void **state)
{
    (void)state;
    rig r;
    rig_init(&r);
    /* a pattern at its peak at phase 0, where the phase sits while not walking */
    r.prof.patterns[3] = (rf_pattern){0.9f, 0.1f, 0.5f, 1.0f};
    r.in.angle_rad = 0.1f;
    r.stride_s = 100.0; /* one very long stance: never walking */
    for (int i = 0; i < 3000; i++) {
        const ctl_output out = rig_step(&r, &r.prof);
        assert_false(out.walking);
        assert_near(out.torque_ff_nm, 0.0, 0.0);
        if (i > 1000) /* after the soft start: stand PD only */
            assert_near(out.cmd.torque_nm, 150.0 * -0.1, 1e-3);
    }
}

static void test_heel_strike_reported_once_per_stride(void **state)
{
    (void)state;
    rig r;
    rig_init(&r);
    int strikes = 0;
    for (int i = 0; i < 11000; i++)
        strikes += rig_step(&r, &r.prof).heel_strike;
    assert_int_equal(strikes, 10);
}

static void test_missing_or_bad_profile_is_a_fault(void **state)
{
    (void)state;
    rig r;
    rig_init(&r);
    ctl_output out = rig_step(&r, NULL);
    assert_true(out.cmd.safe);
    assert_true(out.faults & SAFE_F_PROFILE);

    rig_init(&r);
    for (int i = 0; i < 100; i++)
        assert_false(rig_step(&r, &r.prof).cmd.safe);
    prof_profile bad = r.prof;
    bad.patterns[3].fall = -1.0f;
    out = rig_step(&r, &bad); /* a swap to an invalid profile */
    assert_true(out.cmd.safe);
    assert_true(out.faults & SAFE_F_PROFILE);
}

static void corrupt_peak_nan(prof_profile *p)
{
    p->patterns[0].peak = NAN;
}
static void corrupt_peak_huge(prof_profile *p)
{
    p->patterns[0].peak = 1e30f;
}
static void corrupt_rise_zero(prof_profile *p)
{
    p->patterns[0].rise = 0.0f;
}
static void corrupt_kp_nan(prof_profile *p)
{
    p->walk.seg[1].kp_nm_per_rad = NAN;
}
static void corrupt_kd_negative(prof_profile *p)
{
    p->walk.seg[0].kd_nm_s_per_rad = -50.0f;
}
static void corrupt_segments(prof_profile *p)
{
    p->walk.n = 200;
}
static void corrupt_limit(prof_profile *p)
{
    p->limits.torque_max_nm = 1e9f;
}
static void corrupt_mass(prof_profile *p)
{
    p->body_mass_kg = 1e6f;
}

/* A profile changed in memory while walking (the same pointer, so no new
 * validation): SAFE_F_PROFILE within GUARD_SLICES cycles, and every torque
 * on the way finite and within the limits (rig_step checks each). */
static void test_profile_corrupted_in_place_is_a_fault_within_the_guard_bound(void **state)
{
    (void)state;
    static const struct {
        const char *what;
        void (*corrupt)(prof_profile *p);
    } cases[] = {
        {"peak nan", corrupt_peak_nan},       {"peak 1e30", corrupt_peak_huge},
        {"rise 0", corrupt_rise_zero},        {"kp nan", corrupt_kp_nan},
        {"kd negative", corrupt_kd_negative}, {"200 segments", corrupt_segments},
        {"limit 1e9", corrupt_limit},         {"mass 1e6", corrupt_mass},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        rig r;
        rig_init(&r);
        prof_profile live = r.prof;
        for (int k = 0; k < 3300; k++)
            assert_false(rig_step(&r, &live).cmd.safe);
        cases[i].corrupt(&live);
        int cycles = 1;
        while (!(rig_step(&r, &live).faults & SAFE_F_PROFILE) && cycles <= GUARD_SLICES)
            cycles++;
        if (cycles > GUARD_SLICES)
            fail_msg("%s: no profile fault within %d cycles", cases[i].what, GUARD_SLICES);
        assert_true(rig_step(&r, &live).cmd.safe);
    }
}

/* Sealed before the first cycle: the cycles use the seal (no new one), a
 * restart keeps it, and an invalid profile sealed is a fault at once. */
static void test_seal_ahead_and_restart_keep_the_guard(void **state)
{
    (void)state;
    rig r;
    rig_init(&r);
    prof_profile live = r.prof;
    assert_false(ctl_seal(&r.st, &r.cfg, NULL));
    assert_true(ctl_seal(&r.st, &r.cfg, &live));
    assert_ptr_equal(r.st.guard.prof, &live);
    ctl_restart(&r.st);
    assert_ptr_equal(r.st.guard.prof, &live);
    for (int k = 0; k < 3300; k++)
        assert_false(rig_step(&r, &live).cmd.safe);
    live.walk.seg[2].kd_nm_s_per_rad = 1e9f; /* valid, but not what was sealed */
    int cycles = 1;
    while (!(rig_step(&r, &live).faults & SAFE_F_PROFILE) && cycles <= GUARD_SLICES)
        cycles++;
    assert_true(cycles <= GUARD_SLICES);

    rig_init(&r);
    prof_profile bad = r.prof;
    bad.limits.torque_rate_nm_per_s = 0.0f;
    assert_false(ctl_seal(&r.st, &r.cfg, &bad));
    assert_true(rig_step(&r, &bad).faults & SAFE_F_PROFILE);
}

static void cfg_gait_nan(ctl_config *c)
{
    c->gait.load_on_n = NAN;
}
static void cfg_ramp_nan(ctl_config *c)
{
    c->toe_off_ramp_s = NAN;
}
static void cfg_ramp_negative(ctl_config *c)
{
    c->toe_off_ramp_s = -0.01f;
}
static void cfg_lever_nan(ctl_config *c)
{
    c->ff_load_lever_m = NAN;
}
static void cfg_lever_negative(ctl_config *c)
{
    c->ff_load_lever_m = -0.1f;
}

/* Every invalid controller setting is SAFE_F_CONFIG in the first cycle. */
static void test_bad_config_is_a_fault(void **state)
{
    (void)state;
    static const struct {
        const char *what;
        void (*set)(ctl_config *c);
    } cases[] = {
        {"gait threshold nan", cfg_gait_nan},         {"toe-off ramp nan", cfg_ramp_nan},
        {"toe-off ramp negative", cfg_ramp_negative}, {"load lever nan", cfg_lever_nan},
        {"load lever negative", cfg_lever_negative},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        rig r;
        rig_init(&r);
        cases[i].set(&r.cfg);
        const ctl_output out = rig_step(&r, &r.prof);
        if (!out.cmd.safe || !(out.faults & SAFE_F_CONFIG))
            fail_msg("%s: not a config fault (faults 0x%x)", cases[i].what, out.faults);
    }
}

static void test_nan_angle_safe_in_same_cycle(void **state)
{
    (void)state;
    rig r;
    rig_init(&r);
    for (int i = 0; i < 5000; i++)
        rig_step(&r, &r.prof);
    r.in.angle_rad = NAN;
    const ctl_output out = rig_step(&r, &r.prof);
    assert_true(out.cmd.safe);
    assert_true(out.causes & SAFE_F_NONFINITE);
    r.in.angle_rad = 0.0f;
    assert_true(rig_step(&r, &r.prof).cmd.safe); /* latched */
    r.in.reset = true;
    rig_step(&r, &r.prof);
    r.in.reset = false;
    assert_false(rig_step(&r, &r.prof).cmd.safe);
}

/* Plantarflexion pattern torque never exceeds ff_load_lever_m x the foot
 * load (the ankle can only push against the ground); dorsiflexion pattern
 * torque is not capped. The cap must bind somewhere in a stride, or the test
 * would prove nothing. */
static void test_load_lever_caps_plantarflexion_pattern_torque(void **state)
{
    (void)state;
    rig r;
    rig_init(&r);
    r.cfg.ff_load_lever_m = 0.05f;
    int bound = 0, negative = 0, checked = 0;
    for (int i = 0; i < 11000; i++) {
        const ctl_output out = rig_step(&r, &r.prof);
        if (!out.walking || !out.stance)
            continue;
        const double load = fmax(0.0, (double)r.in.load_n);
        const double uncapped = (double)prof_ff_torque_nm(&r.prof, out.phase);
        const double cap = 0.05 * load;
        if (uncapped > 0.0) {
            assert_near(out.torque_ff_nm, fmin(uncapped, cap), 1e-3);
            assert_near(out.clip_lever_nm, fmax(0.0, uncapped - cap), 1e-3); /* what it took */
            bound += uncapped > cap + 1e-3;
        } else {
            assert_near(out.torque_ff_nm, uncapped, 1e-4);
            assert_near(out.clip_lever_nm, 0.0, 0.0);
            negative += uncapped < 0.0;
        }
        checked++;
    }
    assert_true(checked > 4000);
    assert_true(bound > 100);
    assert_true(negative > 10);
}

/* A non-finite or negative load never lifts the cap: the cap is then 0. */
static void test_load_lever_with_bad_load_gives_no_push(void **state)
{
    (void)state;
    rig r;
    rig_init(&r);
    r.cfg.ff_load_lever_m = 0.2f;
    for (int i = 0; i < 6000; i++)
        rig_step(&r, &r.prof);
    /* find a stance cycle with plantarflexion pattern torque */
    for (int i = 0; i < 2000; i++) {
        const ctl_output out = rig_step(&r, &r.prof);
        if (out.walking && out.stance && out.torque_ff_nm > 5.0f)
            break;
    }
    const float bad_loads[] = {-500.0f, NAN};
    for (int k = 0; k < 2; k++) {
        rig b = r;
        b.in.load_n = bad_loads[k];
        b.in.load_age_cycles = 1; /* not fresh: the gait holds its state, the cap sees it */
        ctl_output out;
        ctl_step(&b.st, &b.cfg, &b.prof, &b.in, &out);
        assert_near(out.torque_ff_nm, 0.0, 0.0); /* neither a push nor a pull */
    }
}

/* With no toe-off ramp the pattern torque stops in the cycle of toe-off. */
static void test_no_toe_off_ramp_stops_at_once(void **state)
{
    (void)state;
    rig r;
    rig_init(&r);
    r.cfg.toe_off_ramp_s = 0.0f;
    r.prof.patterns[2] = (rf_pattern){0.55f, 0.2f, 0.2f, 1.0f};
    int swing = 0;
    for (int i = 0; i < 8800; i++) {
        const ctl_output out = rig_step(&r, &r.prof);
        if (out.walking && !out.stance) {
            assert_near(out.torque_ff_nm, 0.0, 0.0);
            swing++;
        }
    }
    assert_true(swing > 1000);
}

/* A load sample older than max_load_age_cycles is a fault in that cycle;
 * younger ones are tolerated. */
static void test_stale_load_is_a_fault_in_the_same_cycle(void **state)
{
    (void)state;
    rig r;
    rig_init(&r);
    for (int i = 0; i < 3000; i++)
        rig_step(&r, &r.prof);
    r.in.load_age_cycles = r.cfg.safety.max_load_age_cycles;
    ctl_output out = rig_step(&r, &r.prof);
    assert_false(out.cmd.safe);
    r.in.load_age_cycles++;
    out = rig_step(&r, &r.prof);
    assert_true(out.cmd.safe);
    assert_true(out.causes & SAFE_F_STALE_LOAD);
}

/* A load sample the cell did not send again (the firmware holds its last
 * value, age > 0) is no evidence of contact: held over the debounce time it
 * completes no heel strike, and a fresh low sample after it cancels the
 * pending one. */
static void test_held_load_completes_no_heel_strike(void **state)
{
    (void)state;
    rig r;
    rig_init(&r);
    const struct {
        float load_n;
        uint16_t age;
        int cycles;
    } script[] = {
        {0.0f, 0, 100}, /* swing */
        {600.0f, 0, 6}, /* contact, 6 ms of the 10 ms debounce */
        {600.0f, 1, 5}, /* the cell is silent 5 cycles (within max_load_age_cycles) */
        {0.0f, 0, 100}, /* fresh again: the foot is off the ground */
    };
    for (size_t k = 0; k < sizeof script / sizeof script[0]; k++)
        for (int i = 0; i < script[k].cycles; i++) {
            r.in.load_n = script[k].load_n;
            r.in.load_age_cycles = script[k].age ? (uint16_t)(script[k].age + i) : 0;
            ctl_output out;
            ctl_step(&r.st, &r.cfg, &r.prof, &r.in, &out);
            r.in.t_us += 1000u;
            assert_false(out.heel_strike);
            assert_int_equal(out.causes, 0);
        }
    assert_int_equal(r.st.gait.strikes, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_walking_torque_is_patterns_plus_pd),
        cmocka_unit_test(test_no_pattern_torque_after_toe_off),
        cmocka_unit_test(test_standing_has_no_pattern_torque),
        cmocka_unit_test(test_heel_strike_reported_once_per_stride),
        cmocka_unit_test(test_missing_or_bad_profile_is_a_fault),
        cmocka_unit_test(test_profile_corrupted_in_place_is_a_fault_within_the_guard_bound),
        cmocka_unit_test(test_seal_ahead_and_restart_keep_the_guard),
        cmocka_unit_test(test_bad_config_is_a_fault),
        cmocka_unit_test(test_nan_angle_safe_in_same_cycle),
        cmocka_unit_test(test_load_lever_caps_plantarflexion_pattern_torque),
        cmocka_unit_test(test_load_lever_with_bad_load_gives_no_push),
        cmocka_unit_test(test_no_toe_off_ramp_stops_at_once),
        cmocka_unit_test(test_stale_load_is_a_fault_in_the_same_cycle),
        cmocka_unit_test(test_held_load_completes_no_heel_strike),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
