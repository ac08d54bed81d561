/* SPDX-License-Identifier: Apache-2.0 */
/*
 * ankle-tune: tune a torque profile (its patterns and PD law) together with
 * the simulated patient's reflexes for an objective written in YAML
 * (profiles/objectives/), by CMA-ES in the study's protocol: `seeds`
 * optimisations side by side from the same start, the best of them the
 * start of the next round, until a round improves the cost by less than
 * `tolerance` or `rounds` are done. Every candidate is a whole SIL run
 * (firmware, CAN loopback, drive emulator, walker).
 *
 * The candidates of a generation are evaluated in --jobs forked workers, or
 * across the ranks of `mpirun -np N ankle-tune ...` (tools/ankle_tune_dist.h);
 * the result depends only on the objective, the base and the seed, never
 * on how the work was spread.
 *
 * In -o DIR: profile.yaml (the tuned profile, its provenance in the header),
 * walker.yaml (the patient's parameters found with it), progress.csv (best
 * and median cost per generation), both rewritten after every generation;
 * at the end cases.csv and validation.csv (the base, each seed's best pair
 * and the run's best in each of the objective's cases and of its validation
 * cases), progress.svg, torque.svg (before and after, with the able-bodied
 * band), before/ and after/ (30 s SIL runs, ankle-sil --out and --json) and
 * report.svg / report.html (both runs in one picture, ankle-report), drawn
 * by the sibling programs.
 */
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "firmware/fw.h"
#include "firmware/host/cli_opt.h"
#include "firmware/host/output.h"
#include "firmware/host/profile_yaml.h"
#include "sim_plant/analysis/push_off.h"
#include "sim_plant/optim/cmaes.h"
#include "sim_plant/optim/pool.h"
#include "sim_plant/tune/tune_cost.h"
#include "sim_plant/tune/tune_outputs.h"
#include "sim_plant/tune/tune_space.h"
#include "sim_plant/tune/tune_state.h"
#include "sim_plant/walker/walker.h"
#include "tools/ankle_tune_dist.h"
#include "tools/ankle_tune_report.h"

static const char usage[] =
    "usage: ankle-tune OBJECTIVE.yaml --profile BASE.yaml --walker SET.yaml -o DIR\n"
    "                  [--jobs N] [--seed N] [--seeds N] [--rounds N] [--generations N]\n"
    "                  [--population N] [--evaluation S] [--check S] [--no-report] [--resume]\n"
    "Tunes BASE's patterns and PD law with the walker's parameters for the objective\n"
    "(profiles/objectives/README.md) and writes DIR/profile.yaml, DIR/walker.yaml and the\n"
    "report. The numbered options override the objective's optimiser section; --jobs\n"
    "(default 2) never changes the result. Under mpirun every rank evaluates a share.\n"
    "--resume goes on from DIR/state.tune (written after every generation, up to 256 MiB).\n"
    "Exit status: 0 done, 1 a file could not be read or written (or a run failed),\n"
    "2 usage.\n";

typedef struct {
    const char *objective, *profile, *walker, *out;
    int jobs, seeds, rounds, generations, population;
    uint64_t seed;
    double evaluation_s, check_s;
    bool no_report, resume;
} opts;

#define UNSET (-1)

typedef struct {
    double cost;
    double z[TUNE_MAX_DIM];
    tune_measures m;
} tune_best;

typedef struct {
    opts o;
    tune_dist dist;
    tune_objective obj;
    tune_space space;
    double cond_w[TUNE_MAX_CONDITIONS];
    tune_measures base_m;
    double base_cost;
    tune_best best;
    tune_best seed_best[TUNE_MAX_SEEDS]; /* each seed's best in this round */
    int round;                           /* the round running */
    int lambda;                          /* per seed */
    cmaes *c[TUNE_MAX_SEEDS];
    double *pop;               /* seeds x lambda rows of n */
    tune_measures *meas;       /* their measures */
    tune_measures *runs;       /* each candidate's runs, one per case (candidate-major) */
    const tune_case *case_set; /* the cases evaluate_all runs: the objective's, or the checks' */
    int n_case_set;
    double *cost, *sorted;
    tune_progress prog;
    struct timespec t0;
    bool state_limit_said; /* a state too large to resume from: said once */
} tuner;

/* ---- one candidate -------------------------------------------------------------- */

/* Run i: candidate i / cases in case i % cases. */
static void evaluate(void *ctx, int i, void *out)
{
    const tuner *t = ctx;
    const tune_case *k = &t->case_set[i % t->n_case_set];
    prof_profile p;
    walker_params_set w;
    const double *z = t->pop + (size_t)(i / t->n_case_set) * (size_t)t->space.n;
    if (tune_space_point(&t->space, z, &p, &w) != 0)
        return; /* out stays zero: not run */
    sil_options so;
    sil_default_options(&so);
    so.plant = "walker";
    so.walker_set = &w;
    so.profile = &p;
    so.duration_s = t->obj.evaluation_s;
    so.init_speed_m_s = k->init_speed_m_s;
    so.push_off_scale = k->push_off_scale;
    sil_result *r = malloc(sizeof *r);
    char err[600];
    const bool ran = r && sil_run(&so, r, err, sizeof err) == 0;
    if (r)
        tune_measure(&t->obj, r, ran, so.duration_s, out);
    free(r);
}

