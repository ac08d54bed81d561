/* SPDX-License-Identifier: Apache-2.0 */
#include <string.h>

#include "control/pd.h"
#include "tests/test_util.h"

static pd_schedule three(void)
{
    pd_schedule s = {.n = 3};
    s.seg[0] = (pd_segment){0.10f, 100.0f, 1.0f, 0.05f, 0.0f};
    s.seg[1] = (pd_segment){0.40f, 300.0f, 2.0f, -0.10f, 0.0f};
    s.seg[2] = (pd_segment){0.65f, 20.0f, 0.5f, 0.0f, 0.0f};
    return s;
}

static void test_lookup_table(void **state)
{
    (void)state;
    const pd_schedule s = three();
    assert_true(pd_schedule_valid(&s));
    static const struct {
        float phase;
        int seg;
    } cases[] = {
        {0.00f, 2}, {0.05f, 2}, {0.0999f, 2}, /* before the first start: the last wraps over */
        {0.10f, 0}, {0.25f, 0}, {0.3999f, 0}, {0.40f, 1}, {0.6499f, 1},
        {0.65f, 2}, {0.99f, 2}, {1.20f, 0},   {-0.5f, 1}, /* taken modulo 1 */
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const pd_segment *g = pd_lookup(&s, cases[i].phase);
        if (g != &s.seg[cases[i].seg])
            fail_msg("phase %g: got segment %d, want %d", (double)cases[i].phase, (int)(g - s.seg),
                     cases[i].seg);
    }
    assert_ptr_equal(pd_lookup(&s, NAN), &s.seg[0]);
}

static void test_single_segment_holds_everywhere(void **state)
{
    (void)state;
    pd_schedule s = {.n = 1};
    s.seg[0] = (pd_segment){0.3f, 5.0f, 0.1f, 0.0f, 0.0f};
    for (int i = 0; i < 100; i++)
        assert_ptr_equal(pd_lookup(&s, (float)i / 100.0f), &s.seg[0]);
}

static void test_torque_law(void **state)
{
    (void)state;
    const pd_segment g = {0.0f, 200.0f, 3.0f, 0.1f, 0.5f};
    assert_near(pd_torque_nm(&g, 0.1f, 0.5f), 0.0, 1e-6);
    assert_near(pd_torque_nm(&g, 0.0f, 0.0f), 200.0 * 0.1 + 3.0 * 0.5, 1e-4);
    assert_near(pd_torque_nm(&g, 0.2f, -1.0f), 200.0 * -0.1 + 3.0 * 1.5, 1e-4);
    /* Restoring: above the reference the torque pushes back. */
    assert_true(pd_torque_nm(&g, 0.3f, 0.5f) < 0.0f);
}

/* Each field of a segment, one at a time, out of its range. */
static void test_segment_rules(void **state)
{
    (void)state;
    static const struct {
        const char *what;
        size_t off;
        float value;
    } cases[] = {
        {"phase_start nan", offsetof(pd_segment, phase_start), NAN},
        {"phase_start negative", offsetof(pd_segment, phase_start), -0.01f},
        {"phase_start 1", offsetof(pd_segment, phase_start), 1.0f},
        {"kp nan", offsetof(pd_segment, kp_nm_per_rad), NAN},
        {"kp negative", offsetof(pd_segment, kp_nm_per_rad), -1.0f},
        {"kd inf", offsetof(pd_segment, kd_nm_s_per_rad), INFINITY},
        {"kd negative", offsetof(pd_segment, kd_nm_s_per_rad), -0.1f},
        {"theta_ref nan", offsetof(pd_segment, theta_ref_rad), NAN},
        {"omega_ref nan", offsetof(pd_segment, omega_ref_rad_s), NAN},
        {"omega_ref inf", offsetof(pd_segment, omega_ref_rad_s), -INFINITY},
    };
    const pd_segment good = {0.5f, 100.0f, 1.0f, -0.1f, 0.2f};
    assert_true(pd_segment_valid(&good));
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        pd_segment g = good;
        memcpy((char *)&g + cases[i].off, &cases[i].value, sizeof(float));
        if (pd_segment_valid(&g))
            fail_msg("%s: accepted", cases[i].what);
    }
}

static void test_validation(void **state)
{
    (void)state;
    pd_schedule s = three();
    s.seg[1].phase_start = 0.10f; /* not strictly increasing */
    assert_false(pd_schedule_valid(&s));
    s = three();
    s.seg[2].kd_nm_s_per_rad = -0.1f;
    assert_false(pd_schedule_valid(&s));
    s = three();
    s.seg[0].theta_ref_rad = NAN;
    assert_false(pd_schedule_valid(&s));
    s = three();
    s.seg[2].phase_start = 1.0f;
    assert_false(pd_schedule_valid(&s));
    s = three();
    s.n = 0;
    assert_false(pd_schedule_valid(&s));
    s.n = PD_MAX_SEGMENTS + 1;
    assert_false(pd_schedule_valid(&s));
}

/* A count beyond the array is refused as it stands, even when every segment
 * in the array is valid and in order (a corrupted count must not make the
 * check, or a lookup, read past the array). */
static void test_count_beyond_the_array_refused(void **state)
{
    (void)state;
    pd_schedule s = {.n = PD_MAX_SEGMENTS};
    for (int i = 0; i < PD_MAX_SEGMENTS; i++)
        s.seg[i] = (pd_segment){0.1f * (float)i, 10.0f, 0.5f, 0.0f, 0.0f};
    assert_true(pd_schedule_valid(&s));
    const uint8_t counts[] = {PD_MAX_SEGMENTS + 1, 255};
    for (size_t i = 0; i < sizeof counts / sizeof counts[0]; i++) {
        s.n = counts[i];
        if (pd_schedule_valid(&s))
            fail_msg("n = %u accepted", counts[i]);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lookup_table), cmocka_unit_test(test_single_segment_holds_everywhere),
        cmocka_unit_test(test_torque_law),   cmocka_unit_test(test_segment_rules),
        cmocka_unit_test(test_validation),   cmocka_unit_test(test_count_beyond_the_array_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
