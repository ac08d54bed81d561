/* SPDX-License-Identifier: Apache-2.0 */
/* The tuned numbers as one vector, and a vector back as a valid profile. */
#include "sim_plant/tune/tune_space.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define KP_MAX_NM_PER_RAD   5000.0 /* the profile loader's ranges */
#define KD_MAX_NM_S_PER_RAD 100.0
#define PEAK_FILE_MAX       1000.0f /* |peak| in the file's units */

/* The largest |peak| (pattern units) that both prof_validate (in float) and
 * the YAML loader (in double) take under the profile's torque limit. */
static float peak_limit(const prof_profile *p)
{
    const float scale = prof_torque_scale(p), t = p->limits.torque_max_nm;
    float lim = fminf(t / scale, PEAK_FILE_MAX);
    while (lim > 0.0f && (lim * scale > t || (double)lim * (double)scale > (double)t))
        lim = nextafterf(lim, 0.0f);
    return lim;
}

static void add(tune_space *s, tune_x_kind kind, int index, double x0, double step)
{
    const int i = s->n_profile++;
    s->what[i].kind = kind;
    s->what[i].index = index;
    s->x0[i] = x0;
    s->step[i] = step;
}

static void add_patterns(tune_space *s, const tune_objective *o)
{
    const double limit = peak_limit(&s->profile);
    for (int k = 0; k < RF_NUM_PATTERNS; k++) {
        const rf_pattern *p = &s->profile.patterns[k];
        const double dt = o->steps.timing_pct / 100.0;
        if (o->moves.timing) {
            add(s, TUNE_X_START, k, p->start, dt);
            add(s, TUNE_X_RISE, k, p->rise, dt);
            add(s, TUNE_X_FALL, k, p->fall, dt);
        }
        if (o->moves.peaks)
            add(s, TUNE_X_PEAK, k, p->peak, o->steps.peak_fraction * fabs(p->peak) + 0.01 * limit);
    }
}

static void add_pd(tune_space *s, const tune_objective *o)
{
    const double f = o->steps.pd_fraction;
    for (int k = 0; k < s->profile.walk.n; k++) {
        const pd_segment *g = &s->profile.walk.seg[k];
        add(s, TUNE_X_KP, k, g->kp_nm_per_rad, f * g->kp_nm_per_rad + 1.0);
        add(s, TUNE_X_KD, k, g->kd_nm_s_per_rad, f * g->kd_nm_s_per_rad + 0.05);
        add(s, TUNE_X_THETA_REF, k, g->theta_ref_rad, f);
    }
}

int tune_space_init(tune_space *s, const tune_objective *o, const prof_profile *base,
                    const walker_params_set *walker, float hw_torque_max_nm)
{
    memset(s, 0, sizeof *s);
    s->profile = *base;
    s->walker = *walker;
    s->hw_torque_max_nm = hw_torque_max_nm;
    if (base->mode == PROF_MODE_POWERED) {
        add_patterns(s, o);
        if (o->moves.pd)
            add_pd(s, o);
    }
    s->n = s->n_profile;
    if (o->moves.walker) {
        const walker_params_steps st = {.fraction = o->steps.walker_fraction,
                                        .ff_timing_cycles = o->steps.feedforward_timing_cycles,
                                        .ff_peak = o->steps.feedforward_peak};
        walker_params_vector(walker, s->x0 + s->n, NULL);
        s->n += walker_params_vector_steps(walker, &st, s->step + s->n);
    }
    return s->n > 0 ? 0 : -1;
}

static float clampf(double v, double lo, double hi)
{
    return (float)(v < lo ? lo : v > hi ? hi : v);
}

/* One pattern coordinate's value x (the rise and fall each in [0, 1]; their
 * sum is made valid once the whole pattern is set). */
