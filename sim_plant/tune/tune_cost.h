/* SPDX-License-Identifier: Apache-2.0 */
/*
 * The cost of one SIL run under an objective (tune_objective.h gives the
 * formula): first the run's measures, then their weighted sum. Pure
 * functions of their arguments.
 */
#ifndef SIM_PLANT_TUNE_TUNE_COST_H
#define SIM_PLANT_TUNE_TUNE_COST_H

#include <stdbool.h>

#include "sim_plant/tune/tune_objective.h"
#include "sim_plant/sil/sil.h"

typedef struct {
    bool ran;               /* the SIL run ended with a result */
    bool gait;              /* walked to the end with at least two measured strides */
    double walked_fraction; /* of the walker's time */
    double term[TUNE_TERMS];
    double peak_torque_nm, net_work_j_per_stride, rate_clipped_fraction;
    double net_work_least_j_per_stride, net_work_most_j_per_stride; /* over the cases */
    double walking_speed_m_s;
    /* reported beside the terms (seeds.csv), not costed */
    double metabolic_net_j_per_kg_m; /* without the basal rate */
    double wbam_first_half, wbam_second_half;
    /* Uchida 2016's metabolic cost, with and without the basal rate */
    double metabolic_uchida2016_j_per_kg_m, metabolic_uchida2016_net_j_per_kg_m;
} tune_measures;

/* The measures of run r (ran: r holds a result) for an evaluation of duration_s. */
void tune_measure(const tune_objective *o, const sil_result *r, bool ran, double duration_s,
                  tune_measures *m);

/* One candidate's measures from its n runs (the objective's cases, each[0..n-1]):
 * it ran and walked only if every run did; the peak torque and the clipped
 * fraction are the largest and the net work's least and most are kept (the
 * bounds hold in every case); every other number is the mean (the speed
 * term is the mean distance from the target, not the mean speed's). n = 1
 * copies each[0]. */
void tune_measures_combine(const tune_measures *each, int n, tune_measures *out);

/* The condition weights w_c = share_c * base cost / term_c at the base
 * (0 where the base's term is not positive or the base did not walk). */
void tune_condition_weights(const tune_objective *o, const tune_measures *base,
                            double w[TUNE_MAX_CONDITIONS]);

/* The cost (lower is better; NaN when the run did not end with a result).
 * cond_w NULL: without the condition terms (the base cost). */
double tune_cost(const tune_objective *o, const double *cond_w, const tune_measures *m);

/* The sum of the bound penalties alone. */
double tune_penalty(const tune_objective *o, const tune_measures *m);

#endif
