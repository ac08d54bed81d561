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
 * With --push-off-scales, each candidate walks once per scale with the
 * profile's push-off patterns scaled (sim_plant/analysis/push_off.h); with
 * --init-speeds, once per starting speed (each scale at each speed); with
 * --sensor-noise, every walk has noisy sensors (sim_plant/walker/patient.h),
 * each with its own noise stream. Its cost is the mean: a set that falls
 * when push-off, speed or its senses change is no patient to tune a profile
 * against.
 */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "firmware/host/cli_opt.h"
#include "firmware/host/file_read.h"
#include "firmware/host/file_replace.h"
#include "firmware/host/profile_yaml.h"
#include "firmware/device.h"
#include "firmware/profile_bin.h"
#include "sim_plant/analysis/push_off.h"
#include "sim_plant/sil/sil.h"
#include "sim_plant/walker/walker_params.h"
#include "sim_plant/optim/cmaes.h"
#include "sim_plant/optim/pool.h"
#include "sim_plant/rng/rng.h"
#include "firmware/host/output.h"

static const char usage[] =
    "usage: ankle-walkopt --init FILE -o FILE [--profile FILE] [--seed N] [--jobs N]\n"
    "                     [--generations N] [--pop N] [--duration S] [--speed LO:HI]\n"
    "                     [--std-factor F] [--ff-timing-step C] [--ff-peak-step E]\n"
    "                     [--kin-weight W] [--grf-weight W] [--state FILE]\n"
    "                     [--resume]\n"
    "                     [--w-effort W] [--w-knee-intact W] [--w-knee-residual W] [--w-wbam W]\n"
    "                     [--push-off-scales F,F,...] [--init-speeds V,V,...]\n"
    "                     [--sensor-noise LEVEL] [--split-legs]\n"
    "Optimises the walker's parameters (starting from --init) for the profile, writes the\n"
    "best set to -o FILE after every generation, and the optimiser state to --state\n"
    "(default OUT.cmaes); --resume continues from that state. --push-off-scales: each\n"
    "candidate walks once per factor (0.5..1.5, at most 8) with the profile's push-off\n"
    "patterns scaled, and costs the mean. --init-speeds: the same with the walker's\n"
    "starting speed (0.5..2 m/s, at most 8; each scale at each speed). --sensor-noise:\n"
    "every walk with noisy sensors (ankle-sil --sensor-noise), each scale and speed of a\n"
    "generation its own stream (from --seed), new in every generation.\n"
    "--split-legs: every reflex both legs share becomes one per leg first, so the\n"
    "intact and the residual leg are tuned apart.\n"
    "Each number moves by --std-factor of its value plus 0.01 per unit of sigma (1), but a\n"
    "feed-forward pattern's start, rise and fall by --ff-timing-step cycles (0.02) and\n"
    "its peak by --ff-peak-step (0.05), so a pattern of peak 0 moves. --resume needs the\n"
    "options, initial set, steps and profile file of the run it continues (--generations\n"
    "and --jobs may change).\n"
    "Exit status: 0 done, 1 a file could not be read or written, 2 usage.\n";

#define MAX_JOBS        64 /* worker processes at once */
#define MAX_LIST_VALUES 8  /* and starting speeds */

/* A list option's values: at most MAX_LIST_VALUES in [lo, hi]. */
typedef struct {
    double v[MAX_LIST_VALUES];
    int n; /* 0: not given */
} value_list;

typedef struct {
    const char *profile, *init, *out, *state;
    uint64_t seed;
    int jobs, generations, pop;
    double duration_s, v_lo, v_hi, std_factor, kin_weight, grf_weight;
    double ff_timing_step_cycles; /* a feed-forward pattern's start, rise and fall step */
    double ff_peak_step;          /* and its peak's, in excitation */
    double w_effort_extra, w_knee_intact, w_knee_residual, w_wbam;
    value_list scales; /* push-off; none: the profile as it is */
    value_list speeds; /* starting speeds, m/s; none: the model's */
    double sensor_noise;
    bool resume, split_legs;
} opts;

typedef struct {
    walker_params_set base;
    double x0[WALKER_PARAMS_MAX_VECTOR], std[WALKER_PARAMS_MAX_VECTOR];
    int n;
} problem;

