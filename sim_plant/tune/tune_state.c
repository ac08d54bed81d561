/* SPDX-License-Identifier: Apache-2.0 */
/* ankle-tune's state file. */
#include "sim_plant/tune/tune_state.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firmware/host/file_read.h"
#include "firmware/host/file_replace.h"
#include "firmware/profile_bin.h"

#define STATE_VERSION 1
#define PATH_LEN      1024

uint32_t tune_fingerprint(const tune_space *s, const tune_objective *o)
{
    const tune_optimiser *p = &o->opt;
    /* not generations, rounds and tolerance: a resumed run may go on for longer */
    const double head[] = {s->n,     s->n_profile,   o->speed_m_s,    o->evaluation_s,
                           o->fall,  p->seeds,       o->n_conditions, p->population,
                           p->sigma, (double)p->seed};
    const size_t n =
        sizeof head / sizeof head[0] + 2 * (size_t)s->n + TUNE_TERMS + 2 * TUNE_MAX_CONDITIONS;
    double *v = calloc(n, sizeof *v);
    if (!v)
        return 0;
    size_t k = 0;
    memcpy(v, head, sizeof head);
    k += sizeof head / sizeof head[0];
    for (int i = 0; i < s->n; i++)
        v[k++] = s->x0[i], v[k++] = s->step[i];
    for (int t = 0; t < TUNE_TERMS; t++)
        v[k++] = o->weight[t];
    for (int c = 0; c < o->n_conditions; c++)
        v[k++] = o->condition[c].term, v[k++] = o->condition[c].share;
    const uint32_t crc = prof_crc32((const uint8_t *)v, sizeof *v * n);
    free(v);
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
    fprintf(f, "ankle-tune-state %d %08x %d %d %d %d %d %d\n", STATE_VERSION,
            (unsigned)st->fingerprint, st->n, st->seeds, st->lambda, st->round, st->gen_done, p->n);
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

int tune_state_save(const char *dir, const tune_state *st, const tune_progress *p, cmaes *const *c,
                    char *err, size_t n)
{
    char path[PATH_LEN];
    snprintf(path, sizeof path, "%s/state.tune", dir);
    file_replace r;
    if (file_replace_begin(&r, path, err, n) != 0)
        return -1;
    write_state(r.f, st, p, c);
    return file_replace_commit(&r, err, n);
}

static int get_doubles(FILE *f, const char *name, double *v, int n)
{
    char word[32];
    if (name[0] && (fscanf(f, " %31s", word) != 1 || strcmp(word, name) != 0))
        return -1;
    for (int i = 0; i < n; i++)
        if (fscanf(f, " %la", &v[i]) != 1)
            return -1;
    return 0;
}

static int read_rows(FILE *f, int rows, tune_progress *p)
{
    for (int i = 0; i < rows; i++) {
        int round, gen;
        double v[4];
        if (fscanf(f, " row %d %d", &round, &gen) != 2 || get_doubles(f, "", v, 4) != 0 ||
            tune_progress_add(p, round, gen, v[0], v[1], v[2], v[3]) != 0)
            return -1;
    }
    return 0;
}

/* The head and what follows, checked against want. */
static const char *read_state(FILE *f, const tune_state *want, tune_state *st, tune_progress *p,
                              cmaes **c)
{
    int version, rows;
    unsigned fp;
    if (fscanf(f, "ankle-tune-state %d %x %d %d %d %d %d %d", &version, &fp, &st->n, &st->seeds,
               &st->lambda, &st->round, &st->gen_done, &rows) != 8 ||
        version != STATE_VERSION)
        return "not an ankle-tune state of this version";
    if (fp != want->fingerprint || st->n != want->n || st->seeds != want->seeds ||
        st->lambda != want->lambda)
        return "written for another objective, base profile, walker set or optimiser setting";
    if (st->round < 0 || st->gen_done < 0 || rows < 0 || rows > 100 * 100000)
        return "a counter out of range";
    if (get_doubles(f, "round_before", &st->round_before, 1) ||
        get_doubles(f, "best_cost", &st->best_cost, 1) ||
        get_doubles(f, "best_z", st->best_z, st->n) ||
        get_doubles(f, "seed_cost", st->seed_cost, st->seeds))
        return "cut short or damaged";
    for (int k = 0; k < st->seeds; k++)
        if (get_doubles(f, "seed_z", st->seed_z[k], st->n))
            return "cut short or damaged";
    if (read_rows(f, rows, p))
        return "cut short or damaged";
    for (int s = 0; s < st->seeds; s++) {
        if (fscanf(f, " ") != 0 || !(c[s] = cmaes_load(f)) || cmaes_dim(c[s]) != st->n ||
            cmaes_lambda(c[s]) != st->lambda)
            return "an optimiser state that does not read";
    }
    return NULL;
}

int tune_state_load(const char *dir, const tune_state *want, tune_state *st, tune_progress *p,
                    cmaes **c, char *err, size_t n)
{
    char path[PATH_LEN], why[256];
    snprintf(path, sizeof path, "%s/state.tune", dir);
    char *buf;
    size_t len;
    if (file_read_regular(path, TUNE_STATE_MAX_BYTES, &buf, &len, why, sizeof why) != 0) {
        snprintf(err, n, "cannot resume from %s: %s", path, why);
        return -1;
    }
    FILE *f = len > 0 ? fmemopen(buf, len, "r") : NULL;
    tune_progress rows = {0};
    const char *bad = f ? read_state(f, want, st, &rows, c) : "empty";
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
