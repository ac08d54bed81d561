/* SPDX-License-Identifier: Apache-2.0 */
/* Strict loader on libyaml's document API (the file is small and read whole
 * first, with its size bounded). */
#include "sim_plant/walker/walker_params.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

#include "firmware/host/file_read.h"
#include "firmware/host/file_replace.h"
#include "firmware/host/yaml_diag.h"

#define WALKER_PARAMS_MAX_SCALAR 256 /* bytes of a decoded scalar */

/* Muscle kinds: H0914's seven, then the two H0918 adds. */
#define KINDS       9
#define KINDS_H0914 7
static const char *const kinds[KINDS] = {"hams", "gmax", "ilps", "vas", "gas",
                                         "sol",  "ta",   "bfsh", "rf"};
static const char *const gain_names[WALKER_PARAMS_GAINS] = {
    "C0", "KF",       "KL",       "L0",      "KV",      "KP",
    "P0", "knee_max", "ff_start", "ff_rise", "ff_fall", "ff_peak"};
/* Every parameter reflex fits its arcs, one per leg, so walker_params_build drops none. */
_Static_assert(REFLEX_MAX_REFLEXES >= 2 * WALKER_PARAMS_MAX_REFLEXES, "reflex arcs");
_Static_assert(REFLEX_MAX_MUSCLES >= WALKER_MAX_MUSCLES, "reflex muscles");

static const char *const thr_names[5] = {"stance_load_threshold", "swing_load_threshold",
                                         "late_stance_threshold", "liftoff_threshold",
                                         "landing_threshold"};
static const char *const off_names[7] = {"tilt",  "hip_r",  "knee_r", "ankle_r",
                                         "hip_l", "knee_l", "ankle_l"};
static const char *const leg_names[3] = {"both", "intact", "residual"};

/* The accepted range of a value, inclusive, in the file's units. */
typedef struct {
    double lo, hi;
    const char *unit;
} walker_params_range;

/* Thresholds, in thr_names order: loads in body weights; foot positions
 * relative to the body in leg lengths (a foot cannot be 1.5 leg lengths
 * away; liftoff_threshold -1 means "never by position"). */
static const walker_params_range thr_range[5] = {{0, 1, "BW"},
                                                 {0, 1, "BW"},
                                                 {-1.5, 1.5, "leg lengths"},
                                                 {-1.5, 1.5, "leg lengths"},
                                                 {-1.5, 1.5, "leg lengths"}};
/* Initial pose offsets: +-0.8 rad (46 deg) from the reference pose. */
static const walker_params_range off_range = {-0.8, 0.8, "rad"};
/* Reflex gains, in gain_names order. C0 is an excitation offset (the sum is
 * clamped to [0, 1]); KF, KL, KV, KP are excitation per normalised force,
 * length, velocity or per rad of trunk tilt (the shipped sets, SCONE's
 * included, stay within +-5); L0 is a normalised fibre length; P0 a trunk
 * lean; knee_max a knee angle (extension +, full flexion about -2.4 rad);
 * ff_start, ff_rise, ff_fall fractions of the leg's gait cycle from its
 * heel strike, ff_peak an excitation. */
static const walker_params_range gain_range[WALKER_PARAMS_GAINS] = {
    {-3, 3, ""},          {-10, 10, ""},    {-10, 10, ""},      {0, 2, "l_opt"},
    {-10, 10, ""},        {-10, 10, ""},    {-0.5, 0.5, "rad"}, {-2.5, 0.3, "rad"},
    {0, 0.999, "cycles"}, {0, 1, "cycles"}, {0, 1, "cycles"},   {-1, 1, ""}};
/* Neural delays: 0..60 ms (the reflex history holds REFLEX_MAX_DELAY samples). */
static const walker_params_range delay_range = {0, 0.06, "s"};

/* Where each threshold lives in reflex_state_params, in thr_names order. */
static const size_t thr_offset[5] = {offsetof(reflex_state_params, stance_load_threshold),
                                     offsetof(reflex_state_params, swing_load_threshold),
                                     offsetof(reflex_state_params, late_stance_threshold),
                                     offsetof(reflex_state_params, liftoff_threshold),
                                     offsetof(reflex_state_params, landing_threshold)};

static double *thr(reflex_state_params *sp, int i)
{
    return (double *)(void *)((char *)sp + thr_offset[i]);
}

