/* SPDX-License-Identifier: Apache-2.0 */
/* The stride-to-stride measure (patient_result.stride_time_cv): nothing for
 * strides that repeat, the sample SD over the mean for strides that do not,
 * the mean of both legs, and only the strides from the measured time on. */
#include <math.h>
#include <string.h>

#include "sim_plant/walker/patient.h"
#include "tests/test_util.h"

#define DT_CTL_S 0.001

static patient_params p;
static patient_state s;

static void setup(void)
{
    walker_params_set w;
    char err[300];
    if (walker_params_load("sim_plant/walker/params/walker_pow.yaml", &w, err, sizeof err) != 0)
        fail_msg("%s", err);
    patient_params_from(&p, &w, DT_CTL_S);
    patient_init(&s, &p);
    s.t_from_s = 0.0;
}

/* Leg's heel strikes at the sums of the durations, from t0. */
static void strikes(int leg, double t0, const double *durations_s, int n)
{
    s.strike_t[leg][0] = t0;
    for (int i = 0; i < n; i++)
        s.strike_t[leg][i + 1] = s.strike_t[leg][i] + durations_s[i];
    s.strikes[leg] = n + 1;
}

static double cv(void)
{
    static patient_result r;
    s.w.t_s = 30.0;
    patient_finish(&s, &p, &r);
    return r.stride_time_cv;
}

static void test_a_gait_that_repeats_has_none(void **state)
{
    (void)state;
    setup();
    const double d[] = {1.1, 1.1, 1.1, 1.1, 1.1};
    strikes(0, 0.2, d, 5);
    strikes(1, 0.7, d, 5);
    assert_near(cv(), 0.0, 1e-12);
}

static void test_sample_sd_over_mean_of_both_legs(void **state)
{
    (void)state;
    setup();
    const double a[] = {0.9, 1.1, 0.9, 1.1}; /* mean 1, sample SD sqrt(0.04 / 3) */
    const double b[] = {1.0, 1.0, 1.0, 1.0};
    strikes(0, 0.2, a, 4);
    strikes(1, 0.7, b, 4);
    assert_near(cv(), 0.5 * sqrt(0.04 / 3.0), 1e-9);
}

static void test_only_the_measured_strides_count(void **state)
{
    (void)state;
    setup();
    const double a[] = {0.5, 1.6, 1.0, 1.0, 1.0, 1.0}; /* the warm-up's two, then regular */
    strikes(0, 0.2, a, 6);
    strikes(1, 0.7, a, 6);
    s.t_from_s = 2.25; /* the strikes from 2.3 s on */
    assert_near(cv(), 0.0, 1e-12);
    s.t_from_s = 0.0;
    assert_true(cv() > 0.2);
}

static void test_too_few_strides_give_none(void **state)
{
    (void)state;
    setup();
    const double a[] = {0.8, 1.2};
    strikes(0, 0.2, a, 2);
    strikes(1, 0.7, a, 2);
    assert_near(cv(), 0.0, 0.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_a_gait_that_repeats_has_none),
        cmocka_unit_test(test_sample_sd_over_mean_of_both_legs),
        cmocka_unit_test(test_only_the_measured_strides_count),
        cmocka_unit_test(test_too_few_strides_give_none),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