/* Candidates 0..n-1 of t->pop into t->meas: each in every case, this rank's
 * share of the runs in its jobs, merged over the ranks, then combined. */
static int evaluate_all(tuner *t, int n)
{
    const int cases = t->n_case_set, runs = n * cases;
    const size_t bytes = sizeof(tune_measures) * (size_t)runs;
    if (tune_dist_bcast(&t->dist, t->pop, sizeof(double) * (size_t)n * (size_t)t->space.n) != 0)
        return -1;
    memset(t->runs, 0, bytes);
    const int rc = pool_run(t->o.jobs, t->dist.rank, t->dist.size, runs, sizeof(tune_measures),
                            evaluate, t, t->runs);
    if (rc != 0) {
        /* its candidates would count as worst, and the result would depend on --jobs */
        fprintf(stderr, "ankle-tune: a worker process could not start or died: stopping\n");
        return -1;
    }
    if (tune_dist_merge(&t->dist, t->runs, bytes) != 0)
        return -1;
    for (int i = 0; i < n; i++)
        tune_measures_combine(t->runs + (size_t)i * (size_t)cases, cases, &t->meas[i]);
    return 0;
}

/* ---- the protocol ----------------------------------------------------------------- */

static int cmp(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return isnan(x) ? !isnan(y) : isnan(y) ? -1 : (x > y) - (x < y);
}

static double elapsed_s(const tuner *t)
{
    struct timespec t1;
    clock_gettime(CLOCK_MONOTONIC, &t1);
    return (double)(t1.tv_sec - t->t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t->t0.tv_nsec);
}

/* The base point: its measures, the condition weights, the first best. */
static int evaluate_base(tuner *t)
{
    memset(t->pop, 0, sizeof(double) * (size_t)t->space.n);
    if (evaluate_all(t, 1) != 0)
        return -1;
    t->base_m = t->meas[0];
    if (t->obj.n_conditions > 0 && !t->base_m.gait && t->dist.rank == 0)
        fprintf(stderr,
                "ankle-tune: warning: the base did not walk%s: the condition terms have no "
                "weight\n",
                t->obj.n_cases > 1 ? " in every case" : "");
    tune_condition_weights(&t->obj, &t->base_m, t->cond_w);
    t->base_cost = tune_cost(&t->obj, t->cond_w, &t->base_m);
    t->best.cost = isnan(t->base_cost) ? INFINITY : t->base_cost;
    memset(t->best.z, 0, sizeof t->best.z);
    t->best.m = t->base_m;
    return 0;
}

/* Seed s's value in round r: seed + r x seeds + s (profiles/objectives/README.md). */
static uint64_t seed_of(const tune_optimiser *p, int round, int s)
{
    return p->seed + (uint64_t)round * (uint64_t)p->seeds + (uint64_t)s;
}

/* A new optimiser per seed around the best so far. */
static int start_round(tuner *t, int round)
{
    const tune_optimiser *p = &t->obj.opt;
    for (int s = 0; s < p->seeds; s++) {
        cmaes_free(t->c[s]);
        t->c[s] = cmaes_new(t->space.n, t->best.z, p->sigma, p->population, seed_of(p, round, s));
        if (!t->c[s])
            return -1;
        t->seed_best[s].cost = INFINITY;
        memset(&t->seed_best[s].m, 0, sizeof t->seed_best[s].m);
    }
    return 0;
}

static void keep_if_better(tune_best *b, double cost, const double *z, int dim,
                           const tune_measures *m)
{
    if (cost < b->cost) {
        b->cost = cost;
        memcpy(b->z, z, sizeof(double) * (size_t)dim);
        b->m = *m;
    }
}

/* One generation of every seed; 0, or -1 when the evaluation failed. */
static int generation(tuner *t)
{
    const int seeds = t->obj.opt.seeds, n = seeds * t->lambda, dim = t->space.n;
    if (t->dist.rank == 0)
        for (int s = 0; s < seeds; s++)
            cmaes_ask(t->c[s], t->pop + (size_t)s * (size_t)t->lambda * (size_t)dim);
    if (evaluate_all(t, n) != 0)
        return -1;
    for (int i = 0; i < n; i++) {
        t->cost[i] = tune_cost(&t->obj, t->cond_w, &t->meas[i]);
        keep_if_better(&t->best, t->cost[i], t->pop + (size_t)i * (size_t)dim, dim, &t->meas[i]);
        keep_if_better(&t->seed_best[i / t->lambda], t->cost[i], t->pop + (size_t)i * (size_t)dim,
                       dim, &t->meas[i]);
    }
    if (t->dist.rank == 0)
        for (int s = 0; s < seeds; s++)
            cmaes_tell(t->c[s], t->cost + (size_t)s * (size_t)t->lambda);
    memcpy(t->sorted, t->cost, sizeof(double) * (size_t)n);
    qsort(t->sorted, (size_t)n, sizeof(double), cmp);
    return 0;
}

