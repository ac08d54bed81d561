/* SPDX-License-Identifier: Apache-2.0 */
/* An objective's cost of a SIL run. */
#include "sim_plant/tune/tune_cost.h"

#include <math.h>
#include <string.h>

/* No measured gait (a fall, or fewer than two strides): above any walking
 * candidate, whose cost stays far below (its terms are a few tens, its
 * penalties bounded by the run's own measures). */
#define NO_GAIT_COST 1000.0

static double walked_fraction(const sil_result *r, double duration_s)
{
    const patient_result *p = &r->pt;
    const double walked = p->fell ? p->t_fell_s : p->sim_s;
    /* the walker starts once the prosthesis is active: its time is the run's minus that */
    const double t_total = fmax(duration_s - (r->sim_s - p->sim_s), 1e-3);
    return fmin(walked / t_total, 1.0);
}

void tune_measure(const tune_objective *o, const sil_result *r, bool ran, double duration_s,
                  tune_measures *m)
{
    memset(m, 0, sizeof *m);
    m->ran = ran && r->walker;
    if (!m->ran)
        return;
    const patient_result *p = &r->pt;
    const double walked = p->fell ? p->t_fell_s : p->sim_s;
    m->gait = !p->fell && p->strides_residual >= 2;
    m->walked_fraction = walked_fraction(r, duration_s);
    m->walking_speed_m_s = m->gait ? p->walking_speed_m_s : p->distance_m / fmax(walked, 0.1);
    m->term[TUNE_T_KINEMATICS] = p->kinematics_rmse_deg;
    m->term[TUNE_T_GRF] = p->grf_rmse_bw;
    m->term[TUNE_T_METABOLIC] = p->metabolic_cost_j_per_kg_m;
    m->term[TUNE_T_SPEED] = fabs(m->walking_speed_m_s - o->speed_m_s);
    m->term[TUNE_T_KNEE_INTACT] = p->knee_load_peak_bw_intact;
    m->term[TUNE_T_KNEE_RESIDUAL] = p->knee_load_peak_bw_residual;
    m->term[TUNE_T_WBAM] = fabs(p->wbam_range_difference);
    m->term[TUNE_T_TRACKING] = p->tracking.sd_normalised_error;
    m->term[TUNE_T_TILT] = p->pelvis_tilt_mean_abs_deg;
    m->term[TUNE_T_PERIODICITY] = 100.0 * p->stride_time_cv;
    m->metabolic_net_j_per_kg_m = p->metabolic_cost_net_j_per_kg_m;
    m->metabolic_uchida2016_j_per_kg_m = p->metabolic_cost_uchida2016_j_per_kg_m;
    m->metabolic_uchida2016_net_j_per_kg_m = p->metabolic_cost_uchida2016_net_j_per_kg_m;
    m->wbam_first_half = p->wbam_range_first_half;
    m->wbam_second_half = p->wbam_range_second_half;
    m->peak_torque_nm = r->peak_torque_nm;
    m->net_work_j_per_stride = r->net_work_j_per_stride;
    m->net_work_least_j_per_stride = m->net_work_most_j_per_stride = r->net_work_j_per_stride;
    m->rate_clipped_fraction =
        r->ticks ? (double)r->clip[SIL_CLIP_RATE].cycles / (double)r->ticks : 0.0;
}

void tune_measures_combine(const tune_measures *each, int n, tune_measures *out)
{
    *out = each[0];
    for (int k = 1; k < n; k++) {
        const tune_measures *m = &each[k];
        out->ran &= m->ran;
        out->gait &= m->gait;
        out->walked_fraction += m->walked_fraction;
        for (int t = 0; t < TUNE_TERMS; t++)
            out->term[t] += m->term[t];
        out->peak_torque_nm = fmax(out->peak_torque_nm, m->peak_torque_nm);
        out->rate_clipped_fraction = fmax(out->rate_clipped_fraction, m->rate_clipped_fraction);
        out->net_work_j_per_stride += m->net_work_j_per_stride;
        out->net_work_least_j_per_stride =
            fmin(out->net_work_least_j_per_stride, m->net_work_least_j_per_stride);
        out->net_work_most_j_per_stride =
            fmax(out->net_work_most_j_per_stride, m->net_work_most_j_per_stride);
        out->walking_speed_m_s += m->walking_speed_m_s;
        out->metabolic_net_j_per_kg_m += m->metabolic_net_j_per_kg_m;
        out->metabolic_uchida2016_j_per_kg_m += m->metabolic_uchida2016_j_per_kg_m;
        out->metabolic_uchida2016_net_j_per_kg_m += m->metabolic_uchida2016_net_j_per_kg_m;
        out->wbam_first_half += m->wbam_first_half;
        out->wbam_second_half += m->wbam_second_half;
    }
    if (n <= 1)
        return;
    out->walked_fraction /= n;
    for (int t = 0; t < TUNE_TERMS; t++)
        out->term[t] /= n;
    out->net_work_j_per_stride /= n;
    out->walking_speed_m_s /= n;
    out->metabolic_net_j_per_kg_m /= n;
    out->metabolic_uchida2016_j_per_kg_m /= n;
    out->metabolic_uchida2016_net_j_per_kg_m /= n;
    out->wbam_first_half /= n;
    out->wbam_second_half /= n;
}

/* How far v is beyond a bound, relative to the bound (at least 1 unit): 0 inside. */
static double above(double v, double hi)
{
    return v > hi ? (v - hi) / fmax(fabs(hi), 1.0) : 0.0;
}

static double below(double v, double lo)
{
    return v < lo ? (lo - v) / fmax(fabs(lo), 1.0) : 0.0;
}

double tune_penalty(const tune_objective *o, const tune_measures *m)
{
    const tune_bounds *b = &o->bounds;
    double e = 0.0;
    if (b->peak_torque_nm > 0.0)
        e += above(m->peak_torque_nm, b->peak_torque_nm);
    if (b->rate_clipped_fraction > 0.0)
        e += m->rate_clipped_fraction > b->rate_clipped_fraction
                 ? (m->rate_clipped_fraction - b->rate_clipped_fraction) / b->rate_clipped_fraction
                 : 0.0;
    e += above(m->net_work_most_j_per_stride, b->max_net_work_j_per_stride);  /* +inf: none */
    e += below(m->net_work_least_j_per_stride, b->min_net_work_j_per_stride); /* -inf: none */
    return b->penalty * e;
}

double tune_cost(const tune_objective *o, const double *cond_w, const tune_measures *m)
{
    if (!m->ran)
        return NAN;
    double cost = o->fall * (1.0 - m->walked_fraction) + tune_penalty(o, m);
    if (!m->gait)
        return cost + NO_GAIT_COST + o->weight[TUNE_T_SPEED] * m->term[TUNE_T_SPEED];
    for (int t = 0; t < TUNE_TERMS; t++)
        if (o->weight[t] != 0.0) /* a term not asked for cannot spoil the cost */
            cost += o->weight[t] * m->term[t];
    for (int c = 0; cond_w && c < o->n_conditions; c++)
        cost += cond_w[c] * m->term[o->condition[c].term];
    return isfinite(cost) ? cost : NAN;
}

void tune_condition_weights(const tune_objective *o, const tune_measures *base,
                            double w[TUNE_MAX_CONDITIONS])
{
    const double j = tune_cost(o, NULL, base);
    for (int c = 0; c < TUNE_MAX_CONDITIONS; c++) {
        const double t = c < o->n_conditions ? base->term[o->condition[c].term] : 0.0;
        w[c] = base->gait && isfinite(j) && t > 0.0 ? o->condition[c].share * j / t : 0.0;
    }
}
