/* SPDX-License-Identifier: Apache-2.0 */
/* Strict loader on libyaml's document API (the file is small). */
#include "sim_plant/walker_params.h"

#include <errno.h>
#include <stddef.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

#include "tools/output.h"

static const char *const kinds[7] = {"hams", "gmax", "ilps", "vas", "gas", "sol", "ta"};
static const char *const gain_names[WP_GAINS] = {"C0", "KF", "KL", "L0",
                                                 "KV", "KP", "P0", "knee_max"};
static const char *const thr_names[5] = {"stance_load_threshold", "swing_load_threshold",
                                         "late_stance_threshold", "liftoff_threshold",
                                         "landing_threshold"};
static const char *const off_names[7] = {"tilt",  "hip_r",  "knee_r", "ankle_r",
                                         "hip_l", "knee_l", "ankle_l"};
static const char *const leg_names[3] = {"both", "intact", "residual"};

/* Where each threshold lives in rx_state_params, in thr_names order. */
static const size_t thr_offset[5] = {offsetof(rx_state_params, stance_load_threshold),
                                     offsetof(rx_state_params, swing_load_threshold),
                                     offsetof(rx_state_params, late_stance_threshold),
                                     offsetof(rx_state_params, liftoff_threshold),
                                     offsetof(rx_state_params, landing_threshold)};

static double *thr(rx_state_params *sp, int i)
{
    return (double *)(void *)((char *)sp + thr_offset[i]);
}

static double thr_value(const rx_state_params *sp, int i)
{
    double v;
    memcpy(&v, (const char *)sp + thr_offset[i], sizeof v);
    return v;
}

typedef struct {
    yaml_document_t doc;
    const char *path;
    char *err;
    size_t n;
} ctx;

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