static void say_progress(const tuner *t, int round, int g)
{
    const tune_optimiser *p = &t->obj.opt;
    const int n = p->seeds * t->lambda;
    const double el = elapsed_s(t);
    const int done = round * p->generations + g + 1, all = p->rounds * p->generations;
    printf("round %d/%d gen %3d/%d  best %9.4f (base %.4f)  this gen best %9.4f median %9.4f"
           "  %5.0f s, at most %.0f s left\n",
           round + 1, p->rounds, g + 1, p->generations, t->best.cost, t->base_cost, t->sorted[0],
           t->sorted[n / 2], el, el / done * (all - done));
    fflush(stdout);
}

/* DIR/seeds.csv: the round's best of each seed. */
static int save_seeds(const tuner *t, char *err, size_t n)
{
    const tune_optimiser *p = &t->obj.opt;
    uint64_t values[TUNE_MAX_SEEDS];
    double costs[TUNE_MAX_SEEDS];
    tune_measures m[TUNE_MAX_SEEDS];
    for (int s = 0; s < p->seeds; s++) {
        values[s] = seed_of(p, t->round, s);
        costs[s] = t->seed_best[s].cost;
        m[s] = t->seed_best[s].m;
    }
    return tune_seeds_save(t->o.out, t->round, p->seeds, values, costs, m, t->best.cost, &t->best.m,
                           err, n);
}

/* A point's profile and walker set in dir. */
static int save_pair(const tuner *t, const char *dir, const double *z, const tune_provenance *pv,
                     char *err, size_t n)
{
    prof_profile p;
    walker_params_set w;
    if (tune_space_point(&t->space, z, &p, &w) != 0) {
        snprintf(err, n, "%s: the point has no profile", dir);
        return -1;
    }
    return tune_save_profile(dir, &p, pv, t->space.hw_torque_max_nm, err, n) != 0 ||
                   tune_save_walker(dir, &w, pv, err, n) != 0
               ? -1
               : 0;
}

static int make_dir(const char *dir, char *err, size_t n)
{
    struct stat st;
    if (mkdir(dir, 0777) == 0)
        return 0;
    const int e = errno;
    if (stat(dir, &st) == 0 && S_ISDIR(st.st_mode))
        return 0;
    snprintf(err, n, "cannot create %s: %s", dir, strerror(e));
    return -1;
}

/* DIR/NAME removed, so that no file of an earlier run's is taken for this one's. */
static int remove_output(const tuner *t, const char *name)
{
    char path[1024];
    if (snprintf(path, sizeof path, "%s/%s", t->o.out, name) >= (int)sizeof path) {
        fprintf(stderr, "ankle-tune: %s: path too long\n", t->o.out);
        return -1;
    }
    if (unlink(path) == 0 || errno == ENOENT)
        return 0;
    fprintf(stderr, "ankle-tune: cannot remove %s: %s\n", path, strerror(errno));
    return -1;
}

/* The checks' files, which the run writes again at its end (rank 0). */
static int remove_checks(const tuner *t)
{
    return remove_output(t, "cases.csv") != 0 || remove_output(t, "validation.csv") != 0 ? -1 : 0;
}

/* An earlier round's (or run's) DIR/seeds/SEED/ folders: only the pairs this
 * round keeps are left to be taken for seeds.csv's (rank 0). */
static int clear_seed_pairs(const tuner *t)
{
    static const char *const files[] = {"profile.yaml", "walker.yaml"};
    char dir[1024], path[1024 + 2 * 256 + 16]; /* a name in a folder is at most 255 bytes */
    if (snprintf(dir, sizeof dir, "%s/seeds", t->o.out) >= (int)sizeof dir) {
        fprintf(stderr, "ankle-tune: %s: path too long\n", t->o.out);
        return -1;
    }
    DIR *d = opendir(dir);
    if (!d)
        return errno == ENOENT ? 0 : -1;
    int rc = 0;
    for (struct dirent *e; (e = readdir(d));) {
        if (e->d_name[0] == '.')
            continue;
        for (int f = 0; f < 2; f++) {
            snprintf(path, sizeof path, "%s/%s/%s", dir, e->d_name, files[f]);
            if (unlink(path) != 0 && errno != ENOENT)
                rc = -1;
        }
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        if (rmdir(path) != 0 && errno != ENOENT)
            fprintf(stderr, "ankle-tune: warning: %s: %s: left as it is\n", path, strerror(errno));
    }
    closedir(d);
    if (rc != 0)
        fprintf(stderr, "ankle-tune: cannot clear %s of an earlier round's pairs\n", dir);
    return rc;
}

/* DIR/seeds/SEED/: each seed's best pair of this round, the points seeds.csv
 * measures (a seed that kept none has no folder). */
