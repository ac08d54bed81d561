/* SPDX-License-Identifier: Apache-2.0 */
/* Strict YAML documents on libyaml's event API: events build a small,
 * bounded node tree with source marks; schema helpers check keys, types and
 * ranges and report every error at its node. */
#include "firmware/host/strict_yaml.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

#include "firmware/host/yaml_diag.h"
#include "firmware/profile_bin.h"

#define SY_MAX_NODES  1024
#define SY_MAX_SCALAR 256
#define SY_MAX_FIELDS 16

struct sy_doc {
    sy_node nodes[SY_MAX_NODES];
    int n_nodes;
    size_t n_arena, arena_size;
    sy_error *err;
    char arena[]; /* the decoded scalars, each terminated */
};

sy_doc *sy_doc_new(sy_error *err, size_t max_bytes)
{
    const size_t arena = max_bytes + SY_MAX_NODES;
    sy_doc *d = calloc(1, sizeof *d + arena);
    if (!d) {
        snprintf(err->msg, sizeof err->msg, "out of memory");
        return NULL;
    }
    d->arena_size = arena;
    d->err = err;
    return d;
}

void sy_doc_free(sy_doc *d)
{
    free(d);
}

int sy_fail(sy_doc *L, int line, int col, const char *fmt, ...)
{
    L->err->line = line;
    L->err->col = col;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(L->err->msg, sizeof L->err->msg, fmt, ap);
    va_end(ap);
    return -1;
}

const sy_node *sy_root(const sy_doc *d)
{
    return d->n_nodes > 0 ? &d->nodes[0] : NULL;
}

/* ---- events to tree ------------------------------------------------------ */

static int add_node(sy_doc *L, sy_kind kind, const yaml_mark_t *mark, int *stack, int depth)
{
    if (L->n_nodes >= SY_MAX_NODES)
        return sy_fail(L, (int)mark->line + 1, (int)mark->column + 1,
                       "too many nodes (more than %d)", SY_MAX_NODES);
    const int idx = L->n_nodes++;
    L->nodes[idx] = (sy_node){.kind = kind,
                              .line = (int)mark->line + 1,
                              .col = (int)mark->column + 1,
                              .first = -1,
                              .last = -1,
                              .next = -1};
    if (depth > 0) {
        sy_node *parent = &L->nodes[stack[depth - 1]];
        if (parent->last < 0)
            parent->first = idx;
        else
            L->nodes[parent->last].next = idx;
        parent->last = idx;
        parent->count++;
    }
    return idx;
}

static int refuse_decorations(sy_doc *L, const yaml_event_t *ev, const yaml_char_t *anchor,
                              const yaml_char_t *tag)
{
    const int line = (int)ev->start_mark.line + 1, col = (int)ev->start_mark.column + 1;
    if (anchor)
        return sy_fail(L, line, col, "anchors are not allowed (&%s)", (const char *)anchor);
    if (tag)
        return sy_fail(L, line, col, "tags are not allowed (%s)", (const char *)tag);
    return 0;
}

/* Copy a scalar into the arena. Its length is the decoded one: escapes such
 * as "\L" (2 bytes in the file, 3 in UTF-8) make it longer than its source,
 * so the space left is checked against what is written. */
