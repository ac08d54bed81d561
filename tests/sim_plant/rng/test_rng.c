/* SPDX-License-Identifier: Apache-2.0 */
/* The simulator's random stream: xorshift64* as published (Vigna 2016), its
 * ranges, and the moments of its normal draws. */
#include <math.h>

#include "sim_plant/rng/rng.h"
#include "tests/test_util.h"

static void test_the_published_stream(void **state)
{
    (void)state;
    /* the first three outputs from state 1, top 53 bits (computed apart, in Python) */
    const uint64_t want[3] = {2529537253518747ull, 6045066965290796ull, 6537840858852963ull};
    uint64_t s = rng_seed(1);
    for (int i = 0; i < 3; i++)
        assert_int_equal(rng_bits53(&s), want[i]);
}

static void test_seed_zero_is_usable(void **state)
{
    (void)state;
    uint64_t s = rng_seed(0);
    assert_true(s != 0);
    const uint64_t a = rng_bits53(&s), b = rng_bits53(&s);
    assert_true(a != b);
}

static void test_ranges(void **state)
{
    (void)state;
    uint64_t s = rng_seed(7);
    double lo = 1, hi = -1;
    for (int i = 0; i < 200000; i++) {
        const double u = rng_open01(&s), v = rng_symmetric(&s);
        assert_true(u > 0.0 && u < 1.0);
        assert_true(v >= -1.0 && v < 1.0);
        lo = fmin(lo, v), hi = fmax(hi, v);
    }
    assert_true(lo < -0.999 && hi > 0.999); /* the whole range is used */
}

static void test_gauss_moments(void **state)
{
    (void)state;
    uint64_t s = rng_seed(11);
    const int n = 400000;
    double sum = 0, sq = 0, beyond2 = 0;
    for (int i = 0; i < n; i++) {
        const double g = rng_gauss(&s);
        assert_true(isfinite(g));
        sum += g, sq += g * g, beyond2 += fabs(g) > 2.0;
    }
    const double mean = sum / n, sd = sqrt(sq / n - mean * mean);
    assert_near(mean, 0.0, 0.01);            /* 6 standard errors */
    assert_near(sd, 1.0, 0.01);              /* 9 standard errors */
    assert_near(beyond2 / n, 0.0455, 0.002); /* a normal's tails, not a uniform's */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_the_published_stream),
        cmocka_unit_test(test_seed_zero_is_usable),
        cmocka_unit_test(test_ranges),
        cmocka_unit_test(test_gauss_moments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
