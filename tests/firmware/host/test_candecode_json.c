/* SPDX-License-Identifier: Apache-2.0 */
/* Every line ankle-candecode prints is valid JSON (loaded back with
 * jansson's json_loads) and says what the log said: random hostile logs
 * with odd interface names, junk, long lines, comments, NUL bytes and time
 * stamps around the limits, remote frames (never decoded, whatever their
 * ID) and directions, for both drivers. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hal/candump.h"
#include "firmware/host/candecode.h"
#include "tests/test_util.h"

#define LINES      4000
#define MAX_FRAMES LINES

typedef struct {
    char t_text[32]; /* SEC.USEC as in the log */
    char iface[CANDUMP_IFACE_MAX];
    candump_dir dir;
    bool remote, error;
    int len;
} expected;

/* An interface name of 1..15 printable non-blank bytes, biased to the JSON specials. */
static void odd_iface(test_rng *r, char iface[CANDUMP_IFACE_MAX])
{
    static const char specials[] = "\"\\{}[]:,/'";
    const int n = 1 + (int)(rng_next(r) % (CANDUMP_IFACE_MAX - 1));
    for (int i = 0; i < n; i++)
        iface[i] = rng_next(r) % 2 ? specials[rng_next(r) % (sizeof specials - 1)]
                                   : (char)(0x21 + rng_next(r) % 94);
    iface[n] = '\0';
}

static uint64_t time_us(test_rng *r)
{
    switch (rng_next(r) % 4) {
    case 0:
        return rng_next(r) % 100000000ull; /* the first 100 s */
    case 1:
        return 1700000000000000ull + rng_next(r) % 1000000000000ull; /* an epoch time */
    case 2:
        return CANDECODE_T_US_LIMIT - 1 - rng_next(r) % 1000; /* just below the limit */
    default:
        return rng_next(r) % CANDECODE_T_US_LIMIT;
    }
}

static void random_frame(test_rng *r, can_frame *f)
{
    memset(f, 0, sizeof *f);
    static const uint32_t ids[] = {0x000, 0x001, 0x080, 0x081, 0x181, 0x201,
                                   0x281, 0x581, 0x601, 0x701, 0x7FF};
    const unsigned kind = (unsigned)(rng_next(r) % 8);
    f->extended = kind == 0 || kind == 2;
    f->error = kind == 1;
    f->remote = kind == 2 || kind == 3; /* on the drivers' IDs too: their data is never decoded */
    f->id = kind <= 2 ? (uint32_t)(rng_next(r) & HAL_CAN_EFF_MASK)
                      : ids[rng_next(r) % (sizeof ids / sizeof ids[0])];
    f->len = (uint8_t)(rng_next(r) % (HAL_CAN_MAX_DLEN + 1));
    for (int i = 0; i < f->len; i++)
        f->data[i] = (uint8_t)rng_next(r);
    f->t_us = time_us(r);
}

/* A line that is not a frame; bad counts those that must be reported. */
static void junk_line(test_rng *r, FILE *log, long *bad)
{
    switch (rng_next(r) % 5) {
    case 0: /* a comment longer than any buffer, with a frame in its tail */
        fprintf(log, "#%*s(1.000000) can0 001#00\n", (int)(rng_next(r) % 400), "");
        return;
    case 1: /* junk before a frame */
        fprintf(log, "%*s(1.000000) can0 001#00\n", 1 + (int)(rng_next(r) % 400), "");
        break;
    case 2: /* a NUL byte in a frame line */
        fputs("(1.000000) can0 001#00", log);
        fputc('\0', log);
        fputs("00\n", log);
        break;
    case 3: /* a time stamp JSON cannot carry, or one that does not fit 64 bits */
        fprintf(log, "(%s) can0 001#00\n",
                rng_next(r) % 2 ? "4294967296.000000" : "18446744073709.551616");
        break;
    default: /* random bytes, no newline among them (the '!' keeps it from being a comment) */
        fputc('!', log);
        for (int i = (int)(rng_next(r) % 200); i > 0; i--) {
            const int c = (int)(rng_next(r) % 256);
            fputc(c == '\n' ? ' ' : c, log);
        }
        fputc('\n', log);
        break;
    }
    (*bad)++;
}

