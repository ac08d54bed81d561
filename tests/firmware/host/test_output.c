/* SPDX-License-Identifier: Apache-2.0 */
/* Checked output (firmware/host/output.h) and the JSON values (firmware/host/json_out.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tests/test_util.h"
#include "firmware/host/json_out.h"
#include "firmware/host/output.h"

static void test_close_reports_a_full_device(void **state)
{
    (void)state;
    char err[200];
    FILE *f = fopen("/dev/full", "w");
    assert_non_null(f);
    fputs("result\n", f); /* buffered: fails at the flush */
    assert_int_equal(output_close(f, "the result", err, sizeof err), -1);
    assert_string_equal(err, "cannot write the result: No space left on device");
}

/* A write that failed before the close, with nothing left to flush: fclose
 * alone returns 0 here; the stream's error state still tells. */
static void test_close_reports_an_earlier_failed_write(void **state)
{
    (void)state;
    char err[200];
    FILE *f = fopen("/dev/full", "w");
    assert_non_null(f);
    setvbuf(f, NULL, _IONBF, 0);
    fputs("lost\n", f);
    assert_int_equal(output_close(f, "x.svg", err, sizeof err), -1);
    assert_non_null(strstr(err, "cannot write x.svg: "));
}

static void test_close_passes_good_output(void **state)
{
    (void)state;
    char err[200] = "";
    FILE *f = tmpfile();
    assert_non_null(f);
    fputs("fine\n", f);
    assert_int_equal(output_close(f, "tmp", err, sizeof err), 0);
    assert_int_equal(output_close(NULL, "nothing", err, sizeof err), 0);
    assert_string_equal(err, "");
}

/* The text jansson writes for v. */
static char *text_of(json_t *v)
{
    char *s = json_dumps(v, JSON_ENCODE_ANY | JSON_REAL_PRECISION(JSON_OUT_PRECISION));
    json_decref(v);
    assert_non_null(s);
    return s;
}

static void expect_text(json_t *v, const char *want)
{
    char *s = text_of(v);
    if (strcmp(s, want) != 0)
        fail_msg("'%s', expected '%s'", s, want);
    free(s);
}

static void test_numbers_json_can_carry(void **state)
{
    (void)state;
    expect_text(json_out_fixed(NAN, 3), "null");
    expect_text(json_out_fixed(-INFINITY, 3), "null");
    expect_text(json_out_sig(INFINITY, 6), "null");
    expect_text(json_out_fixed(9.95, 4), "9.95");
    expect_text(json_out_fixed(0.1, 3), "0.1");
    expect_text(json_out_fixed(2.71828, 3), "2.718");
    expect_text(json_out_fixed(85.0, 1), "85.0");
    expect_text(json_out_fixed(1e300, 3), "1e300");
    expect_text(json_out_sig(-0.00019073798, 6), "-0.000190738");
    expect_text(json_out_sig(9.9500001, 6), "9.95");
    expect_text(json_out_uint(12345), "12345");
    expect_text(json_out_uint(UINT64_MAX), "null");
}

static void test_strings_are_always_valid_json(void **state)
{
    (void)state;
    expect_text(json_out_str("a\"b\\c\n\x01"), "\"a\\\"b\\\\c\\n\\u0001\"");
    expect_text(json_out_str(NULL), "null");
    /* not UTF-8: the ASCII stays, the other bytes become U+FFFD */
    char *s = text_of(json_out_str("ok\xff\xfe/"));
    json_t *back = json_loads(s, JSON_DECODE_ANY, NULL);
    assert_non_null(back);
    assert_string_equal(json_string_value(back), "ok\xEF\xBF\xBD\xEF\xBF\xBD/");
    json_decref(back);
    free(s);
}

static void test_merge_and_write(void **state)
{
    (void)state;
    json_t *j =
        json_out_merge(json_pack("{s:i}", "a", 1), json_pack("{s:o}", "b", json_out_fixed(NAN, 1)));
    char *text = NULL;
    size_t n = 0;
    FILE *f = open_memstream(&text, &n);
    assert_int_equal(json_out_write(f, j, 0), 0);
    assert_int_equal(json_out_write(f, NULL, 0), -1); /* a value that could not be built */
    fclose(f);
    assert_string_equal(text, "{\"a\": 1, \"b\": null}\n");
    free(text);
    json_decref(j);
    assert_null(json_out_merge(json_object(), NULL));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_close_reports_a_full_device),
        cmocka_unit_test(test_close_reports_an_earlier_failed_write),
        cmocka_unit_test(test_close_passes_good_output),
        cmocka_unit_test(test_numbers_json_can_carry),
        cmocka_unit_test(test_strings_are_always_valid_json),
        cmocka_unit_test(test_merge_and_write),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
