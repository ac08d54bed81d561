/* SPDX-License-Identifier: Apache-2.0 */
/* Strict profile loader on libyaml's event API: events build a small,
 * bounded node tree with source marks; the schema walk fills a temporary
 * prof_profile, which is copied out only when everything has passed. */
#include "firmware/host/profile_yaml.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

#include "firmware/host/file_read.h"
#include "firmware/profile_bin.h"
#include "firmware/host/yaml_diag.h"

#define MAX_NODES    1024
#define MAX_SCALAR   256
#define PEAK_ABS_MAX 1000.0

typedef enum { N_SCALAR, N_MAP, N_SEQ } node_kind;

typedef struct {
    node_kind kind;
    int line, col; /* 1-based */
    int first;     /* first child, -1 if none; map children alternate key, value */
    int last;
    int next; /* next sibling, -1 if none */
    int count;
    const char *text; /* scalars: terminated text in the arena */
    bool plain;       /* scalars: written without quotes */
} ynode;

typedef struct {
    ynode nodes[MAX_NODES];
    int n_nodes;
    char arena[PROF_YAML_MAX_BYTES + MAX_NODES];
    size_t n_arena;
    prof_yaml_error *err;
    float hw_max_nm;
} loader;

static int fail_at(loader *L, int line, int col, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

static int fail_at(loader *L, int line, int col, const char *fmt, ...)
{
    L->err->line = line;
    L->err->col = col;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(L->err->msg, sizeof L->err->msg, fmt, ap);
    va_end(ap);
    return -1;
}

#define FAIL(L, n, ...) fail_at((L), (n)->line, (n)->col, __VA_ARGS__)

/* ---- events to tree ------------------------------------------------------ */

static int add_node(loader *L, node_kind kind, const yaml_mark_t *mark, int *stack, int depth)
{
    if (L->n_nodes >= MAX_NODES)
        return fail_at(L, (int)mark->line + 1, (int)mark->column + 1,
                       "too many nodes (more than %d)", MAX_NODES);
    const int idx = L->n_nodes++;
    L->nodes[idx] = (ynode){.kind = kind,
                            .line = (int)mark->line + 1,
                            .col = (int)mark->column + 1,
                            .first = -1,
                            .last = -1,
                            .next = -1};
    if (depth > 0) {
        ynode *parent = &L->nodes[stack[depth - 1]];
        if (parent->last < 0)
            parent->first = idx;
        else
            L->nodes[parent->last].next = idx;
        parent->last = idx;
        parent->count++;
    }
    return idx;
}

static int refuse_decorations(loader *L, const yaml_event_t *ev, const yaml_char_t *anchor,
                              const yaml_char_t *tag)
{
    const int line = (int)ev->start_mark.line + 1, col = (int)ev->start_mark.column + 1;
    if (anchor)
        return fail_at(L, line, col, "anchors are not allowed (&%s)", (const char *)anchor);
    if (tag)
        return fail_at(L, line, col, "tags are not allowed (%s)", (const char *)tag);
    return 0;
}

/* Copy a scalar into the arena. Its length is the decoded one: escapes such
 * as "\L" (2 bytes in the file, 3 in UTF-8) make it longer than its source,
 * so the space left is checked against what is written. */
static int add_scalar(loader *L, const yaml_event_t *ev, int *stack, int depth)
{
    const int line = (int)ev->start_mark.line + 1, col = (int)ev->start_mark.column + 1;
    const size_t n = ev->data.scalar.length;
    if (n > MAX_SCALAR || memchr(ev->data.scalar.value, '\0', n))
        return fail_at(L, line, col, "scalar too long or contains NUL (at most %d bytes)",
                       MAX_SCALAR);
    if (n + 1 > sizeof L->arena - L->n_arena)
        return fail_at(L, line, col, "too much text (more than %zu bytes after decoding escapes)",
                       sizeof L->arena);
    const int idx = add_node(L, N_SCALAR, &ev->start_mark, stack, depth);
    if (idx < 0)
        return -1;
    char *dst = L->arena + L->n_arena;
    memcpy(dst, ev->data.scalar.value, n);
    dst[n] = '\0';
    L->n_arena += n + 1;
    L->nodes[idx].text = dst;
    L->nodes[idx].plain = ev->data.scalar.style == YAML_PLAIN_SCALAR_STYLE;
    return 0;
}

static int build_tree(loader *L, const char *buf, size_t len)
{
    yaml_parser_t parser;
    if (!yaml_parser_initialize(&parser))
        return fail_at(L, 0, 0, "out of memory");
    yaml_parser_set_encoding(&parser, YAML_UTF8_ENCODING);
    yaml_parser_set_input_string(&parser, (const unsigned char *)buf, len);

    int stack[PROF_YAML_MAX_DEPTH];
    int depth = 0, docs = 0, rc = 0;
    bool done = false;
    while (!done && rc == 0) {
        yaml_event_t ev;
        if (!yaml_parser_parse(&parser, &ev)) {
            int ln, cl;
            char why[200];
            yaml_diag_problem(&parser, buf, len, &ln, &cl, why, sizeof why);
            rc = fail_at(L, ln, cl, "%s", why);
            break;
        }
        const int line = (int)ev.start_mark.line + 1, col = (int)ev.start_mark.column + 1;
        switch (ev.type) {
        case YAML_DOCUMENT_START_EVENT:
            if (++docs > 1)
                rc = fail_at(L, line, col, "only one document is allowed");
            break;
        case YAML_ALIAS_EVENT:
            rc = fail_at(L, line, col, "aliases are not allowed (*%s)",
                         (const char *)ev.data.alias.anchor);
            break;
        case YAML_SCALAR_EVENT: {
            rc = refuse_decorations(L, &ev, ev.data.scalar.anchor, ev.data.scalar.tag);
            if (rc)
                break;
            if (depth == 0 && L->n_nodes > 0) {
                rc = fail_at(L, line, col, "only one document is allowed");
                break;
            }
            rc = add_scalar(L, &ev, stack, depth);
            break;
        }
        case YAML_SEQUENCE_START_EVENT:
        case YAML_MAPPING_START_EVENT: {
            const bool seq = ev.type == YAML_SEQUENCE_START_EVENT;
            rc = refuse_decorations(
                L, &ev, seq ? ev.data.sequence_start.anchor : ev.data.mapping_start.anchor,
                seq ? ev.data.sequence_start.tag : ev.data.mapping_start.tag);
            if (rc)
                break;
            if (depth >= PROF_YAML_MAX_DEPTH) {
                rc = fail_at(L, line, col, "nesting deeper than %d levels", PROF_YAML_MAX_DEPTH);
                break;
            }
            if (depth == 0 && L->n_nodes > 0) {
                rc = fail_at(L, line, col, "only one document is allowed");
                break;
            }
            const int idx = add_node(L, seq ? N_SEQ : N_MAP, &ev.start_mark, stack, depth);
            if (idx < 0)
                rc = -1;
            else
                stack[depth++] = idx;
            break;
        }
        case YAML_SEQUENCE_END_EVENT:
        case YAML_MAPPING_END_EVENT:
            depth--;
            break;
        case YAML_STREAM_END_EVENT:
            done = true;
            break;
        default:
            break;
        }
        yaml_event_delete(&ev);
    }
    yaml_parser_delete(&parser);
    if (rc == 0 && L->n_nodes == 0)
        rc = fail_at(L, 1, 1, "empty file: expected a profile mapping");
    return rc;
}

/* ---- schema helpers ------------------------------------------------------ */

static const ynode *node(const loader *L, int i)
{
    return i >= 0 ? &L->nodes[i] : NULL;
}

static const char *kind_name(node_kind k)
{
    static const char *const names[] = {"a scalar", "a mapping", "a sequence"};
    return names[k];
}

static int expect_kind(loader *L, const ynode *n, node_kind kind, const char *what)
{
    if (n->kind != kind)
        return FAIL(L, n, "%s must be %s, found %s", what, kind_name(kind), kind_name(n->kind));
    return 0;
}

/* Index of the key after key k in a mapping (children alternate key, value). */
static int next_key(const loader *L, int k)
{
    const int v = L->nodes[k].next;
    return v >= 0 ? L->nodes[v].next : -1;
}

/* Check a mapping's keys against the allowed list: plain scalars, known, unique. */
static int check_keys(loader *L, const ynode *map, const char *const *allowed, int n_allowed,
                      const char *where)
{
    for (int k = map->first; k >= 0; k = next_key(L, k)) {
        const ynode *key = &L->nodes[k];
        if (key->kind != N_SCALAR)
            return FAIL(L, key, "keys in %s must be plain strings", where);
        bool known = false;
        for (int a = 0; a < n_allowed && !known; a++)
            known = strcmp(key->text, allowed[a]) == 0;
        if (!known) {
            char list[256] = "";
            for (int a = 0; a < n_allowed; a++) {
                strncat(list, allowed[a], sizeof list - strlen(list) - 1);
                if (a + 1 < n_allowed)
                    strncat(list, ", ", sizeof list - strlen(list) - 1);
            }
            return FAIL(L, key, "unknown key '%s' in %s (allowed: %s)", key->text, where, list);
        }
        for (int j = map->first; j != k; j = next_key(L, j))
            if (strcmp(L->nodes[j].text, key->text) == 0)
                return FAIL(L, key, "duplicate key '%s' in %s (first at line %d)", key->text, where,
                            L->nodes[j].line);
    }
    return 0;
}

/* Value node for key, or -1. Keys must have been checked. */
static int lookup(const loader *L, const ynode *map, const char *key)
{
    for (int k = map->first; k >= 0; k = next_key(L, k))
        if (strcmp(L->nodes[k].text, key) == 0)
            return L->nodes[k].next;
    return -1;
}

static int require(loader *L, const ynode *map, const char *key, const char *where, int *out)
{
    *out = lookup(L, map, key);
    if (*out < 0)
        return FAIL(L, map, "missing required key '%s' in %s", key, where);
    return 0;
}

static bool is_decimal(const char *s)
{
    if (*s == '+' || *s == '-')
        s++;
    int digits = 0;
    while (*s >= '0' && *s <= '9')
        s++, digits++;
    if (*s == '.') {
        s++;
        while (*s >= '0' && *s <= '9')
            s++, digits++;
    }
    if (digits == 0)
        return false;
    if (*s == 'e' || *s == 'E') {
        s++;
        if (*s == '+' || *s == '-')
            s++;
        if (!(*s >= '0' && *s <= '9'))
            return false;
        while (*s >= '0' && *s <= '9')
            s++;
    }
    return *s == '\0';
}

static bool looks_nonfinite(const char *s)
{
    char low[16] = "";
    size_t i = 0;
    for (; s[i] && i + 1 < sizeof low; i++)
        low[i] = (char)((s[i] >= 'A' && s[i] <= 'Z') ? s[i] + 32 : s[i]);
    low[i] = '\0';
    return strstr(low, "nan") || strstr(low, "inf");
}

static int parse_number(loader *L, const ynode *n, const char *key, double *out)
{
    if (n->kind != N_SCALAR)
        return FAIL(L, n, "%s must be a number, found %s", key, kind_name(n->kind));
    if (!n->plain)
        return FAIL(L, n, "%s must be a number, found a quoted string", key);
    if (looks_nonfinite(n->text))
        return FAIL(L, n, "%s must be a finite number, found '%s' (NaN and Inf are not allowed)",
                    key, n->text);
    if (!is_decimal(n->text))
        return FAIL(L, n, "%s must be a decimal number, found '%s'", key, n->text);
    errno = 0;
    char *end = NULL;
    const double v = strtod(n->text, &end);
    if (errno == ERANGE || !isfinite(v) || end == n->text || *end != '\0')
        return FAIL(L, n, "%s: '%s' is out of the representable range", key, n->text);
    *out = v;
    return 0;
}

/* The code point at s[*i] (advancing *i), or -1 for a byte that does not
 * start a valid UTF-8 sequence (libyaml hands out valid UTF-8; this is
 * defence in depth). */
static long utf8_next(const unsigned char *s, size_t len, size_t *i)
{
    const unsigned char c = s[*i];
    int extra = -1; /* continuation bytes after the lead byte */
    if (c < 0x80)
        extra = 0;
    else if ((c & 0xE0) == 0xC0)
        extra = 1;
    else if ((c & 0xF0) == 0xE0)
        extra = 2;
    else if ((c & 0xF8) == 0xF0)
        extra = 3;
    if (extra < 0 || (size_t)extra >= len - *i)
        return -1;
    long cp = extra == 0 ? c : (long)(c & (0x3F >> extra));
    for (int k = 1; k <= extra; k++) {
        if ((s[*i + (size_t)k] & 0xC0) != 0x80)
            return -1;
        cp = (cp << 6) | (s[*i + (size_t)k] & 0x3F);
    }
    *i += (size_t)extra + 1;
    return cp;
}

/* Printable and written back unchanged by prof_yaml_write, i.e. what
 * libyaml's reader accepts raw in a file (an escape can produce more): no C0
 * or C1 control, no DEL, no U+FFFE/U+FFFF, no line or paragraph separator (a
 * line break inside a quoted scalar), no byte-order mark. */
static bool printable(long cp, bool ascii_only)
{
    if (cp < 0x20 || (cp >= 0x7F && cp <= 0x9F))
        return false;
    if (ascii_only)
        return cp < 0x7F;
    return cp != 0x2028 && cp != 0x2029 && cp != 0xFEFF && cp != 0xFFFE && cp != 0xFFFF &&
           !(cp >= 0xD800 && cp <= 0xDFFF) && cp <= 0x10FFFF;
}

static int get_string(loader *L, const ynode *n, const char *key, size_t max_len, bool ascii_only,
                      char *dst)
{
    if (n->kind != N_SCALAR)
        return FAIL(L, n, "%s must be a string, found %s", key, kind_name(n->kind));
    const size_t len = strlen(n->text);
    if (len > max_len)
        return FAIL(L, n, "%s is too long (%zu bytes, at most %zu)", key, len, max_len);
    const unsigned char *s = (const unsigned char *)n->text;
    for (size_t i = 0; i < len;) {
        const size_t at = i;
        const long cp = utf8_next(s, len, &i);
        if (cp < 0)
            return FAIL(L, n, "%s is not valid UTF-8 (byte %zu)", key, at + 1);
        if (!printable(cp, ascii_only))
            return FAIL(L, n, "%s may hold only printable %scharacters (U+%04lX at byte %zu)", key,
                        ascii_only ? "ASCII " : "", (unsigned long)cp, at + 1);
    }
    memcpy(dst, n->text, len + 1);
    return 0;
}

/* One numeric key of a mapping, converted to a float field. */
typedef struct {
    const char *key;
    bool required;
    double min, max; /* file units */
    bool min_open, max_open;
    double scale;  /* file units to struct units */
    double dflt;   /* file units, when optional and absent */
    size_t offset; /* offsetof the float */
} num_field;

static int read_number_field(loader *L, const ynode *map, const num_field *f, const char *where,
                             void *dst)
{
    double v = f->dflt;
    const int vi = lookup(L, map, f->key);
    if (vi < 0 && f->required)
        return FAIL(L, map, "missing required key '%s' in %s", f->key, where);
    if (vi >= 0) {
        const ynode *n = node(L, vi);
        if (parse_number(L, n, f->key, &v))
            return -1;
        const bool lo_bad = f->min_open ? !(v > f->min) : !(v >= f->min);
        const bool hi_bad = f->max_open ? !(v < f->max) : !(v <= f->max);
        if (lo_bad || hi_bad)
            return FAIL(L, n, "%s must be in %c%g, %g%c, found %s", f->key, f->min_open ? '(' : '[',
                        f->min, f->max, f->max_open ? ')' : ']', n->text);
    }
    const float fv = (float)(v * f->scale);
    /* The controller checks the float: a value just inside an open bound
     * (start_pct 99.9999999, peak_torque_nm 1e-50) must not round onto it. */
    if (vi >= 0 && ((f->min_open && !(fv > (float)(f->min * f->scale))) ||
                    (f->max_open && !(fv < (float)(f->max * f->scale)))))
        return FAIL(L, node(L, vi), "%s must be in %c%g, %g%c, found %s (%g in single precision)",
                    f->key, f->min_open ? '(' : '[', f->min, f->max, f->max_open ? ')' : ']',
                    node(L, vi)->text, (double)fv / f->scale);
    memcpy((char *)dst + f->offset, &fv, sizeof fv);
    return 0;
}

static int read_fields(loader *L, const ynode *map, const num_field *fields, int n_fields,
                       const char *where, void *dst)
{
    if (expect_kind(L, map, N_MAP, where))
        return -1;
    const char *keys[8];
    for (int i = 0; i < n_fields; i++)
        keys[i] = fields[i].key;
    if (check_keys(L, map, keys, n_fields, where))
        return -1;
    for (int i = 0; i < n_fields; i++)
        if (read_number_field(L, map, &fields[i], where, dst))
            return -1;
    return 0;
}

/* ---- the schema ------------------------------------------------------------ */

#define PCT 0.01
#define DEG (M_PI / 180.0)

static const num_field pattern_fields[] = {
    {"start_pct", true, 0, 100, false, true, PCT, 0, offsetof(rf_pattern, start)},
    {"rise_pct", true, 0, 100, false, false, PCT, 0, offsetof(rf_pattern, rise)},
    {"fall_pct", true, 0, 100, false, false, PCT, 0, offsetof(rf_pattern, fall)},
    {"peak", true, -PEAK_ABS_MAX, PEAK_ABS_MAX, false, false, 1.0, 0, offsetof(rf_pattern, peak)},
};

#define GAIN_FIELDS                                                                                  \
    {"kp_nm_per_rad", true, 0, 5000, false, false, 1.0, 0, offsetof(pd_segment, kp_nm_per_rad)},     \
        {"kd_nm_s_per_rad",                                                                          \
         true,                                                                                       \
         0,                                                                                          \
         100,                                                                                        \
         false,                                                                                      \
         false,                                                                                      \
         1.0,                                                                                        \
         0,                                                                                          \
         offsetof(pd_segment, kd_nm_s_per_rad)},                                                     \
        {"theta_ref_deg", true, -90, 90, false, false, DEG, 0, offsetof(pd_segment, theta_ref_rad)}, \
    {                                                                                                \
        "omega_ref_deg_s", false, -1000, 1000, false, false, DEG, 0,                                 \
            offsetof(pd_segment, omega_ref_rad_s)                                                    \
    }

static const num_field walk_fields[] = {
    {"phase_start_pct", true, 0, 100, false, true, PCT, 0, offsetof(pd_segment, phase_start)},
    GAIN_FIELDS,
};
static const num_field stand_fields[] = {GAIN_FIELDS};

static const num_field limit_fields[] = {
    {"peak_torque_nm", true, 0, 0 /* set to the hardware limit */, true, false, 1.0, 0,
     offsetof(safe_limits, torque_max_nm)},
    {"torque_rate_nm_per_s", true, 0, 1e5, true, false, 1.0, 0,
     offsetof(safe_limits, torque_rate_nm_per_s)},
    {"angle_min_deg", true, -90, 90, false, false, DEG, 0, offsetof(safe_limits, angle_min_rad)},
    {"angle_max_deg", true, -90, 90, false, false, DEG, 0, offsetof(safe_limits, angle_max_rad)},
};

#define N_OF(a) ((int)(sizeof(a) / sizeof((a)[0])))

static int read_limits(loader *L, const ynode *n, prof_profile *p)
{
    num_field f[N_OF(limit_fields)];
    memcpy(f, limit_fields, sizeof f);
    f[0].max = L->hw_max_nm;
    if (read_fields(L, n, f, N_OF(f), "limits", &p->limits))
        return -1;
    if (!(p->limits.angle_max_rad > p->limits.angle_min_rad))
        return FAIL(L, node(L, lookup(L, n, "angle_max_deg")),
                    "angle_max_deg must be greater than angle_min_deg");
    return 0;
}

static int read_patterns(loader *L, const ynode *seq, prof_profile *p)
{
    if (expect_kind(L, seq, N_SEQ, "patterns"))
        return -1;
    int i = 0;
    for (int c = seq->first; c >= 0; c = L->nodes[c].next, i++) {
        const ynode *item = &L->nodes[c];
        if (i >= RF_NUM_PATTERNS)
            return FAIL(L, item, "more than %d patterns", RF_NUM_PATTERNS);
        rf_pattern *pat = &p->patterns[i];
        if (read_fields(L, item, pattern_fields, N_OF(pattern_fields), "a pattern", pat))
            return -1;
        if ((double)pat->rise + (double)pat->fall > 1.0 + 1e-9)
            return FAIL(L, item,
                        "pattern %d: rise_pct + fall_pct exceeds 100 (longer than a stride)",
                        i + 1);
        const double peak_nm = fabs((double)pat->peak) * (double)prof_torque_scale(p);
        if (peak_nm > (double)p->limits.torque_max_nm)
            return FAIL(L, node(L, lookup(L, item, "peak")),
                        "pattern %d: peak %.4g N*m is above limits.peak_torque_nm (%.4g)", i + 1,
                        peak_nm, (double)p->limits.torque_max_nm);
        if (p->mode == PROF_MODE_PASSIVE && pat->peak != 0.0f)
            return FAIL(L, node(L, lookup(L, item, "peak")),
                        "pattern %d: a passive profile adds no pattern torque (peak must be 0)",
                        i + 1);
    }
    if (i != RF_NUM_PATTERNS)
        return FAIL(L, seq, "exactly %d patterns are required, found %d (unused ones have peak: 0)",
                    RF_NUM_PATTERNS, i);
    return 0;
}

static int read_walk(loader *L, const ynode *seq, prof_profile *p)
{
    if (expect_kind(L, seq, N_SEQ, "walk_pd"))
        return -1;
    if (seq->count < 1)
        return FAIL(L, seq, "walk_pd needs at least one segment");
    int i = 0;
    for (int c = seq->first; c >= 0; c = L->nodes[c].next, i++) {
        const ynode *item = &L->nodes[c];
        if (i >= PD_MAX_SEGMENTS)
            return FAIL(L, item, "more than %d walk_pd segments", PD_MAX_SEGMENTS);
        pd_segment *s = &p->walk.seg[i];
        if (read_fields(L, item, walk_fields, N_OF(walk_fields), "a walk_pd segment", s))
            return -1;
        if (i > 0 && !(s->phase_start > p->walk.seg[i - 1].phase_start))
            return FAIL(L, node(L, lookup(L, item, "phase_start_pct")),
                        "walk_pd segment %d: phase_start_pct must be greater than the previous "
                        "segment's",
                        i + 1);
        if (p->mode == PROF_MODE_PASSIVE && i > 0 &&
            (s->kp_nm_per_rad != p->walk.seg[0].kp_nm_per_rad ||
             s->theta_ref_rad != p->walk.seg[0].theta_ref_rad))
            return FAIL(L, item,
                        "walk_pd segment %d: a passive profile keeps one spring (the same "
                        "kp_nm_per_rad and theta_ref_deg in every segment); only kd may change",
                        i + 1);
        if (p->mode == PROF_MODE_PASSIVE && s->omega_ref_rad_s != 0.0f)
            return FAIL(L, node(L, lookup(L, item, "omega_ref_deg_s")),
                        "a passive profile must have omega_ref_deg_s 0");
    }
    p->walk.n = (uint8_t)i;
    return 0;
}

/* Index of item i of a sequence, or -1. */
static int seq_item(const loader *L, const ynode *seq, int i)
{
    int c = seq->first;
    for (int k = 0; k < i && c >= 0; k++)
        c = L->nodes[c].next;
    return c;
}

/* The node prof_validate's verdict is about: at[e] is the key's value node
 * (or -1), and in a sequence the pattern or segment `where`. */
static const ynode *rejected_node(const loader *L, prof_error e, int where,
                                  const int at[PROF_E_PASSIVE + 1])
{
    const ynode *n = node(L, (unsigned)e <= PROF_E_PASSIVE ? at[e] : -1);
    if (n && n->kind == N_SEQ && where >= 0)
        n = node(L, seq_item(L, n, where));
    return n;
}

static int read_enum(loader *L, const ynode *n, const char *key, const char *const *names,
                     int n_names, int *out)
{
    if (n->kind != N_SCALAR)
        return FAIL(L, n, "%s must be a string, found %s", key, kind_name(n->kind));
    for (int i = 0; i < n_names; i++)
        if (strcmp(n->text, names[i]) == 0) {
            *out = i;
            return 0;
        }
    return FAIL(L, n, "%s must be %s or %s, found '%s'", key, names[0], names[1], n->text);
}

static const char *const top_keys[] = {"format",       "name",         "description", "mode",
                                       "torque_units", "body_mass_kg", "patterns",    "walk_pd",
                                       "stand_pd",     "limits"};
static const char *const mode_names[] = {"powered", "passive"};
static const char *const unit_names[] = {"N*m", "N*m/kg"};

static int read_profile(loader *L, prof_profile *p)
{
    const ynode *root = &L->nodes[0];
    if (expect_kind(L, root, N_MAP, "a profile"))
        return -1;
    if (check_keys(L, root, top_keys, N_OF(top_keys), "the profile"))
        return -1;
    int fi, ni, mi, ui, pi, wi, si, li;
    if (require(L, root, "format", "the profile", &fi) ||
        require(L, root, "name", "the profile", &ni) ||
        require(L, root, "mode", "the profile", &mi) ||
        require(L, root, "torque_units", "the profile", &ui) ||
        require(L, root, "limits", "the profile", &li) ||
        require(L, root, "patterns", "the profile", &pi) ||
        require(L, root, "walk_pd", "the profile", &wi) ||
        require(L, root, "stand_pd", "the profile", &si))
        return -1;

    double format;
    if (parse_number(L, node(L, fi), "format", &format))
        return -1;
    if (format != PROF_FORMAT_VERSION)
        return FAIL(L, node(L, fi), "format %s is not supported (this loader reads format %d)",
                    node(L, fi)->text, PROF_FORMAT_VERSION);
    if (get_string(L, node(L, ni), "name", PROF_NAME_LEN - 1, true, p->name))
        return -1;
    if (p->name[0] == '\0')
        return FAIL(L, node(L, ni), "name must not be empty");
    const int di = lookup(L, root, "description");
    if (di >= 0 &&
        get_string(L, node(L, di), "description", PROF_DESC_LEN - 1, false, p->description))
        return -1;
    int mode, units;
    if (read_enum(L, node(L, mi), "mode", mode_names, 2, &mode) ||
        read_enum(L, node(L, ui), "torque_units", unit_names, 2, &units))
        return -1;
    p->mode = (prof_mode)mode;
    p->units = (prof_units)units;

    const int bi = lookup(L, root, "body_mass_kg");
    if (p->units == PROF_UNITS_NM_PER_KG) {
        if (bi < 0)
            return FAIL(L, node(L, ui), "torque_units N*m/kg needs body_mass_kg");
        const num_field mass = {"body_mass_kg",
                                true,
                                0,
                                PROF_MASS_MAX_KG,
                                true,
                                false,
                                1.0,
                                0,
                                offsetof(prof_profile, body_mass_kg)};
        if (read_number_field(L, root, &mass, "the profile", p))
            return -1;
    } else if (bi >= 0) {
        return FAIL(L, node(L, bi), "body_mass_kg is only allowed with torque_units: N*m/kg");
    }

    if (read_limits(L, node(L, li), p) || read_patterns(L, node(L, pi), p) ||
        read_walk(L, node(L, wi), p) ||
        read_fields(L, node(L, si), stand_fields, N_OF(stand_fields), "stand_pd", &p->stand))
        return -1;
    p->stand.phase_start = 0.0f;
    if (p->mode == PROF_MODE_PASSIVE && (p->stand.kp_nm_per_rad != p->walk.seg[0].kp_nm_per_rad ||
                                         p->stand.theta_ref_rad != p->walk.seg[0].theta_ref_rad ||
                                         p->stand.omega_ref_rad_s != 0.0f))
        return FAIL(L, node(L, si),
                    "a passive profile keeps one spring: stand_pd needs the same "
                    "kp_nm_per_rad and theta_ref_deg as walk_pd, and no omega_ref");

    int where;
    const prof_error e = prof_validate(p, L->hw_max_nm, &where);
    if (e == PROF_OK)
        return 0;
    const int at[PROF_E_PASSIVE + 1] = {
        [PROF_E_NAME] = ni,    [PROF_E_MODE] = mi,
        [PROF_E_UNITS] = ui,   [PROF_E_MASS] = bi >= 0 ? bi : ui,
        [PROF_E_PATTERN] = pi, [PROF_E_PATTERN_PEAK] = pi,
        [PROF_E_WALK] = wi,    [PROF_E_STAND] = si,
        [PROF_E_LIMITS] = li,  [PROF_E_PASSIVE] = where >= 0 ? pi : mi,
    };
    const ynode *n = rejected_node(L, e, where, at);
    return FAIL(L, n ? n : root, "profile rejected: %s", prof_error_text(e));
}

/* ---- public ---------------------------------------------------------------- */

static void set_file(prof_yaml_error *err, const char *name)
{
    snprintf(err->file, sizeof err->file, "%s", name);
    err->line = 0;
    err->col = 0;
    err->msg[0] = '\0';
}

/* ---- checksum trailer ------------------------------------------------------ */

#define TRAILER_HINT "if you edited the file by hand, check it and run `ankle-profile sign FILE`"

static bool is_lower_hex(const char *s, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (!((s[i] >= '0' && s[i] <= '9') || (s[i] >= 'a' && s[i] <= 'f')))
            return false;
    return true;
}

/* Offset of the first byte of the last line (the line holding the last byte). */
static size_t last_line_start(const char *buf, size_t len)
{
    size_t i = len > 0 && buf[len - 1] == '\n' ? len - 1 : len;
    while (i > 0 && buf[i - 1] != '\n')
        i--;
    return i;
}

prof_yaml_crc prof_yaml_check_trailer(const char *buf, size_t len, prof_yaml_error *err)
{
    static const char prefix[] = PROF_YAML_TRAILER_PREFIX;
    const size_t plen = sizeof prefix - 1, hex = PROF_YAML_TRAILER_LEN - plen - 1;
    const size_t start = last_line_start(buf, len), n = len - start;
    yaml_diag_position(buf, len, start, &err->line, &err->col);
    if (n < sizeof "# crc32:" - 1 || memcmp(buf + start, prefix, sizeof "# crc32:" - 1) != 0) {
        snprintf(err->msg, sizeof err->msg,
                 "no checksum: the last line must be '%s' and 8 hex digits (is the file cut "
                 "short?); " TRAILER_HINT,
                 prefix);
        return PROF_YAML_CRC_MISSING;
    }
    if (n != PROF_YAML_TRAILER_LEN || buf[start + plen - 1] != ' ' ||
        !is_lower_hex(buf + start + plen, hex) || buf[len - 1] != '\n') {
        snprintf(err->msg, sizeof err->msg,
                 "malformed checksum line: it must be exactly '%s', 8 lowercase hex digits and a "
                 "newline; " TRAILER_HINT,
                 prefix);
        return PROF_YAML_CRC_MALFORMED;
    }
    char want[16];
    snprintf(want, sizeof want, "%08x", (unsigned)prof_crc32((const uint8_t *)buf, start));
    if (memcmp(want, buf + start + plen, hex) != 0) {
        snprintf(err->msg, sizeof err->msg,
                 "checksum mismatch: the file says %.8s, its content gives %s (changed or cut "
                 "short); " TRAILER_HINT,
                 buf + start + plen, want);
        return PROF_YAML_CRC_MISMATCH;
    }
    err->line = err->col = 0;
    err->msg[0] = '\0';
    return PROF_YAML_CRC_VALID;
}

int prof_yaml_load_buffer_ex(const char *name, const char *buf, size_t len, float hw_torque_max_nm,
                             unsigned flags, prof_profile *out, prof_yaml_error *err,
                             prof_yaml_crc *crc)
{
    set_file(err, name);
    if (len > PROF_YAML_MAX_BYTES) {
        snprintf(err->msg, sizeof err->msg, "file too large (%zu bytes, at most %d)", len,
                 PROF_YAML_MAX_BYTES);
        return -1;
    }
    if (!(hw_torque_max_nm > 0.0f) || !isfinite(hw_torque_max_nm)) {
        snprintf(err->msg, sizeof err->msg, "hardware torque limit must be > 0");
        return -1;
    }
    if (len == 0) {
        if (crc)
            *crc = PROF_YAML_CRC_MISSING;
        err->line = err->col = 1;
        snprintf(err->msg, sizeof err->msg, "empty file: expected a profile mapping");
        return -1;
    }
    /* The trailer first: a file cut short is reported as that, whatever
     * its prefix happens to parse as. */
    const prof_yaml_crc c = prof_yaml_check_trailer(buf, len, err);
    if (crc)
        *crc = c;
    if (c != PROF_YAML_CRC_VALID && !(flags & PROF_YAML_ACCEPT_UNSIGNED))
        return -1;
    set_file(err, name);
    loader *L = calloc(1, sizeof *L);
    if (!L) {
        snprintf(err->msg, sizeof err->msg, "out of memory");
        return -1;
    }
    L->err = err;
    L->hw_max_nm = hw_torque_max_nm;
    prof_profile *tmp = calloc(1, sizeof *tmp);
    int rc = tmp ? 0 : fail_at(L, 0, 0, "out of memory");
    if (rc == 0)
        rc = build_tree(L, buf, len);
    if (rc == 0)
        rc = read_profile(L, tmp);
    if (rc == 0)
        *out = *tmp;
    free(tmp);
    free(L);
    return rc;
}

int prof_yaml_load_buffer(const char *name, const char *buf, size_t len, float hw_torque_max_nm,
                          prof_profile *out, prof_yaml_error *err)
{
    return prof_yaml_load_buffer_ex(name, buf, len, hw_torque_max_nm, 0, out, err, NULL);
}

int prof_yaml_load_file_ex(const char *path, float hw_torque_max_nm, unsigned flags,
                           prof_profile *out, prof_yaml_error *err, prof_yaml_crc *crc)
{
    set_file(err, path);
    char *buf;
    size_t len;
    if (file_read_regular(path, PROF_YAML_MAX_BYTES, &buf, &len, err->msg, sizeof err->msg))
        return -1;
    const int rc = prof_yaml_load_buffer_ex(path, buf, len, hw_torque_max_nm, flags, out, err, crc);
    free(buf);
    return rc;
}

int prof_yaml_load_file(const char *path, float hw_torque_max_nm, prof_profile *out,
                        prof_yaml_error *err)
{
    return prof_yaml_load_file_ex(path, hw_torque_max_nm, 0, out, err, NULL);
}

void prof_yaml_format_error(const prof_yaml_error *err, char *buf, size_t n)
{
    if (err->line > 0)
        snprintf(buf, n, "%s:%d:%d: error: %s", err->file, err->line, err->col, err->msg);
    else
        snprintf(buf, n, "%s: error: %s", err->file, err->msg);
}

/* ---- writer ---------------------------------------------------------------- */

/* Short decimal text for v / scale that the loader turns back into exactly v:
 * fixed-point with as few decimals as possible, else %g with enough digits. */
static void fmt_exact(char *out, size_t n, float v, double scale)
{
    const double x = (double)v / scale;
    for (int dec = 0; dec <= 8; dec++) {
        snprintf(out, n, "%.*f", dec, x);
        if ((float)(strtod(out, NULL) * scale) == v && !signbit(strtod(out, NULL)) == !signbit(v))
            return;
    }
    for (int prec = 1; prec <= 17; prec++) {
        snprintf(out, n, "%.*g", prec, x);
        if ((float)(strtod(out, NULL) * scale) == v)
            return;
    }
}

static void write_quoted(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; s++) {
        if (*s == '"' || *s == '\\')
            fputc('\\', f);
        fputc(*s, f);
    }
    fputc('"', f);
}

