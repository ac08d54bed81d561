/* SPDX-License-Identifier: Apache-2.0 */
/*
 * Profile files: YAML (schema in profiles/README.md) to prof_profile and back.
 *
 * The loader is strict: unknown, duplicate or missing keys, wrong types,
 * numbers that do not parse in full, NaN/Inf, values out of range, anchors,
 * aliases, tags, more than one document, too deep or too large input are all
 * errors. An error names the node: FILE:LINE:COL (1-based). On any error
 * *out is left untouched. Host-side only (uses libyaml and stdio).
 */
#ifndef FIRMWARE_PROFILE_YAML_H
#define FIRMWARE_PROFILE_YAML_H

#include <stddef.h>
#include <stdio.h>

#include "control/profile.h"

#define PROF_YAML_MAX_BYTES (64 * 1024)
#define PROF_YAML_MAX_DEPTH 6

typedef struct {
    char file[256];
    int line; /* 1-based; 0 when the error is about the whole file */
    int col;  /* 1-based */
    char msg[256];
} prof_yaml_error;

/* Load and validate a profile against the hardware torque limit (N*m).
 * Returns 0 and fills *out, or -1 and fills *err. */
int prof_yaml_load_file(const char *path, float hw_torque_max_nm, prof_profile *out,
                        prof_yaml_error *err);

/* The same from memory; name is used in error messages. */
int prof_yaml_load_buffer(const char *name, const char *buf, size_t len, float hw_torque_max_nm,
                          prof_profile *out, prof_yaml_error *err);

/* "FILE:LINE:COL: error: MESSAGE" into buf (always terminated). */
void prof_yaml_format_error(const prof_yaml_error *err, char *buf, size_t n);

/* Write p in canonical form. Loading the result gives a bit-identical
 * struct. Returns 0, or -1 on a write error. */
int prof_yaml_write(FILE *f, const prof_profile *p);

#endif
