/* SPDX-License-Identifier: Apache-2.0 */
/* libankle's C API under ASan and UBSan (the Python tests use the release
 * library): NULL arguments and out-parameters left untouched on error, the
 * error messages, a random walk of readings never giving a torque out of
 * bounds, bad times latching the time fault, the SIL options' string copies, and the measures'
 * list. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sim_plant/api/ankle_api.h"
#include "sim_plant/sil/sil_cli.h"
#include "tests/test_util.h"

#define ERR_LEN 700

static ankle_profile *load_pow(void)
{
    ankle_profile *p = NULL;
    char err[ERR_LEN] = "";
    if (ankle_profile_load("profiles/pow.yaml", &p, err, sizeof err) != ANKLE_OK)
        fail_msg("profiles/pow.yaml: %s", err);
    return p;
}

static void test_null_arguments_are_refused(void **state)
{
    (void)state;
    char err[ERR_LEN] = "";
    ankle_profile *p = (ankle_profile *)&err; /* must stay as it is */
    assert_int_equal(ankle_profile_load(NULL, &p, err, sizeof err), ANKLE_E_ARG);
    assert_ptr_equal(p, (ankle_profile *)&err);
    assert_non_null(strstr(err, "must not be NULL"));
    assert_int_equal(ankle_profile_load("profiles/pow.yaml", NULL, NULL, 0), ANKLE_E_ARG);
    ankle_output out;
    const ankle_input in = {0};
    assert_int_equal(ankle_controller_step(NULL, &in, &out), ANKLE_E_ARG);
    assert_int_equal(ankle_controller_enable(NULL, 1), ANKLE_E_ARG);
    assert_int_equal(ankle_controller_reset(NULL), ANKLE_E_ARG);
    assert_int_equal(ankle_sil_options_new(NULL), ANKLE_E_ARG);
    assert_null(ankle_sil_result_measure(NULL, 0));
    assert_null(ankle_profile_name(NULL));
    assert_true(isnan(ankle_profile_torque_max_nm(NULL)));
    ankle_profile_free(NULL);
    ankle_controller_free(NULL);
    ankle_sil_options_free(NULL);
    ankle_sil_result_free(NULL);
    assert_int_equal(ankle_api_sizeof(0), sizeof(ankle_input));
    assert_int_equal(ankle_api_sizeof(1), sizeof(ankle_output));
    assert_int_equal(ankle_api_sizeof(2), 0);
}

static void test_profile_error_is_file_line_col(void **state)
{
    (void)state;
    const char *path = "build/tests/sim_plant/api/bad_profile.yaml";
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs("format: 1\nname: [\n", f); /* a flow sequence never closed */
    assert_int_equal(fclose(f), 0);
    ankle_profile *p = NULL;
    char err[ERR_LEN] = "";
    assert_int_equal(ankle_profile_load(path, &p, err, sizeof err), ANKLE_E_PROFILE);
    assert_null(p);
    char want[100];
    snprintf(want, sizeof want, "%s:", path);
    assert_memory_equal(err, want, strlen(want));
    int line = 0, col = 0;
    assert_int_equal(sscanf(err + strlen(want), "%d:%d: error: ", &line, &col), 2);
    assert_true(line >= 2 && col >= 1);
    char tiny[8]; /* a short buffer: cut and terminated */
    assert_int_equal(ankle_profile_load(path, &p, tiny, sizeof tiny), ANKLE_E_PROFILE);
    assert_int_equal(strlen(tiny), sizeof tiny - 1);
}

/* Random readings, NaN and infinities among them: every command finite and
 * within the limit, and the state says whether a fault latched. */