static double thr_value(const reflex_state_params *sp, int i)
{
    double v;
    memcpy(&v, (const char *)sp + thr_offset[i], sizeof v);
    return v;
}

static bool in_range(double v, const walker_params_range *r)
{
    return v >= r->lo && v <= r->hi; /* false for NaN */
}

typedef struct {
    yaml_document_t doc;
    const char *path;
    char *err;
    size_t n;
} ctx;

static int fail(ctx *c, const yaml_node_t *nd, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

static int fail(ctx *c, const yaml_node_t *nd, const char *fmt, ...)
{
    char msg[300];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    snprintf(c->err, c->n, "%s:%d:%d: error: %s", c->path, (int)nd->start_mark.line + 1,
             (int)nd->start_mark.column + 1, msg);
    return -1;
}

static const char *text(const yaml_node_t *nd)
{
    return nd->type == YAML_SCALAR_NODE ? (const char *)nd->data.scalar.value : NULL;
}

/* A plain decimal number in [r->lo, r->hi]. */
static int number(ctx *c, const yaml_node_t *nd, const char *key, const walker_params_range *r,
                  double *out)
{
    const char *s = text(nd);
    if (!s || !*s || nd->data.scalar.style != YAML_PLAIN_SCALAR_STYLE)
        return fail(c, nd, "'%s' must be a number", key);
    char *end;
    errno = 0;
    const double v = strtod(s, &end);
    if (*end || errno || !isfinite(v) || strpbrk(s, "xXnNiI") || *s == ' ')
        return fail(c, nd, "'%s' must be a finite decimal number, got '%s'", key, s);
    if (!in_range(v, r))
        return fail(c, nd, "'%s' must be in [%g, %g]%s%s, got %s", key, r->lo, r->hi,
                    *r->unit ? " " : "", r->unit, s);
    *out = v;
    return 0;
}

static int index_of(const char *s, const char *const *list, int n)
{
    for (int i = 0; s && i < n; i++)
        if (strcmp(s, list[i]) == 0)
            return i;
    return -1;
}

/* Every scalar short and without NUL bytes (a "\0" escape would cut a key
 * or a value short when read as a C string). */
static int scalars_ok(ctx *c)
{
    for (const yaml_node_t *nd = c->doc.nodes.start; nd < c->doc.nodes.top; nd++) {
        if (nd->type != YAML_SCALAR_NODE)
            continue;
        const size_t len = nd->data.scalar.length;
        if (len > WALKER_PARAMS_MAX_SCALAR || memchr(nd->data.scalar.value, '\0', len))
            return fail(c, nd, "scalar too long or contains NUL (at most %d bytes)",
                        WALKER_PARAMS_MAX_SCALAR);
    }
    return 0;
}

/* Each key of a mapping must be a known, unique scalar. */
static int keys_ok(ctx *c, const yaml_node_t *map, const char *where, const char *const *allowed,
                   int n_allowed, const char *const *more, int n_more)
{
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top;
         p++) {
        const yaml_node_t *k = yaml_document_get_node(&c->doc, p->key);
        const char *s = text(k);
        if (!s || (index_of(s, allowed, n_allowed) < 0 && index_of(s, more, n_more) < 0))
            return fail(c, k, "unknown key '%s' in %s", s ? s : "(not a scalar)", where);
        for (yaml_node_pair_t *q = map->data.mapping.pairs.start; q < p; q++)
            if (strcmp(text(yaml_document_get_node(&c->doc, q->key)), s) == 0)
                return fail(c, k, "duplicate key '%s' in %s", s, where);
    }
    return 0;
}

/* A feed-forward reflex: the whole pattern, the target's own muscle, and
 * no feedback (C0 may offset it). */
static bool feedforward_ok(const walker_params_reflex *r)
{
    const unsigned ff = r->present & WALKER_PARAMS_FF_BITS;
    const unsigned feedback = r->present & ~WALKER_PARAMS_FF_BITS & ~(1u << WALKER_PARAMS_C0);
    return ff == WALKER_PARAMS_FF_BITS && !feedback && r->source < 0 && !r->trunk &&
           r->delay_s == 0.0; /* it reads the phase now */
}

