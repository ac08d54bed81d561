/* SPDX-License-Identifier: Apache-2.0 */
/*
 * Gait-state reflex control of the muscles, in the style of Geyer & Herr
 * 2010 as SCONE's GaitStateController implements it (plant notes 2.5).
 *
 * Per leg, five states: EarlyStance -> LateStance -> Liftoff -> Swing ->
 * Landing -> EarlyStance, driven by the leg's load (body weights), the
 * other leg's load and the foot's sagittal position relative to the body
 * (in leg lengths, forward +):
 *   Landing -> EarlyStance    load > stance_load_threshold
 *   EarlyStance -> LateStance position < late_stance_threshold
 *   LateStance -> Liftoff     other leg's load > stance_load_threshold, or position <
 * liftoff_threshold Liftoff -> Swing          load <= swing_load_threshold Swing -> Landing
 * position > landing_threshold
 *
 * Reflexes are data: each adds to one target muscle's excitation, only in
 * the states of its mask, from sensors read `delay_s` ago:
 *   muscle reflex  C0 + KF [F/Fmax - F0] + KL [l_ce/lopt - L0] + KV [v_ce/lopt]
 *                  of a source muscle (the target itself when source < 0);
 *                  [x] clips at 0 for KV only (SCONE: allow_neg for F and L)
 *   trunk reflex   C0 + KP (P0 - tilt) - KV tilt_rate   (tilt: pelvis tilt,
 *                  forward lean negative, so KP > 0 on hip extensors
 *                  straightens a forward-leaning trunk)
 *   feed-forward   C0 + the rise-fall pattern ff (control/risefall.h) at the
 *                  leg's gait phase now (the study's muscle feed-forward
 *                  excitations, seeds/004); C0 alone before the leg has a
 *                  stride to take its phase from
 * A muscle reflex may be conditional on its leg's knee angle (SCONE's
 * ConditionalMuscleReflex): active only while knee <= knee_max.
 * The excitation is clamped to [0, 1].
 */
#ifndef SIM_PLANT_REFLEX_H
#define SIM_PLANT_REFLEX_H

#include <stdbool.h>

#include "control/risefall.h"

enum {
    REFLEX_EARLY_STANCE,
    REFLEX_LATE_STANCE,
    REFLEX_LIFTOFF,
    REFLEX_SWING,
    REFLEX_LANDING,
    REFLEX_STATES
};

#define REFLEX_MAX_MUSCLES  16
#define REFLEX_MAX_REFLEXES 128 /* a parameter reflex gives at most one arc per leg */
#define REFLEX_MAX_DELAY    64  /* samples of sensor history */

typedef struct {
    double stance_load_threshold, swing_load_threshold;
    double late_stance_threshold, liftoff_threshold, landing_threshold;
} reflex_state_params;

typedef enum { REFLEX_MUSCLE, REFLEX_TRUNK, REFLEX_FEEDFORWARD } reflex_kind;

typedef struct {
    reflex_kind kind;
    int leg;         /* 0 or 1 */
    unsigned states; /* bit i: active in state i */
    int target;      /* muscle index */
    int source;      /* muscle index for REFLEX_MUSCLE; -1: the target */
    double delay_s;
    double C0, KF, F0, KL, L0, KV, KP, P0;
    bool knee_cond;
    double knee_max_rad;
    rf_pattern ff; /* REFLEX_FEEDFORWARD: excitation over the leg's gait phase */
} reflex_arc;

typedef struct {
    reflex_state_params sp;
    reflex_arc r[REFLEX_MAX_REFLEXES];
    int n;
    int n_muscles;
    double dt_s; /* the control step the history is sampled at */
} reflex_params;

/* What the controller reads each control step. */
typedef struct {
    double load_bw[2];
    double foot_pos[2];                       /* sagittal, relative to the body, in leg lengths */
    double force_norm[REFLEX_MAX_MUSCLES];    /* F / Fmax */
    double length_norm[REFLEX_MAX_MUSCLES];   /* l_ce / lopt */
    double velocity_norm[REFLEX_MAX_MUSCLES]; /* v_ce / lopt, 1/s */
    double tilt_rad, tilt_rate_rad_s;
    double knee_rad[2]; /* knee angle per leg, extension +, 0 straight */
    double phase[2];    /* each leg's gait phase: time since its heel strike over its last
                           stride, [0, 1); < 0 before it has one */
} reflex_sensors;

typedef struct {
    int state[2];
    reflex_sensors hist[REFLEX_MAX_DELAY];
    int head, count;
} reflex_state;

/* Start both legs in the given states with a history filled by s0. */
void reflex_init(reflex_state *s, const reflex_params *p, int state_leg0, int state_leg1,
                 const reflex_sensors *s0);

/* One control step: record the sensors, advance the leg states, write the
 * excitations u[n_muscles]. */
void reflex_step(reflex_state *s, const reflex_params *p, const reflex_sensors *in, double *u);

const char *reflex_gait_state_name(int state);

#endif