static void write_gains(FILE *f, const pd_segment *s)
{
    char kp[32], kd[32], th[32], om[32];
    fmt_exact(kp, sizeof kp, s->kp_nm_per_rad, 1.0);
    fmt_exact(kd, sizeof kd, s->kd_nm_s_per_rad, 1.0);
    fmt_exact(th, sizeof th, s->theta_ref_rad, DEG);
    fmt_exact(om, sizeof om, s->omega_ref_rad_s, DEG);
    fprintf(f, "kp_nm_per_rad: %s, kd_nm_s_per_rad: %s, theta_ref_deg: %s", kp, kd, th);
    if (s->omega_ref_rad_s != 0.0f)
        fprintf(f, ", omega_ref_deg_s: %s", om);
}

/* The canonical text, without header or trailer. */
static int write_body(FILE *f, const prof_profile *p)
{
    char a[32], b[32], c[32], d[32];
    fprintf(f, "format: %d\nname: ", PROF_FORMAT_VERSION);
    write_quoted(f, p->name);
    if (p->description[0]) {
        fputs("\ndescription: ", f);
        write_quoted(f, p->description);
    }
    fprintf(f, "\nmode: %s\ntorque_units: %s\n", mode_names[p->mode], unit_names[p->units]);
    if (p->units == PROF_UNITS_NM_PER_KG) {
        fmt_exact(a, sizeof a, p->body_mass_kg, 1.0);
        fprintf(f, "body_mass_kg: %s\n", a);
    }
    fputs("patterns: # start, rise, fall in % of the gait cycle; peak in torque_units\n", f);
    for (int i = 0; i < RF_NUM_PATTERNS; i++) {
        const rf_pattern *r = &p->patterns[i];
        fmt_exact(a, sizeof a, r->start, PCT);
        fmt_exact(b, sizeof b, r->rise, PCT);
        fmt_exact(c, sizeof c, r->fall, PCT);
        fmt_exact(d, sizeof d, r->peak, 1.0);
        fprintf(f, "  - {start_pct: %s, rise_pct: %s, fall_pct: %s, peak: %s}\n", a, b, c, d);
    }
    fputs("walk_pd:\n", f);
    for (int i = 0; i < p->walk.n; i++) {
        fmt_exact(a, sizeof a, p->walk.seg[i].phase_start, PCT);
        fprintf(f, "  - {phase_start_pct: %s, ", a);
        write_gains(f, &p->walk.seg[i]);
        fputs("}\n", f);
    }
    fputs("stand_pd: {", f);
    write_gains(f, &p->stand);
    fputs("}\nlimits:\n", f);
    fmt_exact(a, sizeof a, p->limits.torque_max_nm, 1.0);
    fmt_exact(b, sizeof b, p->limits.torque_rate_nm_per_s, 1.0);
    fmt_exact(c, sizeof c, p->limits.angle_min_rad, DEG);
    fmt_exact(d, sizeof d, p->limits.angle_max_rad, DEG);
    fprintf(f,
            "  peak_torque_nm: %s\n  torque_rate_nm_per_s: %s\n  angle_min_deg: %s\n"
            "  angle_max_deg: %s\n",
            a, b, c, d);
    return ferror(f) ? -1 : 0;
}

/* Comment lines only, each '#' first; a missing last newline is added. */
static int write_header(FILE *f, const char *header)
{
    for (const char *h = header; h && *h;) {
        if (*h != '#')
            return -1;
        const char *e = strchr(h, '\n');
        const size_t n = e ? (size_t)(e - h) : strlen(h);
        if (fwrite(h, 1, n, f) != n || fputc('\n', f) == EOF)
            return -1;
        h += n + (e ? 1 : 0);
    }
    return 0;
}

int prof_yaml_write(FILE *f, const char *header, const prof_profile *p)
{
    /* The trailer is a checksum of everything before it: build it in memory. */
    char *text = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&text, &len);
    if (!m)
        return -1;
    const int hrc = write_header(m, header), brc = write_body(m, p);
    const int mrc = fclose(m);
    int rc = (hrc || brc || mrc) ? -1 : 0;
    if (rc == 0 && (fwrite(text, 1, len, f) != len ||
                    fprintf(f, PROF_YAML_TRAILER_PREFIX "%08x\n",
                            (unsigned)prof_crc32((const uint8_t *)text, len)) < 0))
        rc = -1;
    free(text);
    return rc == 0 && !ferror(f) ? 0 : -1;
}
