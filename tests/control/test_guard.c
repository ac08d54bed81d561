/* SPDX-License-Identifier: Apache-2.0 */
#include <stddef.h>

#include "control/guard.h"
#include "tests/control/fixtures.h"
#include "tests/test_util.h"

#define HW_NM DEVICE_HW_TORQUE_MAX_NM

static void test_valid_profile_passes_every_cycle(void **state)
{
    (void)state;
    prof_guard g;
    guard_init(&g);
    const prof_profile p = fixture_profile();
    for (int i = 0; i < 1000; i++)
        assert_true(guard_check(&g, &p, HW_NM));
    assert_false(guard_check(&g, NULL, HW_NM));
    assert_true(guard_check(&g, &p, HW_NM)); /* back after NULL: sealed again */
}

static void test_invalid_profile_fails_in_the_first_cycle(void **state)
{
    (void)state;
    prof_guard g;
    guard_init(&g);
    prof_profile p = fixture_profile();
    p.patterns[2].rise = -0.1f;
    assert_false(guard_check(&g, &p, HW_NM));
    assert_false(guard_check(&g, &p, HW_NM));
    /* validated against the hardware limit it is given: lowering it reseals */
    const prof_profile q = fixture_profile();
    assert_true(guard_check(&g, &q, HW_NM));
    assert_false(guard_check(&g, &q, q.limits.torque_max_nm - 1.0f));
}

/* One bit of every guarded byte changed at every position of the slice
 * cycle: the guard fails within GUARD_SLICES cycles of the write, and stays
 * failed after the byte is restored. */
static void test_every_guarded_byte_is_seen_within_the_bound(void **state)
{
    (void)state;
    const size_t first = offsetof(prof_profile, mode);
    int worst = 0;
    for (size_t byte = first; byte < sizeof(prof_profile); byte++) {
        for (int lead = 0; lead < GUARD_SLICES; lead++) {
            prof_profile p = fixture_profile();
            prof_guard g;
            guard_init(&g);
            for (int i = 0; i <= lead; i++)
                assert_true(guard_check(&g, &p, HW_NM));
            uint8_t *b = (uint8_t *)&p + byte;
            const uint8_t was = *b;
            *b ^= (uint8_t)(1u << (byte % 8));
            int cycles = 1;
            while (guard_check(&g, &p, HW_NM) && cycles <= GUARD_SLICES)
                cycles++;
            if (cycles > GUARD_SLICES)
                fail_msg("byte %zu changed after %d cycles: unseen for %d cycles", byte, lead + 1,
                         GUARD_SLICES);
            worst = cycles > worst ? cycles : worst;
            *b = was;
            for (int i = 0; i < 2 * GUARD_SLICES; i++)
                assert_false(guard_check(&g, &p, HW_NM));
        }
    }
    assert_int_equal(worst, GUARD_SLICES); /* the bound is tight, not loose */
}

/* The name and description are text for people, outside the guard. */
static void test_name_and_description_are_not_guarded(void **state)
{
    (void)state;
    prof_profile p = fixture_profile();
    prof_guard g;
    guard_init(&g);
    assert_true(guard_check(&g, &p, HW_NM));
    p.name[0] = 'X';
    p.description[5] = '?';
    for (int i = 0; i < 3 * GUARD_SLICES; i++)
        assert_true(guard_check(&g, &p, HW_NM));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_valid_profile_passes_every_cycle),
        cmocka_unit_test(test_invalid_profile_fails_in_the_first_cycle),
        cmocka_unit_test(test_every_guarded_byte_is_seen_within_the_bound),
        cmocka_unit_test(test_name_and_description_are_not_guarded),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
