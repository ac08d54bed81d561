/* SPDX-License-Identifier: Apache-2.0 */
/* The shipped profiles follow the study's reported directions (seeds/004),
 * estimated on the able-bodied trajectory at a 1.1 s stride. */
#include <stdio.h>

#include "firmware/host/profile_yaml.h"
#include "tests/test_util.h"
#include "sim_plant/analysis/profile_metrics.h"

static prof_metrics metrics_of(const char *name)
{
    char path[128];
    snprintf(path, sizeof path, "profiles/%s.yaml", name);
    prof_profile p;
    prof_yaml_error err;
    if (prof_yaml_load_file(path, 150.0f, &p, &err) != 0)
        fail_msg("%s:%d:%d: %s", path, err.line, err.col, err.msg);
    prof_metrics m;
    metrics_compute(&p, 1.1, 72.2, &m);
    return m;
}

static void test_pow_fits_the_able_bodied_moment(void **state)
{
    (void)state;
    const prof_metrics pow = metrics_of("pow");
    assert_true(pow.rmse_vs_reference_nm < 2.0);
    assert_near(pow.peak_torque_nm, 72.2 * 1.315, 3.0); /* able-bodied peak 1.315 N*m/kg */
    assert_true(pow.peak_phase > 0.42 && pow.peak_phase < 0.50);
    /* able-bodied net ankle work, Bovi mean curve: about +0.25 J/kg */
    assert_near(pow.net_work_j, 0.254 * 72.2, 2.0);
}

static void test_pass_only_loses_energy(void **state)
{
    (void)state;
    assert_true(metrics_of("pass").net_work_j < 0.0);
}

static void test_variants_follow_the_study(void **state)
{
    (void)state;
    const double w_pow = metrics_of("pow").net_work_j;
    const struct {
        const char *name;
        double dwork_j;
    } v[] = {{"ijl", -1.1}, {"dynbal", -2.0}, {"mc", -3.5}, {"rjl", 0.1}, {"irjl", 2.9}};
    double lowest = 1e9, highest = -1e9;
    const char *lo_name = "", *hi_name = "";
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++) {
        const prof_metrics m = metrics_of(v[i].name);
        assert_true(m.net_work_j > 0.0); /* all powered conditions positive */
        assert_true(m.peak_torque_nm >= 103.0 && m.peak_torque_nm <= 128.0);
        assert_true(m.peak_phase > 0.42 && m.peak_phase < 0.50); /* peak timing similar */
        assert_near(m.net_work_j - w_pow, v[i].dwork_j, 0.5);
        if (m.net_work_j < lowest)
            lowest = m.net_work_j, lo_name = v[i].name;
        if (m.net_work_j > highest)
            highest = m.net_work_j, hi_name = v[i].name;
    }
    assert_string_equal(lo_name, "mc");
    assert_string_equal(hi_name, "irjl");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pow_fits_the_able_bodied_moment),
        cmocka_unit_test(test_pass_only_loses_energy),
        cmocka_unit_test(test_variants_follow_the_study),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