static void check_line(const char *line, const expected *e)
{
    json_error_t jerr;
    json_t *j = json_loads(line, 0, &jerr);
    if (!j)
        fail_msg("not JSON (%s): %s", jerr.text, line);
    const json_t *t = json_object_get(j, "t_s"), *iface = json_object_get(j, "iface");
    const json_t *kind = json_object_get(j, "kind"), *dir = json_object_get(j, "dir");
    if (!json_is_real(t) || !json_is_string(iface) ||
        !json_is_integer(json_object_get(j, "can_id")) || !json_is_string(kind))
        fail_msg("fields missing: %s", line);
    static const char *const dir_text[] = {[CANDUMP_DIR_RX] = "rx", [CANDUMP_DIR_TX] = "tx"};
    if (e->dir == CANDUMP_DIR_NONE
            ? dir != NULL
            : !json_is_string(dir) || strcmp(json_string_value(dir), dir_text[e->dir]) != 0)
        fail_msg("the log's direction was %d: %s", (int)e->dir, line);
    const char *want_kind = e->remote ? "remote" : e->error ? "error_frame" : NULL;
    if (want_kind && strcmp(json_string_value(kind), want_kind) != 0)
        fail_msg("kind '%s', the log's frame was %s: %s", json_string_value(kind), want_kind, line);
    if (e->remote && (json_integer_value(json_object_get(j, "dlc")) != e->len ||
                      json_object_get(j, "data") != NULL))
        fail_msg("a remote frame of DLC %d: %s", e->len, line);
    char t_text[40];
    snprintf(t_text, sizeof t_text, "%.6f", json_real_value(t));
    if (strcmp(t_text, e->t_text) != 0)
        fail_msg("t_s %s, the log said %s: %s", t_text, e->t_text, line);
    if (strcmp(json_string_value(iface), e->iface) != 0)
        fail_msg("iface '%s', the log said '%s'", json_string_value(iface), e->iface);
    json_decref(j);
}

/* Decode log text, then check every output line against the frames written. */
static void decode_and_check(const candecode_options *o, char *text, size_t n, const expected *want,
                             long n_want, long bad_want)
{
    FILE *in = fmemopen(text, n, "r");
    char *out_text = NULL, *err_text = NULL;
    size_t out_n = 0, err_n = 0;
    FILE *out = open_memstream(&out_text, &out_n), *errs = open_memstream(&err_text, &err_n);
    assert_true(in && out && errs);
    const long bad = candecode_decode_log(o, in, "log", out, errs);
    fclose(in);
    fclose(out);
    fclose(errs);
    if (bad != bad_want)
        fail_msg("%ld lines refused, %ld expected", bad, bad_want);
    long lines = 0;
    for (char *line = out_text, *nl; (nl = strchr(line, '\n')); line = nl + 1) {
        *nl = '\0';
        assert_true(lines < n_want);
        check_line(line, &want[lines++]);
    }
    assert_int_equal(lines, n_want);
    free(out_text);
    free(err_text);
}

static void test_every_line_is_json(void **state)
{
    (void)state;
    static expected want[MAX_FRAMES];
    test_rng r = {0x5EEDF00Dull};
    for (int round = 0; round < 4; round++) {
        candecode_options o = {.cia402 = round % 2, .id = 1, .reply_id = 0, .node = 1};
        o.ranges = *mit_model_ranges(MIT_AK80_9);
        char *text = NULL;
        size_t n = 0;
        FILE *log = open_memstream(&text, &n);
        long frames = 0, bad = 0;
        for (int i = 0; i < LINES; i++) {
            if (rng_next(&r) % 4 == 0) {
                junk_line(&r, log, &bad);
                continue;
            }
            can_frame f;
            random_frame(&r, &f);
            expected *e = &want[frames++];
            odd_iface(&r, e->iface);
            e->dir = (candump_dir)(rng_next(&r) % 3);
            e->remote = f.remote;
            e->error = f.error;
            e->len = f.len;
            char line[CANDUMP_LINE_MAX];
            assert_true(candump_format(&f, e->iface, e->dir, line, sizeof line) > 0);
            snprintf(e->t_text, sizeof e->t_text, "%llu.%06llu",
                     (unsigned long long)(f.t_us / 1000000u),
                     (unsigned long long)(f.t_us % 1000000u));
            fputs(line, log);
        }
        fclose(log);
        decode_and_check(&o, text, n, want, frames, bad);
        free(text);
    }
}

/* Ranges that make every decoded value NaN or infinite: null, never a nan token. */
static void test_non_finite_values_are_null(void **state)
{
    (void)state;
    candecode_options o = {.id = 1, .reply_id = 0, .node = 1};
    o.ranges = *mit_model_ranges(MIT_AK80_9);
    o.ranges.p_min_rad = NAN;
    o.ranges.v_max_rad_s = INFINITY;
    const candump_record rec = {
        .frame = {.id = 1, .len = 8, .data = {0x7F, 0xFF, 0x7F, 0xF0, 0, 0, 0x07, 0xFF}},
        .iface = "can0"};
    const can_frame cmd = rec.frame;
    json_t *fields = candecode_frame_fields(&o, &rec);
    char *text = NULL;
    size_t n = 0;
    FILE *out = open_memstream(&text, &n);
    assert_int_equal(candecode_write_frame(out, &cmd, fields), 0);
    fclose(out);
    json_decref(fields);
    json_t *j = json_loads(text, 0, NULL);
    if (!j)
        fail_msg("not JSON: %s", text);
    assert_true(json_is_null(json_object_get(j, "p_des_rad")));
    assert_true(json_is_null(json_object_get(j, "v_des_rad_s")));
    assert_true(json_is_real(json_object_get(j, "t_ff_nm")));
    json_decref(j);
    free(text);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_line_is_json),
        cmocka_unit_test(test_non_finite_values_are_null),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
