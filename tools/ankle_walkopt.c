/* SPDX-License-Identifier: Apache-2.0 */
/*
 * ankle-walkopt: CMA-ES over the walker's reflex and initial-state
 * parameters, each candidate a full SIL run (firmware, CAN loopback, drive
 * emulator, walker). Candidates are evaluated in parallel worker processes;
 * the run is deterministic for a seed (whatever the number of jobs) and can
 * be resumed from its state file.
 *
 * Cost of a candidate, lower is better:
 *   100 (1 - t_walked / duration)                     not falling
 * + 100 max(0, |v - v_mid| - v_half)                  speed in the wanted band
 * + metabolic cost of transport (J/(kg m), Wang2012)  effort
 * + kin_weight * kinematics RMSE (deg) vs Bovi 2011   looking like walking
 * + grf_weight * ground-force RMSE (BW) vs Bovi 2011
 * and the study's condition terms (seeds/004), each with its own weight:
 * + w_effort_extra * metabolic cost                    MC
 * + w_knee_intact * intact knee peak (BW)              IJL, IRJL
 * + w_knee_residual * residual knee peak (BW)          RJL, IRJL
 * + w_wbam * WBAM range difference between the halves  DynBal
 */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "firmware/host/file_read.h"
#include "firmware/host/file_replace.h"
#include "sim_plant/sil/sil.h"
#include "sim_plant/walker/walker_params.h"
#include "sim_plant/optim/cmaes.h"
#include "firmware/host/output.h"

static const char usage[] =
    "usage: ankle-walkopt --init FILE --out FILE [--profile FILE] [--seed N] [--jobs N]\n"
    "                     [--generations N] [--pop N] [--duration S] [--speed LO:HI]\n"
    "                     [--std-factor F] [--kin-weight W] [--grf-weight W] [--state FILE]\n"
    "                     [--resume]\n"
    "                     [--w-effort W] [--w-knee-intact W] [--w-knee-residual W] [--w-wbam W]\n"
    "Optimises the walker's parameters (starting from --init) for the profile, writes the\n"
    "best set to --out after every generation, and the optimiser state to --state\n"
    "(default OUT.cmaes); --resume continues from that state.\n";

typedef struct {
    const char *profile, *init, *out, *state;
    uint64_t seed;
    int jobs, generations, pop;
    double duration_s, v_lo, v_hi, std_factor, kin_weight, grf_weight;
    double w_effort_extra, w_knee_intact, w_knee_residual, w_wbam;
    bool resume;
} opts;

typedef struct {
    walker_params_set base;
    double x0[WALKER_PARAMS_MAX_VECTOR], std[WALKER_PARAMS_MAX_VECTOR];
    int n;
} problem;

static void candidate(const problem *pb, const double *z, walker_params_set *w)
{
    double x[WALKER_PARAMS_MAX_VECTOR];
    for (int i = 0; i < pb->n; i++)
        x[i] = pb->x0[i] + pb->std[i] * z[i];
    *w = pb->base;
    walker_params_from_vector(w, x);
}

static double evaluate(const opts *o, const problem *pb, const double *z, sil_result *r)
{
    walker_params_set w;
    candidate(pb, z, &w);
    sil_options so;
    sil_default_options(&so);
    so.plant = "walker";
    so.walker_set = &w;
    so.profile_path = o->profile;
    so.duration_s = o->duration_s;
    char err[600];
    if (sil_run(&so, r, err, sizeof err) != 0)
        return NAN;
    const patient_result *p = &r->pt;
    const double walked = p->fell ? p->t_fell_s : p->sim_s;
    /* the walker starts once the prosthesis is active: its time is the run's minus that */
    const double t_total = fmax(o->duration_s - (r->sim_s - p->sim_s), 1e-3);
    const double v = p->fell || p->strides_residual < 2 ? p->distance_m / fmax(walked, 0.1)
                                                        : p->walking_speed_m_s;
    const double mid = 0.5 * (o->v_lo + o->v_hi), half = 0.5 * (o->v_hi - o->v_lo);
    double cost = 100.0 * (1.0 - walked / t_total) + 100.0 * fmax(0.0, fabs(v - mid) - half);
    if (!p->fell && p->strides_residual >= 2)
        cost += (1.0 + o->w_effort_extra) * p->metabolic_cost_j_per_kg_m +
                o->kin_weight * p->kinematics_rmse_deg + o->grf_weight * p->grf_rmse_bw +
                o->w_knee_intact * p->knee_load_peak_bw_intact +
                o->w_knee_residual * p->knee_load_peak_bw_residual +
                o->w_wbam * fabs(p->wbam_range_difference);
    else
        cost += 20.0; /* no measured effort: worse than any walker */
    return isfinite(cost) ? cost : NAN;
}

