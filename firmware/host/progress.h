/* SPDX-License-Identifier: Apache-2.0 */
/*
 * A progress line for runs longer than a few seconds, on stderr and only
 * when stderr is a terminal (a log file or a pipe gets nothing): after
 * PROGRESS_AFTER_S of wall time, at most every PROGRESS_EVERY_S, one line
 * rewritten in place ("\r"), erased at the end. The wall clock is read only
 * here; the caller says how far it is in its own unit.
 */
#ifndef FIRMWARE_HOST_PROGRESS_H
#define FIRMWARE_HOST_PROGRESS_H

#include <stdbool.h>

#define PROGRESS_AFTER_S 2.0
#define PROGRESS_EVERY_S 0.5

typedef struct {
    const char *what, *unit; /* "ankle-sil", "s simulated" */
    double total;            /* in the caller's unit; 0: unknown */
    double t0_s, last_s;     /* wall clock */
    bool on, shown;
} progress;

/* on: false to keep it quiet whatever stderr is. */
void progress_begin(progress *p, const char *what, const char *unit, double total, bool on);
void progress_update(progress *p, double done);
void progress_end(progress *p);

#endif