static int reflex(ctx *c, const yaml_node_t *m, walker_params_reflex *r)
{
    static const char *const keys[] = {"states", "target", "source", "trunk", "leg", "delay_s"};
    if (m->type != YAML_MAPPING_NODE)
        return fail(c, m, "a reflex must be a mapping");
    if (keys_ok(c, m, "a reflex", keys, 6, gain_names, WALKER_PARAMS_GAINS))
        return -1;
    *r = (walker_params_reflex){.source = -1, .target = -1, .states = 0, .delay_s = -1};
    for (yaml_node_pair_t *p = m->data.mapping.pairs.start; p < m->data.mapping.pairs.top; p++) {
        const char *k = text(yaml_document_get_node(&c->doc, p->key));
        const yaml_node_t *v = yaml_document_get_node(&c->doc, p->value);
        const char *s = text(v);
        const int g = index_of(k, gain_names, WALKER_PARAMS_GAINS);
        if (g >= 0) {
            if (number(c, v, k, &gain_range[g], &r->gain[g]))
                return -1;
            r->present |= 1u << g;
        } else if (strcmp(k, "states") == 0) {
            if (!s || strlen(s) != REFLEX_STATES || strspn(s, "01") != REFLEX_STATES)
                return fail(c, v, "'states' must be 5 digits 0/1 (EarlyStance .. Landing)");
            for (int i = 0; i < REFLEX_STATES; i++)
                r->states |= (unsigned)(s[i] == '1') << i;
        } else if (strcmp(k, "target") == 0 || strcmp(k, "source") == 0) {
            const int i = index_of(s, kinds, KINDS);
            if (i < 0)
                return fail(c, v, "unknown muscle '%s' (hams gmax ilps vas gas sol ta bfsh rf)",
                            s ? s : "");
            *(k[0] == 't' ? &r->target : &r->source) = i;
        } else if (strcmp(k, "trunk") == 0) {
            if (!s || (strcmp(s, "0") && strcmp(s, "1")))
                return fail(c, v, "'trunk' must be 0 or 1");
            r->trunk = s[0] == '1';
        } else if (strcmp(k, "leg") == 0) {
            r->leg = index_of(s, leg_names, 3);
            if (r->leg < 0)
                return fail(c, v, "'leg' must be both, intact or residual");
        } else if (number(c, v, k, &delay_range, &r->delay_s)) {
            return -1;
        }
    }
    if (r->target < 0 || !r->states || r->delay_s < 0)
        return fail(c, m, "a reflex needs states, target and delay_s");
    if (r->trunk && r->source >= 0)
        return fail(c, m, "a trunk reflex has no source muscle");
    if (r->present & WALKER_PARAMS_FF_BITS) {
        if (!feedforward_ok(r))
            return fail(c, m,
                        "a feed-forward reflex needs ff_start, ff_rise, ff_fall and ff_peak, "
                        "delay_s 0, no source, trunk or feedback gain (C0 may stay)");
        if (r->gain[WALKER_PARAMS_FF_RISE] + r->gain[WALKER_PARAMS_FF_FALL] > 1.0)
            return fail(c, m, "ff_rise + ff_fall is above one cycle");
    }
    return 0;
}

/* `state` or `init_offsets_rad`: a mapping with exactly its keys, all numbers. */
static int number_map(ctx *c, const yaml_node_t *v, const char *k, int which, walker_params_set *w)
{
    const char *const *names = which == 0 ? thr_names : off_names;
    const int count = which == 0 ? 5 : 7;
    if (v->type != YAML_MAPPING_NODE)
        return fail(c, v, "'%s' must be a mapping", k);
    if (keys_ok(c, v, k, names, count, NULL, 0))
        return -1;
    if ((int)(v->data.mapping.pairs.top - v->data.mapping.pairs.start) != count)
        return fail(c, v, "'%s' needs all of its %d keys", k, count);
    for (yaml_node_pair_t *q = v->data.mapping.pairs.start; q < v->data.mapping.pairs.top; q++) {
        const char *kk = text(yaml_document_get_node(&c->doc, q->key));
        const int i = index_of(kk, names, count);
        double *dst = which == 0 ? thr(&w->sp, i) : &w->init_offsets_rad[i];
        if (number(c, yaml_document_get_node(&c->doc, q->value), kk,
                   which == 0 ? &thr_range[i] : &off_range, dst))
            return -1;
    }
    return 0;
}

/* The value node of key in a mapping (the mapping itself if it has none). */
static const yaml_node_t *value_of(ctx *c, const yaml_node_t *map, const char *key)
{
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; p++)
        if (strcmp(text(yaml_document_get_node(&c->doc, p->key)), key) == 0)
            return yaml_document_get_node(&c->doc, p->value);
    return map;
}

