/* SPDX-License-Identifier: Apache-2.0 */
/* The objective file's schema over a strict YAML document. */
#include "sim_plant/tune/tune_objective.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firmware/host/file_read.h"

#define N_OF(a) ((int)(sizeof(a) / sizeof((a)[0])))

static const char *const term_names[TUNE_TERMS] = {
    "kinematics",    "grf",  "metabolic", "speed", "knee_intact",
    "knee_residual", "wbam", "tracking",  "tilt",  "periodicity"};

const char *tune_term_name(tune_term t)
{
    return (unsigned)t < TUNE_TERMS ? term_names[t] : "?";
}

void tune_objective_default(tune_objective *o)
{
    memset(o, 0, sizeof *o);
    o->evaluation_s = 20.0;
    o->fall = 100.0;
    o->moves = (tune_moves){.timing = true, .peaks = true, .pd = true, .walker = true};
    o->steps = (tune_steps){.timing_pct = 1.0,
                            .peak_fraction = 0.1,
                            .pd_fraction = 0.1,
                            .walker_fraction = 0.03,
                            .feedforward_timing_cycles = 0.1,
                            .feedforward_peak = 0.3};
    o->bounds.penalty = 100.0;
    o->bounds.max_net_work_j_per_stride = INFINITY;
    o->bounds.min_net_work_j_per_stride = -INFINITY;
    o->opt = (tune_optimiser){.seed = 1,
                              .seeds = 3,
                              .generations = 30,
                              .population = 0,
                              .sigma = 1.0,
                              .rounds = 3,
                              .tolerance = 0.005};
    o->cases[0] = (tune_case){.init_speed_m_s = 0.0, .push_off_scale = 1.0};
    o->n_cases = 1;
    static const tune_case held_out[] = {
        {1.1, 1.0}, {1.2, 1.0}, {0.0, 0.95}, {0.0, 1.05}}; /* profiles/objectives/README.md */
    memcpy(o->validation, held_out, sizeof held_out);
    o->n_validation = (int)N_OF(held_out);
}

/* A double member: key, inclusive range, offset in its structure. */
typedef struct {
    const char *key;
    double lo, hi;
    size_t offset;
} num_field;

#define OFS(m) offsetof(tune_objective, m)

/* The optional number fields of a mapping that are present, into the structure at o. */
static int read_numbers(sy_doc *d, const sy_node *map, const num_field *f, int n, void *o)
{
    for (int i = 0; i < n; i++) {
        const int vi = sy_lookup(d, map, f[i].key);
        if (vi < 0)
            continue;
        const sy_node *v = sy_node_at(d, vi);
        double x;
        if (sy_number(d, v, f[i].key, &x))
            return -1;
        if (!(x >= f[i].lo && x <= f[i].hi))
            return SY_FAIL(d, v, "%s: %s is outside [%g, %g]", f[i].key, v->text, f[i].lo, f[i].hi);
        memcpy((char *)o + f[i].offset, &x, sizeof x);
    }
    return 0;
}

static int read_map(sy_doc *d, const sy_node *map, const char *where, const char *const *keys,
                    int n_keys)
{
    return sy_expect_kind(d, map, SY_MAP, where) || sy_check_keys(d, map, keys, n_keys, where);
}

static int read_weights(sy_doc *d, const sy_node *map, tune_objective *o)
{
    static const char *const keys[] = {"fall",     "kinematics",  "grf",           "metabolic",
                                       "speed",    "knee_intact", "knee_residual", "wbam",
                                       "tracking", "tilt",        "periodicity"};
    static const num_field f[] = {
        {"fall", 0, 1e6, OFS(fall)},
        {"kinematics", 0, 1e6, OFS(weight[TUNE_T_KINEMATICS])},
        {"grf", 0, 1e6, OFS(weight[TUNE_T_GRF])},
        {"metabolic", 0, 1e6, OFS(weight[TUNE_T_METABOLIC])},
        {"speed", 0, 1e6, OFS(weight[TUNE_T_SPEED])},
        {"knee_intact", 0, 1e6, OFS(weight[TUNE_T_KNEE_INTACT])},
        {"knee_residual", 0, 1e6, OFS(weight[TUNE_T_KNEE_RESIDUAL])},
        {"wbam", 0, 1e6, OFS(weight[TUNE_T_WBAM])},
        {"tracking", 0, 1e6, OFS(weight[TUNE_T_TRACKING])},
        {"tilt", 0, 1e6, OFS(weight[TUNE_T_TILT])},
        {"periodicity", 0, 1e6, OFS(weight[TUNE_T_PERIODICITY])},
    };
    return read_map(d, map, "weights", keys, N_OF(keys)) || read_numbers(d, map, f, N_OF(f), o);
}

