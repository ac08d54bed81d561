/* SPDX-License-Identifier: Apache-2.0 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tests/test_util.h"
#include "sim_plant/optim/cmaes.h"

static double sphere(const double *x, int n)
{
    double s = 0;
    for (int i = 0; i < n; i++)
        s += (x[i] - 1.0) * (x[i] - 1.0);
    return s;
}

static double rosenbrock(const double *x, int n)
{
    double s = 0;
    for (int i = 0; i + 1 < n; i++)
        s += 100 * (x[i + 1] - x[i] * x[i]) * (x[i + 1] - x[i] * x[i]) + (1 - x[i]) * (1 - x[i]);
    return s;
}

static double run(cmaes *c, double (*f)(const double *, int), int gens)
{
    const int n = cmaes_dim(c), lam = cmaes_lambda(c);
    double *pop = malloc(sizeof(double) * (size_t)(n * lam)),
           *cost = malloc(sizeof(double) * (size_t)lam);
    for (int g = 0; g < gens; g++) {
        cmaes_ask(c, pop);
        for (int k = 0; k < lam; k++)
            cost[k] = f(&pop[k * n], n);
        cmaes_tell(c, cost);
    }
    free(pop);
    free(cost);
    double best;
    cmaes_best(c, &best);
    return best;
}

static void test_sphere_converges(void **state)
{
    (void)state;
    double x0[10] = {0};
    cmaes *c = cmaes_new(10, x0, 0.5, 0, 1);
    assert_non_null(c);
    const double best = run(c, sphere, 400);
    assert_true(best < 1e-12);
    assert_near(cmaes_mean(c)[3], 1.0, 1e-5);
    cmaes_free(c);
}

static void test_rosenbrock_converges(void **state)
{
    (void)state;
    double x0[8] = {0};
    cmaes *c = cmaes_new(8, x0, 0.3, 0, 7);
    const double best = run(c, rosenbrock, 3000);
    if (!(best < 1e-8))
        fail_msg("rosenbrock best %g", best);
    const double *b = cmaes_best(c, NULL);
    for (int i = 0; i < 8; i++)
        assert_near(b[i], 1.0, 1e-3);
    cmaes_free(c);
}

static void test_same_seed_same_run_and_resume_is_exact(void **state)
{
    (void)state;
    double x0[6] = {3, -2, 0.5, 1, 0, -1};
    cmaes *a = cmaes_new(6, x0, 1.0, 12, 99), *b = cmaes_new(6, x0, 1.0, 12, 99);
    run(a, rosenbrock, 50);
    run(b, rosenbrock, 50);
    assert_memory_equal(cmaes_mean(a), cmaes_mean(b), 6 * sizeof(double));
    /* save after 50 generations, load, continue: identical to not stopping */
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    assert_int_equal(cmaes_save(b, f), 0);
    fclose(f);
    f = fmemopen(buf, len, "r");
    cmaes *r = cmaes_load(f);
    fclose(f);
    assert_non_null(r);
    run(a, rosenbrock, 60);
    run(r, rosenbrock, 60);
    assert_memory_equal(cmaes_mean(a), cmaes_mean(r), 6 * sizeof(double));
    assert_int_equal(cmaes_generation(r), 110);
    double ca, cr;
    cmaes_best(a, &ca);
    cmaes_best(r, &cr);
    assert_true(ca == cr);
    /* a different seed gives a different run */
    cmaes *d = cmaes_new(6, x0, 1.0, 12, 100);
    run(d, rosenbrock, 50);
    assert_memory_not_equal(cmaes_mean(d), cmaes_mean(b), 6 * sizeof(double));
    cmaes_free(a);
    cmaes_free(b);
    cmaes_free(r);
    cmaes_free(d);
    free(buf);
}