/* Whether a muscle kind (or -1, no source) is in the set. */
static bool kind_in_set(int kind, walker_muscle_set set)
{
    return kind < (set == WALKER_H0914 ? KINDS_H0914 : KINDS);
}

/* `model`: the muscle set, H0914 (the default) or H0918. */
static int model(ctx *c, const yaml_node_t *v, walker_params_set *w)
{
    const char *s = text(v);
    for (int m = 0; m < WALKER_MUSCLE_SETS; m++)
        if (s && strcmp(s, walker_muscle_set_name((walker_muscle_set)m)) == 0) {
            w->muscle_set = (walker_muscle_set)m;
            return 0;
        }
    return fail(c, v, "'model' must be H0914 or H0918");
}

static int document(ctx *c, walker_params_set *w)
{
    static const char *const top[] = {"state", "init_offsets_rad", "reflexes", "model"};
    const yaml_node_t *nodes[WALKER_PARAMS_MAX_REFLEXES];
    const yaml_node_t *root = yaml_document_get_root_node(&c->doc);
    if (!root || root->type != YAML_MAPPING_NODE) {
        snprintf(c->err, c->n,
                 "%s:1:1: error: expected a mapping with state, init_offsets_rad, reflexes",
                 c->path);
        return -1;
    }
    if (scalars_ok(c) || keys_ok(c, root, "the top level", top, 4, NULL, 0))
        return -1;
    memset(w, 0, sizeof *w);
    int seen = 0;
    for (yaml_node_pair_t *p = root->data.mapping.pairs.start; p < root->data.mapping.pairs.top;
         p++) {
        const char *k = text(yaml_document_get_node(&c->doc, p->key));
        const yaml_node_t *v = yaml_document_get_node(&c->doc, p->value);
        const int which = index_of(k, top, 4);
        seen |= 1 << which;
        if (which == 3) {
            if (model(c, v, w))
                return -1;
            continue;
        }
        if (which != 2) {
            if (number_map(c, v, k, which, w))
                return -1;
            continue;
        }
        if (v->type != YAML_SEQUENCE_NODE)
            return fail(c, v, "'reflexes' must be a sequence");
        for (yaml_node_item_t *it = v->data.sequence.items.start; it < v->data.sequence.items.top;
             it++) {
            const yaml_node_t *m = yaml_document_get_node(&c->doc, *it);
            if (w->n >= WALKER_PARAMS_MAX_REFLEXES)
                return fail(c, m, "at most %d reflexes", WALKER_PARAMS_MAX_REFLEXES);
            nodes[w->n] = m;
            if (reflex(c, m, &w->r[w->n++]))
                return -1;
        }
    }
    if ((seen & 7) != 7)
        return fail(c, root, "state, init_offsets_rad and reflexes are all required");
    for (int i = 0; i < w->n; i++) {
        const bool target_ok = kind_in_set(w->r[i].target, w->muscle_set);
        if (!target_ok || !kind_in_set(w->r[i].source, w->muscle_set))
            return fail(c, value_of(c, nodes[i], target_ok ? "source" : "target"),
                        "muscle '%s' is not in %s (add model: H0918)",
                        kinds[target_ok ? w->r[i].source : w->r[i].target],
                        walker_muscle_set_name(w->muscle_set));
    }
    return 0;
}

int walker_params_load_buffer(const char *name, const char *buf, size_t len, walker_params_set *w,
                              char *err, size_t n)
{
    if (len > WALKER_PARAMS_MAX_BYTES) {
        snprintf(err, n, "%s: error: too large (%zu bytes, at most %d)", name, len,
                 WALKER_PARAMS_MAX_BYTES);
        return -1;
    }
    yaml_parser_t parser;
    ctx c = {.path = name, .err = err, .n = n};
    if (!yaml_parser_initialize(&parser)) {
        snprintf(err, n, "%s: error: out of memory", name);
        return -1;
    }
    yaml_parser_set_encoding(&parser, YAML_UTF8_ENCODING);
    yaml_parser_set_input_string(&parser, (const unsigned char *)buf, len);
    int rc;
    if (!yaml_parser_load(&parser, &c.doc)) {
        int line, col;
        char msg[300];
        yaml_diag_problem(&parser, buf, len, &line, &col, msg, sizeof msg);
        if (line > 0)
            snprintf(err, n, "%s:%d:%d: error: %s", name, line, col, msg);
        else
            snprintf(err, n, "%s: error: %s", name, msg);
        rc = -1;
    } else {
        walker_params_set *tmp = malloc(sizeof *tmp);
        rc = tmp ? document(&c, tmp) : -1;
        if (!tmp)
            snprintf(err, n, "%s: error: out of memory", name);
        if (rc == 0)
            *w = *tmp;
        free(tmp);
        yaml_document_delete(&c.doc);
    }
    yaml_parser_delete(&parser);
    return rc;
}

