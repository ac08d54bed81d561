/* SPDX-License-Identifier: Apache-2.0 */
/* The resumable state: what is saved loads back exactly; a state cut short,
 * changed, foreign, out of range or holding a cost that is not a number is
 * refused with the reason, and nothing of it is kept. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "firmware/fw.h"
#include "firmware/host/profile_yaml.h"
#include "firmware/profile_bin.h"
#include "sim_plant/tune/tune_state.h"
#include "tests/test_util.h"

#define SEEDS  2
#define LAMBDA 5

static tune_space space;
static tune_objective obj;
static tune_state st, want, got;
static cmaes *c[SEEDS];
static tune_progress prog;
static char dir[] = "/tmp/test-tune-state-XXXXXX";
static char path[600];

static int set_up(void **state)
{
    (void)state;
    fw_config cfg;
    fw_default_config(&cfg, 1000.0f);
    prof_profile p;
    prof_yaml_error e;
    walker_params_set w;
    char err[300];
    if (prof_yaml_load_file("profiles/pow.yaml", cfg.ctl.safety.hw_torque_max_nm, &p, &e) != 0 ||
        walker_params_load("sim_plant/walker/params/walker_pow.yaml", &w, err, sizeof err) != 0 ||
        !mkdtemp(dir))
        return -1;
    tune_objective_default(&obj);
    obj.opt.seeds = SEEDS;
    tune_space_init(&space, &obj, &p, &w, cfg.ctl.safety.hw_torque_max_nm);
    snprintf(path, sizeof path, "%s/state.tune", dir);
    st = (tune_state){.fingerprint = tune_fingerprint(&space, &obj),
                      .n = space.n,
                      .seeds = SEEDS,
                      .lambda = LAMBDA,
                      .round = 1,
                      .gen_done = 3,
                      .generations = obj.opt.generations,
                      .round_before = 12.5,
                      .best_cost = 11.25,
                      .seed_cost = {11.25, INFINITY}};
    for (int i = 0; i < space.n; i++)
        st.best_z[i] = 0.01 * i, st.seed_z[0][i] = -0.02 * i;
    want = st;
    double *pop = malloc(sizeof(double) * LAMBDA * (size_t)space.n);
    double cost[LAMBDA];
    for (int s = 0; s < SEEDS; s++) {
        c[s] = cmaes_new(space.n, st.best_z, 0.3, LAMBDA, 7 + (uint64_t)s);
        cmaes_ask(c[s], pop);
        for (int k = 0; k < LAMBDA; k++)
            cost[k] = k + s;
        cmaes_tell(c[s], cost);
    }
    free(pop);
    tune_progress_add(&prog, 0, 0, 13.0, 13.0, 40.0, 1.5);
    tune_progress_add(&prog, 1, 2, 11.25, 11.5, NAN, 9.0);
    return 0;
}

static int tear_down(void **state)
{
    (void)state;
    for (int s = 0; s < SEEDS; s++)
        cmaes_free(c[s]);
    tune_progress_free(&prog);
    unlink(path);
    rmdir(dir);
    return 0;
}

static char *slurp(size_t *len)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    char *buf = malloc(1 << 24);
    *len = fread(buf, 1, 1 << 24, f);
    fclose(f);
    return buf;
}

static void put(const char *buf, size_t len)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(buf, 1, len, f), len);
    assert_int_equal(fclose(f), 0);
}

/* buf's body (all but its last line) with a fresh CRC line. */
static void put_signed(const char *body, size_t len)
{
    char *buf = malloc(len + 16);
    memcpy(buf, body, len);
    const int k =
        snprintf(buf + len, 16, "crc32 %08x\n", (unsigned)prof_crc32((const uint8_t *)body, len));
    put(buf, len + (size_t)k);
    free(buf);
}

/* Load; the reason when refused, "loaded" when not. */
static const char *load(char *err, size_t n)
{
    cmaes *back[SEEDS] = {0};
    tune_progress p = {0};
    const int rc = tune_state_load(dir, &want, &got, &p, back, err, n);
    for (int s = 0; s < SEEDS; s++) {
        if (rc != 0)
            assert_null(back[s]); /* nothing kept */
        cmaes_free(back[s]);
    }
    tune_progress_free(&p);
    return rc == 0 ? "loaded" : err;
}

