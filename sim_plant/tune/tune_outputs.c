/* SPDX-License-Identifier: Apache-2.0 */
/* ankle-tune's files: the tuned profile and walker set, the progress. */
#include "sim_plant/tune/tune_outputs.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firmware/host/file_replace.h"
#include "firmware/host/profile_yaml.h"
#include "sim_plant/analysis/svg.h"

#define HEADER_MAX 4096
#define PATH_MAX_  1024

typedef struct {
    char *buf;
    size_t len, cap;
} text;

static void put(text *t, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void put(text *t, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    const int k = vsnprintf(t->buf + t->len, t->cap - t->len, fmt, ap);
    va_end(ap);
    if (k > 0)
        t->len = t->len + (size_t)k < t->cap ? t->len + (size_t)k : t->cap - 1;
}

/* The measures of one point, one line. */
static void put_measures(text *t, const char *what, double cost, const tune_measures *m)
{
    put(t,
        "%s: cost %.4f, %s, metabolic %.3f J/(kg m), speed %.3f m/s, knee peak intact %.2f / "
        "residual %.2f BW, WBAM difference %.3f, peak torque %.1f N*m\n",
        what, cost, m->gait ? "walked" : "fell", m->term[TUNE_T_METABOLIC], m->walking_speed_m_s,
        m->term[TUNE_T_KNEE_INTACT], m->term[TUNE_T_KNEE_RESIDUAL], m->term[TUNE_T_WBAM],
        m->peak_torque_nm);
}

/* A path as a shell word: as it is when it is plain, else in single quotes. */
static void put_word(text *t, const char *w)
{
    const bool plain = w[0] && strspn(w, "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                         "0123456789_./+-=:,") == strlen(w);
    if (plain) {
        put(t, "%s", w);
        return;
    }
    put(t, "'");
    for (; *w; w++)
        put(t, *w == '\'' ? "'\\''" : "%c", *w);
    put(t, "'");
}

/* The provenance as lines without a comment mark. */
static void provenance(text *t, const tune_provenance *pv)
{
    const tune_optimiser *o = &pv->obj->opt;
    put(t, "Tuned by ankle-tune (tools/ankle_tune.c) for the objective \"%s\" (%s).\n",
        pv->obj->name, pv->objective);
    const tune_moves *m = &pv->obj->moves;
    put(t, "Base profile %s, walker set %s", pv->profile, pv->walker);
    if (m->feedforward)
        put(t, " with feed-forward excitations (the objective's tune: feedforward)%s",
            m->split_legs ? "," : "");
    if (m->split_legs)
        put(t, " split per leg (the objective's tune: split_legs)");
    put(t, "; %d generations run.\n", pv->generations_done);
    put(t, "Reproduce: ankle-tune ");
    put_word(t, pv->objective);
    put(t, " --profile ");
    put_word(t, pv->profile);
    put(t, " --walker ");
    put_word(t, pv->walker);
    put(t, " -o DIR --seed %llu --seeds %d\n", (unsigned long long)o->seed, o->seeds);
    put(t, "  --rounds %d --generations %d --population %d --evaluation %.17g\n", o->rounds,
        o->generations, pv->lambda, pv->obj->evaluation_s);
    put(t, "  (any --jobs, any number of MPI ranks: the same result)\n");
    for (int c = 0; c < pv->obj->n_conditions; c++)
        put(t, "Condition term %s at %.0f %% of the base cost: weight %.6g.\n",
            tune_term_name(pv->obj->condition[c].term), 100.0 * pv->obj->condition[c].share,
            pv->cond_w[c]);
    if (pv->point)
        put(t, "This is %s (the run's best: ../../profile.yaml).\n", pv->point);
    put_measures(t, "Base", pv->base_cost, pv->base);
    put_measures(t, "Tuned", pv->best_cost, pv->best);
}

static int join(char *out, size_t n, const char *dir, const char *file, char *err, size_t en)
{
    if (snprintf(out, n, "%s/%s", dir, file) >= (int)n) {
        snprintf(err, en, "%s/%s: path too long", dir, file);
        return -1;
    }
    return 0;
}

/* p as the loader reads it, in memory (malloc'd text in *buf), and loaded
 * back: the same struct bit for bit. 0, or -1 with the reason in err. */
static int render_checked(const char *path, const prof_profile *p, const char *header,
                          float hw_torque_max_nm, char **buf, size_t *len, char *err, size_t n)
{
    *buf = NULL;
    FILE *f = open_memstream(buf, len);
    const bool written = f && prof_yaml_write(f, header, p) == 0;
    if (!f || fclose(f) != 0 || !written) {
        snprintf(err, n, "%s: cannot render the profile", path);
        return -1;
    }
    prof_profile back;
    prof_yaml_error ye;
    if (prof_yaml_load_buffer(path, *buf, *len, hw_torque_max_nm, &back, &ye) != 0) {
        prof_yaml_format_error(&ye, err, n);
        return -1;
    }
    if (memcmp(&back, p, sizeof back) != 0) {
        snprintf(err, n, "%s: would read back differently from what was written", path);
        return -1;
    }
    return 0;
}

/* The checked text to path, replacing it atomically: a profile the loader
 * would refuse never replaces the last good one. */
static int write_profile(const char *path, const prof_profile *p, const char *header,
                         float hw_torque_max_nm, char *err, size_t n)
{
    char *buf;
    size_t len;
    file_replace r;
    int rc = render_checked(path, p, header, hw_torque_max_nm, &buf, &len, err, n);
    if (rc == 0 && (rc = file_replace_begin(&r, path, err, n)) == 0) {
        fwrite(buf, 1, len, r.f);
        rc = file_replace_commit(&r, err, n);
    }
    free(buf);
    return rc;
}

/* The profile's header: the licence line, then the provenance as comments. */
static void profile_header(char *out, size_t n, const tune_provenance *pv)
{
    char body[HEADER_MAX];
    text t = {body, 0, sizeof body};
    provenance(&t, pv);
    text h = {out, 0, n};
    put(&h, "# SPDX-License-Identifier: Apache-2.0\n");
    for (char *line = body, *e; *line; line = e + 1) {
        e = strchr(line, '\n');
        if (!e)
            break;
        put(&h, "# %.*s\n", (int)(e - line), line);
    }
}

int tune_save_profile(const char *dir, const prof_profile *p, const tune_provenance *pv,
                      float hw_torque_max_nm, char *err, size_t n)
{
    char path[PATH_MAX_], header[HEADER_MAX + 512];
    if (join(path, sizeof path, dir, "profile.yaml", err, n) != 0)
        return -1;
    prof_profile q = *p;
    memset(q.name, 0, sizeof q.name);
    memset(q.description, 0, sizeof q.description);
    /* "MC tuned": told apart from its base in every plot and table */
    snprintf(q.name, sizeof q.name, "%.*s tuned", (int)sizeof q.name - 7, pv->obj->name);
    snprintf(q.description, sizeof q.description, "tuned by ankle-tune for %s from \"%s\"",
             pv->obj->name, p->name);
    profile_header(header, sizeof header, pv);
    return write_profile(path, &q, header, hw_torque_max_nm, err, n);
}

int tune_save_walker(const char *dir, const walker_params_set *w, const tune_provenance *pv,
                     char *err, size_t n)
{
    char path[PATH_MAX_], header[HEADER_MAX];
    text t = {header, 0, sizeof header};
    provenance(&t, pv);
    if (t.len > 0 && header[t.len - 1] == '\n')
        header[--t.len] = '\0';
    return join(path, sizeof path, dir, "walker.yaml", err, n) != 0
               ? -1
               : walker_params_save(path, w, header, err, n);
}

#define MEASURE_COLUMNS                                                                            \
    "cost,walked,metabolic_j_per_kg_m,knee_intact_bw,knee_residual_bw,wbam_difference,"            \
    "kinematics_deg,grf_bw,speed_m_s,peak_torque_nm,net_work_j_per_stride,"                        \
    "metabolic_net_j_per_kg_m,wbam_first_half,wbam_second_half,tracking_error,pelvis_tilt_deg,"    \
    "stride_time_cv_pct,metabolic_uchida2016_j_per_kg_m,metabolic_uchida2016_net_j_per_kg_m\n"

/* The MEASURE_COLUMNS of one point, and the line's end. */
static void measure_cells(FILE *f, double cost, const tune_measures *q)
{
    fprintf(f,
            "%.6f,%d,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.3f,%.3f,%.6f,%.6f,%.6f,%.6f,%.4f,%.4f,"
            "%.6f,%.6f\n",
            cost, q->gait ? 1 : 0, q->term[TUNE_T_METABOLIC], q->term[TUNE_T_KNEE_INTACT],
            q->term[TUNE_T_KNEE_RESIDUAL], q->term[TUNE_T_WBAM], q->term[TUNE_T_KINEMATICS],
            q->term[TUNE_T_GRF], q->walking_speed_m_s, q->peak_torque_nm, q->net_work_j_per_stride,
            q->metabolic_net_j_per_kg_m, q->wbam_first_half, q->wbam_second_half,
            q->term[TUNE_T_TRACKING], q->term[TUNE_T_TILT], q->term[TUNE_T_PERIODICITY],
            q->metabolic_uchida2016_j_per_kg_m, q->metabolic_uchida2016_net_j_per_kg_m);
}

/* DIR/file begun (replaced atomically at file_replace_commit) with its header line. */
static int csv_begin(file_replace *r, const char *dir, const char *file, const char *header,
                     char *err, size_t n)
{
    char path[PATH_MAX_];
    if (join(path, sizeof path, dir, file, err, n) != 0 || file_replace_begin(r, path, err, n) != 0)
        return -1;
    fputs(header, r->f);
    return 0;
}

int tune_seeds_save(const char *dir, int round, int seeds, const uint64_t *seed_values,
                    const double *costs, const tune_measures *m, double best_cost,
                    const tune_measures *best, char *err, size_t n)
{
    file_replace r;
    if (csv_begin(&r, dir, "seeds.csv", "round,seed," MEASURE_COLUMNS, err, n) != 0)
        return -1;
    for (int k = 0; k < seeds; k++) {
        fprintf(r.f, "%d,%llu,", round + 1, (unsigned long long)seed_values[k]);
        measure_cells(r.f, costs[k], &m[k]);
    }
    fprintf(r.f, "%d,best,", round + 1);
    measure_cells(r.f, best_cost, best);
    return file_replace_commit(&r, err, n);
}

const char *tune_case_outcome(const tune_measures *m)
{
    return !m->ran ? "not-run" : m->gait ? "walked" : "did-not-walk";
}

int tune_case_rows_save(const char *dir, const char *name, const tune_case_row *rows, int n_rows,
                        char *err, size_t n)
{
    file_replace r;
    if (csv_begin(&r, dir, name, "pair,init_speed_m_s,push_off_scale,outcome," MEASURE_COLUMNS, err,
                  n) != 0)
        return -1;
    for (int i = 0; i < n_rows; i++) {
        const tune_case_row *v = &rows[i];
        fprintf(r.f, "%s,%g,%g,%s,", v->pair, v->init_speed_m_s, v->push_off_scale,
                tune_case_outcome(&v->m));
        measure_cells(r.f, v->cost, &v->m);
    }
    return file_replace_commit(&r, err, n);
}

int tune_progress_add(tune_progress *p, int round, int generation, double best_so_far,
                      double gen_best, double gen_median, double elapsed_s)
{
    if (p->n == p->cap) {
        const int cap = p->cap ? 2 * p->cap : 64;
        tune_progress_row *r = realloc(p->rows, sizeof *r * (size_t)cap);
        if (!r)
            return -1;
        p->rows = r, p->cap = cap;
    }
    p->rows[p->n++] =
        (tune_progress_row){round, generation, best_so_far, gen_best, gen_median, elapsed_s};
    return 0;
}

void tune_progress_free(tune_progress *p)
{
    free(p->rows);
    *p = (tune_progress){0};
}

int tune_progress_save(const tune_progress *p, const char *dir, char *err, size_t n)
{
    char path[PATH_MAX_];
    file_replace r;
    if (join(path, sizeof path, dir, "progress.csv", err, n) != 0 ||
        file_replace_begin(&r, path, err, n) != 0)
        return -1;
    fprintf(r.f, "round,generation,best_so_far,generation_best,generation_median,elapsed_s\n");
    for (int i = 0; i < p->n; i++) {
        const tune_progress_row *q = &p->rows[i];
        fprintf(r.f, "%d,%d,%.6f,%.6f,%.6f,%.1f\n", q->round + 1, q->generation + 1, q->best_so_far,
                q->gen_best, q->gen_median, q->elapsed_s);
    }
    return file_replace_commit(&r, err, n);
}

/* The three curves against the generation counted over every round. */
static void plot_curves(FILE *f, const tune_progress *p, const char *title, double *x, double *y)
{
    double lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i < p->n; i++) {
        const double v[] = {p->rows[i].best_so_far, p->rows[i].gen_best, p->rows[i].gen_median};
        for (int k = 0; k < 3; k++)
            if (isfinite(v[k]))
                lo = fmin(lo, v[k]), hi = fmax(hi, v[k]);
    }
    if (!(hi > lo))
        lo = isfinite(lo) ? lo - 1 : 0, hi = lo + 2;
    svg_nice_range(&lo, &hi);
    char t[160];
    snprintf(t, sizeof t, "ankle-tune: %s, cost per generation", title);
    svg_begin(f, 900, 420, t);
    svg_panel panel;
    svg_panel_begin(&panel, f, 10, 35, 880, 380, 1, p->n > 1 ? p->n : 2, lo, hi,
                    "generation (every round, one after the other)", "cost (lower is better)");
    static const char *const names[] = {"best so far", "generation best", "generation median"};
    for (int k = 0; k < 3; k++) {
        for (int i = 0; i < p->n; i++) {
            const tune_progress_row *q = &p->rows[i];
            x[i] = i + 1;
            y[i] = k == 0 ? q->best_so_far : k == 1 ? q->gen_best : q->gen_median;
            y[i] = isfinite(y[i]) ? y[i] : hi;
        }
        svg_line(&panel, x, y, p->n, svg_color(k), k == 0 ? 2.0 : 1.0, k == 2 ? "4 3" : NULL);
        svg_legend(&panel, names[k], svg_color(k), false);
    }
    svg_end(f);
}

int tune_progress_plot(const tune_progress *p, const char *title, const char *dir, char *err,
                       size_t n)
{
    char path[PATH_MAX_];
    double *x = malloc(sizeof(double) * (size_t)(p->n + 1));
    double *y = malloc(sizeof(double) * (size_t)(p->n + 1));
    file_replace r;
    int rc = -1;
    if (!x || !y)
        snprintf(err, n, "out of memory");
    else if (join(path, sizeof path, dir, "progress.svg", err, n) == 0 &&
             file_replace_begin(&r, path, err, n) == 0) {
        plot_curves(r.f, p, title, x, y);
        rc = file_replace_commit(&r, err, n);
    }
    free(x);
    free(y);
    return rc;
}
