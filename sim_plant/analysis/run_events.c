/* SPDX-License-Identifier: Apache-2.0 */
#include "sim_plant/analysis/run_events.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int run_events_init(run_events *e, double fall_t_s)
{
    memset(e, 0, sizeof *e);
    e->fall_t_s = fall_t_s;
    e->ring = malloc(EVENTS_ROWS_MAX * sizeof *e->ring);
    return e->ring ? 0 : -1;
}

void run_events_free(run_events *e)
{
    for (int i = 0; i < e->kept; i++)
        free(e->ev[i].rows);
    free(e->ring);
    memset(e, 0, sizeof *e);
}

static void append(run_event *ev, const event_sample *x)
{
    if (x->t_s > ev->t_s + EVENTS_POST_S) { /* after a gap in time it may be far beyond */
        ev->open = false;
        return;
    }
    if (ev->nrows < EVENTS_ROWS_MAX)
        ev->rows[ev->nrows++] = *x;
    if (ev->nrows == EVENTS_ROWS_MAX)
        ev->open = false;
}

/* A new event at x, with the ring's rows since EVENTS_PRE_S before it. */
static void begin(run_events *e, event_kind kind, const char *what, const event_sample *x)
{
    e->seen++;
    if (e->kept == EVENTS_MAX)
        return;
    run_event *ev = &e->ev[e->kept];
    *ev = (run_event){.kind = kind, .t_s = x->t_s, .open = true};
    if (!(ev->rows = malloc(EVENTS_ROWS_MAX * sizeof *ev->rows)))
        return;
    e->kept++;
    snprintf(ev->what, sizeof ev->what, "%s", what);
    for (int i = 0; i < e->ring_count; i++) {
        const int k = (e->ring_next - e->ring_count + i + EVENTS_ROWS_MAX) % EVENTS_ROWS_MAX;
        if (e->ring[k].t_s >= x->t_s - EVENTS_PRE_S)
            ev->rows[ev->nrows++] = e->ring[k];
    }
}

void run_events_expect(run_events *e, double t_s, const char *what)
{
    if (e->n_expect == EVENTS_EXPECT_MAX || !isfinite(t_s))
        return;
    int i = e->n_expect++;
    for (; i > 0 && e->expect_t_s[i - 1] > t_s; i--) { /* kept in time order */
        e->expect_t_s[i] = e->expect_t_s[i - 1];
        memcpy(e->expect_what[i], e->expect_what[i - 1], sizeof e->expect_what[i]);
    }
    e->expect_t_s[i] = t_s;
    snprintf(e->expect_what[i], sizeof e->expect_what[i], "%s", what);
}

void run_events_add(run_events *e, const run_row *row)
{
    const double *v = row->v;
    const double joint =
        isnan(v[RUN_TORQUE_DELIVERED_NM]) ? v[RUN_TORQUE_MEAS_NM] : v[RUN_TORQUE_DELIVERED_NM];
    const event_sample x = {v[RUN_T_S], (float)v[RUN_TORQUE_CMD_NM], (float)joint,
                            (float)v[RUN_ANGLE_DEG], row->state};
    const bool faulted = row->faults[0] != '\0';
    if (faulted && !e->was_faulted) {
        e->faults_seen++;
        begin(e, EVENT_FAULT, row->faults, &x);
    }
    while (e->expect_taken < e->n_expect && v[RUN_T_S] >= e->expect_t_s[e->expect_taken]) {
        begin(e, EVENT_INJECTED, e->expect_what[e->expect_taken], &x);
        e->expect_taken++;
    }
    e->was_faulted = faulted;
    if (!e->fall_taken && v[RUN_T_S] >= e->fall_t_s) {
        e->fall_taken = true;
        begin(e, EVENT_FALL, "fall", &x);
    }
    for (int i = 0; i < e->kept; i++)
        if (e->ev[i].open)
            append(&e->ev[i], &x);
    e->ring[e->ring_next] = x;
    e->ring_next = (e->ring_next + 1) % EVENTS_ROWS_MAX;
    if (e->ring_count < EVENTS_ROWS_MAX)
        e->ring_count++;
}