int walker_params_load(const char *path, walker_params_set *w, char *err, size_t n)
{
    char *buf;
    size_t len;
    char why[256];
    if (file_read_regular(path, WALKER_PARAMS_MAX_BYTES, &buf, &len, why, sizeof why)) {
        snprintf(err, n, "%s: error: %s", path, why);
        return -1;
    }
    const int rc = walker_params_load_buffer(path, buf, len, w, err, n);
    free(buf);
    return rc;
}

static int check_fail(char *err, size_t n, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

static int check_fail(char *err, size_t n, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, n, fmt, ap);
    va_end(ap);
    return -1;
}

static bool reflex_shape_ok(const walker_params_reflex *r)
{
    const bool ff = (r->present & WALKER_PARAMS_FF_BITS) != 0;
    return r->target >= 0 && r->target < KINDS && r->source >= -1 && r->source < KINDS &&
           r->leg >= 0 && r->leg <= WALKER_PARAMS_LEG_RESIDUAL && r->states != 0 &&
           r->states < (1u << REFLEX_STATES) && !(r->trunk && r->source >= 0) &&
           (!ff || (feedforward_ok(r) &&
                    r->gain[WALKER_PARAMS_FF_RISE] + r->gain[WALKER_PARAMS_FF_FALL] <= 1.0));
}

int walker_params_check(const walker_params_set *w, char *err, size_t n)
{
    if ((unsigned)w->muscle_set >= WALKER_MUSCLE_SETS)
        return check_fail(err, n, "muscle set %d is neither H0914 nor H0918", (int)w->muscle_set);
    for (int i = 0; i < 5; i++)
        if (!in_range(thr_value(&w->sp, i), &thr_range[i]))
            return check_fail(err, n, "%s %g is outside [%g, %g] %s", thr_names[i],
                              thr_value(&w->sp, i), thr_range[i].lo, thr_range[i].hi,
                              thr_range[i].unit);
    for (int i = 0; i < 7; i++)
        if (!in_range(w->init_offsets_rad[i], &off_range))
            return check_fail(err, n, "offset %s %g is outside [%g, %g] rad", off_names[i],
                              w->init_offsets_rad[i], off_range.lo, off_range.hi);
    if (w->n < 0 || w->n > WALKER_PARAMS_MAX_REFLEXES)
        return check_fail(err, n, "%d reflexes (at most %d)", w->n, WALKER_PARAMS_MAX_REFLEXES);
    for (int i = 0; i < w->n; i++) {
        const walker_params_reflex *r = &w->r[i];
        if (!reflex_shape_ok(r) || !kind_in_set(r->target, w->muscle_set) ||
            !kind_in_set(r->source, w->muscle_set))
            return check_fail(err, n,
                              "reflex %d: bad states, muscles (of the model), leg, trunk flag "
                              "or feed-forward pattern",
                              i + 1);
        if (!in_range(r->delay_s, &delay_range))
            return check_fail(err, n, "reflex %d: delay_s %g is outside [%g, %g] s", i + 1,
                              r->delay_s, delay_range.lo, delay_range.hi);
        for (int g = 0; g < WALKER_PARAMS_GAINS; g++)
            if ((r->present & (1u << g)) && !in_range(r->gain[g], &gain_range[g]))
                return check_fail(err, n, "reflex %d: %s %g is outside [%g, %g]", i + 1,
                                  gain_names[g], r->gain[g], gain_range[g].lo, gain_range[g].hi);
    }
    return 0;
}

