/* SPDX-License-Identifier: Apache-2.0 */
/*
 * What ankle-tune leaves in its folder while it runs: the best profile and
 * walker set so far, each headed by its provenance, and the cost per
 * generation (progress.csv, and progress.svg at the end). Every file is
 * replaced atomically (firmware/host/file_replace.h): an interrupted run
 * leaves the last whole generation's files.
 */
#ifndef SIM_PLANT_TUNE_TUNE_OUTPUTS_H
#define SIM_PLANT_TUNE_TUNE_OUTPUTS_H

#include <stddef.h>

#include "control/profile.h"
#include "sim_plant/tune/tune_cost.h"
#include "sim_plant/tune/tune_objective.h"
#include "sim_plant/walker/walker_params.h"

/* Where a tuned profile comes from, and how it compares with its base. */
typedef struct {
    const char *objective, *profile, *walker; /* the paths as given */
    const tune_objective *obj;                /* with the command line's overrides */
    int lambda;                               /* candidates per seed and generation */
    int generations_done;
    double base_cost, best_cost;
    const tune_measures *base, *best;
    const double *cond_w; /* the condition weights (TUNE_MAX_CONDITIONS) */
    const char *point;    /* NULL: the best of the run; else which point best_cost and best
                             are ("seed 203's best of round 1") */
} tune_provenance;

/* DIR/profile.yaml: p named after the objective ("MC tuned"), its provenance in the
 * header, rendered and loaded back in memory first: a text the loader would
 * refuse or read differently is an error and never replaces the file.
 * 0, or -1 with the reason in err. */
int tune_save_profile(const char *dir, const prof_profile *p, const tune_provenance *pv,
                      float hw_torque_max_nm, char *err, size_t n);
/* DIR/walker.yaml. */
int tune_save_walker(const char *dir, const walker_params_set *w, const tune_provenance *pv,
                     char *err, size_t n);

/* DIR/seeds.csv: each seed's best point of the round (round is 0-based;
 * seed_values the seeds it ran with; costs and m, `seeds` of each), the
 * spread the statistics are taken over, then a row "best": the best point
 * of the whole run (best_cost, best). */
int tune_seeds_save(const char *dir, int round, int seeds, const uint64_t *seed_values,
                    const double *costs, const tune_measures *m, double best_cost,
                    const tune_measures *best, char *err, size_t n);

/* One run of a pair ("base", "best" or a seed's value) in one case. */
typedef struct {
    char pair[24];
    double init_speed_m_s, push_off_scale; /* as run: the speed the walker started at */
    double cost;                           /* NaN: not run */
    tune_measures m;
} tune_case_row;

/* "walked", "did-not-walk" (a fall, a fault or too few strides) or "not-run"
 * (the SIL refused it: a scaled profile the device would not load). */
const char *tune_case_outcome(const tune_measures *m);

/* DIR/NAME (ankle-tune's cases.csv and validation.csv): one line per row,
 * the measures in seeds.csv's columns after pair, init_speed_m_s,
 * push_off_scale and outcome. */
int tune_case_rows_save(const char *dir, const char *name, const tune_case_row *rows, int n_rows,
                        char *err, size_t n);

/* The cost per generation. */
typedef struct {
    int round, generation;
    double best_so_far, gen_best, gen_median, elapsed_s;
} tune_progress_row;

typedef struct {
    tune_progress_row *rows;
    int n, cap;
} tune_progress;

/* 0, or -1 without memory. */
int tune_progress_add(tune_progress *p, int round, int generation, double best_so_far,
                      double gen_best, double gen_median, double elapsed_s);
void tune_progress_free(tune_progress *p);
/* DIR/progress.csv; DIR/progress.svg (best so far and each generation's
 * best and median against the generation, rounds one after the other). */
int tune_progress_save(const tune_progress *p, const char *dir, char *err, size_t n);
int tune_progress_plot(const tune_progress *p, const char *title, const char *dir, char *err,
                       size_t n);

#endif
