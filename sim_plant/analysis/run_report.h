/* SPDX-License-Identifier: Apache-2.0 */
/*
 * The comparison of runs that `ankle-report` draws: one SVG, and one
 * self-contained HTML page (the same SVG inline, the measures as a table, no
 * script, nothing fetched). Each run is a telemetry log (a trial on the
 * device, or a SIL run's log.csv) read through run_log, with its strides
 * (strides.h), its events (run_events.h) and, for a SIL run, the summary
 * ankle-sil wrote beside it (summary.json, read with jansson).
 *
 * Conventions, on every plot and in the table: plantarflexion positive
 * (angle, torque), power positive when the ankle gives energy, time in
 * seconds, the gait cycle from heel strike to heel strike in percent; the
 * able-bodied band is Bovi 2011 (mean +- 1 SD) scaled by the first run's body
 * mass, or per kilogram with per_kg. Each run's curve is its mean over n
 * strides with a +-1 SD band, n in the legend; its mean toe-off is a dashed
 * vertical line; the torque limit, when known, a dashed horizontal pair.
 * When the profile a run names (summary.json's "profile", or ", profile
 * PATH," in the log's first line) can be read, a fourth panel draws it as
 * the firmware commands it on the able-bodied path (patterns + PD,
 * profile_metrics.h, clamped to its limit).
 */
#ifndef SIM_PLANT_ANALYSIS_RUN_REPORT_H
#define SIM_PLANT_ANALYSIS_RUN_REPORT_H

#include <jansson.h>
#include <stdbool.h>
#include <stdio.h>

#include "control/profile.h"
#include "sim_plant/analysis/run_events.h"
#include "sim_plant/analysis/run_log.h"
#include "sim_plant/analysis/strides.h"

#define REPORT_RUNS_MAX 8

typedef struct {
    char label[RUN_TEXT_MAX];   /* how the run is named in the legend and the table */
    char path[RUN_TEXT_MAX];    /* the log read */
    char version[RUN_TEXT_MAX]; /* of the program that wrote it */
    char source[RUN_TEXT_MAX];
    double body_mass_kg; /* NaN: unknown */
    bool sil;
    unsigned long rows;
    unsigned long cut_line; /* a last row cut short and left out (run_log.h); 0: none */
    double duration_s;
    strides st;
    run_events ev;
    json_t *summary;  /* a SIL run's summary.json; NULL without */
    bool has_profile; /* the profile the run names could be read */
    prof_profile profile;
} report_run;

typedef struct {
    bool per_kg;            /* torque in N*m/kg and power in W/kg */
    double torque_limit_nm; /* drawn as +-limit; NaN: not drawn */
    const char *version;    /* of ankle-report */
} report_options;

/* Read path (a telemetry CSV) into run, with the summary (may be NULL: a
 * reference the run takes over). 0, or -1 with "PATH:LINE: why" in err. */
int report_read_run(report_run *run, const char *path, json_t *summary, char *err, size_t n);
void report_free_run(report_run *run);

/* Write the SVG or the HTML page of runs[0..n-1] to f. The caller checks
 * the stream where it closes it. -1 when a run cannot be drawn per kg
 * (no body mass), with the reason in err. */
int report_write_svg(FILE *f, const report_run *runs, int n, const report_options *o, char *err,
                     size_t errn);
int report_write_html(FILE *f, const report_run *runs, int n, const report_options *o, char *err,
                      size_t errn);

#endif
