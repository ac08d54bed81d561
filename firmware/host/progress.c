/* SPDX-License-Identifier: Apache-2.0 */
#include "firmware/host/progress.h"

#include <stdio.h>
#include <time.h>
#include <unistd.h>

static double wall_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

void progress_begin(progress *p, const char *what, const char *unit, double total, bool on)
{
    *p = (progress){.what = what, .unit = unit, .total = total, .on = on && isatty(STDERR_FILENO)};
    if (p->on)
        p->t0_s = p->last_s = wall_s();
}

void progress_update(progress *p, double done)
{
    if (!p->on)
        return;
    const double now = wall_s();
    if (now - p->t0_s < PROGRESS_AFTER_S || now - p->last_s < PROGRESS_EVERY_S)
        return;
    p->last_s = now;
    p->shown = true;
    if (p->total > 0)
        fprintf(stderr, "\r%s: %.1f of %.1f %s (%.0f %%), %.0f s\033[K", p->what, done, p->total,
                p->unit, 100.0 * done / p->total, now - p->t0_s);
    else
        fprintf(stderr, "\r%s: %.1f %s, %.0f s\033[K", p->what, done, p->unit, now - p->t0_s);
}

void progress_end(progress *p)
{
    if (p->shown)
        fputs("\r\033[K", stderr);
    p->shown = false;
}