static int number(ctx *c, const yaml_node_t *nd, const char *key, double *out)
{
    const char *s = text(nd);
    if (!s || !*s)
        return fail(c, nd, "'%s' must be a number", key);
    char *end;
    errno = 0;
    const double v = strtod(s, &end);
    if (*end || errno || !isfinite(v) || strpbrk(s, "xXnNiI"))
        return fail(c, nd, "'%s' must be a finite decimal number, got '%s'", key, s);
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

static int reflex(ctx *c, const yaml_node_t *m, wp_reflex *r)
{
    static const char *const keys[] = {"states", "target", "source", "trunk", "leg", "delay_s"};
    if (m->type != YAML_MAPPING_NODE)
        return fail(c, m, "a reflex must be a mapping");
    if (keys_ok(c, m, "a reflex", keys, 6, gain_names, WP_GAINS))
        return -1;
    *r = (wp_reflex){.source = -1, .target = -1, .states = 0, .delay_s = -1};
    for (yaml_node_pair_t *p = m->data.mapping.pairs.start; p < m->data.mapping.pairs.top; p++) {
        const char *k = text(yaml_document_get_node(&c->doc, p->key));
        const yaml_node_t *v = yaml_document_get_node(&c->doc, p->value);
        const char *s = text(v);
        const int g = index_of(k, gain_names, WP_GAINS);
        if (g >= 0) {
            if (number(c, v, k, &r->gain[g]))
                return -1;
            r->present |= 1u << g;
        } else if (strcmp(k, "states") == 0) {
            if (!s || strlen(s) != RX_STATES || strspn(s, "01") != RX_STATES)
                return fail(c, v, "'states' must be 5 digits 0/1 (EarlyStance .. Landing)");
            for (int i = 0; i < RX_STATES; i++)
                r->states |= (unsigned)(s[i] == '1') << i;
        } else if (strcmp(k, "target") == 0 || strcmp(k, "source") == 0) {
            const int i = index_of(s, kinds, 7);
            if (i < 0)
                return fail(c, v, "unknown muscle '%s' (hams gmax ilps vas gas sol ta)",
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
        } else if (number(c, v, k, &r->delay_s)) {
            return -1;
        } else if (!(r->delay_s >= 0 && r->delay_s <= 0.06)) {
            return fail(c, v, "'delay_s' must be in [0, 0.06] s");
        }
    }
    if (r->target < 0 || !r->states || r->delay_s < 0)
        return fail(c, m, "a reflex needs states, target and delay_s");
    if (r->trunk && r->source >= 0)
        return fail(c, m, "a trunk reflex has no source muscle");
    return 0;
}

static int document(ctx *c, wp_set *w)
{
    static const char *const top[] = {"state", "init_offsets_rad", "reflexes"};
    const yaml_node_t *root = yaml_document_get_root_node(&c->doc);
    if (!root || root->type != YAML_MAPPING_NODE) {
        snprintf(c->err, c->n,
                 "%s:1:1: error: expected a mapping with state, init_offsets_rad, reflexes",
                 c->path);
        return -1;
    }
    if (keys_ok(c, root, "the top level", top, 3, NULL, 0))
        return -1;
    memset(w, 0, sizeof *w);
    int seen = 0;
    for (yaml_node_pair_t *p = root->data.mapping.pairs.start; p < root->data.mapping.pairs.top;
         p++) {
        const char *k = text(yaml_document_get_node(&c->doc, p->key));
        const yaml_node_t *v = yaml_document_get_node(&c->doc, p->value);
        const int which = index_of(k, top, 3);
        seen |= 1 << which;
        if (which == 2) {
            if (v->type != YAML_SEQUENCE_NODE)
                return fail(c, v, "'reflexes' must be a sequence");
            for (yaml_node_item_t *it = v->data.sequence.items.start;
                 it < v->data.sequence.items.top; it++) {
                const yaml_node_t *m = yaml_document_get_node(&c->doc, *it);
                if (w->n >= WP_MAX_REFLEXES)
                    return fail(c, m, "at most %d reflexes", WP_MAX_REFLEXES);
                if (reflex(c, m, &w->r[w->n++]))
                    return -1;
            }
            continue;
        }
        const char *const *names = which == 0 ? thr_names : off_names;
        const int count = which == 0 ? 5 : 7;
        if (v->type != YAML_MAPPING_NODE)
            return fail(c, v, "'%s' must be a mapping", k);
        if (keys_ok(c, v, k, names, count, NULL, 0))
            return -1;
        if ((int)(v->data.mapping.pairs.top - v->data.mapping.pairs.start) != count)
            return fail(c, v, "'%s' needs all of its %d keys", k, count);
        for (yaml_node_pair_t *q = v->data.mapping.pairs.start; q < v->data.mapping.pairs.top;
             q++) {
            const char *kk = text(yaml_document_get_node(&c->doc, q->key));
            const int i = index_of(kk, names, count);
            double *dst = which == 0 ? thr(&w->sp, i) : &w->init_offsets_rad[i];
            if (number(c, yaml_document_get_node(&c->doc, q->value), kk, dst))
                return -1;
        }
    }
    if (seen != 7)
        return fail(c, root, "state, init_offsets_rad and reflexes are all required");
    return 0;
}

int wp_load(const char *path, wp_set *w, char *err, size_t n)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        snprintf(err, n, "%s: error: cannot open: %s", path, strerror(errno));
        return -1;
    }
    yaml_parser_t parser;
    ctx c = {.path = path, .err = err, .n = n};
    yaml_parser_initialize(&parser);
    yaml_parser_set_input_file(&parser, f);
    int rc;
    if (!yaml_parser_load(&parser, &c.doc)) {
        snprintf(err, n, "%s:%d:%d: error: %s", path, (int)parser.problem_mark.line + 1,
                 (int)parser.problem_mark.column + 1, parser.problem ? parser.problem : "bad YAML");
        rc = -1;
    } else {
        wp_set tmp;
        rc = document(&c, &tmp);
        if (rc == 0)
            *w = tmp;
        yaml_document_delete(&c.doc);
    }
    yaml_parser_delete(&parser);
    fclose(f);
    return rc;
}

