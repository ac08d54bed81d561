/* SPDX-License-Identifier: Apache-2.0 */
/* The candump line format: the exact bytes candump_format writes (what
 * can-utils' candump -L and -L -x write), every variant candump_parse
 * reads (candump's interface padding and -t z, python-can 4.1's writer,
 * remote frames, the direction), the near misses it refuses and why, and
 * the line reader. */
#include <stdio.h>
#include <string.h>

#include "hal/candump.h"
#include "tests/test_util.h"

static void assert_records_equal(const candump_record *a, const candump_record *b, const char *line)
{
    const can_frame *f = &a->frame, *g = &b->frame;
    if (f->id != g->id || f->extended != g->extended || f->error != g->error ||
        f->remote != g->remote || f->len != g->len || f->t_us != g->t_us ||
        memcmp(f->data, g->data, sizeof f->data) != 0 || strcmp(a->iface, b->iface) != 0 ||
        a->dir != b->dir)
        fail_msg("'%s': read id %x ext %d err %d rtr %d len %d t %llu iface '%s' dir %d", line,
                 (unsigned)f->id, f->extended, f->error, f->remote, f->len,
                 (unsigned long long)f->t_us, a->iface, (int)a->dir);
}

typedef struct {
    can_frame f;
    const char *iface;
    candump_dir dir;
    const char *line;
} format_case;

/* The bytes of `candump -L` (candump.c: "(%010llu.%06llu) ", "%*s ", lib.c
 * snprintf_canframe) and of `candump -L -x` (" R", " T"). */