typedef struct {
    opts o;
    char state_path[600]; /* the default --state */
    problem pb;
    cmaes *c;
    int lambda;
    uint32_t search;             /* search_fingerprint's, in the state's first line */
    double *pop, *cost, *sorted; /* a generation's candidates, their costs, the costs in order */
    struct timespec t0;
} walkopt;

static void candidate(const problem *pb, const double *z, walker_params_set *w)
{
    double x[WALKER_PARAMS_MAX_VECTOR];
    for (int i = 0; i < pb->n; i++)
        x[i] = pb->x0[i] + pb->std[i] * z[i];
    *w = pb->base;
    walker_params_from_vector(w, x);
}

/* One walk: push-off scale, starting speed (0: the model's), noise stream. */
typedef struct {
    double push_off_scale, init_speed_m_s;
    uint64_t noise_seed;
} walk_case;

static double evaluate_at(const opts *o, const walker_params_set *w, const walk_case *k,
                          sil_result *r)
{
    sil_options so;
    sil_default_options(&so);
    so.plant = "walker";
    so.walker_set = w;
    so.profile_path = o->profile;
    so.duration_s = o->duration_s;
    so.push_off_scale = k->push_off_scale;
    so.init_speed_m_s = k->init_speed_m_s;
    so.sensor_noise = o->sensor_noise;
    so.seed = k->noise_seed;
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

/* Each case of a generation walks its own noise stream, the same for every
 * candidate of the generation (they are ranked on equal terms) and new in
 * the next (no set is fitted to one stream); noise_base is the generation's
 * (next_noise_base). */
static double evaluate(const opts *o, const problem *pb, const double *z, uint64_t noise_base,
                       sil_result *r)
{
    walker_params_set w;
    candidate(pb, z, &w);
    const int ns = o->scales.n ? o->scales.n : 1, nv = o->speeds.n ? o->speeds.n : 1;
    double sum = 0.0;
    for (int i = 0; i < ns; i++)
        for (int j = 0; j < nv; j++) {
            const walk_case k = {.push_off_scale = o->scales.n ? o->scales.v[i] : 1.0,
                                 .init_speed_m_s = o->speeds.n ? o->speeds.v[j] : 0.0,
                                 .noise_seed = rng_stream_seed(noise_base, (uint64_t)(i * nv + j))};
            sum += evaluate_at(o, &w, &k, r); /* a NaN stays NaN */
        }
    return sum / (ns * nv);
}

typedef struct {
    const opts *o;
    const problem *pb;
    const double *pop;
    uint64_t noise_base;
} population;

/* One candidate's result; all zero bytes: its worker died. */
typedef struct {
    double cost;
    int done;
} outcome;

static void evaluate_one(void *ctx, int i, void *out)
{
    const population *p = ctx;
    outcome *res = out;
    sil_result *r = malloc(sizeof *r);
    res->cost =
        r ? evaluate(p->o, p->pb, p->pop + (size_t)i * (size_t)p->pb->n, p->noise_base, r) : NAN;
    res->done = 1;
    free(r);
}

/* A population's costs in `jobs` forked workers (sim_plant/optim/pool.h); a
 * candidate whose worker died costs NaN (the worst). */
static int evaluate_all(const opts *o, const problem *pb, const double *pop, int lambda,
                        uint64_t noise_base, double *cost)
{
    const population p = {o, pb, pop, noise_base};
    outcome *res = calloc((size_t)lambda, sizeof *res);
    if (!res)
        return -1;
    const int rc = pool_run(o->jobs, 0, 1, lambda, sizeof *res, evaluate_one, (void *)&p, res);
    for (int i = 0; i < lambda; i++)
        cost[i] = res[i].done ? res[i].cost : NAN;
    free(res);
    return rc;
}

/* Far above the largest walker state: WALKER_PARAMS_MAX_VECTOR (780) parameters give C
 * and B 2 x 780^2 hex floats, about 27 MB. */
#define STATE_MAX_BYTES (64u << 20)
/* The state's first line: the search it belongs to (search_fingerprint), then cmaes_save's. */
#define STATE_HEAD     "ankle-walkopt state, search "
#define STATE_HEAD_LEN (sizeof STATE_HEAD - 1 + 9) /* "xxxxxxxx\n" */

static void write_values(FILE *f, const char *what, const double *v, int count)
{
    fprintf(f, "%s %d:", what, count);
    for (int k = 0; k < count; k++)
        fprintf(f, " %.17g", v[k]);
    fputc('\n', f);
}

/* The text search_fingerprint takes the CRC of; 0, or -1 on a write error. */
static int write_search(FILE *f, const opts *o, const problem *pb, const char *prof, size_t len)
{
    fprintf(f,
            "seed %llu duration %.17g speed %.17g:%.17g kin %.17g grf %.17g effort %.17g "
            "knee %.17g %.17g wbam %.17g noise %.17g\n",
            (unsigned long long)o->seed, o->duration_s, o->v_lo, o->v_hi, o->kin_weight,
            o->grf_weight, o->w_effort_extra, o->w_knee_intact, o->w_knee_residual, o->w_wbam,
            o->sensor_noise);
    write_values(f, "push-off scales", o->scales.v, o->scales.n);
    write_values(f, "starting speeds", o->speeds.v, o->speeds.n);
    write_values(f, "steps", pb->std, pb->n);
    if (walker_params_write(f, &pb->base, NULL) != 0 || fwrite(prof, 1, len, f) != len)
        return -1;
    return 0;
}

/* What a resumed run must share with the run that wrote the state: every
 * option but --generations, --jobs, --pop (checked against the state's),
 * -o and --state; the initial set as it is searched (after --split-legs)
 * and its numbers' steps; the profile file's bytes. 0, or -1 after saying
 * why. */
static int search_fingerprint(const opts *o, const problem *pb, uint32_t *search)
{
    char *prof, *text = NULL, why[256];
    size_t prof_len, len = 0;
    if (file_read_regular(o->profile, PROF_YAML_MAX_BYTES, &prof, &prof_len, why, sizeof why) !=
        0) {
        fprintf(stderr, "ankle-walkopt: %s: %s\n", o->profile, why);
        return -1;
    }
    FILE *f = open_memstream(&text, &len);
    const int bad = !f || write_search(f, o, pb, prof, prof_len) != 0;
    if ((f && fclose(f) != 0) || bad) {
        fprintf(stderr, "ankle-walkopt: out of memory\n");
        free(prof);
        free(text);
        return -1;
    }
    *search = prof_crc32((const uint8_t *)text, len);
    free(prof);
    free(text);
    return 0;
}

/* The search a state's first line names; -1 when it has none. */
static int state_search(const char *buf, size_t len, uint32_t *search)
{
    const char *hex = buf + sizeof STATE_HEAD - 1;
    if (len < STATE_HEAD_LEN || memcmp(buf, STATE_HEAD, sizeof STATE_HEAD - 1) != 0 ||
        buf[STATE_HEAD_LEN - 1] != '\n')
        return -1;
    for (int k = 0; k < 8; k++)
        if (!isxdigit((unsigned char)hex[k]))
            return -1;
    *search = (uint32_t)strtoul(hex, NULL, 16);
    return 0;
}

/* The optimiser state of the search fingerprinted `search`: a regular file, read
 * whole, its first line checked, the rest by cmaes_load. */
static cmaes *load_state(const char *path, uint32_t search)
{
    char *buf, why[256];
    size_t len;
    uint32_t written;
    if (file_read_regular(path, STATE_MAX_BYTES, &buf, &len, why, sizeof why) != 0) {
        fprintf(stderr, "ankle-walkopt: cannot resume from %s: %s\n", path, why);
        return NULL;
    }
    cmaes *c = NULL;
    if (state_search(buf, len, &written) != 0)
        fprintf(stderr,
                "ankle-walkopt: cannot resume from %s: no '" STATE_HEAD
                "' line (not a state, or one of an older ankle-walkopt)\n",
                path);
    else if (written != search)
        fprintf(stderr,
                "ankle-walkopt: cannot resume from %s: written for another search (options "
                "other than --generations, --jobs and --pop, another --init set or profile, "
                "other steps)\n",
                path);
    else {
        FILE *f = fmemopen(buf + STATE_HEAD_LEN, len - STATE_HEAD_LEN, "r");
        c = f ? cmaes_load(f) : NULL;
        if (f)
            fclose(f);
        if (!c)
            fprintf(stderr, "ankle-walkopt: cannot resume from %s: not a valid optimiser state\n",
                    path);
    }
    free(buf);
    return c;
}

static int cmp(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return isnan(x) ? 1 : isnan(y) ? -1 : (x > y) - (x < y);
}

/* The optimiser state of the search fingerprinted `search` to path, replaced
 * atomically (an interrupt never leaves half a file); 0, or -1 with "cannot
 * write PATH: REASON" in err. */
static int save_state(const cmaes *c, uint32_t search, const char *path, char *err, size_t n)
{
    file_replace r;
    if (file_replace_begin(&r, path, err, n) != 0)
        return -1;
    if (fprintf(r.f, STATE_HEAD "%08x\n", (unsigned)search) < 0 || cmaes_save(c, r.f) != 0) {
        file_replace_abort(&r);
        snprintf(err, n, "cannot write %s: write error", path);
        return -1;
    }
    return file_replace_commit(&r, err, n);
}

static bool parse_speed(void *opts_, const char *value)
{
    opts *o = opts_;
    double lo, hi;
    if (sscanf(value, "%lf:%lf", &lo, &hi) != 2 || !(lo < hi))
        return false;
    o->v_lo = lo, o->v_hi = hi;
    return true;
}

/* V,V,...: 1..MAX_LIST_VALUES numbers in [lo, hi] into l; false (l emptied) if not. */
static bool parse_list(const char *value, double lo, double hi, value_list *l)
{
    l->n = 0;
    for (const char *at = value;;) {
        char *end;
        const double f = strtod(at, &end);
        if (end == at || !(f >= lo && f <= hi) || l->n == MAX_LIST_VALUES)
            break;
        l->v[l->n++] = f;
        if (*end == '\0')
            return true;
        if (*end != ',')
            break;
        at = end + 1;
    }
    l->n = 0;
    return false;
}

static bool parse_scales(void *opts_, const char *value)
{
    if (parse_list(value, 0.5, 1.5, &((opts *)opts_)->scales))
        return true;
    fprintf(stderr,
            "ankle-walkopt: --push-off-scales %s: needs 1..%d factors in [0.5, 1.5], "
            "comma-separated (0.8,0.9,1,1.1,1.2)\n",
            value, MAX_LIST_VALUES);
    return false;
}

static bool parse_speeds(void *opts_, const char *value)
{
    if (parse_list(value, 0.5, 2.0, &((opts *)opts_)->speeds))
        return true;
    fprintf(stderr,
            "ankle-walkopt: --init-speeds %s: needs 1..%d speeds in [0.5, 2] m/s, "
            "comma-separated (1.1,1.5)\n",
            value, MAX_LIST_VALUES);
    return false;
}

/* --out names a folder in every program (ankle-sil --out DIR): here the
 * output is one file, -o FILE, as in ankle-report and ankle-profile plot. */
static bool refuse_out(void *options_struct, const char *value)
{
    (void)options_struct;
    fprintf(stderr,
            "ankle-walkopt: --out %s: --out is a folder in ankle-ctl's programs; the "
            "parameter set is one file: -o FILE\n",
            value);
    return false;
}

#define OPT(f) CLI_FIELD(opts, f)
static const cli_opt options[] = {
    {"--help", .kind = CLI_HELP},
    {"--resume", OPT(resume)},
    {"--split-legs", OPT(split_legs)},
    {"--init", OPT(init)},
    {"-o", OPT(out)},
    {"--out", .kind = CLI_PARSE, .parse = refuse_out},
    {"--profile", OPT(profile)},
    {"--state", OPT(state)},
    {"--seed", OPT(seed), .lo = 0, .hi = 1e15},
    {"--jobs", OPT(jobs), .lo = 1, .hi = MAX_JOBS},
    {"--generations", OPT(generations), .lo = 1, .hi = 100000},
    {"--pop", OPT(pop), .lo = 2, .hi = 1000},
    {"--duration", OPT(duration_s), .lo = 1, .hi = 600},
    {"--std-factor", OPT(std_factor), .lo = 1e-4, .hi = 10},
    {"--ff-timing-step", OPT(ff_timing_step_cycles), .lo = 1e-4, .hi = 1},
    {"--ff-peak-step", OPT(ff_peak_step), .lo = 1e-4, .hi = 2},
    {"--kin-weight", OPT(kin_weight), .lo = 0, .hi = 100},
    {"--grf-weight", OPT(grf_weight), .lo = 0, .hi = 1000},
    {"--w-effort", OPT(w_effort_extra), .lo = 0, .hi = 1000},
    {"--w-knee-intact", OPT(w_knee_intact), .lo = 0, .hi = 1000},
    {"--w-knee-residual", OPT(w_knee_residual), .lo = 0, .hi = 1000},
    {"--w-wbam", OPT(w_wbam), .lo = 0, .hi = 10000},
    {"--speed", .kind = CLI_PARSE, .parse = parse_speed}, /* LO:HI, LO < HI */
    {"--push-off-scales", .kind = CLI_PARSE, .parse = parse_scales},
    {"--init-speeds", .kind = CLI_PARSE, .parse = parse_speeds},
    {"--sensor-noise", OPT(sensor_noise), .lo = 0, .hi = 10,
     .why = "--sensor-noise needs a level in [0, 10], got"},
};

/* The arguments into o: -1 to go on, else the exit status (help, a refused argument). */
static int parse_options(int argc, char **argv, opts *o)
{
    const int asked = cli_help_version(argc, argv, "ankle-walkopt", usage);
    if (asked >= 0)
        return asked;
    int at = 0;
    switch (cli_parse(options, sizeof options / sizeof options[0], argc, argv, o, &at)) {
    case CLI_WANTS_HELP:
        fputs(usage, stdout);
        return output_close_stdout("ankle-walkopt") == 0 ? 0 : 1;
    case CLI_REFUSED: {
        const cli_opt *t = cli_find(options, sizeof options / sizeof options[0], argv[at]);
        if (t && t->why && at + 1 < argc)
            fprintf(stderr, "ankle-walkopt: %s '%s'\n", t->why, argv[at + 1]);
        else if (!(t && t->kind == CLI_PARSE && at + 1 < argc)) /* else the parser has said why */
            fprintf(
                stderr,
                "ankle-walkopt: unknown option or a missing value: '%s' (ankle-walkopt --help)\n",
                argv[at]);
        return 2;
    }
    case CLI_PARSED:
        break;
    }
    if (!o->init || !o->out) {
        fputs(usage, stderr);
        return 2;
    }
    return -1;
}

/* The initial parameter set and the search scale of each parameter. */
static int load_initial(walkopt *w)
{
    problem *pb = &w->pb;
    char err[600];
    if (walker_params_load(w->o.init, &pb->base, err, sizeof err) != 0) {
        fprintf(stderr, "ankle-walkopt: %s\n", err);
        return -1;
    }
    walker_model wk;
    walker_model_init(&wk, pb->base.muscle_set);
    if (w->o.split_legs && walker_params_split_legs(&pb->base, &wk, err, sizeof err) != 0) {
        fprintf(stderr, "ankle-walkopt: --split-legs: %s: %s\n", w->o.init, err);
        return -1;
    }
    const walker_params_steps st = {.fraction = w->o.std_factor,
                                    .ff_timing_cycles = w->o.ff_timing_step_cycles,
                                    .ff_peak = w->o.ff_peak_step};
    pb->n = walker_params_vector(&pb->base, pb->x0, NULL);
    walker_params_vector_steps(&pb->base, &st, pb->std);
    return 0;
}

/* Resumed from the state file of the search fingerprinted `search`, or new
 * around the initial set; NULL after saying why. */
static cmaes *start_optimiser(const opts *o, const problem *pb, uint32_t search)
{
    if (!o->resume) {
        const double z0[WALKER_PARAMS_MAX_VECTOR] = {0};
        return cmaes_new(pb->n, z0, 1.0, o->pop, o->seed);
    }
    cmaes *c = load_state(o->state, search);
    if (c && cmaes_dim(c) != pb->n) {
        fprintf(stderr, "ankle-walkopt: %s has %d parameters, %s has %d\n", o->state, cmaes_dim(c),
                o->init, pb->n);
        cmaes_free(c);
        return NULL;
    }
    if (c && o->pop != 0 && o->pop != cmaes_lambda(c)) {
        fprintf(stderr,
                "ankle-walkopt: cannot resume from %s: its search has %d candidates a "
                "generation, --pop says %d\n",
                o->state, cmaes_lambda(c), o->pop);
        cmaes_free(c);
        return NULL;
    }
    return c;
}

/* Push-off scales need push-off patterns: a profile without them (a passive
 * foot) would make every candidate fail. 0, or -1 after saying why. */
static int check_scales(const opts *o)
{
    if (o->scales.n == 0)
        return 0;
    prof_profile p;
    prof_yaml_error ye;
    if (prof_yaml_load_file(o->profile, DEVICE_HW_TORQUE_MAX_NM, &p, &ye) != 0) {
        char msg[600];
        prof_yaml_format_error(&ye, msg, sizeof msg);
        fprintf(stderr, "ankle-walkopt: %s\n", msg);
        return -1;
    }
    for (int i = 0; i < o->scales.n; i++) {
        prof_profile scaled = p;
        int where;
        if (push_off_scale(&scaled, o->scales.v[i]) == 0) {
            fprintf(stderr,
                    "ankle-walkopt: --push-off-scales: %s has no push-off pattern (a peak at "
                    "%.0f..%.0f %% of the cycle) to scale\n",
                    o->profile, 100 * PUSH_OFF_FROM, 100 * PUSH_OFF_TO);
            return -1;
        }
        const prof_error e = prof_validate(&scaled, DEVICE_HW_TORQUE_MAX_NM, &where);
        if (e != PROF_OK) { /* every candidate would fail at this scale */
            fprintf(stderr, "ankle-walkopt: --push-off-scales: %s scaled by %g: %s (at %d)\n",
                    o->profile, o->scales.v[i], prof_error_text(e), where);
            return -1;
        }
    }
    return 0;
}

static int set_up(walkopt *w)
{
    if (check_scales(&w->o) != 0)
        return -1;
    if (!w->o.state) {
        snprintf(w->state_path, sizeof w->state_path, "%s.cmaes", w->o.out);
        w->o.state = w->state_path;
    }
    if (load_initial(w) != 0 || search_fingerprint(&w->o, &w->pb, &w->search) != 0 ||
        !(w->c = start_optimiser(&w->o, &w->pb, w->search)))
        return -1;
    w->lambda = cmaes_lambda(w->c);
    const size_t lambda = (size_t)w->lambda;
    w->pop = malloc(sizeof(double) * lambda * (size_t)w->pb.n);
    w->cost = malloc(sizeof(double) * lambda);
    w->sorted = malloc(sizeof(double) * lambda);
    return w->pop && w->cost && w->sorted ? 0 : -1;
}

static void generation(walkopt *w)
{
    /* the generation about to run: the same on a resumed run */
    const uint64_t noise_base = rng_stream_seed(w->o.seed, (uint64_t)cmaes_generation(w->c));
    cmaes_ask(w->c, w->pop);
    if (evaluate_all(&w->o, &w->pb, w->pop, w->lambda, noise_base, w->cost) != 0)
        fprintf(stderr, "ankle-walkopt: a worker failed; its candidates count as worst\n");
    cmaes_tell(w->c, w->cost);
    memcpy(w->sorted, w->cost, sizeof(double) * (size_t)w->lambda);
    qsort(w->sorted, (size_t)w->lambda, sizeof(double), cmp);
}

/* " --option v,v,..." for a given list, else "". */
static void list_text(const char *option, const value_list *l, char *buf, size_t n)
{
    buf[0] = '\0';
    for (int k = 0, at = 0; k < l->n && (size_t)at < n; k++)
        at += snprintf(buf + at, n - (size_t)at, "%s%.15g", k ? "," : option, l->v[k]);
}

/* The best set so far to --out, headed by how to reproduce it, then the optimiser state. */
static int save_result(const walkopt *w)
{
    const opts *o = &w->o;
    double best;
    walker_params_set set;
    candidate(&w->pb, cmaes_best(w->c, &best), &set);
    char scales[MAX_LIST_VALUES * 24 + 32] = "", speeds[MAX_LIST_VALUES * 24 + 32] = "",
                                       noise[40] = "", ff[96] = "";
    char header[1600], err[600];
    list_text(" --push-off-scales ", &o->scales, scales, sizeof scales);
    list_text(" --init-speeds ", &o->speeds, speeds, sizeof speeds);
    if (o->sensor_noise > 0.0)
        snprintf(noise, sizeof noise, " --sensor-noise %.15g", o->sensor_noise);
    if (walker_params_has_feedforward(&w->pb.base, -1))
        snprintf(ff, sizeof ff, " --ff-timing-step %.15g --ff-peak-step %.15g",
                 o->ff_timing_step_cycles, o->ff_peak_step);
    snprintf(header, sizeof header,
             "Walker parameters found by ankle-walkopt (generation %d, cost %.4f).\n"
             "Reproduce: build/ankle-walkopt --init %s -o %s --profile %s --seed %llu\n"
             "  --generations %d --pop %d --duration %.15g --speed %.15g:%.15g --std-factor "
             "%.15g%s\n"
             "  --kin-weight %.15g --grf-weight %.15g --w-effort %.15g --w-knee-intact %.15g "
             "--w-knee-residual %.15g\n"
             "  --w-wbam %.15g%s%s%s%s (any --jobs)",
             cmaes_generation(w->c), best, o->init, o->out, o->profile, (unsigned long long)o->seed,
             o->generations, w->lambda, o->duration_s, o->v_lo, o->v_hi, o->std_factor, ff,
             o->kin_weight, o->grf_weight, o->w_effort_extra, o->w_knee_intact, o->w_knee_residual,
             o->w_wbam, scales, speeds, noise, o->split_legs ? " --split-legs" : "");
    if (walker_params_save(o->out, &set, header, err, sizeof err) != 0 ||
        save_state(w->c, w->search, o->state, err, sizeof err) != 0) {
        fprintf(stderr, "ankle-walkopt: %s\n", err);
        return -1;
    }
    return 0;
}

/* The progress line after generation g (the run started at g0); false if stdout failed. */
static bool progress(const walkopt *w, int g, int g0)
{
    struct timespec t1;
    clock_gettime(CLOCK_MONOTONIC, &t1);
    const double el =
        (double)(t1.tv_sec - w->t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - w->t0.tv_nsec);
    const double left = el / (g + 1 - g0) * (w->o.generations - g - 1);
    double best;
    cmaes_best(w->c, &best);
    printf("gen %4d/%d  best %9.4f  this gen best %9.4f median %9.4f  sigma %.3f  %5.0f s, "
           "about %.0f s left\n",
           g + 1, w->o.generations, best, w->sorted[0], w->sorted[w->lambda / 2], cmaes_sigma(w->c),
           el, left);
    return fflush(stdout) == 0 && !ferror(stdout);
}

static int optimise(walkopt *w)
{
    const opts *o = &w->o;
    printf("ankle-walkopt: %d parameters, population %d, %d jobs, %g s per candidate, seed %llu, "
           "profile %s\n",
           w->pb.n, w->lambda, o->jobs, o->duration_s, (unsigned long long)o->seed, o->profile);
    clock_gettime(CLOCK_MONOTONIC, &w->t0);
    const int g0 = cmaes_generation(w->c);
    for (int g = g0; g < o->generations; g++) {
        generation(w);
        if (save_result(w) != 0)
            return -1;
        if (!progress(w, g, g0))
            break; /* output_close_stdout says why */
    }
    return 0;
}

int main(int argc, char **argv)
{
    walkopt w = {.o = {.profile = "profiles/pow.yaml",
                       .seed = 1,
                       .jobs = 2,
                       .generations = 100,
                       .pop = 0,
                       .duration_s = 10,
                       .v_lo = 1.2,
                       .v_hi = 1.35,
                       .std_factor = 0.05,
                       .ff_timing_step_cycles = 0.02,
                       .ff_peak_step = 0.05,
                       .kin_weight = 0.05}};
    const int parsed = parse_options(argc, argv, &w.o);
    if (parsed >= 0)
        return parsed;
    int rc = set_up(&w) == 0 && optimise(&w) == 0 ? 0 : 1;
    free(w.pop);
    free(w.cost);
    free(w.sorted);
    cmaes_free(w.c);
    if (rc == 0 && output_close_stdout("ankle-walkopt") != 0)
        rc = 1;
    return rc;
}
