/* SPDX-License-Identifier: Apache-2.0 */
/*
 * Profile files: YAML (schema in profiles/README.md) to prof_profile and back.
 *
 * The loader is strict: a missing or wrong checksum trailer (below),
 * unknown, duplicate or missing keys, wrong types, numbers that do not parse
 * in full, NaN/Inf, values out of range (also after rounding to float),
 * text that is not printable UTF-8, anchors, aliases, tags, more than one
 * document, too deep or too large input (counted after decoding escapes) are
 * all errors. An error names the node: FILE:LINE:COL (1-based). On any error
 * *out is left untouched. Host-side only (uses libyaml and stdio);
 * reentrant (no static buffers).
 */
#ifndef FIRMWARE_PROFILE_YAML_H
#define FIRMWARE_PROFILE_YAML_H

#include <stddef.h>
#include <stdio.h>

#include "control/profile.h"
#include "firmware/host/strict_yaml.h"

#define PROF_YAML_MAX_BYTES (64 * 1024)

typedef sy_error prof_yaml_error;

/*
 * The checksum trailer. The last line of a profile file is exactly
 * "# crc32: xxxxxxxx\n": 8 lowercase hex digits of prof_crc32 (zlib's CRC-32,
 * firmware/profile_bin.h) over every byte before that line. A file cut short
 * at any byte, or changed, fails it; the loaders refuse such a file (the
 * error is at the trailer line, or at the last line when there is none, and
 * tells to run `ankle-profile sign FILE` after a hand edit).
 */
#define PROF_YAML_TRAILER_PREFIX SY_TRAILER_PREFIX
#define PROF_YAML_TRAILER_LEN    SY_TRAILER_LEN

typedef sy_crc prof_yaml_crc;
#define PROF_YAML_CRC_VALID     SY_CRC_VALID
#define PROF_YAML_CRC_MISSING   SY_CRC_MISSING
#define PROF_YAML_CRC_MALFORMED SY_CRC_MALFORMED
#define PROF_YAML_CRC_MISMATCH  SY_CRC_MISMATCH

/* Loader flag for the one caller that rewrites a file's trailer
 * (`ankle-profile sign`): a missing, malformed or stale trailer is not an
 * error (the status is still reported). Everything else stays strict. */
#define PROF_YAML_ACCEPT_UNSIGNED 1u

/* Load and validate a profile against the hardware torque limit (N*m); the
 * file must be a regular file (firmware/host/file_read.h) with a valid trailer.
 * Returns 0 and fills *out, or -1 and fills *err. */
int prof_yaml_load_file(const char *path, float hw_torque_max_nm, prof_profile *out,
                        prof_yaml_error *err);

/* The same from memory; name is used in error messages. */
int prof_yaml_load_buffer(const char *name, const char *buf, size_t len, float hw_torque_max_nm,
                          prof_profile *out, prof_yaml_error *err);

/* The same with flags (0 or PROF_YAML_ACCEPT_UNSIGNED); *crc (if not NULL)
 * gets the trailer's status whenever the size and limit checks passed. */
int prof_yaml_load_file_ex(const char *path, float hw_torque_max_nm, unsigned flags,
                           prof_profile *out, prof_yaml_error *err, prof_yaml_crc *crc);
int prof_yaml_load_buffer_ex(const char *name, const char *buf, size_t len, float hw_torque_max_nm,
                             unsigned flags, prof_profile *out, prof_yaml_error *err,
                             prof_yaml_crc *crc);

/* Only the trailer of buf[0..len): its status; when not valid, err's line,
 * col and msg say where and why (err->file is left as it is). */
prof_yaml_crc prof_yaml_check_trailer(const char *buf, size_t len, prof_yaml_error *err);

/* "FILE:LINE:COL: error: MESSAGE" into buf (always terminated). */
void prof_yaml_format_error(const prof_yaml_error *err, char *buf, size_t n);

/* Write `header` (NULL, or comment lines each starting with '#'; a missing
 * last newline is added), p in canonical form, and the checksum trailer.
 * Loading the result gives a bit-identical struct. Returns 0, or -1 on a
 * write error, or on a header line that is not a comment (then nothing is
 * written). The caller still checks fflush and fclose of f. */
int prof_yaml_write(FILE *f, const char *header, const prof_profile *p);

#endif
