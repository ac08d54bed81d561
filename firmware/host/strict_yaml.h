/* SPDX-License-Identifier: Apache-2.0 */
/*
 * Strict YAML documents for the files a person edits and the device trusts
 * (profiles, the device configuration): read into a bounded tree whose every
 * node keeps its source position, then walked by a schema with the helpers
 * below, which report each error at its node (FILE:LINE:COL, 1-based).
 *
 * Refused while reading: anchors, aliases, tags, more than one document,
 * nesting deeper than SY_MAX_DEPTH, more than 1024 nodes, a scalar over 256
 * bytes or with a NUL, more text than the document's budget counted after
 * decoding escapes (so a short escape that expands cannot overflow), and
 * libyaml's own reader and parser errors at their real position.
 *
 * Every file of this kind ends with a checksum line (sy_check_trailer):
 * "# crc32: xxxxxxxx\n", the zlib CRC-32 of every byte before that line, so
 * a copy cut short at any byte, or changed, is refused.
 *
 * Host side (libyaml); reentrant: a document is a heap object of its caller.
 */
#ifndef FIRMWARE_HOST_STRICT_YAML_H
#define FIRMWARE_HOST_STRICT_YAML_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#define SY_MAX_DEPTH 6

typedef struct {
    char file[256];
    int line; /* 1-based; 0 when the error is about the whole file */
    int col;  /* 1-based */
    char msg[256];
} sy_error;

typedef enum { SY_SCALAR, SY_MAP, SY_SEQ } sy_kind;

/* A node. Children are linked by index (-1: none); a mapping's children
 * alternate key, value. */
typedef struct {
    sy_kind kind;
    int line, col;
    int first, last, next;
    int count;
    const char *text; /* scalars: terminated, decoded */
    bool plain;       /* scalars: written without quotes */
} sy_node;

typedef struct sy_doc sy_doc;

/* A document for at most max_bytes of input; NULL (err->msg set) without memory. */
sy_doc *sy_doc_new(sy_error *err, size_t max_bytes);
void sy_doc_free(sy_doc *d);

/* Read buf into the tree; 0, or -1 with err set. `what` names the expected
 * content for an empty document ("a profile mapping"). */
int sy_parse_tree(sy_doc *d, const char *buf, size_t len, const char *what);

const sy_node *sy_root(const sy_doc *d);
const sy_node *sy_node_at(const sy_doc *d, int index); /* NULL for index < 0 */

/* Set err's position and message; returns -1. */
int sy_fail(sy_doc *d, int line, int col, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
#define SY_FAIL(d, n, ...) sy_fail((d), (n)->line, (n)->col, __VA_ARGS__)

/* Each of these returns 0, or -1 with the error at the offending node. */
int sy_expect_kind(sy_doc *d, const sy_node *n, sy_kind kind, const char *what);
/* The keys of a mapping: plain strings, each in allowed, none twice. */
int sy_check_keys(sy_doc *d, const sy_node *map, const char *const *allowed, int n_allowed,
                  const char *where);
/* The value node of key in a checked mapping (index), or -1. */
int sy_lookup(const sy_doc *d, const sy_node *map, const char *key);
int sy_require(sy_doc *d, const sy_node *map, const char *key, const char *where, int *out);
/* The key after key index k in a mapping, or -1. */
int sy_next_key(const sy_doc *d, int k);
/* Item i of a sequence (index), or -1. */
int sy_seq_item(const sy_doc *d, const sy_node *seq, int i);

/* A plain decimal number, finite, parsed in full. */
int sy_number(sy_doc *d, const sy_node *n, const char *key, double *out);
/* A plain whole number, decimal or 0x hexadecimal, in [lo, hi]. */
int sy_integer(sy_doc *d, const sy_node *n, const char *key, long lo, long hi, long *out);
/* true or false. */
int sy_bool(sy_doc *d, const sy_node *n, const char *key, bool *out);
/* One of names (its index in *out). */
int sy_enum(sy_doc *d, const sy_node *n, const char *key, const char *const *names, int n_names,
            int *out);
/* Printable UTF-8 (ASCII only if asked) of at most max_len bytes, copied to dst. */
int sy_string(sy_doc *d, const sy_node *n, const char *key, size_t max_len, bool ascii_only,
              char *dst);

/* One numeric key of a mapping, converted to a float member of a struct. */
typedef struct {
    const char *key;
    bool required;
    double min, max; /* file units */
    bool min_open, max_open;
    double scale;  /* file units to struct units */
    double dflt;   /* file units, when optional and absent */
    size_t offset; /* offsetof the float */
} sy_num_field;

/* The field's value in range (also after rounding to float), into dst + offset. */
int sy_read_number_field(sy_doc *d, const sy_node *map, const sy_num_field *f, const char *where,
                         void *dst);
/* A mapping of exactly these fields (at most 16). */
int sy_read_fields(sy_doc *d, const sy_node *map, const sy_num_field *fields, int n_fields,
                   const char *where, void *dst);

/* ---- the checksum line ---- */
#define SY_TRAILER_PREFIX "# crc32: "
#define SY_TRAILER_LEN    18 /* the whole line, newline included */

typedef enum {
    SY_CRC_VALID = 0,
    SY_CRC_MISSING,   /* the last line is not a "# crc32:" line */
    SY_CRC_MALFORMED, /* a "# crc32:" line, but not exactly the form above */
    SY_CRC_MISMATCH,  /* well formed, but not the checksum of the content */
} sy_crc;

/* The trailer of buf[0..len): its status; when not valid, err's line, col
 * and msg say where and why, ending with hint (how to re-sign the file). */
sy_crc sy_check_trailer(const char *buf, size_t len, const char *hint, sy_error *err);

/* err->file = name, no position, no message. */
void sy_set_file(sy_error *err, const char *name);

/* "FILE:LINE:COL: error: MESSAGE" (or "FILE: error: MESSAGE") into buf. */
void sy_format_error(const sy_error *err, char *buf, size_t n);

/* The shortest decimal text of v / scale that sy_number (times scale,
 * rounded to float) turns back into exactly v. */
void sy_float_text(char *out, size_t n, float v, double scale);

/* s as a double-quoted YAML scalar (quote and backslash escaped). */
void sy_write_quoted(FILE *f, const char *s);

/* `header` (NULL, or comment lines each starting with '#'; a missing last
 * newline is added), what body writes, and the checksum line of both.
 * Returns 0, or -1 on a write error or a header line that is not a comment
 * (then nothing is written). The caller checks fflush and fclose of f. */
int sy_write_signed(FILE *f, const char *header, int (*body)(FILE *, const void *),
                    const void *arg);

/* The comment lines at the top of buf (licence, provenance), byte for byte
 * and whatever their length, without a UTF-8 byte-order mark before them:
 * what a rewrite keeps. Malloc'd, NUL-terminated; NULL without memory. */
char *sy_leading_comments(const char *buf, size_t len);

#endif