static void save(void)
{
    char err[600];
    assert_int_equal(tune_state_save(dir, &st, &prog, c, TUNE_STATE_MAX_BYTES, err, sizeof err), 0);
}

/* A state longer than the limit is not written (a resume would refuse it),
 * and the older one is removed (a resume would take it for this point of the
 * run); the reason gives both sizes. */
static void test_a_state_above_the_limit_is_not_written(void **state)
{
    (void)state;
    save();
    size_t len = 0;
    free(slurp(&len));
    tune_state other = st;
    other.gen_done = 4;
    char err[600];
    assert_int_equal(tune_state_save(dir, &other, &prog, c, len - 1, err, sizeof err), 1);
    char want_err[100];
    snprintf(want_err, sizeof want_err, "the state is %zu bytes, above the %zu a resume reads", len,
             len - 1);
    assert_non_null(strstr(err, want_err));
    assert_int_equal(access(path, F_OK), -1);
    /* with no older state to remove, the same; and at the limit it fits */
    assert_int_equal(tune_state_save(dir, &other, &prog, c, len - 1, err, sizeof err), 1);
    assert_int_equal(tune_state_save(dir, &other, &prog, c, len, err, sizeof err), 0);
    assert_string_equal(load(err, sizeof err), "loaded");
    assert_int_equal(got.gen_done, 4);
}

static void test_what_is_saved_loads_back_exactly(void **state)
{
    (void)state;
    save();
    char err[600];
    cmaes *back[SEEDS] = {0};
    tune_progress p = {0};
    assert_int_equal(tune_state_load(dir, &want, &got, &p, back, err, sizeof err), 0);
    assert_int_equal(got.round, 1);
    assert_int_equal(got.gen_done, 3);
    assert_true(got.best_cost == st.best_cost && got.round_before == st.round_before);
    assert_true(got.seed_cost[1] == INFINITY);
    assert_memory_equal(got.best_z, st.best_z, sizeof(double) * (size_t)space.n);
    assert_memory_equal(got.seed_z[0], st.seed_z[0], sizeof(double) * (size_t)space.n);
    assert_int_equal(p.n, 2);
    assert_true(isnan(p.rows[1].gen_median) && p.rows[1].generation == 2);
    for (int s = 0; s < SEEDS; s++) { /* the optimiser goes on as it would have */
        double *a = malloc(sizeof(double) * LAMBDA * (size_t)space.n);
        double *b = malloc(sizeof(double) * LAMBDA * (size_t)space.n);
        cmaes_ask(c[s], a);
        cmaes_ask(back[s], b);
        assert_memory_equal(a, b, sizeof(double) * LAMBDA * (size_t)space.n);
        free(a);
        free(b);
        cmaes_free(back[s]);
    }
    tune_progress_free(&p);
}

static void test_a_state_cut_short_or_changed_is_refused(void **state)
{
    (void)state;
    save();
    size_t len;
    char *buf = slurp(&len);
    char err[600];
    const size_t cuts[] = {0, 1, 40, len / 2, len - 16, len - 1};
    for (size_t i = 0; i < sizeof cuts / sizeof cuts[0]; i++) {
        put(buf, cuts[i]);
        assert_string_not_equal(load(err, sizeof err), "loaded");
    }
    buf[len / 3] ^= 0x01; /* one bit */
    put(buf, len);
    assert_non_null(strstr(load(err, sizeof err), "CRC-32"));
    free(buf);
}

/* A change with a valid CRC line: still refused, for its reason. */
static void refused_after(const char *find, const char *replace, const char *why)
{
    save();
    size_t len;
    char *buf = slurp(&len);
    buf[len] = '\0';
    const size_t body = len - 15;
    buf[body] = '\0';
    char *at = strstr(buf, find);
    if (!at)
        fail_msg("'%s' not in the state", find);
    char *edited = malloc(len + strlen(replace) + 64);
    memcpy(edited, buf, (size_t)(at - buf));
    strcpy(edited + (at - buf), replace);
    strcat(edited, at + strlen(find));
    put_signed(edited, strlen(edited));
    char err[600];
    const char *got_why = load(err, sizeof err);
    if (!strstr(got_why, why))
        fail_msg("'%s': %s (want '%s')", replace, got_why, why);
    free(edited);
    free(buf);
}