static void set_pattern_number(tune_x_kind kind, double x, float limit, rf_pattern *r)
{
    switch (kind) {
    case TUNE_X_START: {
        const float u = (float)(x - floor(x));
        r->start = u < 1.0f ? u : 0.0f; /* x just below a whole number rounds to 1 */
        break;
    }
    case TUNE_X_RISE:
        r->rise = clampf(x, 0.0, 1.0);
        break;
    case TUNE_X_FALL:
        r->fall = clampf(x, 0.0, 1.0);
        break;
    default:
        r->peak = clampf(x, -limit, limit);
        break;
    }
}

/* A rise and fall longer than the stride, shortened in proportion (a valid
 * pair, the base's among them, stays as it is). */
static void fit_in_stride(rf_pattern *r)
{
    if (r->rise + r->fall <= 1.0f && (double)r->rise + (double)r->fall <= 1.0)
        return;
    r->rise = r->rise / (r->rise + r->fall);
    r->fall = 1.0f - r->rise;
    while (r->rise + r->fall > 1.0f || (double)r->rise + (double)r->fall > 1.0)
        r->fall = nextafterf(r->fall, 0.0f);
}

/* One PD coordinate's value x; theta_ref within the angle limits, or as far
 * out as the base's own. */
static void set_pd_number(tune_x_kind kind, double x, const safe_limits *lim, float base,
                          pd_segment *g)
{
    switch (kind) {
    case TUNE_X_KP:
        g->kp_nm_per_rad = clampf(x, 0.0, KP_MAX_NM_PER_RAD);
        break;
    case TUNE_X_KD:
        g->kd_nm_s_per_rad = clampf(x, 0.0, KD_MAX_NM_S_PER_RAD);
        break;
    default:
        g->theta_ref_rad =
            clampf(x, fminf(lim->angle_min_rad, base), fmaxf(lim->angle_max_rad, base));
        break;
    }
}

static void set_profile_number(const tune_space *s, int i, double x, prof_profile *p)
{
    const tune_x_kind kind = s->what[i].kind;
    const int k = s->what[i].index;
    if (kind <= TUNE_X_PEAK)
        set_pattern_number(kind, x, peak_limit(p), &p->patterns[k]);
    else
        set_pd_number(kind, x, &p->limits, s->profile.walk.seg[k].theta_ref_rad, &p->walk.seg[k]);
}

int tune_space_point(const tune_space *s, const double *z, prof_profile *p, walker_params_set *w)
{
    *p = s->profile;
    *w = s->walker;
    for (int i = 0; i < s->n_profile; i++)
        set_profile_number(s, i, s->x0[i] + s->step[i] * z[i], p);
    for (int k = 0; k < RF_NUM_PATTERNS; k++)
        fit_in_stride(&p->patterns[k]);
    if (s->n > s->n_profile) {
        double x[WALKER_PARAMS_MAX_VECTOR];
        for (int i = s->n_profile; i < s->n; i++)
            x[i - s->n_profile] = s->x0[i] + s->step[i] * z[i];
        walker_params_from_vector(w, x);
    }
    int where;
    char err[160];
    return prof_validate(p, s->hw_torque_max_nm, &where) == PROF_OK &&
                   walker_params_check(w, err, sizeof err) == 0
               ? 0
               : -1;
}

void tune_space_name(const tune_space *s, int i, char *buf, size_t n)
{
    static const char *const kinds[] = {"start", "rise", "fall", "peak", "kp", "kd", "theta_ref"};
    if (i < 0 || i >= s->n)
        snprintf(buf, n, "?");
    else if (i >= s->n_profile)
        snprintf(buf, n, "walker %d", i - s->n_profile);
    else if (s->what[i].kind <= TUNE_X_PEAK)
        snprintf(buf, n, "pattern %d %s", s->what[i].index + 1, kinds[s->what[i].kind]);
    else
        snprintf(buf, n, "walk_pd %d %s", s->what[i].index + 1, kinds[s->what[i].kind]);
}