static int save_seed_pairs(const tuner *t, tune_provenance pv, char *err, size_t n)
{
    char dir[1024], point[64];
    if (snprintf(dir, sizeof dir, "%s/seeds/%llu", t->o.out, (unsigned long long)UINT64_MAX) >=
        (int)sizeof dir) {
        snprintf(err, n, "%s: path too long", t->o.out);
        return -1;
    }
    snprintf(dir, sizeof dir, "%s/seeds", t->o.out);
    if (make_dir(dir, err, n) != 0)
        return -1;
    const tune_optimiser *p = &t->obj.opt;
    for (int s = 0; s < p->seeds; s++) {
        const tune_best *b = &t->seed_best[s];
        const uint64_t seed = seed_of(p, t->round, s);
        if (b->cost == INFINITY)
            continue;
        snprintf(dir, sizeof dir, "%s/seeds/%llu", t->o.out, (unsigned long long)seed);
        snprintf(point, sizeof point, "seed %llu's best of round %d", (unsigned long long)seed,
                 t->round + 1);
        pv.point = point, pv.best_cost = b->cost, pv.best = &b->m;
        if (make_dir(dir, err, n) != 0 || save_pair(t, dir, b->z, &pv, err, n) != 0)
            return -1;
    }
    return 0;
}

/* The best so far as files, and each seed's (rank 0). */
static int save_best(const tuner *t)
{
    const tune_provenance pv = {.objective = t->o.objective,
                                .profile = t->o.profile,
                                .walker = t->o.walker,
                                .obj = &t->obj,
                                .lambda = t->lambda,
                                .generations_done = t->prog.n,
                                .base_cost = t->base_cost,
                                .best_cost = t->best.cost,
                                .base = &t->base_m,
                                .best = &t->best.m,
                                .cond_w = t->cond_w};
    char err[800];
    if (save_pair(t, t->o.out, t->best.z, &pv, err, sizeof err) != 0 ||
        tune_progress_save(&t->prog, t->o.out, err, sizeof err) != 0 ||
        save_seeds(t, err, sizeof err) != 0 || save_seed_pairs(t, pv, err, sizeof err) != 0) {
        fprintf(stderr, "ankle-tune: %s\n", err);
        return -1;
    }
    return 0;
}

/* The protocol's place after generation g of round (rank 0). A state too
 * large to resume from is not written (and an older one is removed); the run
 * goes on after saying so once. */
static int save_state(tuner *t, int round, int g, double round_before)
{
    static tune_state st; /* large */
    st.fingerprint = tune_fingerprint(&t->space, &t->obj);
    st.n = t->space.n;
    st.seeds = t->obj.opt.seeds;
    st.lambda = t->lambda;
    st.round = round;
    st.gen_done = g + 1;
    st.generations = t->obj.opt.generations;
    st.round_before = round_before;
    st.best_cost = t->best.cost;
    memcpy(st.best_z, t->best.z, sizeof st.best_z);
    for (int s = 0; s < st.seeds; s++) {
        st.seed_cost[s] = t->seed_best[s].cost;
        memcpy(st.seed_z[s], t->seed_best[s].z, sizeof st.seed_z[s]);
    }
    char err[800];
    const int rc =
        tune_state_save(t->o.out, &st, &t->prog, t->c, TUNE_STATE_MAX_BYTES, err, sizeof err);
    if (rc == 1 && !t->state_limit_said) {
        fprintf(stderr, "ankle-tune: warning: %s; this run cannot be resumed\n", err);
        t->state_limit_said = true;
    }
    if (rc < 0) {
        fprintf(stderr, "ankle-tune: %s\n", err);
        return -1;
    }
    return 0;
}

/* After generation g of round: the record, the files, the progress line. */
static int record(tuner *t, int round, int g, double round_before)
{
    const int n = t->obj.opt.seeds * t->lambda;
    if (t->dist.rank != 0)
        return 0;
    if (tune_progress_add(&t->prog, round, g, t->best.cost, t->sorted[0], t->sorted[n / 2],
                          elapsed_s(t)) != 0 ||
        save_best(t) != 0 || save_state(t, round, g, round_before) != 0)
        return -1;
    say_progress(t, round, g);
    return 0;
}

/* The cost a kept point had (+inf: none was kept, or the base itself did
 * not run; the loader refuses NaN and -inf). */
static bool same_cost(double now, double kept)
{
    return now == kept || kept == INFINITY;
}

/* Where the protocol was (rank 0 reads DIR/state.tune, every rank gets it),
 * and the best point's measures evaluated again: its cost must come back. */
