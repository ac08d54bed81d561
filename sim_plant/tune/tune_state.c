/* SPDX-License-Identifier: Apache-2.0 */
/* ankle-tune's state file. */
#include "sim_plant/tune/tune_state.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "firmware/host/file_read.h"
#include "firmware/host/file_replace.h"
#include "firmware/host/profile_yaml.h"
#include "firmware/profile_bin.h"

#define STATE_VERSION 2
#define PATH_LEN      1024
#define MAX_ROUNDS    100 /* the objective's ranges */
#define MAX_GENS      100000
#define TRAILER       "crc32 "
#define TRAILER_LEN   15 /* "crc32 xxxxxxxx\n" */

/* What a resumed run must share with the one that wrote the state, as text. */
static void fingerprint_text(FILE *f, const tune_space *s, const tune_objective *o)
{
    const tune_optimiser *p = &o->opt;
    fprintf(f, "%d %d %a %a %a %a %d %d %a %llu\n", s->n, s->n_profile, o->speed_m_s,
            o->evaluation_s, o->fall, (double)s->hw_torque_max_nm, p->seeds, p->population,
            p->sigma, (unsigned long long)p->seed);
    for (int t = 0; t < TUNE_TERMS; t++) /* (a weight of a later term only when it is set:
                                              earlier states resume) */
        if (t < TUNE_T_PERIODICITY || o->weight[t] != 0.0)
            fprintf(f, "%a ", o->weight[t]);
    for (int c = 0; c < o->n_conditions; c++)
        fprintf(f, "%d %a ", (int)o->condition[c].term, o->condition[c].share);
    const tune_moves *m = &o->moves;
    const tune_steps *st = &o->steps;
    const tune_bounds *b = &o->bounds;
    fprintf(f, "\n%d%d%d%d%s %a %a %a %a\n", m->timing, m->peaks, m->pd, m->walker,
            m->split_legs ? " split" : "", /* (only when set: earlier states resume) */
            st->timing_pct, st->peak_fraction, st->pd_fraction, st->walker_fraction);
    if (walker_params_has_feedforward(&s->walker, -1)) /* (only where they are used: the
                                                           states of other sets resume) */
        fprintf(f, "ff %a %a\n", st->feedforward_timing_cycles, st->feedforward_peak);
    fprintf(f, "%a %a %a %a %a\n", b->peak_torque_nm, b->max_net_work_j_per_stride,
            b->min_net_work_j_per_stride, b->rate_clipped_fraction, b->penalty);
    /* (the one default case adds nothing: states written before cases existed resume) */
    const tune_case *k = o->cases;
    if (o->n_cases != 1 || k->init_speed_m_s != 0.0 || k->push_off_scale != 1.0)
        for (int c = 0; c < o->n_cases; c++)
            fprintf(f, "case %a %a\n", k[c].init_speed_m_s, k[c].push_off_scale);
    prof_yaml_write(f, NULL, &s->profile);
    walker_params_write(f, &s->walker, NULL);
}

uint32_t tune_fingerprint(const tune_space *s, const tune_objective *o)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f)
        return 0;
    fingerprint_text(f, s, o);
    const bool ok = fclose(f) == 0;
    const uint32_t crc = ok ? prof_crc32((const uint8_t *)buf, len) : 0;
    free(buf);
    return crc;
}

static void put_doubles(FILE *f, const char *name, const double *v, int n)
{
    fprintf(f, "%s", name);
    for (int i = 0; i < n; i++)
        fprintf(f, " %a", v[i]);
    fputc('\n', f);
}

static void write_state(FILE *f, const tune_state *st, const tune_progress *p, cmaes *const *c)
{
    fprintf(f, "ankle-tune-state %d %08x %d %d %d %d %d %d %d\n", STATE_VERSION,
            (unsigned)st->fingerprint, st->n, st->seeds, st->lambda, st->round, st->gen_done,
            st->generations, p->n);
    put_doubles(f, "round_before", &st->round_before, 1);
    put_doubles(f, "best_cost", &st->best_cost, 1);
    put_doubles(f, "best_z", st->best_z, st->n);
    put_doubles(f, "seed_cost", st->seed_cost, st->seeds);
    for (int k = 0; k < st->seeds; k++)
        put_doubles(f, "seed_z", st->seed_z[k], st->n);
    for (int i = 0; i < p->n; i++) {
        const tune_progress_row *r = &p->rows[i];
        const double v[] = {r->best_so_far, r->gen_best, r->gen_median, r->elapsed_s};
        fprintf(f, "row %d %d", r->round, r->generation);
        put_doubles(f, "", v, 4);
    }
    for (int s = 0; s < st->seeds; s++)
        cmaes_save(c[s], f);
}

