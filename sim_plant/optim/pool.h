/* SPDX-License-Identifier: Apache-2.0 */
/*
 * Evaluating a population in forked worker processes: item i goes to worker
 * i % jobs, which writes its fixed-size result back through a pipe. The
 * results depend only on eval and its items, never on the number of jobs.
 * POSIX (fork, pipe); no threads, so an evaluation may use any library.
 */
#ifndef SIM_PLANT_OPTIM_POOL_H
#define SIM_PLANT_OPTIM_POOL_H

#include <stddef.h>

/* Writes the result of item i (size bytes) to out. */
typedef void (*pool_eval)(void *ctx, int i, void *out);

/* Items first, first + stride, ... below n, each result into
 * results + i * size: with jobs 1 in this process, else in min(jobs, items)
 * workers. 0, or -1 when a worker could not be started or died (its
 * results are then zero bytes: the caller's "no result"). */
int pool_run(int jobs, int first, int stride, int n, size_t size, pool_eval eval, void *ctx,
             void *results);

#endif