static void test_nan_costs_rank_last_and_bad_arguments(void **state)
{
    (void)state;
    double x0[2] = {0, 0};
    assert_null(cmaes_new(0, x0, 1, 0, 1));
    assert_null(cmaes_new(2, x0, 0, 0, 1));
    assert_null(cmaes_new(2, x0, 1, 1, 1));
    cmaes *c = cmaes_new(2, x0, 1, 6, 3);
    double pop[12], cost[6];
    for (int g = 0; g < 100; g++) {
        cmaes_ask(c, pop);
        for (int k = 0; k < 6; k++)
            cost[k] = pop[2 * k] > 2.0 ? NAN : sphere(&pop[2 * k], 2); /* a failed evaluation */
        cmaes_tell(c, cost);
    }
    double best;
    cmaes_best(c, &best);
    assert_true(best < 1e-6 && isfinite(best));
    const char garbage[] = "cmaes 2 1 1 1 1 1\n";
    FILE *f = fmemopen((void *)garbage, sizeof garbage - 1, "r");
    assert_null(cmaes_load(f));
    fclose(f);
    cmaes_free(c);
}

/* A state file is input: its sizes and numbers are checked before use. */
static void test_load_refuses_bad_sizes_and_numbers(void **state)
{
    (void)state;
    double x0[2] = {0.5, -0.5};
    cmaes *c = cmaes_new(2, x0, 0.3, 6, 3);
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    assert_int_equal(cmaes_save(c, f), 0);
    fclose(f);
    cmaes_free(c);
    f = fmemopen(buf, len, "r");
    c = cmaes_load(f);
    fclose(f);
    assert_non_null(c);
    cmaes_free(c);
    const char *body = strchr(buf, '\n') + 1;
    static const char *const heads[] = {
        "cmaes 1 2 2147483647 0 0 1\n", /* a population nothing could hold */
        "cmaes 1 2 10001 0 0 1\n",      /* above CMAES_MAX_LAMBDA */
        "cmaes 1 2000 2000 0 0 1\n",    /* fine sizes, but the vectors are missing */
        "cmaes 1 2 6 -1 0 1\n",         /* negative generation */
        "cmaes 1 2 6 3 4 1\n",          /* eigen decomposition from the future */
    };
    for (size_t i = 0; i < sizeof heads / sizeof heads[0]; i++) {
        char text[4096];
        snprintf(text, sizeof text, "%s%s", heads[i], body);
        f = fmemopen(text, strlen(text), "r");
        c = cmaes_load(f);
        fclose(f);
        if (c)
            fail_msg("accepted '%s'", heads[i]);
    }
    /* a non-finite or non-positive step size or axis length */
    static const char *const bad_lines[][2] = {
        {"sigma ", "sigma nan\n"}, {"sigma ", "sigma -0x1p+0\n"}, {"D ", "D 0x1p+0 -inf\n"},
        {"mean ", "mean nan 0\n"}, {"C ", "C inf 0 0 1\n"},
    };
    for (size_t i = 0; i < sizeof bad_lines / sizeof bad_lines[0]; i++) {
        char text[4096] = "";
        for (const char *line = buf; *line;) {
            const char *nl = strchr(line, '\n');
            const size_t n = nl ? (size_t)(nl - line) + 1 : strlen(line);
            if (strncmp(line, bad_lines[i][0], strlen(bad_lines[i][0])) == 0)
                strncat(text, bad_lines[i][1], sizeof text - strlen(text) - 1);
            else
                strncat(text, line, n < sizeof text - strlen(text) - 1 ? n : 0);
            line += n;
        }
        f = fmemopen(text, strlen(text), "r");
        c = cmaes_load(f);
        fclose(f);
        if (c)
            fail_msg("accepted '%s'", bad_lines[i][1]);
    }
    free(buf);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sphere_converges),
        cmocka_unit_test(test_rosenbrock_converges),
        cmocka_unit_test(test_same_seed_same_run_and_resume_is_exact),
        cmocka_unit_test(test_nan_costs_rank_last_and_bad_arguments),
        cmocka_unit_test(test_load_refuses_bad_sizes_and_numbers),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
