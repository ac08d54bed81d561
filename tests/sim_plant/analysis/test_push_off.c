/* SPDX-License-Identifier: Apache-2.0 */
/* Push-off perturbation of a profile (sim_plant/analysis/push_off.h). */
#include <string.h>

#include "firmware/device.h"
#include "firmware/host/profile_yaml.h"
#include "sim_plant/analysis/push_off.h"
#include "tests/test_util.h"

static prof_profile load(const char *path)
{
    prof_profile p;
    prof_yaml_error ye;
    if (prof_yaml_load_file(path, DEVICE_HW_TORQUE_MAX_NM, &p, &ye) != 0)
        fail_msg("%s does not load", path);
    return p;
}

/* A pattern peaking at `peak_at` of the cycle (start + rise, wrapped). */
static rf_pattern peaking_at(double start, double rise)
{
    return (rf_pattern){.start = (float)start, .rise = (float)rise, .fall = 0.05f, .peak = 10.0f};
}

static void test_the_window_is_late_stance_and_wraps(void **state)
{
    (void)state;
    prof_profile p;
    memset(&p, 0, sizeof p);
    p.patterns[0] = peaking_at(0.30, 0.05); /* 35 %: early */
    p.patterns[1] = peaking_at(0.36, 0.05); /* 41 % */
    p.patterns[2] = peaking_at(0.50, 0.14); /* 64 % */
    p.patterns[3] = peaking_at(0.60, 0.06); /* 66 %: past it */
    p.patterns[4] = peaking_at(0.90, 0.55); /* 145 % = 45 % of the next cycle */
    const bool in[5] = {false, true, true, false, true};
    for (int k = 0; k < 5; k++)
        assert_int_equal(push_off_pattern(&p, k), in[k]);
}

/* POW: only the push-off peaks change, by the factor; timing and the PD law stay. */
static void test_scaling_touches_only_push_off_peaks(void **state)
{
    (void)state;
    const prof_profile pow = load("profiles/pow.yaml");
    prof_profile p = pow;
    const int n = push_off_scale(&p, 1.2);
    assert_true(n >= 1 && n < RF_NUM_PATTERNS);
    int seen = 0;
    for (int k = 0; k < RF_NUM_PATTERNS; k++) {
        const rf_pattern *a = &pow.patterns[k], *b = &p.patterns[k];
        assert_true(a->start == b->start && a->rise == b->rise && a->fall == b->fall);
        if (push_off_pattern(&pow, k)) {
            assert_near(b->peak, 1.2 * a->peak, 1e-5 * fabs(a->peak) + 1e-9);
            seen++;
        } else {
            assert_true(a->peak == b->peak);
        }
    }
    assert_int_equal(seen, n);
    assert_memory_equal(&pow.walk, &p.walk, sizeof p.walk);
    assert_memory_equal(&pow.limits, &p.limits, sizeof p.limits);
    prof_profile same = pow;
    push_off_scale(&same, 1.0);
    assert_memory_equal(&same, &pow, sizeof pow);
}

/* The passive foot has nothing to scale. */
static void test_a_passive_profile_has_no_push_off(void **state)
{
    (void)state;
    prof_profile p = load("profiles/pass.yaml");
    const prof_profile before = p;
    assert_int_equal(push_off_scale(&p, 1.2), 0);
    assert_memory_equal(&p, &before, sizeof p);
}

/* Scaled and checked as the device would: taken, no push-off, or refused with why. */
static void test_the_checked_scale_says_what_the_device_would(void **state)
{
    (void)state;
    prof_error e = PROF_OK;
    int where = -1;
    prof_profile p = load("profiles/pow.yaml");
    assert_int_equal(push_off_scale_checked(&p, 1.1, DEVICE_HW_TORQUE_MAX_NM, &e, &where),
                     PUSH_OFF_SCALED);
    assert_int_equal(e, PROF_OK);
    prof_profile pass = load("profiles/pass.yaml");
    assert_int_equal(push_off_scale_checked(&pass, 1.1, DEVICE_HW_TORQUE_MAX_NM, &e, &where),
                     PUSH_OFF_NONE);
    p = load("profiles/pow.yaml"); /* a push-off peak far beyond the device's limit */
    assert_int_equal(push_off_scale_checked(&p, 1.0e6, DEVICE_HW_TORQUE_MAX_NM, &e, &where),
                     PUSH_OFF_REFUSED);
    assert_int_not_equal(e, PROF_OK);
    assert_true(where >= 0 && where < RF_NUM_PATTERNS && push_off_pattern(&p, where));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_the_checked_scale_says_what_the_device_would),
        cmocka_unit_test(test_the_window_is_late_stance_and_wraps),
        cmocka_unit_test(test_scaling_touches_only_push_off_peaks),
        cmocka_unit_test(test_a_passive_profile_has_no_push_off),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
