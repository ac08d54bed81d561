/* SPDX-License-Identifier: Apache-2.0 */
/*
 * The moments of a telemetry log worth a closer look, fed one row at a time:
 * each fault (the first row with a fault latched after one without), a
 * fall, and what a SIL run injected (a profile swap, a silent drive: their
 * times given up front, from the run's summary). For each of
 * the first EVENTS_MAX the rows from EVENTS_PRE_S before to EVENTS_POST_S
 * after are kept (a ring of the last rows holds the part before); the rest
 * are only counted. Memory is bounded by EVENTS_ROWS_MAX rows per event.
 */
#ifndef SIM_PLANT_ANALYSIS_RUN_EVENTS_H
#define SIM_PLANT_ANALYSIS_RUN_EVENTS_H

#include <stdbool.h>

#include "sim_plant/analysis/run_log.h"

#define EVENTS_MAX      6
#define EVENTS_PRE_S    0.5
#define EVENTS_POST_S   1.0
#define EVENTS_ROWS_MAX 16384 /* 1.5 s at up to 10 kHz */

#define EVENTS_EXPECT_MAX 8 /* times given up front, besides the fall */

typedef enum { EVENT_FAULT, EVENT_FALL, EVENT_INJECTED } event_kind;

typedef struct {
    double t_s;
    float torque_cmd_nm, torque_joint_nm, angle_deg;
    fw_mode state;
} event_sample;

typedef struct {
    event_kind kind;
    double t_s;
    char what[RUN_TEXT_MAX]; /* the fault names, "fall", or what was injected */
    event_sample *rows;
    int nrows;
    bool open; /* still taking rows after the event */
} run_event;

typedef struct {
    run_event ev[EVENTS_MAX];
    int kept, seen, faults_seen;
    event_sample *ring; /* the last EVENTS_ROWS_MAX rows */
    int ring_next, ring_count;
    double fall_t_s; /* NaN: none */
    bool was_faulted, fall_taken;
    double expect_t_s[EVENTS_EXPECT_MAX];
    char expect_what[EVENTS_EXPECT_MAX][64];
    int n_expect, expect_taken; /* in time order: taken as the log reaches them */
} run_events;

/* fall_t_s: when the walker fell, NaN when it did not. 0, or -1 out of memory. */
int run_events_init(run_events *e, double fall_t_s);
void run_events_free(run_events *e);

/* An event at t_s (what: its name), before the first row; any order, at
 * most EVENTS_EXPECT_MAX (more are dropped). */
void run_events_expect(run_events *e, double t_s, const char *what);
void run_events_add(run_events *e, const run_row *row);

#endif