int wp_save(const char *path, const wp_set *w, const char *header, char *err, size_t n)
{
    FILE *f = fopen(path, "w");
    if (!f) {
        snprintf(err, n, "cannot write %s: %s", path, strerror(errno));
        return -1;
    }
    fprintf(f, "# SPDX-License-Identifier: Apache-2.0\n");
    for (const char *h = header; h && *h;) {
        const char *e = strchr(h, '\n');
        const int len = e ? (int)(e - h) : (int)strlen(h);
        fprintf(f, "# %.*s\n", len, h);
        h += len + (e ? 1 : 0);
    }
    fprintf(f, "state:\n");
    for (int i = 0; i < 5; i++)
        fprintf(f, "  %s: %.17g\n", thr_names[i], thr_value(&w->sp, i));
    fprintf(f, "init_offsets_rad:\n");
    for (int i = 0; i < 7; i++)
        fprintf(f, "  %s: %.17g\n", off_names[i], w->init_offsets_rad[i]);
    fprintf(f, "reflexes:\n");
    for (int i = 0; i < w->n; i++) {
        const wp_reflex *r = &w->r[i];
        char st[RX_STATES + 1];
        for (int s = 0; s < RX_STATES; s++)
            st[s] = (r->states >> s) & 1 ? '1' : '0';
        st[RX_STATES] = '\0';
        fprintf(f, "  - {states: \"%s\", target: %s", st, kinds[r->target]);
        if (r->source >= 0)
            fprintf(f, ", source: %s", kinds[r->source]);
        if (r->trunk)
            fprintf(f, ", trunk: 1");
        if (r->leg)
            fprintf(f, ", leg: %s", leg_names[r->leg]);
        fprintf(f, ", delay_s: %.3f", r->delay_s);
        for (int g = 0; g < WP_GAINS; g++)
            if (r->present & (1u << g))
                fprintf(f, ", %s: %.17g", gain_names[g], r->gain[g]);
        fprintf(f, "}\n");
    }
    return out_close(f, path, err, n);
}

int wp_vector(const wp_set *w, double *x, char names[][40])
{
    int n = 0;
    for (int i = 0; i < 5; i++)
        if (i != 3) {
            if (names)
                snprintf(names[n], 40, "%s", thr_names[i]);
            x[n++] = thr_value(&w->sp, i);
        }
    for (int i = 0; i < 7; i++) {
        if (names)
            snprintf(names[n], 40, "offset.%s", off_names[i]);
        x[n++] = w->init_offsets_rad[i];
    }
    for (int i = 0; i < w->n; i++)
        for (int g = 0; g < WP_GAINS; g++)
            if (w->r[i].present & (1u << g)) {
                if (names)
                    snprintf(names[n], 40, "r%d.%s.%s", i, kinds[w->r[i].target], gain_names[g]);
                x[n++] = w->r[i].gain[g];
            }
    return n;
}

void wp_from_vector(wp_set *w, const double *x)
{
    int n = 0;
    for (int i = 0; i < 5; i++)
        if (i != 3)
            *thr(&w->sp, i) = x[n++];
    for (int i = 0; i < 7; i++)
        w->init_offsets_rad[i] = x[n++];
    for (int i = 0; i < w->n; i++)
        for (int g = 0; g < WP_GAINS; g++)
            if (w->r[i].present & (1u << g))
                w->r[i].gain[g] = x[n++];
}

static int muscle_index(const wk_params *wk, int kind, int leg)
{
    for (int m = 0; m < WK_MUSCLES; m++)
        if (wk->muscle[m].leg == leg && strcmp(wk->muscle[m].name, kinds[kind]) == 0)
            return m;
    return -1;
}

void wp_build(const wp_set *w, const wk_params *wk, double dt_s, rx_params *rx)
{
    memset(rx, 0, sizeof *rx);
    rx->sp = w->sp;
    rx->dt_s = dt_s;
    rx->n_muscles = WK_MUSCLES;
    for (int i = 0; i < w->n; i++) {
        const wp_reflex *r = &w->r[i];
        for (int leg = 0; leg < 2; leg++) {
            if ((r->leg == WP_LEG_INTACT && leg != 1) || (r->leg == WP_LEG_RESIDUAL && leg != 0))
                continue;
            const int t = muscle_index(wk, r->target, leg);
            const int s = r->source >= 0 ? muscle_index(wk, r->source, leg) : t;
            if (t < 0 || s < 0 || rx->n >= RX_MAX_REFLEXES)
                continue;
            rx->r[rx->n++] = (rx_reflex){.kind = r->trunk ? RX_TRUNK : RX_MUSCLE,
                                         .leg = leg,
                                         .states = r->states,
                                         .target = t,
                                         .source = s,
                                         .delay_s = r->delay_s,
                                         .C0 = r->gain[WP_C0],
                                         .KF = r->gain[WP_KF],
                                         .KL = r->gain[WP_KL],
                                         .L0 = r->gain[WP_L0],
                                         .KV = r->gain[WP_KV],
                                         .KP = r->gain[WP_KP],
                                         .P0 = r->gain[WP_P0],
                                         .knee_cond = (r->present >> WP_KNEE_MAX) & 1,
                                         .knee_max_rad = r->gain[WP_KNEE_MAX]};
        }
    }
}
