/* SPDX-License-Identifier: Apache-2.0 */
/*
 * The search space of ankle-tune: the profile's and the walker's numbers
 * that an objective moves (tune_moves), as one vector for CMA-ES.
 *
 * The optimiser works in normalised coordinates z: number i is
 * x0[i] + step[i] * z[i], with x0 the base point and step the objective's
 * scale for its kind (tune_steps), so z = 0 is the base. A point is made a
 * valid profile before it is run: starts are taken modulo the stride, a
 * rise and fall longer than the stride shortened in proportion, peaks
 * clamped to the largest value under the profile's torque limit that the
 * firmware and the YAML loader both take, kp and kd to the loader's ranges,
 * theta_ref to the angle limits (or the base's own value beyond them); a
 * valid base is left as it is at z = 0. A point that still fails
 * prof_validate (or whose walker set fails walker_params_check) is refused.
 * A passive base profile keeps its patterns (all zero) and its one spring:
 * only the walker moves for it.
 */
#ifndef SIM_PLANT_TUNE_TUNE_SPACE_H
#define SIM_PLANT_TUNE_TUNE_SPACE_H

#include "control/profile.h"
#include "sim_plant/tune/tune_objective.h"
#include "sim_plant/walker/walker_params.h"

#define TUNE_MAX_PROFILE_DIM (RF_NUM_PATTERNS * 4 + PD_MAX_SEGMENTS * 3)
#define TUNE_MAX_DIM         (TUNE_MAX_PROFILE_DIM + WALKER_PARAMS_MAX_VECTOR)

/* What one profile coordinate is. */
typedef enum {
    TUNE_X_START,
    TUNE_X_RISE,
    TUNE_X_FALL,
    TUNE_X_PEAK,
    TUNE_X_KP,
    TUNE_X_KD,
    TUNE_X_THETA_REF
} tune_x_kind;

typedef struct {
    prof_profile profile;
    walker_params_set walker;
    float hw_torque_max_nm;
    int n;         /* coordinates in all */
    int n_profile; /* the first n_profile are the profile's */
    struct {
        tune_x_kind kind;
        int index; /* pattern or segment */
    } what[TUNE_MAX_PROFILE_DIM];
    double x0[TUNE_MAX_DIM], step[TUNE_MAX_DIM];
} tune_space;

/* The space of o's moves around the base point; 0, or -1 when nothing would
 * move (a passive profile with only profile moves). */
int tune_space_init(tune_space *s, const tune_objective *o, const prof_profile *base,
                    const walker_params_set *walker, float hw_torque_max_nm);

/* The point z (n numbers) as a profile and a walker set; 0, or -1 when it
 * cannot be made valid (then *p and *w are unspecified). */
int tune_space_point(const tune_space *s, const double *z, prof_profile *p, walker_params_set *w);

/* A name for coordinate i ("pattern 3 peak", "walker 12"), into buf. */
void tune_space_name(const tune_space *s, int i, char *buf, size_t n);

#endif