static void test_random_readings_stay_bounded(void **state)
{
    (void)state;
    ankle_profile *p = load_pow();
    ankle_controller *c = NULL;
    assert_int_equal(ankle_controller_new(p, 1000.0, &c, NULL, 0), ANKLE_OK);
    ankle_profile_free(p); /* the controller keeps its own copy */
    assert_int_equal(ankle_controller_enable(c, 1), ANKLE_OK);
    const double odd[] = {NAN, INFINITY, -INFINITY, 1e300, -1e300, 0.0};
    test_rng rng = {0x9e3779b97f4a7c15ull};
    for (int i = 0; i < 20000; i++) {
        ankle_input in = {.t_s = i * 1e-3,
                          .angle_rad = rng_uniform(&rng, -0.6, 0.6),
                          .velocity_rad_s = rng_uniform(&rng, -8, 8),
                          .load_n = rng_uniform(&rng, -100, 1500),
                          .torque_meas_nm = rng_uniform(&rng, -150, 150),
                          .temp_c = 30};
        if (rng_next(&rng) % 500 == 0)
            in.angle_rad = odd[rng_next(&rng) % 6];
        if (rng_next(&rng) % 2000 == 0)
            assert_int_equal(ankle_controller_reset(c), ANKLE_OK);
        ankle_output out;
        assert_int_equal(ankle_controller_step(c, &in, &out), ANKLE_OK);
        assert_true(isfinite(out.torque_nm) && fabs(out.torque_nm) <= 140.0);
        assert_int_equal(out.state == ANKLE_STATE_FAULT, out.faults != 0);
    }
    ankle_controller_free(c);
}

static void test_controller_rate_range(void **state)
{
    (void)state;
    ankle_profile *p = load_pow();
    ankle_controller *c = NULL;
    char err[ERR_LEN] = "";
    assert_int_equal(ankle_controller_new(p, NAN, &c, err, sizeof err), ANKLE_E_ARG);
    assert_null(c);
    assert_non_null(strstr(err, "500..2000 Hz, got nan"));
    assert_int_equal(ankle_controller_new(p, 2000.0, &c, err, sizeof err), ANKLE_OK);
    ankle_controller_free(c);
    ankle_profile_free(p);
}

/* A bad time latches the time fault, in the first step too (there is no
 * previous time to compare with) and at a time that does not advance. */
static void test_bad_time_latches_a_time_fault(void **state)
{
    (void)state;
    ankle_profile *p = load_pow();
    const double bad[] = {NAN, -1.0, INFINITY, 1e300};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        ankle_controller *c = NULL;
        assert_int_equal(ankle_controller_new(p, 1000.0, &c, NULL, 0), ANKLE_OK);
        assert_int_equal(ankle_controller_enable(c, 1), ANKLE_OK);
        const ankle_input in = {.t_s = bad[i], .load_n = 600, .temp_c = 30};
        ankle_output out;
        assert_int_equal(ankle_controller_step(c, &in, &out), ANKLE_OK);
        assert_int_equal(out.faults, 1u << 7); /* SAFE_F_TIME */
        assert_int_equal(out.state, ANKLE_STATE_FAULT);
        assert_string_equal(ankle_fault_name(out.faults), "time");
        ankle_controller_free(c);
    }
    ankle_controller *c = NULL;
    assert_int_equal(ankle_controller_new(p, 1000.0, &c, NULL, 0), ANKLE_OK);
    ankle_output out;
    for (int k = 0; k < 3; k++) {
        const ankle_input in = {.t_s = k * 1e-3, .load_n = 600 + k, .temp_c = 30};
        assert_int_equal(ankle_controller_step(c, &in, &out), ANKLE_OK);
        assert_int_equal(out.faults, 0);
    }
    const ankle_input again = {.t_s = 2e-3, .load_n = 610, .temp_c = 30};
    assert_int_equal(ankle_controller_step(c, &again, &out), ANKLE_OK);
    assert_int_equal(out.faults, 1u << 7);
    ankle_controller_free(c);
    ankle_profile_free(p);
}