static void test_format_writes_candump_bytes(void **state)
{
    (void)state;
    static const format_case cases[] = {
        {{.id = 0x001,
          .len = 8,
          .data = {0x7F, 0xFF, 0x7F, 0xF0, 0, 0, 0x07, 0xFF},
          .t_us = 1700000000123456ull},
         "can0",
         CANDUMP_DIR_NONE,
         "(1700000000.123456) can0 001#7FFF7FF0000007FF\n"},
        {{.id = 0x1FFFFFFF, .extended = true, .t_us = 5},
         "can0",
         CANDUMP_DIR_NONE,
         "(0000000000.000005) can0 1FFFFFFF#\n"},
        {{.id = 0x040, .error = true, .len = 8, .t_us = 1000000},
         "can0",
         CANDUMP_DIR_NONE,
         "(0000000001.000000) can0 20000040#0000000000000000\n"},
        {{.id = 0x7FF, .len = 3, .data = {1, 2, 3}},
         "sim0",
         CANDUMP_DIR_NONE,
         "(0000000000.000000) sim0 7FF#010203\n"},
        {{.id = 0x4040, .error = true, .len = 7, .t_us = 1000000}, /* found by fuzz_candump */
         "can0",
         CANDUMP_DIR_NONE,
         "(0000000001.000000) can0 20004040#00000000000000\n"},
        {{.id = 0x123, .remote = true, .t_us = 999999999999999ull},
         "vcan0",
         CANDUMP_DIR_NONE,
         "(0999999999.999999) vcan0 123#R\n"},
        {{.id = 0x123, .remote = true, .len = 8, .data = {0xAA, 0xBB}, .t_us = 2000001},
         "can0",
         CANDUMP_DIR_RX,
         "(0000000002.000001) can0 123#R8 R\n"},
        {{.id = 0x12345678, .extended = true, .remote = true, .len = 5, .t_us = 3},
         "can1",
         CANDUMP_DIR_TX,
         "(0000000000.000003) can1 12345678#R5 T\n"},
        {{.id = 0x080, .error = true, .t_us = 12345678901000000ull}, /* after 2286: 11 digits */
         "can0",
         CANDUMP_DIR_RX,
         "(12345678901.000000) can0 20000080# R\n"},
        {{.id = 0x1FFFFFFF,
          .extended = true,
          .len = 8,
          .data = {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF},
          .t_us = UINT64_MAX},
         "fifteen-chars-x",
         CANDUMP_DIR_TX,
         "(18446744073709.551615) fifteen-chars-x 1FFFFFFF#FFFFFFFFFFFFFFFF T\n"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const format_case *c = &cases[i];
        char line[CANDUMP_LINE_MAX];
        memset(line, 'x', sizeof line);
        const size_t n = candump_format(&c->f, c->iface, c->dir, line, sizeof line);
        if (n != strlen(c->line) || strcmp(line, c->line) != 0)
            fail_msg("case %zu: wrote '%.*s', expected '%s'", i, (int)n, line, c->line);
        candump_record back;
        assert_int_equal(candump_parse(line, n, &back), CANDUMP_OK);
        candump_record want = {.frame = c->f, .dir = c->dir};
        snprintf(want.iface, sizeof want.iface, "%s", c->iface);
        if (c->f.remote)
            memset(want.frame.data, 0, sizeof want.frame.data); /* a request has no data */
        assert_records_equal(&back, &want, line);
    }
    /* the longest line, as the header says: 68 bytes and the terminating 0 */
    assert_int_equal(strlen(cases[sizeof cases / sizeof cases[0] - 1].line) + 1, 69);
}

typedef struct {
    const char *line;
    candump_record want;
} parse_case;

/* What candump and python-can 4.1 write besides our own lines. Every line
 * also goes through candump_format and back to the same record. */
static void test_parse_reads_other_writers(void **state)
{
    (void)state;
    static const parse_case cases[] = {
        /* candump on several interfaces: names right-aligned ("%*s") */
        {"(1700000000.123456)  can0 123#11",
         {{.id = 0x123, .len = 1, .data = {0x11}, .t_us = 1700000000123456ull},
          "can0",
          CANDUMP_DIR_NONE}},
        {"(1700000000.123457) vcan0 123#11",
         {{.id = 0x123, .len = 1, .data = {0x11}, .t_us = 1700000000123457ull},
          "vcan0",
          CANDUMP_DIR_NONE}},
        {"(0000000001.000000)            can0 001#",
         {{.id = 1, .t_us = 1000000}, "can0", CANDUMP_DIR_NONE}},
        /* candump -L -t z: relative seconds, "%03" */
        {"(000.000000) can0 001#00", {{.id = 1, .len = 1}, "can0", CANDUMP_DIR_NONE}},
        {"(012.345678) can0 001#00",
         {{.id = 1, .len = 1, .t_us = 12345678}, "can0", CANDUMP_DIR_NONE}},
        {"(1234.000001) can0 001#00",
         {{.id = 1, .len = 1, .t_us = 1234000001}, "can0", CANDUMP_DIR_NONE}},
        /* candump -L -x */
        {"(0000000001.000000) can0 001#00 R",
         {{.id = 1, .len = 1, .t_us = 1000000}, "can0", CANDUMP_DIR_RX}},
        {"(0000000001.000000) can0 001#00 T",
         {{.id = 1, .len = 1, .t_us = 1000000}, "can0", CANDUMP_DIR_TX}},
        {"(0000000001.000000) can0 20000004#0004000000000000 R",
         {{.id = 4, .error = true, .len = 8, .data = {0, 4}, .t_us = 1000000},
          "can0",
          CANDUMP_DIR_RX}},
        /* remote frames as lib.c writes them */
        {"(0000000001.000000) can0 701#R",
         {{.id = 0x701, .remote = true, .t_us = 1000000}, "can0", CANDUMP_DIR_NONE}},
        {"(0000000001.000000) can0 701#R1",
         {{.id = 0x701, .remote = true, .len = 1, .t_us = 1000000}, "can0", CANDUMP_DIR_NONE}},
        {"(0000000001.000000) can0 1ABCDEF0#R8 T",
         {{.id = 0x1ABCDEF0, .extended = true, .remote = true, .len = 8, .t_us = 1000000},
          "can0",
          CANDUMP_DIR_TX}},
        /* python-can 4.1 CanutilsLogWriter: "(%f)", a direction on all but error frames,
         * remote frames without their DLC, an error frame as CAN_ERR_BUSERROR */
        {"(0.000000) vcan0 123#R R", {{.id = 0x123, .remote = true}, "vcan0", CANDUMP_DIR_RX}},
        {"(1700000000.500000) can0 00000123#R T",
         {{.id = 0x123, .extended = true, .remote = true, .t_us = 1700000000500000ull},
          "can0",
          CANDUMP_DIR_TX}},
        {"(12.500000) can1 20000080#\n",
         {{.id = 0x80, .error = true, .t_us = 12500000}, "can1", CANDUMP_DIR_NONE}},
        {"(3.250000) can0 7FF#0102 T\n",
         {{.id = 0x7FF, .len = 2, .data = {1, 2}, .t_us = 3250000}, "can0", CANDUMP_DIR_TX}},
        {"(30.000000) sim0 000#0186A07FD7E41F00 R\r\n",
         {{.id = 0,
           .len = 8,
           .data = {0x01, 0x86, 0xA0, 0x7F, 0xD7, 0xE4, 0x1F, 0x00},
           .t_us = 30000000},
          "sim0",
          CANDUMP_DIR_RX}},
        /* hex digits in either case */
        {"(1.000000) can0 7ab#ff0A",
         {{.id = 0x7AB, .len = 2, .data = {0xFF, 0x0A}, .t_us = 1000000},
          "can0",
          CANDUMP_DIR_NONE}},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const parse_case *c = &cases[i];
        candump_record r;
        const candump_error e = candump_parse(c->line, strlen(c->line), &r);
        if (e != CANDUMP_OK)
            fail_msg("'%s' refused: %s", c->line, candump_error_text(e));
        assert_records_equal(&r, &c->want, c->line);
        char line[CANDUMP_LINE_MAX];
        const size_t n = candump_format(&r.frame, r.iface, r.dir, line, sizeof line);
        candump_record back;
        assert_true(n > 0);
        assert_int_equal(candump_parse(line, n, &back), CANDUMP_OK);
        assert_records_equal(&back, &c->want, line);
    }
}

typedef struct {
    const char *line;
    candump_error why;
} refusal;

static void test_parse_refuses_near_misses_with_the_reason(void **state)
{
    (void)state;
    static const refusal cases[] = {
        {"(1.000000) can0 001#00", CANDUMP_OK}, /* the line the others miss */
        {"", CANDUMP_E_TIME},
        {"1.000000 can0 001#00", CANDUMP_E_TIME},      /* no parentheses */
        {"(1.000000 can0 001#00", CANDUMP_E_TIME},     /* no closing one */
        {"(1.00000) can0 001#00", CANDUMP_E_TIME},     /* 5 digits of microseconds */
        {"(1.0000000) can0 001#00", CANDUMP_E_TIME},   /* 7 */
        {"(1.000000000) can0 001#00", CANDUMP_E_TIME}, /* 9: candump -N's nanoseconds */
        {"(1) can0 001#00", CANDUMP_E_TIME},           /* no fraction */
        {"(.000000) can0 001#00", CANDUMP_E_TIME},     /* no seconds */
        {"(-1.000000) can0 001#00", CANDUMP_E_TIME},   /* python-can of a negative time */
        {"(1.000000)can0 001#00", CANDUMP_E_TIME},     /* no blank */
        {" (1.000000) can0 001#00", CANDUMP_E_TIME},   /* a leading blank */
        {"(000000001.000000) can0 001#00", CANDUMP_E_TIME_PADDING}, /* 9-digit padding */
        {"(01.000000) can0 001#00", CANDUMP_E_TIME_PADDING},
        {"(0001.000000) can0 001#00", CANDUMP_E_TIME_PADDING},
        {"(00000000001.000000) can0 001#00", CANDUMP_E_TIME_PADDING}, /* 11 */
        {"(99999999999999999999.000000) can0 001#00", CANDUMP_E_TIME_RANGE},
        {"(18446744073709.551616) can0 001#00", CANDUMP_E_TIME_RANGE},
        {"(1.000000)  001#00", CANDUMP_E_IFACE}, /* no interface */
        {"(1.000000) averyveryverylongiface 001#00", CANDUMP_E_IFACE},
        {"(1.000000)             can0 001#00", CANDUMP_E_IFACE}, /* 12 blanks + 4: 16 bytes */
        {"(1.000000) can0\t001#00", CANDUMP_E_IFACE},
        {"(1.000000) caf\xc3\xa9 001#00", CANDUMP_E_IFACE},
        {"(1.000000) can0 01#00", CANDUMP_E_ID},   /* 2-digit ID */
        {"(1.000000) can0 0001#00", CANDUMP_E_ID}, /* 4 */
        {"(1.000000) can0 001", CANDUMP_E_ID},     /* no # */
        {"(1.000000) can0  001#00", CANDUMP_E_ID}, /* padding after the name */
        {"(1.000000) can0 00G#00", CANDUMP_E_ID},
        {"(1.000000) can0 800#00", CANDUMP_E_ID_RANGE}, /* 12-bit standard ID */
        {"(1.000000) can0 40000000#00", CANDUMP_E_ID_RANGE},
        {"(1.000000) can0 E0000040#00", CANDUMP_E_ID_RANGE}, /* bits above the error flag */
        {"(1.000000) can0 001##100", CANDUMP_E_FD},
        {"(1.000000) can0 001#0", CANDUMP_E_DATA}, /* odd hex digits */
        {"(1.000000) can0 001#0G", CANDUMP_E_DATA},
        {"(1.000000) can0 001#000000000000000000", CANDUMP_E_DATA}, /* 9 bytes */
        {"(1.000000) can0 001#00.11", CANDUMP_E_DATA},              /* cansend's separator */
        {"(1.000000) can0 001#0011_9", CANDUMP_E_DATA},             /* _ without 8 bytes */
        {"(1.000000) can0 001#0011223344556677_9", CANDUMP_E_RAW_DLC},
        {"(1.000000) can0 001#R8_F", CANDUMP_E_RAW_DLC},
        {"(1.000000) can0 001#R0", CANDUMP_E_REMOTE}, /* lib.c writes no DLC 0 */
        {"(1.000000) can0 001#R9", CANDUMP_E_REMOTE},
        {"(1.000000) can0 001#R10", CANDUMP_E_REMOTE},
        {"(1.000000) can0 001#RR", CANDUMP_E_REMOTE},
        {"(1.000000) can0 001#r", CANDUMP_E_REMOTE},
        {"(1.000000) can0 20000040#R", CANDUMP_E_REMOTE}, /* never an error frame */
        {"(1.000000) can0 001#00 X", CANDUMP_E_SUFFIX},
        {"(1.000000) can0 001#00 r", CANDUMP_E_SUFFIX},
        {"(1.000000) can0 001#00  R", CANDUMP_E_SUFFIX},
        {"(1.000000) can0 001#00 R ", CANDUMP_E_SUFFIX},
        {"(1.000000) can0 001#00 RX", CANDUMP_E_SUFFIX},
        {"(1.000000) can0 001#00 ", CANDUMP_E_SUFFIX},
        {"(1.000000) can0 001#R T R", CANDUMP_E_SUFFIX},
        {"(1.000000) can0 001#00 R\n\n", CANDUMP_E_SUFFIX},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        candump_record r;
        const candump_error e = candump_parse(cases[i].line, strlen(cases[i].line), &r);
        if (e != cases[i].why)
            fail_msg("'%s': %s, expected %s", cases[i].line, candump_error_text(e),
                     candump_error_text(cases[i].why));
    }
    candump_record r;
    static const char nul[] = "(1.000000) can0 001#00\0";
    assert_int_equal(candump_parse(nul, sizeof nul - 1, &r), CANDUMP_E_NUL);
    assert_int_equal(candump_parse("(2.5) x", 0, &r), CANDUMP_E_TIME);
}

/* Every reason has its own words; a value beyond the enum is "unknown". */
static void test_every_refusal_has_a_distinct_text(void **state)
{
    (void)state;
    for (int a = CANDUMP_OK; a <= CANDUMP_E_SUFFIX; a++) {
        const char *ta = candump_error_text((candump_error)a);
        assert_non_null(ta);
        assert_string_not_equal(ta, "unknown");
        for (int b = CANDUMP_OK; b < a; b++)
            assert_string_not_equal(ta, candump_error_text((candump_error)b));
    }
    assert_string_equal(candump_error_text((candump_error)(CANDUMP_E_SUFFIX + 1)), "unknown");
}

/* Seconds * 1e6 + microseconds must fit the frame's uint64 t_us: the last
 * representable time is accepted, one microsecond later is refused (it
 * used to wrap to a time near zero). */
static void test_parse_refuses_time_stamps_that_wrap(void **state)
{
    (void)state;
    candump_record r;
    static const char last[] = "(18446744073709.551615) can0 001#00";
    assert_int_equal(candump_parse(last, strlen(last), &r), CANDUMP_OK);
    assert_true(r.frame.t_us == UINT64_MAX);
    static const char *const wrap[] = {
        "(18446744073709.551616) can0 001#00",
        "(18446744073709.999999) can0 001#00",
        "(18446744073710.000000) can0 001#00",
        "(184467440737095516.000000) can0 001#00",
    };
    for (size_t i = 0; i < sizeof wrap / sizeof wrap[0]; i++)
        if (candump_parse(wrap[i], strlen(wrap[i]), &r) != CANDUMP_E_TIME_RANGE)
            fail_msg("'%s' not refused as out of range (t_us %llu)", wrap[i],
                     (unsigned long long)r.frame.t_us);
}

/* What format writes, parse reads back: an interface name that parse
 * refuses (blank, control or non-ASCII bytes, too long) is refused by
 * format too, and so are a direction that is none of the three, a
 * remote error frame and a short buffer; nothing is written then. */
static void test_format_refuses_what_parse_refuses(void **state)
{
    (void)state;
    const can_frame f = {.id = 0x123, .len = 1, .data = {0xAB}, .t_us = UINT64_MAX};
    char line[CANDUMP_LINE_MAX];
    static const char *const bad_iface[] = {"",          "a b",         "can\n0",          "can0\n",
                                            "tab\there", "caf\xc3\xa9", "sixteen-chars-xx"};
    for (size_t i = 0; i < sizeof bad_iface / sizeof bad_iface[0]; i++)
        if (candump_format(&f, bad_iface[i], CANDUMP_DIR_NONE, line, sizeof line) != 0)
            fail_msg("format accepted interface '%s'", bad_iface[i]);
    /* odd but printable names are candump's business: they round-trip */
    static const char *const odd[] = {"a\"b\\c", "{}[]:,", "fifteen-chars-x"};
    for (size_t i = 0; i < sizeof odd / sizeof odd[0]; i++) {
        const size_t n = candump_format(&f, odd[i], CANDUMP_DIR_NONE, line, sizeof line);
        candump_record r;
        assert_true(n > 0 && n < sizeof line);
        assert_int_equal(candump_parse(line, n, &r), CANDUMP_OK);
        assert_string_equal(r.iface, odd[i]);
        assert_true(r.frame.t_us == UINT64_MAX);
    }
    memset(line, 'x', sizeof line);
    assert_int_equal(candump_format(&f, "can0", (candump_dir)3, line, sizeof line), 0);
    const can_frame remote_error = {.id = 0x40, .error = true, .remote = true};
    assert_int_equal(candump_format(&remote_error, "can0", CANDUMP_DIR_NONE, line, sizeof line), 0);
    assert_int_equal(candump_format(&f, "can0", CANDUMP_DIR_NONE, line, CANDUMP_LINE_MAX - 1), 0);
    assert_int_equal(line[0], 'x');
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
        cmocka_unit_test(test_format_writes_candump_bytes),
        cmocka_unit_test(test_parse_reads_other_writers),
        cmocka_unit_test(test_parse_refuses_near_misses_with_the_reason),
        cmocka_unit_test(test_every_refusal_has_a_distinct_text),
        cmocka_unit_test(test_parse_refuses_time_stamps_that_wrap),
        cmocka_unit_test(test_format_refuses_what_parse_refuses),
        cmocka_unit_test(test_read_line_one_call_per_line),
        cmocka_unit_test(test_read_line_reports_read_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
