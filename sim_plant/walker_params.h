/* SPDX-License-Identifier: Apache-2.0 */
/*
 * The walker's neural-control parameters as data: gait-state thresholds,
 * initial-state offsets and a table of reflexes, read from and written to
 * YAML (files in sim_plant/params/; the format is described at the top of
 * sim_plant/params/walker.yaml). Loading is strict: unknown or duplicate
 * keys, unknown muscles, non-numbers, non-finite values and values outside
 * their physiological range (sim_plant/params/README.md) are errors given
 * as file:line:col. wp_vector / wp_from_vector flatten the tunable numbers
 * (all but delays and the liftoff threshold) for an optimiser.
 */
#ifndef SIM_PLANT_WALKER_PARAMS_H
#define SIM_PLANT_WALKER_PARAMS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "sim_plant/reflex.h"
#include "sim_plant/walker.h"

#define WP_MAX_REFLEXES 32
#define WP_MAX_VECTOR   (5 + 7 + WP_MAX_REFLEXES * 9)

enum { WP_C0, WP_KF, WP_KL, WP_L0, WP_KV, WP_KP, WP_P0, WP_KNEE_MAX, WP_GAINS };
enum { WP_LEG_BOTH, WP_LEG_INTACT, WP_LEG_RESIDUAL };

typedef struct {
    unsigned states; /* bit i: gait state i */
    int target;      /* muscle kind 0..6: hams gmax ilps vas gas sol ta */
    int source;      /* muscle kind, -1: the target */
    bool trunk;
    int leg;
    double delay_s;
    double gain[WP_GAINS];
    unsigned present; /* bit g: gain g given */
} wp_reflex;

typedef struct {
    rx_state_params sp;
    double init_offsets_rad[7]; /* tilt, hip_r, knee_r, ankle_r, hip_l, knee_l, ankle_l */
    wp_reflex r[WP_MAX_REFLEXES];
    int n;
} wp_set;

#define WP_MAX_BYTES (64 * 1024) /* largest parameter file */

/* Read a parameter file (a regular file of at most WP_MAX_BYTES, read with
 * file_read_regular). Every value is range-checked (wp_check's ranges).
 * 0, or -1 with "file:line:col: error: ..." (or "file: error: ...") in err;
 * *w is written only on success. */
int wp_load(const char *path, wp_set *w, char *err, size_t n);
/* The same from memory; name is used in messages. */
int wp_load_buffer(const char *name, const char *buf, size_t len, wp_set *w, char *err, size_t n);
/* 0 when every value of w is in the range the loader accepts (so a set
 * that passes can be saved and loaded back), else -1 with the first value
 * that is not in err. */
int wp_check(const wp_set *w, char *err, size_t n);
/* Write w as YAML (`header` as comment lines); 0, or -1 on a write error. */
int wp_write(FILE *f, const wp_set *w, const char *header);
/* wp_write to path, replacing it atomically (firmware/file_replace.h: a
 * reader never sees half a file); -1 with the reason in err if w fails
 * wp_check or the file cannot be written (then path is untouched). */
int wp_save(const char *path, const wp_set *w, const char *header, char *err, size_t n);

/* The tunable numbers: count, values, and a name for each (static storage). */
int wp_vector(const wp_set *w, double *x, char names[][40]);
void wp_from_vector(wp_set *w, const double *x);

/* Expand into a reflex controller for the walker's muscles (both legs;
 * reflexes on a muscle the residual leg lacks are left out there). */
void wp_build(const wp_set *w, const wk_params *wk, double dt_s, rx_params *rx);

#endif