int walker_params_write(FILE *f, const walker_params_set *w, const char *header)
{
    fprintf(f, "# SPDX-License-Identifier: Apache-2.0\n");
    for (const char *h = header; h && *h;) {
        const char *e = strchr(h, '\n');
        const int len = e ? (int)(e - h) : (int)strlen(h);
        fprintf(f, "# %.*s\n", len, h);
        h += len + (e ? 1 : 0);
    }
    if (w->muscle_set != WALKER_H0914)
        fprintf(f, "model: %s\n", walker_muscle_set_name(w->muscle_set));
    fprintf(f, "state:\n");
    for (int i = 0; i < 5; i++)
        fprintf(f, "  %s: %.17g\n", thr_names[i], thr_value(&w->sp, i));
    fprintf(f, "init_offsets_rad:\n");
    for (int i = 0; i < 7; i++)
        fprintf(f, "  %s: %.17g\n", off_names[i], w->init_offsets_rad[i]);
    fprintf(f, "reflexes:\n");
    for (int i = 0; i < w->n; i++) {
        const walker_params_reflex *r = &w->r[i];
        char st[REFLEX_STATES + 1];
        for (int s = 0; s < REFLEX_STATES; s++)
            st[s] = (r->states >> s) & 1 ? '1' : '0';
        st[REFLEX_STATES] = '\0';
        fprintf(f, "  - {states: \"%s\", target: %s", st, kinds[r->target]);
        if (r->source >= 0)
            fprintf(f, ", source: %s", kinds[r->source]);
        if (r->trunk)
            fprintf(f, ", trunk: 1");
        if (r->leg)
            fprintf(f, ", leg: %s", leg_names[r->leg]);
        fprintf(f, ", delay_s: %.3f", r->delay_s);
        for (int g = 0; g < WALKER_PARAMS_GAINS; g++)
            if (r->present & (1u << g))
                fprintf(f, ", %s: %.17g", gain_names[g], r->gain[g]);
        fprintf(f, "}\n");
    }
    return ferror(f) ? -1 : 0;
}

int walker_params_save(const char *path, const walker_params_set *w, const char *header, char *err,
                       size_t n)
{
    if (walker_params_check(w, err, n))
        return -1;
    file_replace r;
    if (file_replace_begin(&r, path, err, n) != 0)
        return -1;
    if (walker_params_write(r.f, w, header) != 0) {
        file_replace_abort(&r);
        snprintf(err, n, "cannot write %s: write error", path);
        return -1;
    }
    return file_replace_commit(&r, err, n);
}

/* One number of the vector: its value, name (two parts) and gain (each when asked). */
static void put_number(double *x, char names[][40], int *gain, int n, double v, int g,
                       const char *name0, const char *name1)
{
    if (x)
        x[n] = v;
    if (names)
        snprintf(names[n], 40, "%s%s", name0, name1);
    if (gain)
        gain[n] = g;
}

/* The vector's layout, the one order walker_params_from_vector reads back. */
static int vector_layout(const walker_params_set *w, double *x, char names[][40], int *gain)
{
    int n = 0;
    for (int i = 0; i < 5; i++)
        if (i != 3) /* liftoff_threshold stays */
            put_number(x, names, gain, n++, thr_value(&w->sp, i), -1, thr_names[i], "");
    for (int i = 0; i < 7; i++)
        put_number(x, names, gain, n++, w->init_offsets_rad[i], -1, "offset.", off_names[i]);
    for (int i = 0; i < w->n; i++)
        for (int g = 0; g < WALKER_PARAMS_GAINS; g++)
            if (w->r[i].present & (1u << g)) {
                char reflex[24];
                snprintf(reflex, sizeof reflex, "r%d.%s.", i, kinds[w->r[i].target]);
                put_number(x, names, gain, n++, w->r[i].gain[g], g, reflex, gain_names[g]);
            }
    return n;
}

int walker_params_vector(const walker_params_set *w, double *x, char names[][40])
{
    return vector_layout(w, x, names, NULL);
}

int walker_params_vector_gains(const walker_params_set *w, int *gain)
{
    return vector_layout(w, NULL, NULL, gain);
}

static double number_step(const walker_params_steps *s, int gain, double x)
{
    if (gain == WALKER_PARAMS_FF_PEAK)
        return s->ff_peak;
    if (gain == WALKER_PARAMS_FF_START || gain == WALKER_PARAMS_FF_RISE ||
        gain == WALKER_PARAMS_FF_FALL)
        return s->ff_timing_cycles;
    return s->fraction * fabs(x) + 0.01;
}

