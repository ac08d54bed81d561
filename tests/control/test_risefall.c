/* SPDX-License-Identifier: Apache-2.0 */
#include "control/risefall.h"
#include "tests/test_util.h"

/* Independent evaluation of the documented shape, in double precision. */
static double ref_value(double start, double rise, double fall, double peak, double phase)
{
    double u = fmod(phase - start, 1.0);
    if (u < 0.0)
        u += 1.0;
    if (u < rise)
        return peak * sin(M_PI / 2.0 * u / rise);
    if (u < rise + fall)
        return peak * cos(M_PI / 2.0 * (u - rise) / fall);
    return 0.0;
}

static const rf_pattern shapes[] = {
    {0.147f, 0.330f, 0.139f, 1.204f}, /* one-pattern fit to the able-bodied moment */
    {0.0f, 0.1f, 0.1f, -5.0f},        /* negative peak, from phase 0 */
    {0.9f, 0.2f, 0.05f, 30.0f},       /* wraps past the end of the stride */
    {0.5f, 0.5f, 0.5f, 2.0f},         /* rise + fall = 1, wraps */
    {0.3f, 0.0f, 0.2f, 10.0f},        /* no rise: a step up at onset */
    {0.3f, 0.2f, 0.0f, 10.0f},        /* no fall: a step down at offset */
    {0.999f, 0.01f, 0.01f, 100.0f},   /* starts just before the wrap */
};

static void test_matches_formula_everywhere(void **state)
{
    (void)state;
    for (size_t k = 0; k < sizeof shapes / sizeof shapes[0]; k++) {
        const rf_pattern *p = &shapes[k];
        assert_true(rf_pattern_valid(p));
        for (int i = 0; i < 10000; i++) {
            const double ph = (i + 0.37) / 10000.0;
            const double want = ref_value(p->start, p->rise, p->fall, p->peak, ph);
            assert_near(rf_value(p, (float)ph), want, 1e-4 * fabs(p->peak) + 1e-6);
        }
    }
}

static void test_landmarks(void **state)
{
    (void)state;
    const rf_pattern p = {0.2f, 0.2f, 0.1f, 50.0f};
    assert_near(rf_value(&p, 0.2f), 0.0, 1e-6);  /* onset */
    assert_near(rf_value(&p, 0.4f), 50.0, 1e-3); /* peak */
    assert_near(rf_value(&p, 0.3f), 50.0 * sin(M_PI / 4), 1e-3);
    assert_near(rf_value(&p, 0.45f), 50.0 * cos(M_PI / 4), 1e-3);
    assert_near(rf_value(&p, 0.5f), 0.0, 1e-6); /* offset */
    assert_near(rf_value(&p, 0.1f), 0.0, 0.0);
    assert_near(rf_value(&p, 0.7f), 0.0, 0.0);
}

static void test_wrap_continues_into_next_stride(void **state)
{
    (void)state;
    const rf_pattern p = {0.9f, 0.2f, 0.1f, 10.0f};
    /* Rising through the end of the stride, peak at phase 0.1, zero from 0.2. */
    assert_true(rf_value(&p, 0.95f) > 0.0f);
    assert_true(rf_value(&p, 0.999f) < rf_value(&p, 0.0f));
    assert_near(rf_value(&p, 0.0f), 10.0 * sin(M_PI / 4), 1e-4);
    assert_near(rf_value(&p, 0.1f), 10.0, 1e-4);
    assert_near(rf_value(&p, 0.2f), 0.0, 1e-5);
    assert_near(rf_value(&p, 0.5f), 0.0, 0.0);
    assert_near(rf_value(&p, 0.85f), 0.0, 0.0);
    /* Phase is taken modulo 1 */
    assert_near(rf_value(&p, 1.05f), rf_value(&p, 0.05f), 1e-5);
    assert_near(rf_value(&p, -0.05f), rf_value(&p, 0.95f), 1e-5);
}

static void test_tiny_rise_and_fall_stay_bounded(void **state)
{
    (void)state;
    const rf_pattern pats[] = {
        {0.4f, 1e-7f, 0.2f, 80.0f},
        {0.4f, 0.2f, 1e-7f, 80.0f},
        {0.4f, 1e-30f, 1e-30f, -80.0f},
    };
    for (size_t k = 0; k < sizeof pats / sizeof pats[0]; k++) {
        for (int i = 0; i <= 100000; i++) {
            const float v = rf_value(&pats[k], (float)i / 100000.0f);
            assert_true(isfinite(v));
            assert_true(fabsf(v) <= fabsf(pats[k].peak) * (1.0f + 1e-6f));
            assert_true(v * pats[k].peak >= 0.0f);
        }
    }
    /* Just past a tiny rise the fall has begun from the peak. */
    assert_near(rf_value(&pats[0], 0.4001f), 80.0 * cos(M_PI / 2 * (0.0001 - 1e-7) / 0.2), 0.05);
}

