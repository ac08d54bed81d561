/* SPDX-License-Identifier: Apache-2.0 */
/*
 * JSON output through jansson (libjansson): strings are escaped by the
 * library, and numbers are only what JSON can carry. A value that is not
 * finite (NaN, an infinity) is written as null; a real is rounded as the
 * caller asks and printed with JSON_OUT_PRECISION significant digits, so that it
 * reads as written ("0.1", not "0.10000000000000001").
 * Every constructor returns a new reference, or NULL when out of memory;
 * json_pack's "o" takes it over and fails on NULL.
 */
#ifndef TOOLS_JSON_OUT_H
#define TOOLS_JSON_OUT_H

#include <jansson.h>
#include <stdint.h>
#include <stdio.h>

/* DBL_DIG: every decimal of up to 15 significant digits prints back as written. */
#define JSON_OUT_PRECISION 15

/* v rounded to `decimals` places (0..9), a real; null if v is not finite. */
json_t *json_out_fixed(double v, int decimals);

/* v rounded to `digits` significant digits (1..JSON_OUT_PRECISION), a real; null if not finite. */
json_t *json_out_sig(double v, int digits);

/* v as an integer; null above what jansson's json_int_t holds. */
json_t *json_out_uint(uint64_t v);

/* s as a string (NULL: null). A byte that is not part of valid UTF-8
 * becomes U+FFFD, so any C string (a path, a name) gives valid JSON. */
json_t *json_out_str(const char *s);

/* j with the members of `more` added after its own (both consumed: one
 * reference each); NULL, with both released, if either is NULL or the
 * merge fails. json_out_merge(j, NULL) releases j. */
json_t *json_out_merge(json_t *j, json_t *more);

/* Dump v to f with JSON_OUT_PRECISION and `flags` (JSON_INDENT(n), JSON_EMBED, ...),
 * then a newline unless flags has JSON_EMBED. -1 if v is NULL (a value
 * could not be built) or a write failed; the stream's own error state is
 * checked again where it is closed (firmware/host/output.h). */
int json_out_write(FILE *f, const json_t *v, size_t flags);

#endif
