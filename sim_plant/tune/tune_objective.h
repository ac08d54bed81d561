/* SPDX-License-Identifier: Apache-2.0 */
/*
 * What ankle-tune minimises, read from a YAML objective file (schema and the
 * shipped files: profiles/objectives/README.md).
 *
 * The cost of one candidate (a profile and a walker parameter set, run in the
 * SIL for evaluation_s) is
 * with a measured gait (walked to the end, at least two strides)
 *   sum over terms t of weight[t] * term t        (the study's Eq. 1 terms that
 *                                                  the walker measures)
 * + sum over the condition terms c of w_c * term c, with w_c chosen once, at
 *   the base point, as share_c * (base cost) / (term c at the base): the
 *   study's "20 % of POW's cost"
 * + penalty * (relative excess over each bound);
 * (each term over the objective's cases together: tune_measures_combine)
 * without one: 1000 + fall * (1 - walked fraction) + weight[speed] * speed
 * error + the penalties, above any walking candidate.
 *
 * The loader is strict like the profile loader (firmware/host/strict_yaml.h):
 * unknown, duplicate or missing keys, numbers out of range and wrong types
 * are errors as FILE:LINE:COL. No checksum trailer: an objective is a
 * researcher's file, not something the device loads.
 */
#ifndef SIM_PLANT_TUNE_TUNE_OBJECTIVE_H
#define SIM_PLANT_TUNE_TUNE_OBJECTIVE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "firmware/host/strict_yaml.h"

#define TUNE_OBJECTIVE_FORMAT    1
#define TUNE_OBJECTIVE_MAX_BYTES (16 * 1024)
#define TUNE_NAME_LEN            32
#define TUNE_DESC_LEN            160
#define TUNE_MAX_CONDITIONS      4
#define TUNE_MAX_SEEDS           16
#define TUNE_MAX_CASES           4
#define TUNE_MAX_VALIDATION      8

/* The measured terms, in the file's names (tune_term_name). */
typedef enum {
    TUNE_T_KINEMATICS,    /* kinematics RMSE vs Bovi 2011, deg */
    TUNE_T_GRF,           /* ground reaction force RMSE vs Bovi 2011, body weights */
    TUNE_T_METABOLIC,     /* metabolic cost of transport, J/(kg m), Wang 2012 */
    TUNE_T_SPEED,         /* |walking speed - speed_m_s|, m/s */
    TUNE_T_KNEE_INTACT,   /* intact knee contact force peak, body weights */
    TUNE_T_KNEE_RESIDUAL, /* residual knee contact force peak, body weights */
    TUNE_T_WBAM,          /* |WBAM range difference| between the halves of the stride */
    TUNE_T_TRACKING,      /* Eq. 1's tracking: SD-normalised squared error (patient_tracking) */
    TUNE_T_TILT,          /* Eq. 1's posture: mean |pelvis tilt| from upright, deg */
    TUNE_T_PERIODICITY,   /* stride-to-stride: the stride durations' SD over their mean, % */
    TUNE_TERMS
} tune_term;

const char *tune_term_name(tune_term t);

typedef struct {
    tune_term term;
    double share; /* of the base cost, at the base point */
} tune_condition;

/* Which profile and walker numbers move (the rest stay as in the base). */
typedef struct {
    bool timing;      /* every pattern's start, rise and fall */
    bool peaks;       /* every pattern's peak */
    bool pd;          /* every walking PD segment's kp, kd and theta_ref */
    bool walker;      /* the walker's tunable parameters (walker_params_vector) */
    bool split_legs;  /* each reflex both legs share becomes one per leg before the search
                         (walker_params_split_legs), so the legs are tuned apart */
    bool feedforward; /* a feed-forward excitation with peak 0 for every muscle that has none
                         yet, before the search (walker_params_add_feedforward) */
} tune_moves;

/* The optimiser's search scale of each kind of number (one sigma). */
typedef struct {
    double timing_pct;                /* start, rise, fall, in % of the stride */
    double peak_fraction;             /* of |peak|, plus 1 % of the torque limit */
    double pd_fraction;               /* of kp, kd; theta_ref by pd_fraction rad */
    double walker_fraction;           /* of |value|, plus 0.01 (ankle-walkopt's --std-factor) */
    double feedforward_timing_cycles; /* a feed-forward excitation's start, rise, fall (cycles) */
    double feedforward_peak;          /* and its peak (excitation): both absolute, since a
                                         pattern's peak starts at 0 (ankle-walkopt's
                                         --ff-timing-step, --ff-peak-step) */
} tune_steps;

/* Limits on the run, each a penalty above it (0: no bound). */
typedef struct {
    double peak_torque_nm;            /* the delivered peak, mean over strides */
    double max_net_work_j_per_stride; /* the ankle's net work; +inf: no bound */
    double min_net_work_j_per_stride; /* -inf: no bound */
    double rate_clipped_fraction;     /* of the cycles the rate limit clipped */
    double penalty;                   /* cost per unit of relative excess */
} tune_bounds;

typedef struct {
    uint64_t seed;    /* the first seed; the protocol uses seed .. seed + seeds - 1 */
    int seeds;        /* in parallel (the protocol) */
    int generations;  /* per seed and round */
    int population;   /* 0: CMA-ES's default */
    double sigma;     /* initial step, in units of the steps above */
    int rounds;       /* the protocol's most rounds */
    double tolerance; /* relative: a round that improves less ends the protocol */
} tune_optimiser;

/* A condition every candidate walks in (the objective's `cases`); a
 * candidate's measures are those of all its cases together
 * (tune_measures_combine): a point that walks well in one only is no optimum. */
typedef struct {
    double init_speed_m_s; /* the walker's starting speed; 0: the model's */
    double push_off_scale; /* the profile's push-off peaks times this (1: as tuned) */
} tune_case;

typedef struct {
    char name[TUNE_NAME_LEN];
    char description[TUNE_DESC_LEN];
    double speed_m_s;    /* the target speed */
    double evaluation_s; /* simulated time per candidate */
    double fall;         /* weight of the fallen fraction */
    double weight[TUNE_TERMS];
    tune_condition condition[TUNE_MAX_CONDITIONS];
    int n_conditions;
    tune_moves moves;
    tune_steps steps;
    tune_bounds bounds;
    tune_optimiser opt;
    tune_case cases[TUNE_MAX_CASES];
    int n_cases; /* 1.. (default: one, the model's start at the profile as tuned) */
    /* Cases the search never sees: after the run, the base and each seed's best
     * pair walk in each (ankle-tune's validation.csv), so a change that only
     * fits the trajectories it was tuned on shows. Not part of the search: a
     * state resumes whatever they are. Default: starts at 1.1 and 1.2 m/s, push-off
     * times 0.95 and 1.05; `validation: []` none. */
    tune_case validation[TUNE_MAX_VALIDATION];
    int n_validation;
} tune_objective;

/* The defaults of every optional key (profiles/objectives/README.md). */
void tune_objective_default(tune_objective *o);

/* Load a regular file of at most TUNE_OBJECTIVE_MAX_BYTES; 0, or -1 with err
 * (FILE:LINE:COL when it is about a node). *o is written only on success. */
int tune_objective_load(const char *path, tune_objective *o, sy_error *err);
int tune_objective_load_buffer(const char *name, const char *buf, size_t len, tune_objective *o,
                               sy_error *err);

#endif