static int resume(tuner *t, tune_state *st)
{
    int ok = 1;
    if (t->dist.rank == 0) {
        static tune_state want;
        want.fingerprint = tune_fingerprint(&t->space, &t->obj);
        want.n = t->space.n, want.seeds = t->obj.opt.seeds, want.lambda = t->lambda;
        want.generations = t->obj.opt.generations;
        char err[800];
        if (tune_state_load(t->o.out, &want, st, &t->prog, t->c, err, sizeof err) != 0) {
            fprintf(stderr, "ankle-tune: %s\n", err);
            ok = 0;
        }
    }
    if (tune_dist_bcast(&t->dist, &ok, sizeof ok) != 0 || !ok ||
        tune_dist_bcast(&t->dist, st, sizeof *st) != 0)
        return -1;
    const int seeds = t->obj.opt.seeds, dim = t->space.n;
    memcpy(t->pop, st->best_z, sizeof(double) * (size_t)dim);
    for (int s = 0; s < seeds; s++)
        memcpy(t->pop + (size_t)(s + 1) * (size_t)dim, st->seed_z[s], sizeof(double) * (size_t)dim);
    if (evaluate_all(t, 1 + seeds) != 0)
        return -1;
    t->best = (tune_best){.cost = INFINITY};
    keep_if_better(&t->best, st->best_cost, st->best_z, dim, &t->meas[0]);
    for (int s = 0; s < seeds; s++) {
        t->seed_best[s] = (tune_best){.cost = INFINITY};
        keep_if_better(&t->seed_best[s], st->seed_cost[s], st->seed_z[s], dim, &t->meas[s + 1]);
    }
    for (int k = 0; k <= seeds; k++)
        if (!same_cost(tune_cost(&t->obj, t->cond_w, &t->meas[k]),
                       k ? st->seed_cost[k - 1] : st->best_cost)) {
            if (t->dist.rank == 0)
                fprintf(stderr,
                        "ankle-tune: cannot resume from %s/state.tune: a point it kept "
                        "no longer costs what it did (another build or another base?)\n",
                        t->o.out);
            return -1;
        }
    return 0;
}

/* The rounds until one improves by less than the tolerance; --resume goes
 * on from the state file's place. */
static int run_protocol(tuner *t)
{
    const tune_optimiser *p = &t->obj.opt;
    static tune_state st; /* large */
    st.round = 0, st.gen_done = 0;
    if (t->o.resume && resume(t, &st) != 0)
        return -1;
    /* an earlier run's (kept when a resume is refused), which a failure of this one would leave */
    if (t->dist.rank == 0 && remove_checks(t) != 0)
        return -1;
    t->round = st.round; /* (a resume with fewer --rounds runs none: its files keep their round) */
    double before = t->o.resume ? st.round_before : t->best.cost;
    for (int round = st.round; round < p->rounds; round++) {
        const bool resumed = t->o.resume && round == st.round;
        t->round = round;
        if (!resumed) {
            before = t->best.cost;
            if (start_round(t, round) != 0 || (t->dist.rank == 0 && clear_seed_pairs(t) != 0))
                return -1;
        }
        for (int g = resumed ? st.gen_done : 0; g < p->generations; g++)
            if (generation(t) != 0 || record(t, round, g, before) != 0)
                return -1;
        if (!(before - t->best.cost > p->tolerance * fabs(before))) {
            if (t->dist.rank == 0 && round + 1 < p->rounds)
                printf("ankle-tune: round %d improved the cost by less than %g %%: done\n",
                       round + 1, 100.0 * p->tolerance);
            break; /* every rank takes the same decision: the costs are merged */
        }
    }
    return 0;
}

/* ---- the checks after the run ------------------------------------------------------- */

#define PAIR_BASE (-1)
#define PAIR_BEST (-2)

/* The pairs of the checks after the run, each run in each case: the base,
 * each seed's best, the run's best (their points in t->pop). */
typedef struct {
    tune_case cases[TUNE_MAX_CASES + TUNE_MAX_VALIDATION]; /* the objective's, then validation's */
    int n_objective, n_validation;
    int who[TUNE_MAX_SEEDS + 2]; /* PAIR_BASE, PAIR_BEST or a seed */
    int n_pairs;
} pair_checks;

/* DIR/NAME from the runs of the pairs in cases first..first+nc-1, and a line
 * saying how many walked, headed by what (rank 0). */
static int save_case_rows(const tuner *t, const pair_checks *k, int first, int nc, const char *name,
                          const char *what)
{
    static tune_case_row rows[(TUNE_MAX_SEEDS + 2) * (TUNE_MAX_CASES + TUNE_MAX_VALIDATION)];
    const int stride = k->n_objective + k->n_validation;
    printf("ankle-tune: %s, %g s each; walked:", what, t->obj.evaluation_s);
    for (int i = 0; i < k->n_pairs; i++) {
        int walked = 0;
        for (int c = 0; c < nc; c++) {
            const tune_case *kc = &k->cases[first + c];
            tune_case_row *v = &rows[i * nc + c];
            if (k->who[i] < 0)
                snprintf(v->pair, sizeof v->pair, "%s", k->who[i] == PAIR_BASE ? "base" : "best");
            else
                snprintf(v->pair, sizeof v->pair, "%llu",
                         (unsigned long long)seed_of(&t->obj.opt, t->round, k->who[i]));
            v->init_speed_m_s =
                kc->init_speed_m_s > 0.0 ? kc->init_speed_m_s : WALKER_INIT_SPEED_M_S;
            v->push_off_scale = kc->push_off_scale;
            v->m = t->runs[i * stride + first + c];
            v->cost = tune_cost(&t->obj, t->cond_w, &v->m);
            walked += v->m.gait;
        }
        printf(" %s%s %d/%d", k->who[i] < 0 ? "" : "seed ", rows[i * nc].pair, walked, nc);
    }
    printf("\n");
    char err[800];
    if (tune_case_rows_save(t->o.out, name, rows, k->n_pairs * nc, err, sizeof err) != 0) {
        fprintf(stderr, "ankle-tune: %s\n", err);
        return -1;
    }
    return 0;
}

