/* SPDX-License-Identifier: Apache-2.0 */
#include <string.h>

#include "hal/candump.h"
#include "tests/test_util.h"

static void test_format_and_parse_round_trip(void **state)
{
    (void)state;
    const can_frame frames[] = {
        {.id = 0x001,
         .len = 8,
         .data = {0x7F, 0xFF, 0x7F, 0xF0, 0, 0, 0x07, 0xFF},
         .t_us = 1700000000123456ull},
        {.id = 0x1FFFFFFF, .extended = true, .len = 0, .t_us = 5},
        {.id = 0x040, .error = true, .len = 8, .t_us = 1000000},
        {.id = 0x7FF, .len = 3, .data = {1, 2, 3}, .t_us = 0},
        {.id = 0x4040, .error = true, .len = 7, .t_us = 1000000}, /* found by fuzz_candump */
    };
    const char *const want[] = {
        "(1700000000.123456) can0 001#7FFF7FF0000007FF\n", "(0.000005) can0 1FFFFFFF#\n",
        "(1.000000) can0 20000040#0000000000000000\n",     "(0.000000) can0 7FF#010203\n",
        "(1.000000) can0 20004040#00000000000000\n",
    };
    for (size_t i = 0; i < sizeof frames / sizeof frames[0]; i++) {
        char line[CANDUMP_LINE_MAX];
        const size_t n = candump_format(&frames[i], "can0", line, sizeof line);
        assert_int_equal(n, strlen(want[i]));
        assert_string_equal(line, want[i]);
        can_frame back;
        char iface[CANDUMP_IFACE_MAX];
        assert_true(candump_parse(line, n, &back, iface));
        assert_string_equal(iface, "can0");
        assert_int_equal(back.id, frames[i].id);
        assert_int_equal(back.extended, frames[i].extended);
        assert_int_equal(back.error, frames[i].error);
        assert_int_equal(back.len, frames[i].len);
        assert_memory_equal(back.data, frames[i].data, frames[i].len);
        assert_int_equal(back.t_us, frames[i].t_us);
    }
}

static void test_parse_refuses_malformed(void **state)
{
    (void)state;
    static const char *const bad[] = {
        "",
        "(1.000000) can0 001#00",                    /* ok line: checked below */
        "1.000000 can0 001#00",                      /* no parentheses */
        "(1.00000) can0 001#00",                     /* 5 digits of microseconds */
        "(1.000000)can0 001#00",                     /* no space */
        "(1.000000) can0 01#00",                     /* 2-digit ID */
        "(1.000000) can0 800#00",                    /* 12-bit standard ID */
        "(1.000000) can0 001#0",                     /* odd hex digits */
        "(1.000000) can0 001#000000000000000000",    /* 9 bytes */
        "(1.000000) can0 001#0G",                    /* not hex */
        "(1.000000) can0 001##100",                  /* CAN FD */
        "(1.000000)  001#00",                        /* no interface */
        "(1.000000) can0 001",                       /* no # */
        "(99999999999999999999.000000) can0 001#00", /* time overflow */
        "(1.000000) averyveryverylongiface 001#00",
    };
    can_frame f;
    char iface[CANDUMP_IFACE_MAX];
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        const bool ok = candump_parse(bad[i], strlen(bad[i]), &f, iface);
        if (ok != (i == 1))
            fail_msg("'%s': %s", bad[i], ok ? "accepted" : "refused");
    }
    assert_true(candump_parse("(2.5) x", 0, &f, iface) == false);
    assert_true(candump_parse("(1.000000) vcan0 123#AB\r\n", 24, &f, iface));
    assert_int_equal(f.data[0], 0xAB);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_format_and_parse_round_trip),
        cmocka_unit_test(test_parse_refuses_malformed),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