static void test_each_bad_content_is_refused_for_its_reason(void **state)
{
    (void)state;
    refused_after("best_cost 0x1.68p+3", "best_cost -inf", "not a number");
    refused_after("round_before 0x1.9p+3", "round_before nan", "not a number");
    refused_after("best_z 0x0p+0", "best_z inf", "damaged");
    refused_after("ankle-tune-state 2", "ankle-tune-state 1", "version");
    char head[80];
    snprintf(head, sizeof head, "%08x %d %d %d 1 3", (unsigned)st.fingerprint, space.n, SEEDS,
             LAMBDA);
    char bad[80];
    snprintf(bad, sizeof bad, "%08x %d %d %d 99999 3", (unsigned)st.fingerprint, space.n, SEEDS,
             LAMBDA);
    refused_after(head, bad, "out of range");
    snprintf(bad, sizeof bad, "%08x %d %d %d 1 3", (unsigned)st.fingerprint ^ 1u, space.n, SEEDS,
             LAMBDA);
    refused_after(head, bad, "written for another");
    refused_after("\nrow 1 2", "\nrow 1 2 junk", "damaged");
    refused_after("cmaes 1", "cmaes 9", "optimiser state");
}

static void test_trailing_text_and_a_foreign_objective_are_refused(void **state)
{
    (void)state;
    save();
    size_t len;
    char *buf = slurp(&len);
    char *body = malloc(len + 32);
    memcpy(body, buf, len - 15);
    memcpy(body + len - 15, "extra\n", 6);
    put_signed(body, len - 15 + 6);
    char err[600];
    assert_non_null(strstr(load(err, sizeof err), "more after its end"));
    free(body);
    free(buf);
    save();
    tune_objective other = obj;
    other.bounds.penalty = 5000; /* the cost would differ: not the same run */
    const uint32_t fp = want.fingerprint;
    want.fingerprint = tune_fingerprint(&space, &other);
    assert_true(want.fingerprint != fp);
    assert_non_null(strstr(load(err, sizeof err), "written for another"));
    want.fingerprint = fp;
    tune_objective split = obj; /* the flag on its own (a set already per leg splits to itself) */
    split.moves.split_legs = !obj.moves.split_legs;
    assert_true(tune_fingerprint(&space, &split) != fp);
    tune_objective ff_steps = obj; /* the feed-forward steps count where the set has patterns */
    ff_steps.steps.feedforward_peak *= 2;
    assert_true(tune_fingerprint(&space, &ff_steps) == fp); /* none here: older states resume */
    static tune_space with_ff;
    with_ff = space;
    walker_model wk;
    walker_default_model(&wk);
    assert_true(walker_params_add_feedforward(&with_ff.walker, &wk, err, sizeof err) > 0);
    assert_true(tune_fingerprint(&with_ff, &obj) != fp); /* the set itself differs */
    assert_true(tune_fingerprint(&with_ff, &ff_steps) != /* and so do the steps, with patterns */
                tune_fingerprint(&with_ff, &obj));
    want.generations = st.generations + 5; /* round 1 of the state ran the old count */
    assert_non_null(strstr(load(err, sizeof err), "another number of generations"));
    want.generations = st.generations;
    assert_string_equal(load(err, sizeof err), "loaded");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_what_is_saved_loads_back_exactly),
        cmocka_unit_test(test_a_state_above_the_limit_is_not_written),
        cmocka_unit_test(test_a_state_cut_short_or_changed_is_refused),
        cmocka_unit_test(test_each_bad_content_is_refused_for_its_reason),
        cmocka_unit_test(test_trailing_text_and_a_foreign_objective_are_refused),
    };
    return cmocka_run_group_tests(tests, set_up, tear_down);
}
