/* SPDX-License-Identifier: Apache-2.0 */
/*
 * The walker's neural-control parameters as data: gait-state thresholds,
 * initial-state offsets and a table of reflexes, read from and written to
 * YAML (files in sim_plant/walker/params/; the format is described at the top of
 * sim_plant/walker/params/walker.yaml). Loading is strict: unknown or duplicate
 * keys, unknown muscles, non-numbers, non-finite values and values outside
 * their physiological range (sim_plant/walker/params/README.md) are errors given
 * as file:line:col. walker_params_vector / walker_params_from_vector flatten the tunable numbers
 * (all but delays and the liftoff threshold) for an optimiser; a feed-forward pattern read
 * back is made valid (its start taken modulo the cycle, rise, fall and peak clamped to their
 * ranges, a rise and fall longer than the cycle shortened in proportion).
 */
#ifndef SIM_PLANT_WALKER_PARAMS_H
#define SIM_PLANT_WALKER_PARAMS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "sim_plant/walker/reflex.h"
#include "sim_plant/walker/walker.h"

/* An H0918 set split per leg has 36 reflexes, with feed-forward added 51. */
#define WALKER_PARAMS_MAX_REFLEXES 64
#define WALKER_PARAMS_MAX_VECTOR   (5 + 7 + WALKER_PARAMS_MAX_REFLEXES * 12)

enum {
    WALKER_PARAMS_C0,
    WALKER_PARAMS_KF,
    WALKER_PARAMS_KL,
    WALKER_PARAMS_L0,
    WALKER_PARAMS_KV,
    WALKER_PARAMS_KP,
    WALKER_PARAMS_P0,
    WALKER_PARAMS_KNEE_MAX,
    WALKER_PARAMS_FF_START, /* a feed-forward reflex: its rise-fall pattern over the leg's cycle */
    WALKER_PARAMS_FF_RISE,
    WALKER_PARAMS_FF_FALL,
    WALKER_PARAMS_FF_PEAK,
    WALKER_PARAMS_GAINS
};
/* The gain bits of a feed-forward reflex's pattern (all four or none). */
#define WALKER_PARAMS_FF_BITS (0xFu << WALKER_PARAMS_FF_START)
enum { WALKER_PARAMS_LEG_BOTH, WALKER_PARAMS_LEG_INTACT, WALKER_PARAMS_LEG_RESIDUAL };

typedef struct {
    unsigned states; /* bit i: gait state i */
    int target;      /* muscle kind 0..8: hams gmax ilps vas gas sol ta, H0918's bfsh rf */
    int source;      /* muscle kind, -1: the target */
    bool trunk;
    int leg;
    double delay_s;
    double gain[WALKER_PARAMS_GAINS];
    unsigned present; /* bit g: gain g given */
} walker_params_reflex;

typedef struct {
    walker_muscle_set
        muscle_set; /* `model:` H0914 (the default: a file without the key) or H0918 */
    reflex_state_params sp;
    double init_offsets_rad[7]; /* tilt, hip_r, knee_r, ankle_r, hip_l, knee_l, ankle_l */
    walker_params_reflex r[WALKER_PARAMS_MAX_REFLEXES];
    int n;
} walker_params_set;

#define WALKER_PARAMS_MAX_BYTES (64 * 1024) /* largest parameter file */

/* Read a parameter file (a regular file of at most WALKER_PARAMS_MAX_BYTES, read with
 * file_read_regular). Every value is range-checked (walker_params_check's ranges).
 * 0, or -1 with "file:line:col: error: ..." (or "file: error: ...") in err;
 * *w is written only on success. */
int walker_params_load(const char *path, walker_params_set *w, char *err, size_t n);
/* The same from memory; name is used in messages. */
int walker_params_load_buffer(const char *name, const char *buf, size_t len, walker_params_set *w,
                              char *err, size_t n);
/* 0 when every value of w is in the range the loader accepts (so a set
 * that passes can be saved and loaded back), else -1 with the first value
 * that is not in err. */
int walker_params_check(const walker_params_set *w, char *err, size_t n);
/* Write w as YAML (`header` as comment lines); 0, or -1 on a write error. */
int walker_params_write(FILE *f, const walker_params_set *w, const char *header);
/* walker_params_write to path, replacing it atomically (firmware/host/file_replace.h: a
 * reader never sees half a file); -1 with the reason in err if w fails
 * walker_params_check or the file cannot be written (then path is untouched). */
int walker_params_save(const char *path, const walker_params_set *w, const char *header, char *err,
                       size_t n);

/* The tunable numbers: count, values, and a name for each (static storage). */
int walker_params_vector(const walker_params_set *w, double *x, char names[][40]);
/* The same count; for each number the reflex gain it is (WALKER_PARAMS_C0 ..
 * WALKER_PARAMS_FF_PEAK), or -1 for a threshold or an initial offset. */
int walker_params_vector_gains(const walker_params_set *w, int *gain);
void walker_params_from_vector(walker_params_set *w, const double *x);

/* How far a search moves each tunable number per unit of its sigma: a reflex
 * gain, threshold or initial offset by fraction * |x| + 0.01 (in proportion
 * to its value), a feed-forward pattern's start, rise and fall by
 * ff_timing_cycles and its peak by ff_peak (absolute: a pattern added with
 * peak 0 would not move in proportion, and a start is a phase). */
typedef struct {
    double fraction, ff_timing_cycles, ff_peak;
} walker_params_steps;
/* The same count as walker_params_vector; step[i] for its number i. */
int walker_params_vector_steps(const walker_params_set *w, const walker_params_steps *s,
                               double *step);

/* Expand into a reflex controller for the walker's muscles (both legs;
 * reflexes on a muscle the residual leg lacks are left out there). */
void walker_params_build(const walker_params_set *w, const walker_model *wk, double dt_s,
                         reflex_params *rx);

/* Give each leg its own copy of every reflex that both legs share (leg:
 * both), so the two legs' gains can be tuned apart: the intact copies stay
 * in place, the residual copies follow at the end in the same order, and a
 * reflex whose muscle the residual leg of wk lacks gets no residual copy.
 * A set without per-leg reflexes walks bit for bit as before (with some,
 * a muscle's sum may be taken in another order). 0, or -1 with why in err
 * (more than WALKER_PARAMS_MAX_REFLEXES; w untouched). */
int walker_params_split_legs(walker_params_set *w, const walker_model *wk, char *err, size_t n);

/* Add a feed-forward excitation (the study's rise-fall pattern over the leg's
 * cycle, in every gait state, no delay) with peak 0 for each muscle kind of
 * w's muscle set on wk's intact leg that no feed-forward reflex of w drives
 * yet on either leg, shared by both legs (the residual leg runs those of the
 * kinds it has), its timing roughly where that muscle is active in
 * able-bodied walking: a starting point for a search, the set walks bit for
 * bit as before. The number added, or -1 with why in err (more than
 * WALKER_PARAMS_MAX_REFLEXES; w untouched). */
int walker_params_add_feedforward(walker_params_set *w, const walker_model *wk, char *err,
                                  size_t n);
/* Whether a feed-forward reflex of w drives muscle kind `kind` (-1: any). */
bool walker_params_has_feedforward(const walker_params_set *w, int kind);

#endif
