/* SPDX-License-Identifier: Apache-2.0 */
/*
 * Reading a telemetry CSV (firmware/host/telemetry.h): the log of a trial on
 * the device (ankle-fw --telemetry) or of a SIL run (ankle-sil --out
 * DIR/log.csv), one row at a time, so a trial of any length is read in
 * bounded memory. Columns are found by name in the header: the SIL's extra
 * columns are optional, every column of TELEMETRY_COLUMNS is required, and
 * columns it does not know are skipped. The format is this project's own
 * (numbers, state and fault names; never a quoted field), so a field is the
 * text between two commas; a line may end in CR LF.
 *
 * Every refusal names the place: "PATH:LINE: what" (a missing column, a
 * column named twice, a field that is not a number, a row with too few or too many fields, an
 * unknown state, time going backwards).
 */
#ifndef SIM_PLANT_ANALYSIS_RUN_LOG_H
#define SIM_PLANT_ANALYSIS_RUN_LOG_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "firmware/fw.h"

#define RUN_TEXT_MAX   256 /* the version, the source, a row's fault names */
#define RUN_FIELDS_MAX 64  /* columns in a header */

typedef enum {
    RUN_T_S,
    RUN_CYCLE,
    RUN_STATE,
    RUN_PHASE_PCT,
    RUN_WALKING,
    RUN_HEEL_STRIKE,
    RUN_ANGLE_DEG,
    RUN_VELOCITY_DEG_S,
    RUN_LOAD_N,
    RUN_TORQUE_FF_NM,
    RUN_TORQUE_PD_NM,
    RUN_TORQUE_CMD_NM,
    RUN_TORQUE_MEAS_NM,
    RUN_TEMP_C,
    RUN_FAULTS,
    RUN_PHASE_TRUE_PCT,      /* SIL only */
    RUN_TORQUE_DELIVERED_NM, /* SIL only */
    RUN_VGRF_N,              /* SIL only */
    RUN_NCOLUMNS
} run_column;

typedef struct {
    double v[RUN_NCOLUMNS]; /* the numbers; NaN for a column the log lacks */
    fw_mode state;
    char faults[RUN_TEXT_MAX]; /* latched fault names joined by '+', "" when none */
} run_row;

typedef struct {
    FILE *f;
    char path[RUN_TEXT_MAX];
    unsigned long line;
    char version[RUN_TEXT_MAX]; /* "unknown" when the first line has none */
    char source[RUN_TEXT_MAX];  /* the program and what it ran */
    double body_mass_kg;        /* ", body mass M kg" in the source; NaN without */
    bool sil;                   /* it has the SIL's columns */
    int field_of[RUN_NCOLUMNS]; /* the field index of each column, -1 when absent */
    int nfields;
    double last_t_s;
    bool unterminated;      /* the line just read had no end of line */
    unsigned long cut_line; /* a last row cut short (no end of line), left out; 0: none */
} run_reader;

/* The name of a column as the header spells it. */
const char *run_column_name(run_column c);

/* Open path and read its comment line and header. 0, or -1 with the reason
 * in err (nothing left open). */
int run_open(run_reader *r, const char *path, char *err, size_t n);

/* The next row: 1, 0 at the end of the file, -1 with "PATH:LINE: reason".
 * A last line without its end of line is a row whose write stopped (a full
 * disk, a crash, a power cut): it ends the file, its line in cut_line, so a
 * trial is read up to its last whole row. */
int run_next(run_reader *r, run_row *row, char *err, size_t n);

void run_close(run_reader *r);

#endif
