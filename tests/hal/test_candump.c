/* SPDX-License-Identifier: Apache-2.0 */
#include <stdio.h>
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

/* Seconds * 1e6 + microseconds must fit the frame's uint64 t_us: the last
 * representable time is accepted, one microsecond later is refused (it
 * used to wrap to a time near zero). */
static void test_parse_refuses_time_stamps_that_wrap(void **state)
{
    (void)state;
    can_frame f;
    char iface[CANDUMP_IFACE_MAX];
    static const char last[] = "(18446744073709.551615) can0 001#00";
    assert_true(candump_parse(last, strlen(last), &f, iface));
    assert_true(f.t_us == UINT64_MAX);
    static const char *const wrap[] = {
        "(18446744073709.551616) can0 001#00",
        "(18446744073709.999999) can0 001#00",
        "(18446744073710.000000) can0 001#00",
        "(184467440737095516.000000) can0 001#00",
    };
    for (size_t i = 0; i < sizeof wrap / sizeof wrap[0]; i++)
        if (candump_parse(wrap[i], strlen(wrap[i]), &f, iface))
            fail_msg("'%s' accepted as t_us %llu", wrap[i], (unsigned long long)f.t_us);
}

/* What format writes, parse reads back: an interface name that parse
 * refuses (blank, control or non-ASCII bytes, too long) is refused by
 * format too, and nothing is written past n. */
static void test_format_refuses_what_parse_refuses(void **state)
{
    (void)state;
    const can_frame f = {.id = 0x123, .len = 1, .data = {0xAB}, .t_us = UINT64_MAX};
    char line[CANDUMP_LINE_MAX];
    static const char *const bad_iface[] = {"",          "a b",         "can\n0",          "can0\n",
                                            "tab\there", "caf\xc3\xa9", "sixteen-chars-xx"};
    for (size_t i = 0; i < sizeof bad_iface / sizeof bad_iface[0]; i++)
        if (candump_format(&f, bad_iface[i], line, sizeof line) != 0)
            fail_msg("format accepted interface '%s'", bad_iface[i]);
    /* odd but printable names are candump's business: they round-trip */
    static const char *const odd[] = {"a\"b\\c", "{}[]:,", "fifteen-chars-x"};
    for (size_t i = 0; i < sizeof odd / sizeof odd[0]; i++) {
        const size_t n = candump_format(&f, odd[i], line, sizeof line);
        can_frame g;
        char iface[CANDUMP_IFACE_MAX];
        assert_true(n > 0 && n < sizeof line);
        assert_true(candump_parse(line, n, &g, iface));
        assert_string_equal(iface, odd[i]);
        assert_true(g.t_us == UINT64_MAX);
    }
    assert_int_equal(candump_format(&f, "can0", line, CANDUMP_LINE_MAX - 1), 0);
}

typedef struct {
    candump_line_status st;
    const char *text; /* what buf holds */
    size_t len;
} read_case;

/* One call per line, whatever its length: a long line is reported once,
 * with its start, and its tail never comes back as a line of its own. */
static void test_read_line_one_call_per_line(void **state)
{
    (void)state;
    char input[600];
    size_t n_in = 0;
    const char *const parts[] = {"short\n", "fits 13 bytes\r\n", "fifteen bytes..\n"};
    for (size_t i = 0; i < 3; i++)
        n_in += (size_t)snprintf(input + n_in, sizeof input - n_in, "%s", parts[i]);
    memset(input + n_in, 'x', 200); /* a 200-byte line */
    n_in += 200;
    input[n_in++] = '\n';
    n_in += (size_t)snprintf(input + n_in, sizeof input - n_in, "#%s(1.000000) can0 001#00\n",
                             "a comment longer than the buffer ");
    memcpy(input + n_in, "a\0b\n", 4); /* a NUL byte inside a line */
    n_in += 4;
    n_in += (size_t)snprintf(input + n_in, sizeof input - n_in, "no newline at end");
    const read_case want[] = {
        {CANDUMP_LINE_OK, "short\n", 6},
        {CANDUMP_LINE_OK, "fits 13 bytes\r\n", 15},
        {CANDUMP_LINE_TOO_LONG, "fifteen bytes..", 15},
        {CANDUMP_LINE_TOO_LONG, "xxxxxxxxxxxxxxx", 15},
        {CANDUMP_LINE_TOO_LONG, "#a comment long", 15},
        {CANDUMP_LINE_OK, "a\0b\n", 4},
        {CANDUMP_LINE_TOO_LONG, "no newline at e", 15},
        {CANDUMP_LINE_EOF, "", 0},
        {CANDUMP_LINE_EOF, "", 0},
    };
    FILE *in = fmemopen(input, n_in, "r");
    assert_non_null(in);
    for (size_t i = 0; i < sizeof want / sizeof want[0]; i++) {
        char buf[16];
        size_t len = 99;
        const candump_line_status st = candump_read_line(in, buf, sizeof buf, &len);
        if (st != want[i].st || len != want[i].len || memcmp(buf, want[i].text, len) != 0 ||
            buf[len] != '\0')
            fail_msg("line %zu: status %d length %zu, expected %d length %zu", i + 1, (int)st, len,
                     (int)want[i].st, want[i].len);
    }
    fclose(in);
}

static void test_read_line_reports_read_errors(void **state)
{
    (void)state;
    FILE *out = fopen("/dev/null", "w"); /* not readable: getc fails */
    assert_non_null(out);
    char buf[8];
    size_t len;
    assert_int_equal(candump_read_line(out, buf, sizeof buf, &len), CANDUMP_LINE_ERROR);
    assert_int_equal(candump_read_line(out, buf, 0, &len), CANDUMP_LINE_ERROR);
    fclose(out);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_format_and_parse_round_trip),
        cmocka_unit_test(test_parse_refuses_malformed),
        cmocka_unit_test(test_parse_refuses_time_stamps_that_wrap),
        cmocka_unit_test(test_format_refuses_what_parse_refuses),
        cmocka_unit_test(test_read_line_one_call_per_line),
        cmocka_unit_test(test_read_line_reports_read_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