/* The validation cases the base profile can take (a push-off scale of a
 * profile without push-off, or one the device would refuse, is left out),
 * after the objective's own in k->cases. */
static void choose_cases(const tuner *t, pair_checks *k)
{
    k->n_objective = t->obj.n_cases;
    memcpy(k->cases, t->obj.cases, sizeof(tune_case) * (size_t)k->n_objective);
    k->n_validation = 0;
    for (int c = 0; c < t->obj.n_validation; c++) {
        const tune_case *v = &t->obj.validation[c];
        prof_profile p = t->space.profile;
        prof_error e;
        int where;
        if (v->push_off_scale == 1.0 ||
            push_off_scale_checked(&p, v->push_off_scale, t->space.hw_torque_max_nm, &e, &where) ==
                PUSH_OFF_SCALED)
            k->cases[k->n_objective + k->n_validation++] = *v;
    }
}

/* The base, each seed's best and the run's best into t->pop and k->who. */
static void choose_pairs(tuner *t, pair_checks *k)
{
    const int dim = t->space.n;
    k->n_pairs = 0;
    memset(t->pop, 0, sizeof(double) * (size_t)dim);
    k->who[k->n_pairs++] = PAIR_BASE;
    for (int s = 0; s < t->obj.opt.seeds; s++)
        if (t->seed_best[s].cost != INFINITY) {
            memcpy(t->pop + (size_t)k->n_pairs * (size_t)dim, t->seed_best[s].z,
                   sizeof(double) * (size_t)dim);
            k->who[k->n_pairs++] = s;
        }
    memcpy(t->pop + (size_t)k->n_pairs * (size_t)dim, t->best.z, sizeof(double) * (size_t)dim);
    k->who[k->n_pairs++] = PAIR_BEST; /* profile.yaml's: it may be an earlier round's */
}

/* After the run, the base, each seed's best pair and the run's best walk
 * in each of the objective's cases (cases.csv: each case's measures, where
 * seeds.csv has their means over the cases) and in every validation case
 * (validation.csv: a change that fits only the trajectories it was tuned
 * on shows there). */
static int check_pairs(tuner *t)
{
    static pair_checks k;
    choose_cases(t, &k);
    if (k.n_validation < t->obj.n_validation && t->dist.rank == 0)
        printf("ankle-tune: validation: %d push-off case(s) left out: %s cannot take them\n",
               t->obj.n_validation - k.n_validation, t->o.profile);
    choose_pairs(t, &k);
    t->case_set = k.cases, t->n_case_set = k.n_objective + k.n_validation;
    const int rc = evaluate_all(t, k.n_pairs); /* (its measures over all cases are not used) */
    t->case_set = t->obj.cases, t->n_case_set = t->obj.n_cases;
    if (rc != 0)
        return -1;
    if (t->dist.rank != 0)
        return 0;
    char what[64];
    snprintf(what, sizeof what, "the objective's %d case(s)", k.n_objective);
    if (save_case_rows(t, &k, 0, k.n_objective, "cases.csv", what) != 0)
        return -1;
    if (k.n_validation == 0)
        return remove_output(t, "validation.csv");
    snprintf(what, sizeof what, "validation, %d case(s) the search did not see", k.n_validation);
    return save_case_rows(t, &k, k.n_objective, k.n_validation, "validation.csv", what);
}

/* ---- set-up ------------------------------------------------------------------------ */

/* The objective's tune.split_legs: the walker set from path, one reflex per leg. */
static int split_legs(walker_params_set *w, const char *objective, const char *path)
{
    walker_model wk;
    walker_model_init(&wk, w->muscle_set);
    char err[200];
    if (walker_params_split_legs(w, &wk, err, sizeof err) != 0) {
        fprintf(stderr, "ankle-tune: %s: tune: split_legs: %s: %s\n", objective, path, err);
        return -1;
    }
    return 0;
}

/* The objective's tune.feedforward: a feed-forward excitation with peak 0
 * for every muscle of the walker set from path that has none. */
static int add_feedforward(walker_params_set *w, const char *objective, const char *path)
{
    walker_model wk;
    walker_model_init(&wk, w->muscle_set);
    char err[200];
    if (walker_params_add_feedforward(w, &wk, err, sizeof err) < 0) {
        fprintf(stderr, "ankle-tune: %s: tune: feedforward: %s: %s\n", objective, path, err);
        return -1;
    }
    return 0;
}