static int add_scalar(sy_doc *L, const yaml_event_t *ev, int *stack, int depth)
{
    const int line = (int)ev->start_mark.line + 1, col = (int)ev->start_mark.column + 1;
    const size_t n = ev->data.scalar.length;
    if (n > SY_MAX_SCALAR || memchr(ev->data.scalar.value, '\0', n))
        return sy_fail(L, line, col, "scalar too long or contains NUL (at most %d bytes)",
                       SY_MAX_SCALAR);
    if (n + 1 > L->arena_size - L->n_arena)
        return sy_fail(L, line, col, "too much text (more than %zu bytes after decoding escapes)",
                       L->arena_size);
    const int idx = add_node(L, SY_SCALAR, &ev->start_mark, stack, depth);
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

int sy_parse_tree(sy_doc *L, const char *buf, size_t len, const char *what)
{
    yaml_parser_t parser;
    if (!yaml_parser_initialize(&parser))
        return sy_fail(L, 0, 0, "out of memory");
    yaml_parser_set_encoding(&parser, YAML_UTF8_ENCODING);
    yaml_parser_set_input_string(&parser, (const unsigned char *)buf, len);

    int stack[SY_MAX_DEPTH];
    int depth = 0, docs = 0, rc = 0;
    bool done = false;
    while (!done && rc == 0) {
        yaml_event_t ev;
        if (!yaml_parser_parse(&parser, &ev)) {
            int ln, cl;
            char why[200];
            yaml_diag_problem(&parser, buf, len, &ln, &cl, why, sizeof why);
            rc = sy_fail(L, ln, cl, "%s", why);
            break;
        }
        const int line = (int)ev.start_mark.line + 1, col = (int)ev.start_mark.column + 1;
        switch (ev.type) {
        case YAML_DOCUMENT_START_EVENT:
            if (++docs > 1)
                rc = sy_fail(L, line, col, "only one document is allowed");
            break;
        case YAML_ALIAS_EVENT:
            rc = sy_fail(L, line, col, "aliases are not allowed (*%s)",
                         (const char *)ev.data.alias.anchor);
            break;
        case YAML_SCALAR_EVENT: {
            rc = refuse_decorations(L, &ev, ev.data.scalar.anchor, ev.data.scalar.tag);
            if (rc)
                break;
            if (depth == 0 && L->n_nodes > 0) {
                rc = sy_fail(L, line, col, "only one document is allowed");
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
            if (depth >= SY_MAX_DEPTH) {
                rc = sy_fail(L, line, col, "nesting deeper than %d levels", SY_MAX_DEPTH);
                break;
            }
            if (depth == 0 && L->n_nodes > 0) {
                rc = sy_fail(L, line, col, "only one document is allowed");
                break;
            }
            const int idx = add_node(L, seq ? SY_SEQ : SY_MAP, &ev.start_mark, stack, depth);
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
        rc = sy_fail(L, 1, 1, "empty file: expected %s", what);
    return rc;
}

/* ---- schema helpers ------------------------------------------------------ */

const sy_node *sy_node_at(const sy_doc *L, int i)
{
    return i >= 0 ? &L->nodes[i] : NULL;
}

static const char *kind_name(sy_kind k)
{
    static const char *const names[] = {"a scalar", "a mapping", "a sequence"};
    return names[k];
}

int sy_expect_kind(sy_doc *L, const sy_node *n, sy_kind kind, const char *what)
{
    if (n->kind != kind)
        return SY_FAIL(L, n, "%s must be %s, found %s", what, kind_name(kind), kind_name(n->kind));
    return 0;
}

/* Index of the key after key k in a mapping (children alternate key, value). */
int sy_next_key(const sy_doc *L, int k)
{
    const int v = L->nodes[k].next;
    return v >= 0 ? L->nodes[v].next : -1;
}

/* Check a mapping's keys against the allowed list: plain scalars, known, unique. */
int sy_check_keys(sy_doc *L, const sy_node *map, const char *const *allowed, int n_allowed,
                  const char *where)
{
    for (int k = map->first; k >= 0; k = sy_next_key(L, k)) {
        const sy_node *key = &L->nodes[k];
        if (key->kind != SY_SCALAR)
            return SY_FAIL(L, key, "keys in %s must be plain strings", where);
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
            return SY_FAIL(L, key, "unknown key '%s' in %s (allowed: %s)", key->text, where, list);
        }
        for (int j = map->first; j != k; j = sy_next_key(L, j))
            if (strcmp(L->nodes[j].text, key->text) == 0)
                return SY_FAIL(L, key, "duplicate key '%s' in %s (first at line %d)", key->text,
                               where, L->nodes[j].line);
    }
    return 0;
}

/* Value node for key, or -1. Keys must have been checked. */
int sy_lookup(const sy_doc *L, const sy_node *map, const char *key)
{
    for (int k = map->first; k >= 0; k = sy_next_key(L, k))
        if (strcmp(L->nodes[k].text, key) == 0)
            return L->nodes[k].next;
    return -1;
}

int sy_require(sy_doc *L, const sy_node *map, const char *key, const char *where, int *out)
{
    *out = sy_lookup(L, map, key);
    if (*out < 0)
        return SY_FAIL(L, map, "missing required key '%s' in %s", key, where);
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

int sy_number(sy_doc *L, const sy_node *n, const char *key, double *out)
{
    if (n->kind != SY_SCALAR)
        return SY_FAIL(L, n, "%s must be a number, found %s", key, kind_name(n->kind));
    if (!n->plain)
        return SY_FAIL(L, n, "%s must be a number, found a quoted string", key);
    if (looks_nonfinite(n->text))
        return SY_FAIL(L, n, "%s must be a finite number, found '%s' (NaN and Inf are not allowed)",
                       key, n->text);
    if (!is_decimal(n->text))
        return SY_FAIL(L, n, "%s must be a decimal number, found '%s'", key, n->text);
    errno = 0;
    char *end = NULL;
    const double v = strtod(n->text, &end);
    if (errno == ERANGE || !isfinite(v) || end == n->text || *end != '\0')
        return SY_FAIL(L, n, "%s: '%s' is out of the representable range", key, n->text);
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

int sy_string(sy_doc *L, const sy_node *n, const char *key, size_t max_len, bool ascii_only,
              char *dst)
{
    if (n->kind != SY_SCALAR)
        return SY_FAIL(L, n, "%s must be a string, found %s", key, kind_name(n->kind));
    const size_t len = strlen(n->text);
    if (len > max_len)
        return SY_FAIL(L, n, "%s is too long (%zu bytes, at most %zu)", key, len, max_len);
    const unsigned char *s = (const unsigned char *)n->text;
    for (size_t i = 0; i < len;) {
        const size_t at = i;
        const long cp = utf8_next(s, len, &i);
        if (cp < 0)
            return SY_FAIL(L, n, "%s is not valid UTF-8 (byte %zu)", key, at + 1);
        if (!printable(cp, ascii_only))
            return SY_FAIL(L, n, "%s may hold only printable %scharacters (U+%04lX at byte %zu)",
                           key, ascii_only ? "ASCII " : "", (unsigned long)cp, at + 1);
    }
    memcpy(dst, n->text, len + 1);
    return 0;
}

int sy_read_number_field(sy_doc *L, const sy_node *map, const sy_num_field *f, const char *where,
                         void *dst)
{
    double v = f->dflt;
    const int vi = sy_lookup(L, map, f->key);
    if (vi < 0 && f->required)
        return SY_FAIL(L, map, "missing required key '%s' in %s", f->key, where);
    if (vi >= 0) {
        const sy_node *n = sy_node_at(L, vi);
        if (sy_number(L, n, f->key, &v))
            return -1;
        const bool lo_bad = f->min_open ? !(v > f->min) : !(v >= f->min);
        const bool hi_bad = f->max_open ? !(v < f->max) : !(v <= f->max);
        if (lo_bad || hi_bad)
            return SY_FAIL(L, n, "%s must be in %c%g, %g%c, found %s", f->key,
                           f->min_open ? '(' : '[', f->min, f->max, f->max_open ? ')' : ']',
                           n->text);
    }
    const float fv = (float)(v * f->scale);
    /* The controller checks the float: a value just inside an open bound
     * (start_pct 99.9999999, peak_torque_nm 1e-50) must not round onto it. */
    if (vi >= 0 && ((f->min_open && !(fv > (float)(f->min * f->scale))) ||
                    (f->max_open && !(fv < (float)(f->max * f->scale)))))
        return SY_FAIL(L, sy_node_at(L, vi),
                       "%s must be in %c%g, %g%c, found %s (%g in single precision)", f->key,
                       f->min_open ? '(' : '[', f->min, f->max, f->max_open ? ')' : ']',
                       sy_node_at(L, vi)->text, (double)fv / f->scale);
    memcpy((char *)dst + f->offset, &fv, sizeof fv);
    return 0;
}

int sy_read_fields(sy_doc *L, const sy_node *map, const sy_num_field *fields, int n_fields,
                   const char *where, void *dst)
{
    if (sy_expect_kind(L, map, SY_MAP, where))
        return -1;
    const char *keys[SY_MAX_FIELDS] = {NULL};
    if (n_fields > SY_MAX_FIELDS)
        return SY_FAIL(L, map, "%s: too many fields for one mapping", where);
    for (int i = 0; i < n_fields; i++)
        keys[i] = fields[i].key;
    if (sy_check_keys(L, map, keys, n_fields, where))
        return -1;
    for (int i = 0; i < n_fields; i++)
        if (sy_read_number_field(L, map, &fields[i], where, dst))
            return -1;
    return 0;
}

int sy_enum(sy_doc *L, const sy_node *n, const char *key, const char *const *names, int n_names,
            int *out)
{
    if (n->kind != SY_SCALAR)
        return SY_FAIL(L, n, "%s must be a string, found %s", key, kind_name(n->kind));
    char list[200] = "";
    for (int i = 0; i < n_names; i++) {
        if (strcmp(n->text, names[i]) == 0) {
            *out = i;
            return 0;
        }
        const char *sep = i == 0 ? "" : (i + 1 == n_names ? " or " : ", ");
        snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", sep, names[i]);
    }
    return SY_FAIL(L, n, "%s must be %s, found '%s'", key, list, n->text);
}

int sy_seq_item(const sy_doc *L, const sy_node *seq, int i)
{
    int c = seq->first;
    for (int k = 0; k < i && c >= 0; k++)
        c = L->nodes[c].next;
    return c;
}

/* A plain scalar that is a whole decimal or 0x-hexadecimal integer. */
static bool is_integer(const char *s)
{
    if (s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) {
        s += 2;
        if (!*s)
            return false;
        for (; *s; s++)
            if (!((*s >= '0' && *s <= '9') || (*s >= 'a' && *s <= 'f') || (*s >= 'A' && *s <= 'F')))
                return false;
        return true;
    }
    if (*s == '-' || *s == '+')
        s++;
    if (!*s)
        return false;
    for (; *s; s++)
        if (*s < '0' || *s > '9')
            return false;
    return true;
}

int sy_integer(sy_doc *L, const sy_node *n, const char *key, long lo, long hi, long *out)
{
    if (n->kind != SY_SCALAR || !n->plain || !is_integer(n->text))
        return SY_FAIL(L, n, "%s must be a whole number (decimal or 0x hexadecimal), found %s", key,
                       n->kind == SY_SCALAR ? n->text : kind_name(n->kind));
    errno = 0;
    const bool hex = n->text[0] == '0' && (n->text[1] == 'x' || n->text[1] == 'X');
    const long v = strtol(n->text, NULL, hex ? 16 : 10); /* "010" is ten, never octal */
    if (errno == ERANGE || v < lo || v > hi)
        return SY_FAIL(L, n, "%s must be in [%ld, %ld], found %s", key, lo, hi, n->text);
    *out = v;
    return 0;
}

int sy_bool(sy_doc *L, const sy_node *n, const char *key, bool *out)
{
    static const char *const names[] = {"false", "true"};
    int v;
    if (sy_enum(L, n, key, names, 2, &v))
        return -1;
    *out = v == 1;
    return 0;
}

/* ---- checksum trailer ------------------------------------------------------ */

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

sy_crc sy_check_trailer(const char *buf, size_t len, const char *hint, sy_error *err)
{
    static const char prefix[] = SY_TRAILER_PREFIX;
    const size_t plen = sizeof prefix - 1, hex = SY_TRAILER_LEN - plen - 1;
    const size_t start = last_line_start(buf, len), n = len - start;
    yaml_diag_position(buf, len, start, &err->line, &err->col);
    if (n < sizeof "# crc32:" - 1 || memcmp(buf + start, prefix, sizeof "# crc32:" - 1) != 0) {
        snprintf(err->msg, sizeof err->msg,
                 "no checksum: the last line must be '%s' and 8 hex digits (is the file cut "
                 "short?); %s",
                 prefix, hint);
        return SY_CRC_MISSING;
    }
    if (n != SY_TRAILER_LEN || buf[start + plen - 1] != ' ' ||
        !is_lower_hex(buf + start + plen, hex) || buf[len - 1] != '\n') {
        snprintf(err->msg, sizeof err->msg,
                 "malformed checksum line: it must be exactly '%s', 8 lowercase hex digits and a "
                 "newline; %s",
                 prefix, hint);
        return SY_CRC_MALFORMED;
    }
    char want[16];
    snprintf(want, sizeof want, "%08x", (unsigned)prof_crc32((const uint8_t *)buf, start));
    if (memcmp(want, buf + start + plen, hex) != 0) {
        snprintf(err->msg, sizeof err->msg,
                 "checksum mismatch: the file says %.8s, its content gives %s (changed or cut "
                 "short); %s",
                 buf + start + plen, want, hint);
        return SY_CRC_MISMATCH;
    }
    err->line = err->col = 0;
    err->msg[0] = '\0';
    return SY_CRC_VALID;
}

void sy_format_error(const sy_error *err, char *buf, size_t n)
{
    if (err->line > 0)
        snprintf(buf, n, "%s:%d:%d: error: %s", err->file, err->line, err->col, err->msg);
    else
        snprintf(buf, n, "%s: error: %s", err->file, err->msg);
}

void sy_set_file(sy_error *err, const char *name)
{
    snprintf(err->file, sizeof err->file, "%s", name);
    err->line = 0;
    err->col = 0;
    err->msg[0] = '\0';
}

/* ---- writing ----------------------------------------------------------------- */

/* Short decimal text for v / scale that the loader turns back into exactly v:
 * fixed-point with as few decimals as possible, else %g with enough digits. */
void sy_float_text(char *out, size_t n, float v, double scale)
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

void sy_write_quoted(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; s++) {
        if (*s == '"' || *s == '\\')
            fputc('\\', f);
        fputc(*s, f);
    }
    fputc('"', f);
}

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

int sy_write_signed(FILE *f, const char *header, int (*body)(FILE *, const void *), const void *arg)
{
    /* The trailer is a checksum of everything before it: build it in memory. */
    char *text = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&text, &len);
    if (!m)
        return -1;
    const int hrc = write_header(m, header), brc = body(m, arg);
    const int mrc = fclose(m);
    int rc = (hrc || brc || mrc) ? -1 : 0;
    if (rc == 0 && (fwrite(text, 1, len, f) != len ||
                    fprintf(f, SY_TRAILER_PREFIX "%08x\n",
                            (unsigned)prof_crc32((const uint8_t *)text, len)) < 0))
        rc = -1;
    free(text);
    return rc == 0 && !ferror(f) ? 0 : -1;
}

/* The comment lines at the top of the file (licence, provenance), byte for
 * byte and whatever their length; a UTF-8 byte-order mark before them is
 * dropped. Malloc'd, NUL-terminated; NULL when out of memory. */
char *sy_leading_comments(const char *buf, size_t len)
{
    size_t start = 0;
    if (len >= 3 && memcmp(buf, "\xEF\xBB\xBF", 3) == 0)
        start = 3;
    size_t end = start;
    while (end < len && buf[end] == '#') {
        const char *nl = memchr(buf + end, '\n', len - end);
        end = nl ? (size_t)(nl - buf) + 1 : len;
    }
    char *h = malloc(end - start + 1);
    if (h) {
        memcpy(h, buf + start, end - start);
        h[end - start] = '\0';
    }
    return h;
}