static void test_invalid_patterns_are_zero(void **state)
{
    (void)state;
    const rf_pattern bad[] = {
        {NAN, 0.1f, 0.1f, 1.0f},    {0.1f, INFINITY, 0.1f, 1.0f}, {0.1f, 0.1f, 0.1f, NAN},
        {0.1f, -0.01f, 0.1f, 1.0f}, {0.1f, 0.1f, -0.01f, 1.0f},   {0.1f, 0.6f, 0.5f, 1.0f},
        {1.0f, 0.1f, 0.1f, 1.0f},   {-0.1f, 0.1f, 0.1f, 1.0f},
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        assert_false(rf_pattern_valid(&bad[k]));
        for (int i = 0; i < 100; i++)
            assert_near(rf_value(&bad[k], (float)i / 100.0f), 0.0, 0.0);
    }
    const rf_pattern ok = {0.1f, 0.2f, 0.2f, 1.0f};
    assert_near(rf_value(&ok, NAN), 0.0, 0.0);
    assert_near(rf_value(&ok, INFINITY), 0.0, 0.0);
}

static void test_sum_of_eleven(void **state)
{
    (void)state;
    rf_pattern pats[RF_NUM_PATTERNS];
    test_rng rng = {0x5eed1234u};
    for (int i = 0; i < RF_NUM_PATTERNS; i++) {
        const double rise = rng_uniform(&rng, 0.0, 0.4);
        pats[i] =
            (rf_pattern){(float)rng_uniform(&rng, 0.0, 1.0), (float)rise,
                         (float)rng_uniform(&rng, 0.0, 0.5), (float)rng_uniform(&rng, -20, 40)};
        assert_true(rf_pattern_valid(&pats[i]));
    }
    for (int i = 0; i < 2000; i++) {
        const double ph = i / 2000.0;
        double want = 0.0;
        for (int k = 0; k < RF_NUM_PATTERNS; k++)
            want += ref_value(pats[k].start, pats[k].rise, pats[k].fall, pats[k].peak, ph);
        assert_near(rf_sum(pats, (float)ph), want, 2e-3);
    }
    /* Unused slots (peak 0) add nothing. */
    rf_pattern one[RF_NUM_PATTERNS] = {{0.1f, 0.2f, 0.2f, 7.0f}};
    assert_near(rf_sum(one, 0.3f), 7.0, 1e-4);
}

/* The polynomial against libm on 2^20 + 1 points of [0, 1]: close, exact at
 * the ends, clamped outside. */
static void test_quarter_sine_is_close_to_sinf(void **state)
{
    (void)state;
    const int n = 1 << 20;
    double worst = 0.0;
    for (int i = 0; i <= n; i++) {
        const float x = (float)i / (float)n;
        worst = fmax(worst, fabs((double)rf_quarter_sine(x) - sin(M_PI / 2.0 * (double)x)));
    }
    if (!(worst <= 2.5e-7))
        fail_msg("%.3g from sin", worst);
    assert_near(rf_quarter_sine(0.0f), 0.0, 0.0);
    assert_near(rf_quarter_sine(1.0f), 1.0, 0.0);
    assert_near(rf_quarter_sine(-3.0f), 0.0, 0.0);
    assert_near(rf_quarter_sine(7.0f), 1.0, 0.0);
    assert_near(rf_quarter_sine(NAN), 0.0, 0.0);
}

/* rf_sum does not validate: a pattern corrupted in memory (before the guard
 * sees it) still adds a finite value between 0 and its peak. */
static void test_sum_of_invalid_patterns_stays_within_the_peaks(void **state)
{
    (void)state;
    const rf_pattern bad[] = {
        {NAN, 0.1f, 0.1f, 9.0f},      {0.1f, INFINITY, 0.1f, 9.0f}, {0.1f, NAN, NAN, 9.0f},
        {0.1f, -0.3f, 0.5f, 9.0f},    {0.1f, 0.1f, -0.3f, 9.0f},    {0.1f, 0.9f, 0.9f, 9.0f},
        {5.0f, 0.2f, 0.2f, 9.0f},     {-7.5f, 0.3f, 0.2f, 9.0f},    {0.2f, 0.0f, 0.0f, 9.0f},
        {1.0f, 1e-38f, 1e-38f, 9.0f}, {0.5f, 1e30f, 1e30f, 9.0f},
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        rf_pattern one[RF_NUM_PATTERNS] = {bad[k]};
        for (int i = 0; i <= 1000; i++) {
            const float v = rf_sum(one, (float)i / 1000.0f);
            if (!(v >= 0.0f && v <= 9.0f))
                fail_msg("pattern %zu at phase %.3f: %.9g", k, i / 1000.0, (double)v);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_matches_formula_everywhere),
        cmocka_unit_test(test_landmarks),
        cmocka_unit_test(test_wrap_continues_into_next_stride),
        cmocka_unit_test(test_tiny_rise_and_fall_stay_bounded),
        cmocka_unit_test(test_invalid_patterns_are_zero),
        cmocka_unit_test(test_sum_of_eleven),
        cmocka_unit_test(test_quarter_sine_is_close_to_sinf),
        cmocka_unit_test(test_sum_of_invalid_patterns_stays_within_the_peaks),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