int walker_params_vector_steps(const walker_params_set *w, const walker_params_steps *s,
                               double *step)
{
    double x[WALKER_PARAMS_MAX_VECTOR];
    int gain[WALKER_PARAMS_MAX_VECTOR];
    const int m = walker_params_vector(w, x, NULL);
    walker_params_vector_gains(w, gain);
    for (int i = 0; i < m; i++)
        step[i] = number_step(s, gain[i], x[i]);
    return m;
}

/* A feed-forward start is a phase: taken modulo the cycle (the top of its
 * range, just below one cycle, meets 0). */
static double wrap_phase(double x)
{
    const double v = x - floor(x);
    return v > gain_range[WALKER_PARAMS_FF_START].hi ? 0.0 : v;
}

static double clamp_to(double v, const walker_params_range *r)
{
    return v < r->lo ? r->lo : v > r->hi ? r->hi : v;
}

/* A feed-forward pattern made valid: its start a phase, its rise, fall and
 * peak within their ranges, a rise and fall longer than the cycle
 * shortened in proportion (a valid pattern stays as it is). */
static void fit_feedforward(double *gain)
{
    gain[WALKER_PARAMS_FF_START] = wrap_phase(gain[WALKER_PARAMS_FF_START]);
    for (int g = WALKER_PARAMS_FF_RISE; g <= WALKER_PARAMS_FF_PEAK; g++)
        gain[g] = clamp_to(gain[g], &gain_range[g]);
    double *rise = &gain[WALKER_PARAMS_FF_RISE], *fall = &gain[WALKER_PARAMS_FF_FALL];
    if (*rise + *fall <= 1.0)
        return;
    *rise /= *rise + *fall;
    *fall = 1.0 - *rise;
    while (*rise + *fall > 1.0)
        *fall = nextafter(*fall, 0.0);
}

void walker_params_from_vector(walker_params_set *w, const double *x)
{
    int n = 0;
    for (int i = 0; i < 5; i++)
        if (i != 3)
            *thr(&w->sp, i) = x[n++];
    for (int i = 0; i < 7; i++)
        w->init_offsets_rad[i] = x[n++];
    for (int i = 0; i < w->n; i++) {
        walker_params_reflex *r = &w->r[i];
        for (int g = 0; g < WALKER_PARAMS_GAINS; g++)
            if (r->present & (1u << g))
                r->gain[g] = x[n++];
        if ((r->present & WALKER_PARAMS_FF_BITS) == WALKER_PARAMS_FF_BITS)
            fit_feedforward(r->gain);
    }
}

static int muscle_index(const walker_model *wk, int kind, int leg)
{
    for (int m = 0; m < wk->n_muscles; m++)
        if (wk->muscle[m].leg == leg && strcmp(wk->muscle[m].name, kinds[kind]) == 0)
            return m;
    return -1;
}

void walker_params_build(const walker_params_set *w, const walker_model *wk, double dt_s,
                         reflex_params *rx)
{
    memset(rx, 0, sizeof *rx);
    rx->sp = w->sp;
    rx->dt_s = dt_s;
    rx->n_muscles = wk->n_muscles;
    for (int i = 0; i < w->n; i++) {
        const walker_params_reflex *r = &w->r[i];
        for (int leg = 0; leg < 2; leg++) {
            if ((r->leg == WALKER_PARAMS_LEG_INTACT && leg != 1) ||
                (r->leg == WALKER_PARAMS_LEG_RESIDUAL && leg != 0))
                continue;
            const int t = muscle_index(wk, r->target, leg);
            const int s = r->source >= 0 ? muscle_index(wk, r->source, leg) : t;
            if (t < 0 || s < 0 || rx->n >= REFLEX_MAX_REFLEXES)
                continue;
            const bool ff = (r->present & WALKER_PARAMS_FF_BITS) != 0;
            rx->r[rx->n++] = (reflex_arc){.kind = ff         ? REFLEX_FEEDFORWARD
                                                  : r->trunk ? REFLEX_TRUNK
                                                             : REFLEX_MUSCLE,
                                          .leg = leg,
                                          .states = r->states,
                                          .target = t,
                                          .source = s,
                                          .delay_s = r->delay_s,
                                          .C0 = r->gain[WALKER_PARAMS_C0],
                                          .KF = r->gain[WALKER_PARAMS_KF],
                                          .KL = r->gain[WALKER_PARAMS_KL],
                                          .L0 = r->gain[WALKER_PARAMS_L0],
                                          .KV = r->gain[WALKER_PARAMS_KV],
                                          .KP = r->gain[WALKER_PARAMS_KP],
                                          .P0 = r->gain[WALKER_PARAMS_P0],
                                          .knee_cond = (r->present >> WALKER_PARAMS_KNEE_MAX) & 1,
                                          .knee_max_rad = r->gain[WALKER_PARAMS_KNEE_MAX],
                                          .ff = {(float)r->gain[WALKER_PARAMS_FF_START],
                                                 (float)r->gain[WALKER_PARAMS_FF_RISE],
                                                 (float)r->gain[WALKER_PARAMS_FF_FALL],
                                                 (float)r->gain[WALKER_PARAMS_FF_PEAK]}};
        }
    }
}

