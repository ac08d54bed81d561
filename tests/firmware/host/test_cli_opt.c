/* SPDX-License-Identifier: Apache-2.0 */
/* Table-driven command-line options (firmware/host/cli_opt.h). */
#include <stdbool.h>
#include <stdint.h>
#include <string.h>

#include "tests/test_util.h"
#include "firmware/host/cli_opt.h"

typedef struct {
    bool verbose;
    const char *out;
    double rate_hz;
    int jobs, strides;
    uint64_t seed;
    int pairs;
} opts;

static bool parse_pair(void *o, const char *value)
{
    if (strchr(value, ':') == NULL)
        return false;
    ((opts *)o)->pairs++;
    return true;
}

#define OPT(f) CLI_FIELD(opts, f)
static const cli_opt table[] = {
    {"--help", .kind = CLI_HELP},
    {"--verbose", OPT(verbose)},
    {"--out", OPT(out)},
    {"--rate", OPT(rate_hz), .lo = 500, .hi = 2000},
    {"--jobs", OPT(jobs), .lo = 1, .hi = 64},
    {"--strides", OPT(strides), .lo = 1, .hi = 100, .whole = true},
    {"--seed", OPT(seed), .lo = 0, .hi = 1e15},
    {"--pair", .kind = CLI_PARSE, .parse = parse_pair},
};
#define N (sizeof table / sizeof table[0])

static cli_status parse(int argc, const char **args, opts *o, int *at)
{
    char *argv[16];
    for (int i = 0; i < argc; i++)
        argv[i] = (char *)args[i];
    *at = -1;
    return cli_parse(table, N, argc, argv, o, at);
}

static void test_each_kind_lands_in_its_field(void **state)
{
    (void)state;
    const char *args[] = {"prog",      "--verbose", "--out",  "x.yaml", "--rate", "750.5",
                          "--jobs",    "3.9",       "--seed", "1e15",   "--pair", "1:2",
                          "--strides", "7",         "--pair", "3:4"};
    opts o = {0};
    int at;
    assert_int_equal(parse(16, args, &o, &at), CLI_PARSED);
    assert_true(o.verbose);
    assert_string_equal(o.out, "x.yaml");
    assert_near(o.rate_hz, 750.5, 0);
    assert_int_equal(o.jobs, 3); /* truncated */
    assert_true(o.seed == 1000000000000000ull);
    assert_int_equal(o.strides, 7);
    assert_int_equal(o.pairs, 2);
    assert_int_equal(at, 14); /* the last option read */
}

static void test_a_value_is_the_next_argument_whatever_it_looks_like(void **state)
{
    (void)state;
    const char *args[] = {"prog", "--out", "--help", "--verbose"};
    opts o = {0};
    int at;
    assert_int_equal(parse(4, args, &o, &at), CLI_PARSED);
    assert_string_equal(o.out, "--help");
    assert_true(o.verbose);
}

static void test_numbers_outside_their_range_or_malformed_are_refused(void **state)
{
    (void)state;
    static const char *const bad[][2] = {
        {"--rate", "499.9"}, {"--rate", "2001"}, {"--rate", "nan"},    {"--rate", "inf"},
        {"--rate", "1e400"}, {"--rate", ""},     {"--rate", "800x"},   {"--rate", "x"},
        {"--jobs", "0"},     {"--jobs", "65"},   {"--strides", "1.5"}, {"--seed", "-1"},
        {"--seed", "2e15"},  {"--pair", "12"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        const char *args[] = {"prog", "--verbose", bad[i][0], bad[i][1]};
        opts o = {.rate_hz = 1000, .jobs = 2, .strides = 3, .seed = 1};
        int at;
        assert_int_equal(parse(4, args, &o, &at), CLI_REFUSED);
        assert_int_equal(at, 2);
        assert_true(o.verbose); /* what came before stays */
        assert_near(o.rate_hz, 1000, 0);
        assert_int_equal(o.jobs, 2);
        assert_int_equal(o.strides, 3);
        assert_true(o.seed == 1);
        assert_int_equal(o.pairs, 0);
    }
}

static void test_a_missing_value_or_an_unknown_option_is_refused_at_its_index(void **state)
{
    (void)state;
    static const char *const last[] = {"--out", "--rate", "--pair", "--bogus", "-h", ""};
    for (size_t i = 0; i < sizeof last / sizeof last[0]; i++) {
        const char *args[] = {"prog", "--jobs", "4", last[i]};
        opts o = {0};
        int at;
        assert_int_equal(parse(4, args, &o, &at), CLI_REFUSED);
        assert_int_equal(at, 3);
        assert_int_equal(o.jobs, 4);
        assert_null(o.out);
    }
}

static void test_help_stops_the_parse_where_it_is(void **state)
{
    (void)state;
    const char *args[] = {"prog", "--verbose", "--help", "--bogus", "--jobs", "3"};
    opts o = {0};
    int at;
    assert_int_equal(parse(6, args, &o, &at), CLI_WANTS_HELP);
    assert_int_equal(at, 2);
    assert_true(o.verbose);
    assert_int_equal(o.jobs, 0);
    const char *refused_first[] = {"prog", "--bogus", "--help"};
    assert_int_equal(parse(3, refused_first, &o, &at), CLI_REFUSED);
    assert_int_equal(at, 1);
}

static void test_a_number_may_end_at_a_given_character(void **state)
{
    (void)state;
    double v = 0;
    assert_true(cli_number("5.5=1.2", '=', 0, 10, &v));
    assert_near(v, 5.5, 0);
    assert_true(cli_number("7", '\0', 0, 10, &v));
    assert_near(v, 7, 0);
    assert_false(cli_number("5", '=', 0, 10, &v));
    assert_false(cli_number("5x=1", '=', 0, 10, &v));
    assert_false(cli_number("=1", '=', 0, 10, &v));
    assert_false(cli_number("11=1", '=', 0, 10, &v));
    assert_false(cli_number("nan=1", '=', 0, 10, &v));
    assert_false(cli_number(NULL, '\0', 0, 10, &v));
}

static void test_no_arguments_parse(void **state)
{
    (void)state;
    const char *args[] = {"prog"};
    opts o = {0};
    int at;
    assert_int_equal(parse(1, args, &o, &at), CLI_PARSED);
    assert_null(cli_find(table, N, "--Help"));
    assert_ptr_equal(cli_find(table, N, "--seed"), &table[6]);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_each_kind_lands_in_its_field),
        cmocka_unit_test(test_a_value_is_the_next_argument_whatever_it_looks_like),
        cmocka_unit_test(test_numbers_outside_their_range_or_malformed_are_refused),
        cmocka_unit_test(test_a_missing_value_or_an_unknown_option_is_refused_at_its_index),
        cmocka_unit_test(test_help_stops_the_parse_where_it_is),
        cmocka_unit_test(test_a_number_may_end_at_a_given_character),
        cmocka_unit_test(test_no_arguments_parse),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
