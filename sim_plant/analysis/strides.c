/* SPDX-License-Identifier: Apache-2.0 */
#include "sim_plant/analysis/strides.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define RAD_PER_DEG (M_PI / 180.0)

int strides_init(strides *s)
{
    memset(s, 0, sizeof *s);
    s->last_cycle = NAN;
    s->rows = malloc(STRIDES_ROWS_MAX * sizeof *s->rows);
    return s->rows ? 0 : -1;
}

void strides_free(strides *s)
{
    free(s->rows);
    s->rows = NULL;
}

static void measure_add(stride_measure *m, double v)
{
    if (!isfinite(v))
        return;
    m->sum += v;
    m->sumsq += v * v;
    m->n++;
}

static double sample_value(const stride_sample *r, stride_curve c)
{
    switch (c) {
    case STRIDE_TORQUE_CMD:
        return r->torque_cmd_nm;
    case STRIDE_TORQUE_JOINT:
        return r->torque_joint_nm;
    case STRIDE_ANGLE:
        return r->angle_deg;
    default:
        return (double)r->torque_joint_nm * r->velocity_rad_s;
    }
}

/* The stride's rows resampled at STRIDES_BINS points from its first row's
 * time over duration T (linear interpolation). */
static void add_curves(strides *s, double T)
{
    const stride_sample *r = s->rows;
    int j = 0;
    for (int k = 0; k < STRIDES_BINS; k++) {
        const double t = r[0].t_s + T * k / (STRIDES_BINS - 1);
        while (j + 2 < s->nrows && r[j + 1].t_s <= t)
            j++;
        const double dt = r[j + 1].t_s - r[j].t_s;
        const double u = dt > 0 ? fmin(1.0, fmax(0.0, (t - r[j].t_s) / dt)) : 0.0;
        for (int c = 0; c < STRIDE_NCURVES; c++) {
            const double v = sample_value(&r[j], c) * (1 - u) + sample_value(&r[j + 1], c) * u;
            s->curve[c].sum[k] += v;
            s->curve[c].sumsq[k] += v * v;
        }
    }
}

static double toe_off_pct(const strides *s, double T)
{
    double peak = 0;
    for (int i = 0; i < s->nrows; i++)
        peak = fmax(peak, s->rows[i].load_n);
    for (int i = 0; i < s->nrows; i++) {
        const double u = (s->rows[i].t_s - s->rows[0].t_s) / T;
        if (u > STRIDES_TOE_OFF_AFTER && s->rows[i].load_n < STRIDES_TOE_OFF_LOAD * peak)
            return 100.0 * u;
    }
    return NAN;
}

static void add_measures(strides *s, double T)
{
    double peak_tau = -INFINITY, peak_p = 0, pos = 0, neg = 0, lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i < s->nrows; i++) {
        const stride_sample *r = &s->rows[i];
        const double p = sample_value(r, STRIDE_POWER);
        const double dt = i + 1 < s->nrows ? s->rows[i + 1].t_s - r->t_s : 0.0;
        peak_tau = fmax(peak_tau, r->torque_joint_nm);
        peak_p = fmax(peak_p, p);
        pos += fmax(p, 0.0) * dt;
        neg += fmin(p, 0.0) * dt;
        lo = fmin(lo, r->angle_deg);
        hi = fmax(hi, r->angle_deg);
    }
    const double v[STRIDE_NMEASURES] = {T, peak_tau, peak_p, pos, neg, hi - lo, toe_off_pct(s, T)};
    for (int m = 0; m < STRIDE_NMEASURES; m++)
        measure_add(&s->measure[m], v[m]);
}

static void end_stride(strides *s, double t_end_s)
{
    const double T = s->nrows > 0 ? t_end_s - s->rows[0].t_s : 0.0;
    if (!s->clean || s->nrows < 2 || T < STRIDES_MIN_S || T > STRIDES_MAX_S) {
        s->rejected++;
        return;
    }
    add_curves(s, T);
    add_measures(s, T);
    s->strides++;
}

static bool row_clean(const run_row *row, const stride_sample *x)
{
    return row->state == FW_ACTIVE && row->faults[0] == '\0' && isfinite(x->torque_cmd_nm) &&
           isfinite(x->torque_joint_nm) && isfinite(x->angle_deg) && isfinite(x->velocity_rad_s) &&
           isfinite(x->load_n);
}

void strides_add(strides *s, const run_row *row)
{
    const double *v = row->v;
    const double joint =
        isnan(v[RUN_TORQUE_DELIVERED_NM]) ? v[RUN_TORQUE_MEAS_NM] : v[RUN_TORQUE_DELIVERED_NM];
    const stride_sample x = {v[RUN_T_S],
                             (float)v[RUN_TORQUE_CMD_NM],
                             (float)joint,
                             (float)v[RUN_ANGLE_DEG],
                             (float)(v[RUN_VELOCITY_DEG_S] * RAD_PER_DEG),
                             (float)v[RUN_LOAD_N]};
    if (!isnan(s->last_cycle) && !(v[RUN_CYCLE] == s->last_cycle + 1))
        s->clean = false; /* a row missing: the stride under way ends here or later */
    s->last_cycle = v[RUN_CYCLE];
    if (v[RUN_HEEL_STRIKE] == 1.0) {
        if (s->started)
            end_stride(s, v[RUN_T_S]);
        s->started = true;
        s->clean = true;
        s->nrows = 0;
    }
    if (!s->started)
        return;
    if (s->nrows == STRIDES_ROWS_MAX) {
        s->clean = false;
        return;
    }
    s->clean = s->clean && row_clean(row, &x);
    s->rows[s->nrows++] = x;
}

static void mean_sd(double sum, double sumsq, int n, double *mean, double *sd)
{
    *mean = n > 0 ? sum / n : NAN;
    *sd = n > 1 ? sqrt(fmax(0.0, (sumsq - sum * sum / n) / (n - 1))) : (n == 1 ? 0.0 : NAN);
}

void strides_curve(const strides *s, stride_curve c, double *mean, double *sd)
{
    for (int k = 0; k < STRIDES_BINS; k++)
        mean_sd(s->curve[c].sum[k], s->curve[c].sumsq[k], s->strides, &mean[k], &sd[k]);
}

void strides_measure(const strides *s, stride_measure_id m, double *mean, double *sd)
{
    mean_sd(s->measure[m].sum, s->measure[m].sumsq, s->measure[m].n, mean, sd);
}

const char *strides_measure_name(stride_measure_id m)
{
    static const char *const names[STRIDE_NMEASURES] = {
        [STRIDE_TIME_S] = "stride time (s)",
        [STRIDE_PEAK_TORQUE_NM] = "peak plantarflexion torque (N*m)",
        [STRIDE_PEAK_POWER_W] = "peak power (W)",
        [STRIDE_POSITIVE_WORK_J] = "positive work per stride (J)",
        [STRIDE_NEGATIVE_WORK_J] = "negative work per stride (J)",
        [STRIDE_ROM_DEG] = "range of motion (deg)",
        [STRIDE_TOE_OFF_PCT] = "toe-off (% of stride)",
    };
    return m < STRIDE_NMEASURES ? names[m] : "?";
}