/* Each muscle kind's feed-forward pattern in fractions of the cycle from heel
 * strike: start, rise, fall (kinds order). */
static const double ff_timing[KINDS][3] = {
    {0.80, 0.10, 0.15}, /* hams: terminal swing into loading response */
    {0.90, 0.05, 0.15}, /* gmax: the same, later */
    {0.45, 0.10, 0.15}, /* ilps: pre-swing, initial swing */
    {0.90, 0.05, 0.15}, /* vas: weight acceptance */
    {0.25, 0.20, 0.10}, /* gas: mid and terminal stance */
    {0.15, 0.30, 0.10}, /* sol: the same, earlier */
    {0.55, 0.05, 0.20}, /* ta: swing */
    {0.55, 0.10, 0.15}, /* bfsh: pre-swing, swing */
    {0.50, 0.05, 0.10}, /* rf: pre-swing */
};

bool walker_params_has_feedforward(const walker_params_set *w, int kind)
{
    for (int i = 0; i < w->n; i++)
        if ((kind < 0 || w->r[i].target == kind) && (w->r[i].present & WALKER_PARAMS_FF_BITS))
            return true;
    return false;
}

int walker_params_add_feedforward(walker_params_set *w, const walker_model *wk, char *err, size_t n)
{
    walker_params_set out = *w;
    for (int k = 0; k < KINDS; k++) {
        if (!kind_in_set(k, w->muscle_set) || muscle_index(wk, k, 1) < 0 ||
            walker_params_has_feedforward(w, k))
            continue;
        if (out.n >= WALKER_PARAMS_MAX_REFLEXES) {
            snprintf(err, n, "a feed-forward reflex for %s would be one more than %d", kinds[k],
                     WALKER_PARAMS_MAX_REFLEXES);
            return -1;
        }
        walker_params_reflex *r = &out.r[out.n++];
        *r = (walker_params_reflex){.states = (1u << REFLEX_STATES) - 1,
                                    .target = k,
                                    .source = -1,
                                    .leg = WALKER_PARAMS_LEG_BOTH,
                                    .present = WALKER_PARAMS_FF_BITS};
        for (int g = 0; g < 3; g++)
            r->gain[WALKER_PARAMS_FF_START + g] = ff_timing[k][g];
    }
    const int added = out.n - w->n;
    *w = out;
    return added;
}

int walker_params_split_legs(walker_params_set *w, const walker_model *wk, char *err, size_t n)
{
    walker_params_set out = *w;
    walker_params_reflex residual[WALKER_PARAMS_MAX_REFLEXES];
    int n_res = 0;
    out.n = 0;
    for (int i = 0; i < w->n; i++) {
        walker_params_reflex r = w->r[i];
        if (r.leg != WALKER_PARAMS_LEG_BOTH) {
            out.r[out.n++] = r;
            continue;
        }
        r.leg = WALKER_PARAMS_LEG_INTACT;
        out.r[out.n++] = r;
        const bool has_target = muscle_index(wk, r.target, 0) >= 0;
        if (has_target && (r.source < 0 || muscle_index(wk, r.source, 0) >= 0)) {
            r.leg = WALKER_PARAMS_LEG_RESIDUAL;
            residual[n_res++] = r;
        }
    }
    if (out.n + n_res > WALKER_PARAMS_MAX_REFLEXES) {
        snprintf(err, n, "split into %d reflexes, more than %d", out.n + n_res,
                 WALKER_PARAMS_MAX_REFLEXES);
        return -1;
    }
    for (int i = 0; i < n_res; i++)
        out.r[out.n++] = residual[i];
    *w = out;
    return 0;
}