/* Evaluate a population with `jobs` forked workers; candidate i goes to worker i % jobs. */
static int evaluate_all(const opts *o, const problem *pb, const double *pop, int lambda,
                        double *cost)
{
    int fds[64][2];
    pid_t pid[64];
    const int jobs = o->jobs < lambda ? o->jobs : lambda;
    for (int j = 0; j < jobs; j++) {
        if (pipe(fds[j]) != 0)
            return -1;
        pid[j] = fork();
        if (pid[j] < 0)
            return -1;
        if (pid[j] == 0) {
            close(fds[j][0]);
            for (int i = j; i < lambda; i += jobs) {
                sil_result r;
                const double c = evaluate(o, pb, pop + (size_t)i * pb->n, &r);
                if (write(fds[j][1], &c, sizeof c) != (ssize_t)sizeof c)
                    _exit(1);
            }
            _exit(0);
        }
        close(fds[j][1]);
    }
    int rc = 0;
    for (int j = 0; j < jobs; j++) {
        for (int i = j; i < lambda; i += jobs) {
            double c;
            if (read(fds[j][0], &c, sizeof c) != (ssize_t)sizeof c) {
                c = NAN;
                rc = -1;
            }
            cost[i] = c;
        }
        close(fds[j][0]);
        int st;
        waitpid(pid[j], &st, 0);
    }
    return rc;
}

/* Far above the largest walker state: WALKER_PARAMS_MAX_VECTOR parameters give C and B
 * 2 x 300^2 hex floats, about 5 MB. */
#define STATE_MAX_BYTES (64u << 20)

/* The optimiser state: a regular file, read whole, then checked by cmaes_load. */
static cmaes *load_state(const char *path)
{
    char *buf, why[256];
    size_t len;
    if (file_read_regular(path, STATE_MAX_BYTES, &buf, &len, why, sizeof why) != 0) {
        fprintf(stderr, "ankle-walkopt: cannot resume from %s: %s\n", path, why);
        return NULL;
    }
    FILE *f = len > 0 ? fmemopen(buf, len, "r") : NULL;
    cmaes *c = f ? cmaes_load(f) : NULL;
    if (f)
        fclose(f);
    free(buf);
    if (!c)
        fprintf(stderr, "ankle-walkopt: cannot resume from %s: not a valid optimiser state\n",
                path);
    return c;
}

static int cmp(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return isnan(x) ? 1 : isnan(y) ? -1 : (x > y) - (x < y);
}

/* The optimiser state to path; 0, or -1 with "cannot write PATH: REASON" in err. */
/* The optimiser state, replaced atomically: an interrupt never leaves half a file. */
static int save_state(const cmaes *c, const char *path, char *err, size_t n)
{
    file_replace r;
    if (file_replace_begin(&r, path, err, n) != 0)
        return -1;
    if (cmaes_save(c, r.f) != 0) {
        file_replace_abort(&r);
        snprintf(err, n, "cannot write %s: write error", path);
        return -1;
    }
    return file_replace_commit(&r, err, n);
}

static bool num(const char *s, double lo, double hi, double *v)
{
    char *e;
    if (!s)
        return false;
    errno = 0;
    *v = strtod(s, &e);
    return e != s && !*e && !errno && *v >= lo && *v <= hi;
}