static int load_inputs(tuner *t)
{
    const opts *o = &t->o;
    sy_error ye;
    char err[800];
    if (tune_objective_load(o->objective, &t->obj, &ye) != 0) {
        sy_format_error(&ye, err, sizeof err);
        fprintf(stderr, "ankle-tune: %s\n", err);
        return -1;
    }
    fw_config cfg;
    fw_default_config(&cfg, 1000.0f);
    prof_profile base;
    walker_params_set w;
    if (prof_yaml_load_file(o->profile, cfg.ctl.safety.hw_torque_max_nm, &base, &ye) != 0) {
        prof_yaml_format_error(&ye, err, sizeof err);
        fprintf(stderr, "ankle-tune: %s\n", err);
        return -1;
    }
    if (walker_params_load(o->walker, &w, err, sizeof err) != 0) {
        fprintf(stderr, "ankle-tune: %s\n", err);
        return -1;
    }
    if (t->obj.moves.feedforward && add_feedforward(&w, o->objective, o->walker) != 0)
        return -1;
    if (t->obj.moves.split_legs && split_legs(&w, o->objective, o->walker) != 0)
        return -1;
    if (tune_space_init(&t->space, &t->obj, &base, &w, cfg.ctl.safety.hw_torque_max_nm) != 0) {
        fprintf(stderr,
                "ankle-tune: %s: nothing to tune: %s is passive and the walker does not "
                "move (tune: walker: true)\n",
                o->objective, o->profile);
        return -1;
    }
    return 0;
}

/* The command line's numbers over the objective's optimiser section. */
static void apply_overrides(tuner *t)
{
    const opts *o = &t->o;
    tune_optimiser *p = &t->obj.opt;
    if (o->seeds != UNSET)
        p->seeds = o->seeds;
    if (o->rounds != UNSET)
        p->rounds = o->rounds;
    if (o->generations != UNSET)
        p->generations = o->generations;
    if (o->population != UNSET)
        p->population = o->population;
    if (o->seed != (uint64_t)UNSET)
        p->seed = o->seed;
    if (o->evaluation_s > 0)
        t->obj.evaluation_s = o->evaluation_s;
}

static int allocate(tuner *t)
{
    cmaes *probe = cmaes_new(t->space.n, t->best.z, 1.0, t->obj.opt.population, 0);
    if (!probe)
        return -1;
    t->lambda = cmaes_lambda(probe);
    cmaes_free(probe);
    const size_t n = (size_t)t->obj.opt.seeds * (size_t)t->lambda;
    const size_t pairs = (size_t)t->obj.opt.seeds + 2; /* the checks': base, seeds, best */
    const size_t rows = n > pairs ? n : pairs;
    t->pop = calloc(rows * (size_t)t->space.n, sizeof(double));
    t->meas = calloc(rows, sizeof(tune_measures));
    const size_t runs = n * (size_t)t->obj.n_cases,
                 checks = pairs * (size_t)(t->obj.n_cases + t->obj.n_validation);
    t->runs = calloc(runs > checks ? runs : checks, sizeof(tune_measures));
    t->case_set = t->obj.cases, t->n_case_set = t->obj.n_cases;
    t->cost = calloc(n, sizeof(double));
    t->sorted = calloc(n, sizeof(double));
    return t->pop && t->meas && t->runs && t->cost && t->sorted ? 0 : -1;
}

static int make_out_dir(const char *dir)
{
    char err[800];
    if (make_dir(dir, err, sizeof err) == 0)
        return 0;
    fprintf(stderr, "ankle-tune: %s\n", err);
    return -1;
}

/* Each case's push-off scale applied to the base profile: a case the device
 * would refuse at the base is an error here, not a candidate without a cost. */
static int check_cases(const tuner *t)
{
    for (int c = 0; c < t->obj.n_cases; c++) {
        const double scale = t->obj.cases[c].push_off_scale;
        prof_profile p = t->space.profile;
        prof_error e = PROF_OK;
        int where = 0;
        if (scale == 1.0)
            continue;
        switch (push_off_scale_checked(&p, scale, t->space.hw_torque_max_nm, &e, &where)) {
        case PUSH_OFF_NONE:
            fprintf(stderr,
                    "ankle-tune: %s: case %d: push_off_scale %g: %s has no push-off pattern\n",
                    t->o.objective, c + 1, scale, t->o.profile);
            return -1;
        case PUSH_OFF_REFUSED:
            fprintf(stderr,
                    "ankle-tune: %s: case %d: %s with its push-off scaled by %g: %s (at %d)\n",
                    t->o.objective, c + 1, t->o.profile, scale, prof_error_text(e), where);
            return -1;
        case PUSH_OFF_SCALED:
            break;
        }
    }
    return 0;
}

static int set_up(tuner *t)
{
    if (load_inputs(t) != 0 || check_cases(t) != 0)
        return -1;
    apply_overrides(t);
    if (allocate(t) != 0) {
        fprintf(stderr, "ankle-tune: out of memory\n");
        return -1;
    }
    return t->dist.rank == 0 ? make_out_dir(t->o.out) : 0;
}

/* ---- the command line -------------------------------------------------------------- */

