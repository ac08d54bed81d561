/* SPDX-License-Identifier: Apache-2.0 */
/* The worker pool: the same results whatever the number of jobs, a rank's
 * share only, and a worker that dies leaves zeros and says so. */
#include <signal.h>
#include <string.h>
#include <unistd.h>

#include "sim_plant/optim/pool.h"
#include "tests/test_util.h"

typedef struct {
    double v;
    int i;
    pid_t pid;
} item;

static void square(void *ctx, int i, void *out)
{
    const double *x = ctx;
    item *it = out;
    it->v = x[i] * x[i];
    it->i = i + 1;
    it->pid = getpid();
}

#define N 37

static void test_any_number_of_jobs_gives_the_same_results(void **state)
{
    (void)state;
    double x[N];
    for (int i = 0; i < N; i++)
        x[i] = 0.5 * i - 3.0;
    item one[N], many[N];
    assert_int_equal(pool_run(1, 0, 1, N, sizeof(item), square, x, one), 0);
    for (int jobs = 2; jobs <= 5; jobs++) {
        memset(many, 0x77, sizeof many);
        assert_int_equal(pool_run(jobs, 0, 1, N, sizeof(item), square, x, many), 0);
        for (int i = 0; i < N; i++) {
            assert_true(many[i].v == one[i].v);
            assert_int_equal(many[i].i, i + 1);
            assert_true(many[i].pid != getpid()); /* in a worker */
        }
    }
}

static void test_a_share_leaves_the_others_untouched(void **state)
{
    (void)state;
    double x[N];
    for (int i = 0; i < N; i++)
        x[i] = i;
    item r[N];
    memset(r, 0x77, sizeof r);
    assert_int_equal(pool_run(2, 1, 3, N, sizeof(item), square, x, r), 0);
    for (int i = 0; i < N; i++)
        if (i % 3 == 1)
            assert_int_equal(r[i].i, i + 1);
        else
            assert_int_equal(r[i].i, 0x77777777); /* not this share's: untouched */
}

static void die_at_seven(void *ctx, int i, void *out)
{
    if (i == 7)
        raise(SIGKILL);
    square(ctx, i, out);
}

static void test_a_dead_worker_leaves_zeros(void **state)
{
    (void)state;
    double x[N] = {0};
    item r[N];
    memset(r, 0x77, sizeof r);
    assert_int_equal(pool_run(3, 0, 1, N, sizeof(item), die_at_seven, x, r), -1);
    assert_int_equal(r[7].i, 0);
    assert_int_equal(r[8].i, 9); /* another worker's */
    for (int i = 7; i < N; i += 3)
        assert_int_equal(r[i].i, 0); /* the dead worker's from 7 on */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_any_number_of_jobs_gives_the_same_results),
        cmocka_unit_test(test_a_share_leaves_the_others_untouched),
        cmocka_unit_test(test_a_dead_worker_leaves_zeros),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
