/* SPDX-License-Identifier: Apache-2.0 */
/*
 * Strides of a telemetry log, fed one row at a time: a stride runs from one
 * heel strike the firmware detected to the next. A stride counts when every
 * row of it is ACTIVE with no fault latched, no row is missing (the cycle
 * numbers follow one another up to the next heel strike: a telemetry row
 * the device lost may be a heel strike, and two strides would pass for one)
 * and it lasts STRIDES_MIN_S to STRIDES_MAX_S; the others are counted as
 * rejected. Each counted stride is
 * resampled onto STRIDES_BINS points over its own duration (0..100 % from
 * heel strike to heel strike: the gait cycle as measured, not the
 * firmware's phase estimate) and added to the mean and SD of
 *   torque_cmd   the torque commanded, N*m
 *   torque_joint the torque at the joint: delivered (SIL) or the drive's
 *                estimate (hardware), N*m
 *   angle        the joint angle, plantarflexion +, deg
 *   power        torque_joint * velocity, W (positive: the ankle gives energy)
 * and to the per-stride measures. Memory is bounded: one stride's rows
 * (STRIDES_ROWS_MAX; a longer stride is rejected).
 */
#ifndef SIM_PLANT_ANALYSIS_STRIDES_H
#define SIM_PLANT_ANALYSIS_STRIDES_H

#include <stdbool.h>

#include "sim_plant/analysis/run_log.h"

#define STRIDES_BINS     101
#define STRIDES_MIN_S    0.5
#define STRIDES_MAX_S    2.5
#define STRIDES_ROWS_MAX 25000 /* 2.5 s at 10 kHz */
/* Toe-off: the first row after STRIDES_TOE_OFF_AFTER of the stride whose
 * load is below STRIDES_TOE_OFF_LOAD of the stride's peak load. */
#define STRIDES_TOE_OFF_AFTER 0.2
#define STRIDES_TOE_OFF_LOAD  0.05

typedef enum {
    STRIDE_TORQUE_CMD,
    STRIDE_TORQUE_JOINT,
    STRIDE_ANGLE,
    STRIDE_POWER,
    STRIDE_NCURVES
} stride_curve;

typedef struct {
    double sum[STRIDES_BINS], sumsq[STRIDES_BINS];
} stride_bins;

/* A per-stride measure's running sums. */
typedef struct {
    double sum, sumsq;
    int n;
} stride_measure;

typedef enum {
    STRIDE_TIME_S,
    STRIDE_PEAK_TORQUE_NM,  /* the largest plantarflexion torque at the joint */
    STRIDE_PEAK_POWER_W,    /* the largest positive power */
    STRIDE_POSITIVE_WORK_J, /* the integral of the positive power */
    STRIDE_NEGATIVE_WORK_J, /* of the negative power (a negative number) */
    STRIDE_ROM_DEG,         /* the angle's range of motion */
    STRIDE_TOE_OFF_PCT,     /* where the load left the foot, % of the stride */
    STRIDE_NMEASURES
} stride_measure_id;

typedef struct {
    double t_s; /* a float would lose the millisecond after a few hours */
    float torque_cmd_nm, torque_joint_nm, angle_deg, velocity_rad_s, load_n;
} stride_sample;

typedef struct {
    stride_bins curve[STRIDE_NCURVES];
    stride_measure measure[STRIDE_NMEASURES];
    int strides;  /* counted */
    int rejected; /* heel strike to heel strike, but not counted */
    /* the stride under way */
    stride_sample *rows; /* STRIDES_ROWS_MAX of them */
    int nrows;
    bool started, clean;
    double last_cycle; /* of the previous row; NaN before the first */
} strides;

/* 0, or -1 when out of memory. */
int strides_init(strides *s);
void strides_free(strides *s);

/* One row of the log, in order. */
void strides_add(strides *s, const run_row *row);

/* Mean and SD of a curve at each bin (NaN without a stride). */
void strides_curve(const strides *s, stride_curve c, double *mean, double *sd);

/* Mean and SD of a measure (NaN without a value; SD 0 for one). */
void strides_measure(const strides *s, stride_measure_id m, double *mean, double *sd);

const char *strides_measure_name(stride_measure_id m); /* with its unit */

#endif