/* A state of `bytes` is not written; an older one is removed. 1, or -1 when
 * it cannot be. */
static int refuse_too_long(const char *path, size_t bytes, size_t max_bytes, char *err, size_t n)
{
    if (unlink(path) != 0 && errno != ENOENT) {
        snprintf(err, n, "%s: cannot remove the state of an earlier generation: %s", path,
                 strerror(errno));
        return -1;
    }
    snprintf(err, n, "%s: not written: the state is %zu bytes, above the %zu a resume reads", path,
             bytes, max_bytes);
    return 1;
}

int tune_state_save(const char *dir, const tune_state *st, const tune_progress *p, cmaes *const *c,
                    size_t max_bytes, char *err, size_t n)
{
    char path[PATH_LEN];
    if (snprintf(path, sizeof path, "%s/state.tune", dir) >= (int)sizeof path) {
        snprintf(err, n, "%s/state.tune: path too long", dir);
        return -1;
    }
    char *buf = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&buf, &len);
    if (!m) {
        snprintf(err, n, "%s: out of memory", path);
        return -1;
    }
    write_state(m, st, p, c);
    int rc = fclose(m) == 0 ? 0 : -1;
    file_replace r;
    if (max_bytes > TUNE_STATE_MAX_BYTES)
        max_bytes = TUNE_STATE_MAX_BYTES;
    if (rc == 0 && len + TRAILER_LEN > max_bytes) {
        rc = refuse_too_long(path, len + TRAILER_LEN, max_bytes, err, n);
    } else if (rc == 0 && (rc = file_replace_begin(&r, path, err, n)) == 0) {
        fwrite(buf, 1, len, r.f);
        fprintf(r.f, TRAILER "%08x\n", (unsigned)prof_crc32((const uint8_t *)buf, len));
        rc = file_replace_commit(&r, err, n);
    } else if (rc != 0) {
        snprintf(err, n, "%s: out of memory", path);
    }
    free(buf);
    return rc;
}

/* n numbers after the word name (none for ""); finite ones only when asked. */
static int get_doubles(FILE *f, const char *name, double *v, int n, bool finite)
{
    char word[32];
    if (name[0] && (fscanf(f, " %31s", word) != 1 || strcmp(word, name) != 0))
        return -1;
    for (int i = 0; i < n; i++)
        if (fscanf(f, " %la", &v[i]) != 1 || (finite && !isfinite(v[i])))
            return -1;
    return 0;
}

/* A kept cost: a number, or +inf for "nothing kept". */
static bool cost_ok(double c)
{
    return !isnan(c) && c != -INFINITY;
}

static int read_rows(FILE *f, int rows, tune_progress *p)
{
    for (int i = 0; i < rows; i++) {
        int round, gen;
        double v[4];
        if (fscanf(f, " row %9d %9d", &round, &gen) != 2 || round < 0 || round >= MAX_ROUNDS ||
            gen < 0 || gen >= MAX_GENS || get_doubles(f, "", v, 4, false) != 0 ||
            tune_progress_add(p, round, gen, v[0], v[1], v[2], v[3]) != 0)
            return -1;
    }
    return 0;
}

/* The head (counts width-limited: no overflow) against want. */
static const char *read_head(FILE *f, const tune_state *want, tune_state *st, int *rows)
{
    int version;
    unsigned fp;
    if (fscanf(f, "ankle-tune-state %9d %8x %9d %9d %9d %9d %9d %9d %9d", &version, &fp, &st->n,
               &st->seeds, &st->lambda, &st->round, &st->gen_done, &st->generations, rows) != 9 ||
        version != STATE_VERSION)
        return "not an ankle-tune state of this version";
    if (fp != want->fingerprint || st->n != want->n || st->seeds != want->seeds ||
        st->lambda != want->lambda)
        return "written for another objective, base profile, walker set or optimiser setting";
    if (st->round < 0 || st->round >= MAX_ROUNDS || st->gen_done < 0 || st->gen_done > MAX_GENS ||
        st->generations < 1 || st->generations > MAX_GENS || *rows < 0 ||
        *rows > MAX_ROUNDS * MAX_GENS)
        return "a count out of range";
    if (st->round > 0 && st->generations != want->generations)
        return "its finished rounds ran another number of generations (--generations)";
    return NULL;
}

