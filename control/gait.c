/* SPDX-License-Identifier: Apache-2.0 */
#include "gait.h"

#include <math.h>
#include <stddef.h>

#include "timebase.h"

static bool nonneg_finite(float x)
{
    return isfinite(x) && x >= 0.0f;
}

bool gait_params_valid(const gait_params *p)
{
    const bool all_nonneg = nonneg_finite(p->load_on_n) && nonneg_finite(p->load_off_n) &&
                            nonneg_finite(p->debounce_s) && nonneg_finite(p->min_stride_s) &&
                            nonneg_finite(p->period_min_s) && nonneg_finite(p->period_max_s) &&
                            nonneg_finite(p->outlier_frac) && nonneg_finite(p->stop_factor);
    return all_nonneg && p->load_on_n > p->load_off_n && p->period_min_s > 0.0f &&
           p->period_max_s > p->period_min_s && p->outlier_frac > 0.0f && p->stop_factor > 1.0f &&
           p->walk_strides >= 1 && p->walk_strides <= GAIT_HISTORY;
}

/* Field by field: a struct literal would make the compiler call memset,
 * which a freestanding build does not have. */
void gait_init(gait_state *s)
{
    s->loaded = false;
    s->pending = false;
    s->have_strike = false;
    s->walking = false;
    s->stance = false;
    s->t_pending_us = 0;
    s->t_toe_off_us = 0;
    s->t_strike_us = 0;
    for (int i = 0; i < GAIT_HISTORY; i++)
        s->hist_s[i] = 0.0f;
    s->n_hist = 0;
    s->n_consecutive = 0;
    s->outlier_s = 0.0f;
    s->period_s = 0.0f;
    s->strikes = 0;
    s->outliers = 0;
}

static void restart_history(gait_state *s, float stride_s)
{
    s->hist_s[0] = stride_s;
    s->n_hist = 1;
    s->period_s = stride_s;
}

static void accept_stride(gait_state *s, float stride_s)
{
    if (s->n_hist < GAIT_HISTORY) {
        s->hist_s[s->n_hist++] = stride_s;
    } else {
        for (int i = 1; i < GAIT_HISTORY; i++)
            s->hist_s[i - 1] = s->hist_s[i];
        s->hist_s[GAIT_HISTORY - 1] = stride_s;
    }
    float sum = 0.0f;
    for (int i = 0; i < s->n_hist; i++)
        sum += s->hist_s[i];
    s->period_s = sum / (float)s->n_hist;
}

static void stop_walking(gait_state *s)
{
    s->walking = false;
    s->n_hist = 0;
    s->n_consecutive = 0;
    s->outlier_s = 0.0f;
    s->period_s = 0.0f;
}

/* Classify the stride that a new heel strike closes. */
static void on_stride(gait_state *s, const gait_params *p, float stride_s)
{
    if (stride_s < p->period_min_s || stride_s > p->period_max_s) {
        s->n_consecutive = 0;
        s->outlier_s = 0.0f;
        return;
    }
    if (s->n_hist == 0 || fabsf(stride_s - s->period_s) <= p->outlier_frac * s->period_s) {
        accept_stride(s, stride_s);
        s->outlier_s = 0.0f;
        if (s->n_consecutive < GAIT_HISTORY)
            s->n_consecutive++;
        return;
    }
    s->outliers++;
    if (s->outlier_s > 0.0f && fabsf(stride_s - s->outlier_s) <= p->outlier_frac * s->outlier_s) {
        restart_history(s, s->outlier_s);
        accept_stride(s, stride_s);
        s->outlier_s = 0.0f;
        s->n_consecutive = 2;
        return;
    }
    s->outlier_s = stride_s;
    s->n_consecutive = 0;
}

void gait_step(gait_state *s, const gait_params *p, uint64_t t_us, float load_n, bool load_valid,
               gait_out *out)
{
    out->heel_strike = false;
    if (load_valid && isfinite(load_n)) {
        if (!s->loaded && !s->pending && load_n >= p->load_on_n) {
            s->pending = true;
            s->t_pending_us = t_us;
        }
        if (s->pending && load_n < p->load_off_n)
            s->pending = false;
        if (s->loaded && load_n < p->load_off_n) {
            s->loaded = false;
            if (s->stance) {
                s->stance = false;
                s->t_toe_off_us = t_us;
            }
        }
        if (s->pending && tb_us_to_s(t_us - s->t_pending_us) >= p->debounce_s) {
            s->pending = false;
            s->loaded = true;
            const bool too_soon =
                s->have_strike && tb_us_to_s(s->t_pending_us - s->t_strike_us) < p->min_stride_s;
            if (!too_soon) {
                if (s->have_strike)
                    on_stride(s, p, tb_us_to_s(s->t_pending_us - s->t_strike_us));
                s->have_strike = true;
                s->t_strike_us = s->t_pending_us;
                s->stance = true;
                s->strikes++;
                out->heel_strike = true;
            }
        }
    }

    const float since_s = s->have_strike ? tb_us_to_s(t_us - s->t_strike_us) : 0.0f;
    if (s->n_hist > 0 && since_s > p->stop_factor * s->period_s)
        stop_walking(s);
    s->walking = s->n_hist > 0 && s->n_consecutive >= p->walk_strides;

    out->walking = s->walking;
    out->period_s = s->period_s;
    out->stance = s->stance;
    out->since_toe_off_s =
        (s->stance || !s->have_strike) ? 0.0f : tb_us_to_s(t_us - s->t_toe_off_us);
    if (s->walking) {
        const float ph = since_s / s->period_s;
        out->phase = ph < GAIT_PHASE_MAX ? ph : GAIT_PHASE_MAX;
    } else {
        out->phase = 0.0f;
    }
}