static int read_condition(sy_doc *d, const sy_node *item, tune_condition *c)
{
    static const char *const keys[] = {"term", "share"};
    int ti, si;
    if (read_map(d, item, "a condition term", keys, N_OF(keys)) ||
        sy_require(d, item, "term", "a condition term", &ti) ||
        sy_require(d, item, "share", "a condition term", &si))
        return -1;
    int t;
    if (sy_enum(d, sy_node_at(d, ti), "term", term_names, TUNE_TERMS, &t) ||
        sy_number(d, sy_node_at(d, si), "share", &c->share))
        return -1;
    if (!(c->share > 0.0 && c->share <= 10.0))
        return SY_FAIL(d, sy_node_at(d, si), "share: %s is outside (0, 10]",
                       sy_node_at(d, si)->text);
    c->term = (tune_term)t;
    return 0;
}

static int read_conditions(sy_doc *d, const sy_node *seq, tune_objective *o)
{
    if (sy_expect_kind(d, seq, SY_SEQ, "condition"))
        return -1;
    if (seq->count > TUNE_MAX_CONDITIONS)
        return SY_FAIL(d, seq, "condition: %d terms, at most %d", seq->count, TUNE_MAX_CONDITIONS);
    for (int i = 0; i < seq->count; i++)
        if (read_condition(d, sy_node_at(d, sy_seq_item(d, seq, i)), &o->condition[i]))
            return -1;
    o->n_conditions = seq->count;
    return 0;
}

static int read_moves(sy_doc *d, const sy_node *map, tune_moves *m)
{
    static const char *const keys[] = {"timing", "peaks",      "pd",
                                       "walker", "split_legs", "feedforward"};
    bool *const dst[] = {&m->timing, &m->peaks,      &m->pd,
                         &m->walker, &m->split_legs, &m->feedforward};
    if (read_map(d, map, "tune", keys, N_OF(keys)))
        return -1;
    for (int i = 0; i < N_OF(keys); i++) {
        const int vi = sy_lookup(d, map, keys[i]);
        if (vi >= 0 && sy_bool(d, sy_node_at(d, vi), keys[i], dst[i]))
            return -1;
    }
    if (!(m->timing || m->peaks || m->pd || m->walker))
        return SY_FAIL(d, map, "tune: nothing would move (set one of timing, peaks, pd, walker)");
    if (m->split_legs && !m->walker)
        return SY_FAIL(d, map,
                       "tune: split_legs needs walker: true (the split set would not move)");
    if (m->feedforward && !m->walker)
        return SY_FAIL(d, map,
                       "tune: feedforward needs walker: true (the excitations would not move)");
    return 0;
}

static int read_steps(sy_doc *d, const sy_node *map, tune_objective *o)
{
    static const char *const keys[] = {"timing_pct",
                                       "peak_fraction",
                                       "pd_fraction",
                                       "walker_fraction",
                                       "feedforward_timing_cycles",
                                       "feedforward_peak"};
    static const num_field f[] = {
        {"timing_pct", 0.01, 20, OFS(steps.timing_pct)},
        {"peak_fraction", 0.001, 2, OFS(steps.peak_fraction)},
        {"pd_fraction", 0.001, 2, OFS(steps.pd_fraction)},
        {"walker_fraction", 1e-4, 10, OFS(steps.walker_fraction)},
        {"feedforward_timing_cycles", 1e-4, 1, OFS(steps.feedforward_timing_cycles)},
        {"feedforward_peak", 1e-4, 2, OFS(steps.feedforward_peak)},
    };
    return read_map(d, map, "steps", keys, N_OF(keys)) || read_numbers(d, map, f, N_OF(f), o);
}

