/* SPDX-License-Identifier: Apache-2.0 */
/*
 * Online gait-phase estimation from the prosthesis foot load (N) and time.
 *
 * Heel strike: the load rises to load_on_n and stays at or above load_off_n
 * for debounce_s; the strike is timed at the first sample at or above
 * load_on_n. The foot counts as unloaded again once the load falls below
 * load_off_n (hysteresis). A strike less than min_stride_s after the previous
 * one is ignored (debounce of a bouncing heel).
 *
 * Stride period: the mean of the last GAIT_HISTORY accepted strides. A
 * stride further than outlier_frac * estimate from the estimate does not
 * update it, unless two such strides in a row agree with each other within
 * outlier_frac (a real change of speed): then the history restarts from
 * them. Strides outside [period_min_s, period_max_s] are never accepted.
 *
 * Phase = time since the last heel strike / estimated period, saturating at
 * GAIT_PHASE_MAX. Every heel strike restarts the phase at 0, an early one
 * (stumble) included.
 *
 * Stance: true from a heel strike until the load falls below load_off_n
 * (toe-off); since_toe_off_s counts the time since then (0 in stance).
 *
 * Walking: true once walk_strides consecutive strides have been accepted,
 * and false again (history cleared) as soon as the time since the last heel
 * strike exceeds stop_factor * estimate, or a load sample is invalid for
 * longer than that. While not walking the phase is reported as 0.
 */
#ifndef CONTROL_GAIT_H
#define CONTROL_GAIT_H

#include <stdbool.h>
#include <stdint.h>

#define GAIT_HISTORY   4
#define GAIT_PHASE_MAX 0.999f

typedef struct {
    float load_on_n;    /* heel-strike threshold, > load_off_n */
    float load_off_n;   /* unload threshold, >= 0 */
    float debounce_s;   /* load must hold this long to count, >= 0 */
    float min_stride_s; /* no second heel strike within this time */
    float period_min_s; /* plausible stride period range */
    float period_max_s;
    float outlier_frac;   /* e.g. 0.35 */
    float stop_factor;    /* e.g. 1.5 */
    uint8_t walk_strides; /* accepted strides before walking, 1..GAIT_HISTORY */
} gait_params;

typedef struct {
    bool loaded;
    bool pending; /* above load_on, waiting for the debounce */
    bool have_strike;
    bool walking;
    bool stance;
    uint64_t t_pending_us;
    uint64_t t_toe_off_us;
    uint64_t t_strike_us;
    float hist_s[GAIT_HISTORY];
    uint8_t n_hist;
    uint8_t n_consecutive;
    float outlier_s; /* last rejected stride, 0 if none */
    float period_s;  /* estimate, 0 until one exists */
    uint32_t strikes;
    uint32_t outliers;
} gait_state;

typedef struct {
    float phase; /* [0, GAIT_PHASE_MAX]; 0 while not walking */
    bool walking;
    bool heel_strike; /* a heel strike was detected in this call */
    bool stance;      /* between a heel strike and the following toe-off */
    float since_toe_off_s;
    float period_s; /* current estimate, 0 if none */
} gait_out;

/* True when the parameters are finite and consistent (see the fields). */
bool gait_params_valid(const gait_params *p);

/* Start with no strides: not walking, phase 0, no period estimate. */
void gait_init(gait_state *s);

/* One sample. t_us must not decrease between calls; load_valid false means
 * this cycle has no fresh load sample (the contact state is held). */
void gait_step(gait_state *s, const gait_params *p, uint64_t t_us, float load_n, bool load_valid,
               gait_out *out);

#endif