/* String options are copied: the caller's buffer may change after set. */
static void test_sil_options_copy_strings(void **state)
{
    (void)state;
    ankle_sil_options *o = NULL;
    char err[ERR_LEN] = "";
    assert_int_equal(ankle_sil_options_new(&o), ANKLE_OK);
    char value[64] = "bench";
    assert_int_equal(ankle_sil_options_set(o, "plant", value, err, sizeof err), ANKLE_OK);
    strcpy(value, "nonsense");
    assert_int_equal(ankle_sil_options_set(o, "duration", "1.5", err, sizeof err), ANKLE_OK);
    assert_int_equal(ankle_sil_options_set(o, "help", "", err, sizeof err), ANKLE_E_ARG);
    assert_non_null(strstr(err, "unknown option 'help'"));
    assert_int_equal(ankle_sil_options_set(o, "strides", "0", err, sizeof err), ANKLE_E_ARG);
    assert_string_equal(err, "--strides needs a whole number 1..10000, got '0'");
    ankle_sil_result *r = NULL;
    assert_int_equal(ankle_sil_run(o, &r, err, sizeof err), ANKLE_OK);
    double sim_s = 0, v = 0;
    assert_int_equal(ankle_sil_result_get(r, "sim_s", &sim_s, err, sizeof err), ANKLE_OK);
    assert_near(sim_s, 1.5, 1e-9);
    assert_int_equal(ankle_sil_result_get(r, "fell", &v, err, sizeof err), ANKLE_E_ARG);
    size_t n = 0;
    while (ankle_sil_result_measure(r, n))
        assert_int_equal(ankle_sil_result_get(r, ankle_sil_result_measure(r, n++), &v, NULL, 0),
                         ANKLE_OK);
    assert_int_equal(n, 21); /* the bench: no walker measures */
    assert_string_equal(ankle_sil_result_final_state(r), "ACTIVE");
    assert_int_equal(ankle_sil_result_faults(r), 0);
    const char *name = NULL;
    double t_s, applied_s, ms;
    int safe;
    assert_int_equal(ankle_sil_result_fault(r, 0, &name, &t_s, &applied_s, &safe, &ms),
                     ANKLE_E_ARG); /* no fault was injected */
    assert_null(name);
    int status = -1;
    const char *why = NULL;
    assert_string_equal(ankle_sil_result_outcome(r, &status, &why), "walked");
    assert_int_equal(status, 0);
    assert_string_equal(why, "1.5 s without a fault (bench plant)");
    assert_string_equal(ankle_sil_result_outcome(r, NULL, NULL), "walked");
    assert_null(ankle_sil_result_outcome(NULL, &status, &why));
    double c[4];
    for (size_t i = 0; i < 3; i++)
        assert_int_equal(ankle_sil_result_clipped(r, i, &name, &c[0], &c[1], &c[2], &c[3]),
                         ANKLE_OK);
    assert_string_equal(name, "torque_limit");
    assert_int_equal(ankle_sil_result_clipped(r, 3, &name, &c[0], &c[1], &c[2], &c[3]),
                     ANKLE_E_ARG);
    assert_int_equal(ankle_sil_result_clipped(r, 0, NULL, &c[0], &c[1], &c[2], &c[3]), ANKLE_E_ARG);
    ankle_sil_result_free(r);
    ankle_sil_options_free(o);
}

/* The refusal of an unknown name lists every option the run takes, so a
 * new ankle-sil option cannot go missing from it. */
static void test_unknown_option_lists_every_run_option(void **state)
{
    (void)state;
    ankle_sil_options *o = NULL;
    char err[ERR_LEN] = "";
    assert_int_equal(ankle_sil_options_new(&o), ANKLE_OK);
    assert_int_equal(ankle_sil_options_set(o, "frob", "1", err, sizeof err), ANKLE_E_ARG);
    const char *missing = NULL;
    for (size_t i = 0; i < sil_cli_n_options && !missing; i++) {
        const char *name = sil_cli_options[i].name;
        if (sil_cli_options[i].kind == CLI_HELP || strcmp(name, "--json") == 0)
            continue;
        char inner[64], first[64], last[64]; /* a whole item of the list */
        snprintf(inner, sizeof inner, " %s,", name + 2);
        snprintf(first, sizeof first, "(%s,", name + 2);
        snprintf(last, sizeof last, " %s)", name + 2);
        if (!strstr(err, inner) && !strstr(err, first) && !strstr(err, last))
            missing = name + 2;
    }
    ankle_sil_options_free(o);
    if (missing)
        fail_msg("'%s' is not in \"%s\"", missing, err);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_null_arguments_are_refused),
        cmocka_unit_test(test_profile_error_is_file_line_col),
        cmocka_unit_test(test_random_readings_stay_bounded),
        cmocka_unit_test(test_controller_rate_range),
        cmocka_unit_test(test_bad_time_latches_a_time_fault),
        cmocka_unit_test(test_sil_options_copy_strings),
        cmocka_unit_test(test_unknown_option_lists_every_run_option),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
