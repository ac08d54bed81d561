/* SPDX-License-Identifier: Apache-2.0 */
/* Forked workers over a population. */
#include "sim_plant/optim/pool.h"

#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#define POOL_MAX_JOBS 256

/* Read exactly n bytes; 0, or -1 at an early end or an error. */
static int read_all(int fd, void *buf, size_t n)
{
    char *p = buf;
    while (n > 0) {
        const ssize_t k = read(fd, p, n);
        if (k <= 0)
            return -1;
        p += k, n -= (size_t)k;
    }
    return 0;
}

static int write_all(int fd, const void *buf, size_t n)
{
    const char *p = buf;
    while (n > 0) {
        const ssize_t k = write(fd, p, n);
        if (k <= 0)
            return -1;
        p += k, n -= (size_t)k;
    }
    return 0;
}

/* The worker: its items, in order, to fd; never returns. */
static void work(int fd, int from, int step, int n, size_t size, pool_eval eval, void *ctx,
                 char *scratch)
{
    for (int i = from; i < n; i += step) {
        memset(scratch, 0, size);
        eval(ctx, i, scratch);
        if (write_all(fd, scratch, size) != 0)
            _exit(1);
    }
    _exit(0);
}

int pool_run(int jobs, int first, int stride, int n, size_t size, pool_eval eval, void *ctx,
             void *results)
{
    char *res = results;
    int items = first < n ? (n - first + stride - 1) / stride : 0;
    if (jobs > items)
        jobs = items;
    if (jobs > POOL_MAX_JOBS)
        jobs = POOL_MAX_JOBS;
    for (int i = first; i < n; i += stride)
        memset(res + (size_t)i * size, 0, size);
    if (jobs <= 1) {
        for (int i = first; i < n; i += stride)
            eval(ctx, i, res + (size_t)i * size);
        return 0;
    }
    int fd[POOL_MAX_JOBS];
    pid_t pid[POOL_MAX_JOBS];
    int rc = 0, started = 0;
    for (; started < jobs; started++) {
        int p[2];
        if (pipe(p) != 0)
            break;
        pid[started] = fork();
        if (pid[started] < 0) {
            close(p[0]), close(p[1]);
            break;
        }
        if (pid[started] == 0) {
            close(p[0]);
            work(p[1], first + started * stride, jobs * stride, n, size, eval, ctx,
                 res + (size_t)(first + started * stride) * size);
        }
        close(p[1]);
        fd[started] = p[0];
    }
    if (started < jobs)
        rc = -1;
    for (int j = 0; j < started; j++) {
        for (int i = first + j * stride; i < n; i += jobs * stride)
            if (read_all(fd[j], res + (size_t)i * size, size) != 0) {
                memset(res + (size_t)i * size, 0, size);
                rc = -1;
            }
        close(fd[j]);
        int st;
        if (waitpid(pid[j], &st, 0) < 0 || !WIFEXITED(st) || WEXITSTATUS(st) != 0)
            rc = -1;
    }
    return rc;
}
