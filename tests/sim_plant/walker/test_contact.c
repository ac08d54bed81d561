/* SPDX-License-Identifier: Apache-2.0 */
#include "sim_plant/walker/contact.h"
#include "tests/test_util.h"

static void test_normal_force_is_hunt_crossley(void **state)
{
    (void)state;
    contact_params p;
    contact_study_params(&p);
    /* E = 2e6 on both surfaces, R = 0.03 m: fH = 163,299 x^1.5 N */
    for (double x = 0.001; x < 0.04; x += 0.001) {
        const double fh = 163299.3 * pow(x, 1.5);
        assert_near(contact_normal(&p, x, 0.0), fh, 1e-4 * fh);
        assert_near(contact_normal(&p, x, 0.5), fh * (1 + 1.5 * 1.0 * 0.5), 1e-4 * fh);
    }
    /* about 16.7 mm penetration carries half the weight of 72.2 kg */
    assert_near(contact_normal(&p, 0.0167, 0.0), 72.2 * 9.80665 / 2, 5.0);
    assert_near(contact_normal(&p, 0.0, 1.0), 0.0, 0.0);
    assert_near(contact_normal(&p, -0.01, 0.0), 0.0, 0.0);
    /* fast separation cannot pull */
    assert_near(contact_normal(&p, 0.01, -2.0), 0.0, 0.0);
}

static void test_friction(void **state)
{
    (void)state;
    contact_params p;
    contact_study_params(&p);
    const double f = 500.0;
    assert_near(contact_friction(&p, f, 0.0), 0.0, 0.0);
    /* at the transition velocity: mu = mu_d + (mu_s - mu_d) + mu_v * v_t = 0.99 */
    assert_near(contact_friction(&p, f, 0.15), -f * (0.9 + 0.6 * 0.15), 1e-9);
    assert_near(contact_friction(&p, f, -0.15), f * (0.9 + 0.6 * 0.15), 1e-9);
    /* near zero slip it acts like a viscous damper of f ((2 mu_s - mu_d) / v_t + mu_v) */
    assert_near(contact_friction(&p, f, 1e-5), -f * ((2 * 0.9 - 0.6) / 0.15 + 0.6) * 1e-5, 1e-8);
    /* fast sliding tends to mu_d + mu_v v */
    const double v = 3.0, vr = v / 0.15;
    assert_near(contact_friction(&p, f, v), -f * (0.6 + 2 * 0.3 / (1 + vr * vr) + 0.6 * v), 1e-9);
    assert_near(contact_friction(&p, 0.0, 1.0), 0.0, 0.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_normal_force_is_hunt_crossley),
        cmocka_unit_test(test_friction),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