static const char *read_points(FILE *f, tune_state *st)
{
    if (get_doubles(f, "round_before", &st->round_before, 1, false) ||
        get_doubles(f, "best_cost", &st->best_cost, 1, false) ||
        get_doubles(f, "best_z", st->best_z, st->n, true) ||
        get_doubles(f, "seed_cost", st->seed_cost, st->seeds, false))
        return "cut short or damaged";
    if (!cost_ok(st->round_before) || !cost_ok(st->best_cost))
        return "a cost that is not a number";
    for (int k = 0; k < st->seeds; k++)
        if (!cost_ok(st->seed_cost[k]) || get_doubles(f, "seed_z", st->seed_z[k], st->n, true))
            return "cut short or damaged";
    return NULL;
}

static const char *read_state(FILE *f, const tune_state *want, tune_state *st, tune_progress *p,
                              cmaes **c)
{
    int rows;
    const char *bad = read_head(f, want, st, &rows);
    if (!bad)
        bad = read_points(f, st);
    if (!bad && read_rows(f, rows, p))
        bad = "cut short or damaged";
    for (int s = 0; !bad && s < st->seeds; s++)
        if (fscanf(f, " ") != 0 || !(c[s] = cmaes_load(f)) || cmaes_dim(c[s]) != st->n ||
            cmaes_lambda(c[s]) != st->lambda)
            bad = "an optimiser state that does not read";
    char extra;
    if (!bad && fscanf(f, " %c", &extra) == 1)
        bad = "more after its end";
    return bad;
}

/* The content before a valid "crc32 xxxxxxxx\n" last line: its length, or
 * -1 when the line is missing or does not match. */
static long checked_length(const char *buf, size_t len)
{
    if (len < TRAILER_LEN || buf[len - 1] != '\n' ||
        (len > TRAILER_LEN && buf[len - TRAILER_LEN - 1] != '\n'))
        return -1;
    const char *t = buf + len - TRAILER_LEN;
    unsigned want;
    char end;
    if (strncmp(t, TRAILER, strlen(TRAILER)) != 0 ||
        sscanf(t + strlen(TRAILER), "%8x%c", &want, &end) != 2 || end != '\n')
        return -1;
    const size_t body = len - TRAILER_LEN;
    return prof_crc32((const uint8_t *)buf, body) == want ? (long)body : -1;
}

int tune_state_load(const char *dir, const tune_state *want, tune_state *st, tune_progress *p,
                    cmaes **c, char *err, size_t n)
{
    char path[PATH_LEN], why[256];
    if (snprintf(path, sizeof path, "%s/state.tune", dir) >= (int)sizeof path) {
        snprintf(err, n, "%s/state.tune: path too long", dir);
        return -1;
    }
    char *buf;
    size_t len;
    if (file_read_regular(path, TUNE_STATE_MAX_BYTES, &buf, &len, why, sizeof why) != 0) {
        snprintf(err, n, "cannot resume from %s: %s", path, why);
        return -1;
    }
    const long body = checked_length(buf, len);
    FILE *f = body > 0 ? fmemopen(buf, (size_t)body, "r") : NULL;
    tune_progress rows = {0};
    const char *bad = body <= 0 ? "cut short or changed (its last line, the CRC-32, does not match)"
                      : f       ? read_state(f, want, st, &rows, c)
                                : "out of memory";
    if (f)
        fclose(f);
    free(buf);
    if (bad) {
        for (int s = 0; s < want->seeds; s++)
            cmaes_free(c[s]), c[s] = NULL;
        tune_progress_free(&rows);
        snprintf(err, n, "cannot resume from %s: %s", path, bad);
        return -1;
    }
    tune_progress_free(p);
    *p = rows;
    return 0;
}