static int read_bounds(sy_doc *d, const sy_node *map, tune_objective *o)
{
    static const char *const keys[] = {"peak_torque_nm", "max_net_work_j_per_stride",
                                       "min_net_work_j_per_stride", "rate_clipped_fraction",
                                       "penalty"};
    static const num_field f[] = {
        {"peak_torque_nm", 0, 1000, OFS(bounds.peak_torque_nm)},
        {"max_net_work_j_per_stride", -1000, 1000, OFS(bounds.max_net_work_j_per_stride)},
        {"min_net_work_j_per_stride", -1000, 1000, OFS(bounds.min_net_work_j_per_stride)},
        {"rate_clipped_fraction", 0, 1, OFS(bounds.rate_clipped_fraction)},
        {"penalty", 0, 1e6, OFS(bounds.penalty)},
    };
    if (read_map(d, map, "bounds", keys, N_OF(keys)) || read_numbers(d, map, f, N_OF(f), o))
        return -1;
    if (o->bounds.min_net_work_j_per_stride > o->bounds.max_net_work_j_per_stride)
        return SY_FAIL(d, map,
                       "bounds: min_net_work_j_per_stride is above max_net_work_j_per_stride");
    return 0;
}

/* An integer key of the optimiser mapping, if present. */
static int read_int(sy_doc *d, const sy_node *map, const char *key, long lo, long hi, long *out)
{
    const int vi = sy_lookup(d, map, key);
    return vi < 0 ? 0 : sy_integer(d, sy_node_at(d, vi), key, lo, hi, out);
}

static int read_optimiser(sy_doc *d, const sy_node *map, tune_objective *o)
{
    static const char *const keys[] = {"seed",  "seeds",  "generations", "population",
                                       "sigma", "rounds", "tolerance"};
    static const num_field f[] = {
        {"sigma", 0.01, 10, OFS(opt.sigma)},
        {"tolerance", 0, 1, OFS(opt.tolerance)},
    };
    tune_optimiser *p = &o->opt;
    long seed = (long)p->seed, seeds = p->seeds, gens = p->generations, pop = p->population,
         rounds = p->rounds;
    if (read_map(d, map, "optimiser", keys, N_OF(keys)) ||
        read_int(d, map, "seed", 0, 1000000000L, &seed) ||
        read_int(d, map, "seeds", 1, TUNE_MAX_SEEDS, &seeds) ||
        read_int(d, map, "generations", 1, 100000, &gens) ||
        read_int(d, map, "population", 0, 1000, &pop) ||
        read_int(d, map, "rounds", 1, 100, &rounds) || read_numbers(d, map, f, N_OF(f), o))
        return -1;
    if (pop == 1)
        return SY_FAIL(d, sy_node_at(d, sy_lookup(d, map, "population")),
                       "population: 1 is too small (at least 2, or 0 for the default)");
    *p = (tune_optimiser){(uint64_t)seed, (int)seeds,  (int)gens,   (int)pop,
                          p->sigma,       (int)rounds, p->tolerance};
    return 0;
}

static int read_head(sy_doc *d, const sy_node *root, tune_objective *o)
{
    static const num_field f[] = {
        {"speed_m_s", 0.1, 3.0, OFS(speed_m_s)},
        {"evaluation_s", 1.0, 600.0, OFS(evaluation_s)},
    };
    int fi, ni, si;
    double format;
    if (sy_require(d, root, "format", "the objective", &fi) ||
        sy_number(d, sy_node_at(d, fi), "format", &format))
        return -1;
    if (format != TUNE_OBJECTIVE_FORMAT)
        return SY_FAIL(d, sy_node_at(d, fi), "format %s is not supported (this loader reads %d)",
                       sy_node_at(d, fi)->text, TUNE_OBJECTIVE_FORMAT);
    if (sy_require(d, root, "name", "the objective", &ni) ||
        sy_string(d, sy_node_at(d, ni), "name", TUNE_NAME_LEN - 1, true, o->name) ||
        sy_require(d, root, "speed_m_s", "the objective", &si))
        return -1;
    if (!o->name[0])
        return SY_FAIL(d, sy_node_at(d, ni), "name: empty (the tuned profile is named after it)");
    const int di = sy_lookup(d, root, "description");
    if (di >= 0 &&
        sy_string(d, sy_node_at(d, di), "description", TUNE_DESC_LEN - 1, false, o->description))
        return -1;
    return read_numbers(d, root, f, N_OF(f), o);
}

