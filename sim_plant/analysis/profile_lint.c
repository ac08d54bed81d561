/* SPDX-License-Identifier: Apache-2.0 */
#include "sim_plant/analysis/profile_lint.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>

#include "control/risefall.h"
#include "firmware/host/profile_yaml.h"
#include "sim_plant/analysis/profile_metrics.h"

#define SAMPLES     1000
#define DEG_PER_RAD (180.0 / M_PI)

typedef struct {
    const prof_profile *p;
    const sy_doc *d;
    lint_warning *w;
    int n, max;
} linter;

static void warn(linter *l, const sy_node *at, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static void warn(linter *l, const sy_node *at, const char *fmt, ...)
{
    if (l->n == l->max)
        return;
    lint_warning *w = &l->w[l->n++];
    w->line = at ? at->line : 0;
    w->col = at ? at->col : 0;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(w->msg, sizeof w->msg, fmt, ap);
    va_end(ap);
}

/* The value node of key in map, else the map itself (NULL without a map). */
static const sy_node *node(const linter *l, const sy_node *map, const char *key)
{
    if (!map || map->kind != SY_MAP)
        return map;
    const sy_node *v = sy_node_at(l->d, sy_lookup(l->d, map, key));
    return v ? v : map;
}

static const sy_node *item(const linter *l, const char *seq_key, int i)
{
    const sy_node *seq = node(l, sy_root(l->d), seq_key);
    return seq && seq->kind == SY_SEQ ? sy_node_at(l->d, sy_seq_item(l->d, seq, i)) : seq;
}

/* ---- torque beyond the limit ------------------------------------------------------- */

/* The pattern giving most of torque tau (same sign) at phase. */
static int main_pattern(const prof_profile *p, float phase, double tau)
{
    int best = 0;
    double best_v = 0;
    for (int i = 0; i < RF_NUM_PATTERNS; i++) {
        const double v = rf_value(&p->patterns[i], phase) * (tau < 0 ? -1.0 : 1.0);
        if (v > best_v) {
            best_v = v;
            best = i;
        }
    }
    return best;
}

static int walk_segment(const prof_profile *p, double phase)
{
    int k = 0;
    for (int i = 0; i < p->walk.n; i++)
        if (p->walk.seg[i].phase_start <= phase)
            k = i;
    return k;
}

/* The phase where |torque(phase)| exceeds the limit most; false if nowhere. */
static bool worst_excess(const prof_profile *p, bool with_pd, double *phase, double *tau)
{
    const double lim = p->limits.torque_max_nm;
    double worst = 0;
    for (int k = 0; k < SAMPLES; k++) {
        const double ph = (double)k / SAMPLES;
        const double t = with_pd ? metrics_torque_nm(p, ph, LINT_STRIDE_S)
                                 : (double)prof_ff_torque_nm(p, (float)ph);
        if (fabs(t) - lim > worst) {
            worst = fabs(t) - lim;
            *phase = ph;
            *tau = t;
        }
    }
    return worst > 0;
}

static void check_torque(linter *l)
{
    const prof_profile *p = l->p;
    const double lim = p->limits.torque_max_nm;
    double ph = 0, tau = 0;
    const bool ff = worst_excess(p, false, &ph, &tau);
    if (ff) {
        const int i = main_pattern(p, (float)ph, tau);
        warn(l, item(l, "patterns", i),
             "the patterns sum to %.1f N*m at %.1f %% of the cycle, beyond the torque limit "
             "+-%.0f N*m (pattern %d gives the most of it); the firmware clamps there",
             tau, 100 * ph, lim, i + 1);
    }
    if (!ff && worst_excess(p, true, &ph, &tau)) {
        const int k = walk_segment(p, ph);
        warn(l, item(l, "walk_pd", k),
             "patterns plus PD on the able-bodied path reach %.1f N*m at %.1f %% of the cycle, "
             "beyond the torque limit +-%.0f N*m (walk_pd segment %d); the firmware clamps there",
             tau, 100 * ph, lim, k + 1);
    }
}

/* ---- unit mistakes ---------------------------------------------------------------- */

static void check_angle(linter *l, const char *key, double rad)
{
    const double deg = rad * DEG_PER_RAD;
    if (deg != 0 && fabs(deg) < LINT_ANGLE_RAD_MAX_DEG)
        warn(l, node(l, node(l, sy_root(l->d), "limits"), key),
             "%s %.3g is under %.0f degrees: typed in radians? (%.3g rad is %.0f deg)", key, deg,
             LINT_ANGLE_RAD_MAX_DEG, deg, deg * DEG_PER_RAD);
}

static void check_timing(linter *l, int i)
{
    const rf_pattern *r = &l->p->patterns[i];
    const char *const keys[] = {"start_pct", "rise_pct", "fall_pct"};
    const double pct[] = {100.0 * r->start, 100.0 * r->rise, 100.0 * r->fall};
    for (int k = 0; k < 3; k++)
        if (pct[k] > 0 && pct[k] < LINT_PCT_MIN)
            warn(l, node(l, item(l, "patterns", i), keys[k]),
                 "pattern %d: %s %.4g is under %.0f %% of the cycle: a fraction typed as a "
                 "percent? (%.4g would be %.4g %%)",
                 i + 1, keys[k], pct[k], LINT_PCT_MIN, pct[k], 100 * pct[k]);
}

static void check_peaks(linter *l)
{
    const prof_profile *p = l->p;
    double largest = 0;
    for (int i = 0; i < RF_NUM_PATTERNS; i++)
        largest = fmax(largest, fabs(p->patterns[i].peak));
    const sy_node *units = node(l, sy_root(l->d), "torque_units");
    if (p->units == PROF_UNITS_NM_PER_KG && largest > LINT_PEAK_NM_KG_MAX)
        warn(l, units,
             "a pattern peaks at %.3g N*m/kg (%.0f N*m for %.1f kg), above %.0f N*m/kg: peaks "
             "typed in N*m?",
             largest, largest * p->body_mass_kg, p->body_mass_kg, LINT_PEAK_NM_KG_MAX);
    if (p->units == PROF_UNITS_NM && p->mode == PROF_MODE_POWERED && largest > 0 &&
        largest < LINT_PEAK_NM_MIN)
        warn(l, units,
             "a powered profile in N*m whose largest peak is %.3g N*m (under %.0f N*m): peaks "
             "typed in N*m/kg?",
             largest, LINT_PEAK_NM_MIN);
}

/* ---- overlapping patterns -------------------------------------------------------------- */

/* How much two same-signed patterns are one: the integral of the smaller of
 * the two over the cycle, against the larger pattern's own integral (0:
 * apart; 1: the same pattern twice). The study's patterns layer a small one
 * under a large one, or hand over, one rising while the other falls: under
 * 0.4 in every shipped profile. */
static double shared_fraction(const rf_pattern *a, const rf_pattern *b)
{
    double common = 0, area_a = 0, area_b = 0;
    for (int k = 0; k < SAMPLES; k++) {
        const float ph = (float)k / SAMPLES;
        const double va = fabs(rf_value(a, ph)), vb = fabs(rf_value(b, ph));
        common += fmin(va, vb);
        area_a += va;
        area_b += vb;
    }
    const double larger = fmax(area_a, area_b);
    return larger > 0 ? common / larger : 0.0;
}

static void check_overlap(linter *l)
{
    const rf_pattern *r = l->p->patterns;
    for (int j = 1; j < RF_NUM_PATTERNS; j++)
        for (int i = 0; i < j; i++) {
            if (r[i].peak * r[j].peak <= 0)
                continue;
            const double f = shared_fraction(&r[i], &r[j]);
            if (f > LINT_OVERLAP_FRACTION) {
                const sy_node *at_i = item(l, "patterns", i);
                warn(l, item(l, "patterns", j),
                     "pattern %d and pattern %d (line %d) are %.0f %% the same pattern, more "
                     "than %.0f %%: their torques add (a pattern typed twice?)",
                     j + 1, i + 1, at_i ? at_i->line : 0, 100 * f, 100 * LINT_OVERLAP_FRACTION);
                break;
            }
        }
}

int profile_lint(const prof_profile *p, const char *buf, size_t len, lint_warning *w, int max)
{
    sy_error err;
    sy_doc *d = sy_doc_new(&err, PROF_YAML_MAX_BYTES);
    if (!d)
        return 0;
    linter l = {.p = p, .d = d, .w = w, .max = max};
    if (sy_parse_tree(d, buf, len, "a profile mapping") == 0) {
        check_torque(&l);
        check_angle(&l, "angle_min_deg", p->limits.angle_min_rad);
        check_angle(&l, "angle_max_deg", p->limits.angle_max_rad);
        for (int i = 0; i < RF_NUM_PATTERNS; i++)
            check_timing(&l, i);
        check_peaks(&l);
        check_overlap(&l);
    }
    sy_doc_free(d);
    return l.n;
}