int main(int argc, char **argv)
{
    opts o = {.profile = "profiles/pow.yaml",
              .seed = 1,
              .jobs = 2,
              .generations = 100,
              .pop = 0,
              .duration_s = 10,
              .v_lo = 1.2,
              .v_hi = 1.35,
              .std_factor = 0.05,
              .kin_weight = 0.05};
    char state_buf[600];
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        double d;
        if (!strcmp(a, "--help")) {
            fputs(usage, stdout);
            return output_close_stdout("ankle-walkopt") == 0 ? 0 : 1;
        } else if (!strcmp(a, "--resume")) {
            o.resume = true;
        } else if (!strcmp(a, "--init") && v) {
            o.init = v, i++;
        } else if (!strcmp(a, "--out") && v) {
            o.out = v, i++;
        } else if (!strcmp(a, "--profile") && v) {
            o.profile = v, i++;
        } else if (!strcmp(a, "--state") && v) {
            o.state = v, i++;
        } else if (!strcmp(a, "--seed") && num(v, 0, 1e15, &d)) {
            o.seed = (uint64_t)d, i++;
        } else if (!strcmp(a, "--jobs") && num(v, 1, 64, &d)) {
            o.jobs = (int)d, i++;
        } else if (!strcmp(a, "--generations") && num(v, 1, 100000, &d)) {
            o.generations = (int)d, i++;
        } else if (!strcmp(a, "--pop") && num(v, 2, 1000, &d)) {
            o.pop = (int)d, i++;
        } else if (!strcmp(a, "--duration") && num(v, 1, 600, &d)) {
            o.duration_s = d, i++;
        } else if (!strcmp(a, "--std-factor") && num(v, 1e-4, 10, &d)) {
            o.std_factor = d, i++;
        } else if (!strcmp(a, "--kin-weight") && num(v, 0, 100, &d)) {
            o.kin_weight = d, i++;
        } else if (!strcmp(a, "--grf-weight") && num(v, 0, 1000, &d)) {
            o.grf_weight = d, i++;
        } else if (!strcmp(a, "--w-effort") && num(v, 0, 1000, &d)) {
            o.w_effort_extra = d, i++;
        } else if (!strcmp(a, "--w-knee-intact") && num(v, 0, 1000, &d)) {
            o.w_knee_intact = d, i++;
        } else if (!strcmp(a, "--w-knee-residual") && num(v, 0, 1000, &d)) {
            o.w_knee_residual = d, i++;
        } else if (!strcmp(a, "--w-wbam") && num(v, 0, 10000, &d)) {
            o.w_wbam = d, i++;
        } else if (!strcmp(a, "--speed") && v && sscanf(v, "%lf:%lf", &o.v_lo, &o.v_hi) == 2 &&
                   o.v_lo < o.v_hi) {
            i++;
        } else {
            fprintf(stderr, "ankle-walkopt: bad or incomplete option '%s'\n%s", a, usage);
            return 2;
        }
    }
    if (!o.init || !o.out) {
        fputs(usage, stderr);
        return 2;
    }
    if (!o.state) {
        snprintf(state_buf, sizeof state_buf, "%s.cmaes", o.out);
        o.state = state_buf;
    }
    problem pb;
    char err[600];
    if (walker_params_load(o.init, &pb.base, err, sizeof err) != 0) {
        fprintf(stderr, "ankle-walkopt: %s\n", err);
        return 1;
    }
    pb.n = walker_params_vector(&pb.base, pb.x0, NULL);
    for (int i = 0; i < pb.n; i++)
        pb.std[i] = o.std_factor * fabs(pb.x0[i]) + 0.01;
    cmaes *c = NULL;
    if (o.resume) {
        c = load_state(o.state);
        if (!c)
            return 1;
        if (cmaes_dim(c) != pb.n) {
            fprintf(stderr, "ankle-walkopt: %s has %d parameters, %s has %d\n", o.state,
                    cmaes_dim(c), o.init, pb.n);
            return 1;
        }
    } else {
        double z0[WALKER_PARAMS_MAX_VECTOR] = {0};
        c = cmaes_new(pb.n, z0, 1.0, o.pop, o.seed);
    }
    if (!c)
        return 1;
    const int lambda = cmaes_lambda(c);
    double *pop = malloc(sizeof(double) * (size_t)lambda * (size_t)pb.n);
    double *cost = malloc(sizeof(double) * (size_t)lambda),
           *sorted = malloc(sizeof(double) * (size_t)lambda);
    if (!pop || !cost || !sorted)
        return 1;
    printf("ankle-walkopt: %d parameters, population %d, %d jobs, %g s per candidate, seed %llu, "
           "profile %s\n",
           pb.n, lambda, o.jobs, o.duration_s, (unsigned long long)o.seed, o.profile);
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    const int g0 = cmaes_generation(c);
    for (int g = g0; g < o.generations; g++) {
        cmaes_ask(c, pop);
        if (evaluate_all(&o, &pb, pop, lambda, cost) != 0)
            fprintf(stderr, "ankle-walkopt: a worker failed; its candidates count as worst\n");
        cmaes_tell(c, cost);
        memcpy(sorted, cost, sizeof(double) * (size_t)lambda);
        qsort(sorted, (size_t)lambda, sizeof(double), cmp);
        double best;
        const double *zb = cmaes_best(c, &best);
        walker_params_set w;
        candidate(&pb, zb, &w);
        char header[900];
        snprintf(header, sizeof header,
                 "Walker parameters found by ankle-walkopt (generation %d, cost %.4f).\n"
                 "Reproduce: build/ankle-walkopt --init %s --out %s --profile %s --seed %llu\n"
                 "  --generations %d --pop %d --duration %g --speed %g:%g --std-factor %g\n"
                 "  --kin-weight %g --grf-weight %g --w-effort %g --w-knee-intact %g "
                 "--w-knee-residual %g\n"
                 "  --w-wbam %g (any --jobs)",
                 cmaes_generation(c), best, o.init, o.out, o.profile, (unsigned long long)o.seed,
                 o.generations, lambda, o.duration_s, o.v_lo, o.v_hi, o.std_factor, o.kin_weight,
                 o.grf_weight, o.w_effort_extra, o.w_knee_intact, o.w_knee_residual, o.w_wbam);
        if (walker_params_save(o.out, &w, header, err, sizeof err) != 0 ||
            save_state(c, o.state, err, sizeof err) != 0) {
            fprintf(stderr, "ankle-walkopt: %s\n", err);
            return 1;
        }
        clock_gettime(CLOCK_MONOTONIC, &t1);
        const double el =
            (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
        const double left = el / (g + 1 - g0) * (o.generations - g - 1);
        printf("gen %4d/%d  best %9.4f  this gen best %9.4f median %9.4f  sigma %.3f  %5.0f s, "
               "about %.0f s left\n",
               g + 1, o.generations, best, sorted[0], sorted[lambda / 2], cmaes_sigma(c), el, left);
        if (fflush(stdout) != 0 || ferror(stdout))
            break; /* progress cannot be shown: stop here, output_close_stdout says why */
    }
    free(pop);
    free(cost);
    free(sorted);
    cmaes_free(c);
    return output_close_stdout("ankle-walkopt") == 0 ? 0 : 1;
}