static int read_case(sy_doc *d, const sy_node *map, tune_case *c)
{
    static const char *const keys[] = {"init_speed_m_s", "push_off_scale"};
    static const num_field f[] = {
        {"init_speed_m_s", 0.0, 3.0, offsetof(tune_case, init_speed_m_s)},
        {"push_off_scale", 0.5, 1.5, offsetof(tune_case, push_off_scale)},
    };
    *c = (tune_case){.init_speed_m_s = 0.0, .push_off_scale = 1.0};
    return read_map(d, map, "a case", keys, N_OF(keys)) || read_numbers(d, map, f, N_OF(f), c);
}

/* A sequence of lo..hi cases into c[], their number into *n. */
static int read_case_list(sy_doc *d, const sy_node *seq, const char *what, int lo, int hi,
                          tune_case *c, int *n)
{
    if (sy_expect_kind(d, seq, SY_SEQ, what))
        return -1;
    if (seq->count < lo || seq->count > hi)
        return SY_FAIL(d, seq, "%s: %d, %d to %d", what, seq->count, lo, hi);
    for (int i = 0; i < seq->count; i++)
        if (read_case(d, sy_node_at(d, sy_seq_item(d, seq, i)), &c[i]))
            return -1;
    *n = seq->count;
    return 0;
}

static int read_cases(sy_doc *d, const sy_node *seq, tune_objective *o)
{
    return read_case_list(d, seq, "cases", 1, TUNE_MAX_CASES, o->cases, &o->n_cases);
}

static int read_validation(sy_doc *d, const sy_node *seq, tune_objective *o)
{
    return read_case_list(d, seq, "validation", 0, TUNE_MAX_VALIDATION, o->validation,
                          &o->n_validation);
}

typedef int (*section_reader)(sy_doc *, const sy_node *, tune_objective *);

static int read_moves_of(sy_doc *d, const sy_node *map, tune_objective *o)
{
    return read_moves(d, map, &o->moves);
}

static int read_objective(sy_doc *d, tune_objective *o)
{
    static const char *const top[] = {
        "format", "name",  "description", "speed_m_s", "evaluation_s", "weights",   "condition",
        "tune",   "steps", "bounds",      "optimiser", "cases",        "validation"};
    static const struct {
        const char *key;
        section_reader read;
    } sections[] = {{"weights", read_weights}, {"condition", read_conditions},
                    {"tune", read_moves_of},   {"steps", read_steps},
                    {"bounds", read_bounds},   {"optimiser", read_optimiser},
                    {"cases", read_cases},     {"validation", read_validation}};
    const sy_node *root = sy_root(d);
    int wi;
    if (sy_expect_kind(d, root, SY_MAP, "an objective mapping") ||
        sy_check_keys(d, root, top, N_OF(top), "the objective") || read_head(d, root, o) ||
        sy_require(d, root, "weights", "the objective", &wi))
        return -1;
    for (int i = 0; i < N_OF(sections); i++) {
        const int vi = sy_lookup(d, root, sections[i].key);
        if (vi >= 0 && sections[i].read(d, sy_node_at(d, vi), o))
            return -1;
    }
    return 0;
}

int tune_objective_load_buffer(const char *name, const char *buf, size_t len, tune_objective *o,
                               sy_error *err)
{
    sy_set_file(err, name);
    if (len > TUNE_OBJECTIVE_MAX_BYTES) {
        snprintf(err->msg, sizeof err->msg, "too large (%zu bytes, at most %d)", len,
                 TUNE_OBJECTIVE_MAX_BYTES);
        return -1;
    }
    sy_doc *d = sy_doc_new(err, TUNE_OBJECTIVE_MAX_BYTES);
    tune_objective *tmp = malloc(sizeof *tmp);
    int rc = d && tmp ? 0 : -1;
    if (!tmp)
        snprintf(err->msg, sizeof err->msg, "out of memory");
    if (rc == 0) {
        tune_objective_default(tmp);
        rc = sy_parse_tree(d, buf, len, "an objective mapping");
    }
    if (rc == 0)
        rc = read_objective(d, tmp);
    if (rc == 0)
        *o = *tmp;
    free(tmp);
    sy_doc_free(d);
    return rc;
}

int tune_objective_load(const char *path, tune_objective *o, sy_error *err)
{
    sy_set_file(err, path);
    char *buf;
    size_t len;
    if (file_read_regular(path, TUNE_OBJECTIVE_MAX_BYTES, &buf, &len, err->msg, sizeof err->msg))
        return -1;
    const int rc = tune_objective_load_buffer(path, buf, len, o, err);
    free(buf);
    return rc;
}
