/* SPDX-License-Identifier: Apache-2.0 */
/*
 * The moments of a telemetry log worth a closer look, fed one row at a time:
 * each fault (the first row with a fault latched after one without) and a
 * fall (its time given up front: the SIL's summary knows it). For each of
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

typedef enum { EVENT_FAULT, EVENT_FALL } event_kind;

typedef struct {
    double t_s;
    float torque_cmd_nm, torque_joint_nm, angle_deg;
    fw_mode state;
} event_sample;

typedef struct {
    event_kind kind;
    double t_s;
    char what[RUN_TEXT_MAX]; /* the fault names, or "fall" */
    event_sample *rows;
    int nrows;
    bool open; /* still taking rows after the event */
} run_event;

typedef struct {
    run_event ev[EVENTS_MAX];
    int kept, seen;
    event_sample *ring; /* the last EVENTS_ROWS_MAX rows */
    int ring_next, ring_count;
    double fall_t_s; /* NaN: none */
    bool was_faulted, fall_taken;
} run_events;

/* fall_t_s: when the walker fell, NaN when it did not. 0, or -1 out of memory. */
int run_events_init(run_events *e, double fall_t_s);
void run_events_free(run_events *e);
void run_events_add(run_events *e, const run_row *row);

#endif