#define OPT(f) CLI_FIELD(opts, f)
static const cli_opt options[] = {
    {"--help", .kind = CLI_HELP},
    {"--profile", OPT(profile)},
    {"--walker", OPT(walker)},
    {"-o", OPT(out)},
    {"--jobs", OPT(jobs), .lo = 1, .hi = 256, .whole = true},
    {"--seed", OPT(seed), .lo = 0, .hi = 1e9, .whole = true},
    {"--seeds", OPT(seeds), .lo = 1, .hi = TUNE_MAX_SEEDS, .whole = true},
    {"--rounds", OPT(rounds), .lo = 1, .hi = 100, .whole = true},
    {"--generations", OPT(generations), .lo = 1, .hi = 100000, .whole = true},
    {"--population", OPT(population), .lo = 2, .hi = 1000, .whole = true},
    {"--evaluation", OPT(evaluation_s), .lo = 1, .hi = 600},
    {"--check", OPT(check_s), .lo = 1, .hi = 600},
    {"--no-report", OPT(no_report)},
    {"--resume", OPT(resume)},
};
#define N_OPTIONS (sizeof options / sizeof options[0])

static int parse_options(int argc, char **argv, opts *o)
{
    const int asked = cli_help_version(argc, argv, "ankle-tune", usage);
    if (asked >= 0)
        return asked;
    if (argc < 2) {
        fputs(usage, stderr);
        return 2;
    }
    if (argv[1][0] == '-') {
        fprintf(stderr,
                "ankle-tune: the objective file comes first, found '%s' (ankle-tune --help)\n",
                argv[1]);
        return 2;
    }
    o->objective = argv[1];
    int at = 0;
    switch (cli_parse(options, N_OPTIONS, argc - 1, argv + 1, o, &at)) {
    case CLI_WANTS_HELP:
        fputs(usage, stdout);
        return output_close_stdout("ankle-tune") == 0 ? 0 : 1;
    case CLI_REFUSED:
        fprintf(stderr,
                "ankle-tune: unknown option or a bad or missing value: '%s' "
                "(ankle-tune --help)\n",
                argv[at + 1]);
        return 2;
    case CLI_PARSED:
        break;
    }
    if (!o->profile || !o->walker || !o->out) {
        fputs(usage, stderr);
        return 2;
    }
    return -1;
}

/* Under MPI each rank evaluates its share in its own process (a fork after
 * MPI_Init is not safe with every transport): more ranks, not --jobs. */
static int one_job_per_rank(opts *o, int argc, char **argv)
{
    for (int i = 1; i < argc; i++)
        if (strcmp(argv[i], "--jobs") == 0 && o->jobs > 1) {
            fprintf(stderr, "ankle-tune: --jobs under mpirun: each rank runs its share in "
                            "process; give mpirun more ranks instead\n");
            return 2;
        }
    o->jobs = 1;
    return -1;
}

static void clean_up(tuner *t)
{
    for (int s = 0; s < TUNE_MAX_SEEDS; s++)
        cmaes_free(t->c[s]);
    free(t->pop);
    free(t->meas);
    free(t->runs);
    free(t->cost);
    free(t->sorted);
    tune_progress_free(&t->prog);
}

static int tune(tuner *t)
{
    if (set_up(t) != 0 || evaluate_base(t) != 0)
        return 1;
    if (t->dist.rank == 0)
        printf("ankle-tune: %s: %d numbers (%d of the profile), %d seeds x %d candidates, %d "
               "rank(s) x %d job(s), %g s per candidate in each of %d case(s); base cost %.4f\n",
               t->obj.name, t->space.n, t->space.n_profile, t->obj.opt.seeds, t->lambda,
               t->dist.size, t->o.jobs, t->obj.evaluation_s, t->obj.n_cases, t->base_cost);
    if (run_protocol(t) != 0)
        return 1;
    if (t->dist.rank == 0 && save_best(t) != 0) /* a resumed run that had ended ran nothing */
        return 1;
    if (check_pairs(t) != 0)
        return 1;
    if (t->dist.rank != 0 || t->o.no_report)
        return 0;
    char err[800];
    if (tune_progress_plot(&t->prog, t->obj.name, t->o.out, err, sizeof err) != 0) {
        fprintf(stderr, "ankle-tune: %s\n", err);
        return 1;
    }
    return tune_report(t->o.out, t->o.profile, t->o.walker, t->o.check_s) == 0 ? 0 : 1;
}

int main(int argc, char **argv)
{
    static tuner t; /* large: the best point and the space */
    t.o = (opts){.jobs = 2,
                 .seeds = UNSET,
                 .rounds = UNSET,
                 .generations = UNSET,
                 .population = UNSET,
                 .seed = (uint64_t)UNSET,
                 .check_s = 30};
    if (tune_dist_start(&argc, &argv, &t.dist) != 0)
        return 1;
    int rc = parse_options(argc, argv, &t.o); /* help and version close stdout themselves */
    if (rc < 0 && t.dist.mpi)
        rc = one_job_per_rank(&t.o, argc, argv);
    if (rc < 0) {
        clock_gettime(CLOCK_MONOTONIC, &t.t0);
        rc = tune(&t);
        if (rc == 0 && t.dist.rank == 0 && output_close_stdout("ankle-tune") != 0)
            rc = 1;
    }
    clean_up(&t);
    if (rc != 0)
        tune_dist_abort(&t.dist, rc);
    tune_dist_stop(&t.dist);
    return rc;
}
