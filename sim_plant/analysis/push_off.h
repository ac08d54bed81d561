/* SPDX-License-Identifier: Apache-2.0 */
/*
 * A profile's push-off, for perturbing it: the patterns whose peak falls in
 * late stance, PUSH_OFF_FROM..PUSH_OFF_TO of the gait cycle (the study's
 * push-off peak sits at 43..49 %, seeds/004). The early-stance patterns and
 * the PD law are left alone.
 */
#ifndef SIM_PLANT_PUSH_OFF_H
#define SIM_PLANT_PUSH_OFF_H

#include <stdbool.h>

#include "control/profile.h"

#define PUSH_OFF_FROM 0.40 /* fraction of the cycle */
#define PUSH_OFF_TO   0.65

/* Where a pattern peaks: start + rise, modulo the cycle. */
double push_off_peak_phase(const rf_pattern *r);

/* Whether pattern k's peak is in push-off. */
bool push_off_pattern(const prof_profile *p, int k);

/* Scale the push-off patterns' peaks by `factor` (> 0); the number of
 * patterns scaled. The result is not validated (prof_validate says whether
 * the device takes it). */
int push_off_scale(prof_profile *p, double factor);

/* push_off_scale and then prof_validate against hw_max_nm, as the device
 * would: PUSH_OFF_SCALED, PUSH_OFF_NONE (no push-off pattern) or
 * PUSH_OFF_REFUSED (*e and *where say why). */
typedef enum { PUSH_OFF_SCALED, PUSH_OFF_NONE, PUSH_OFF_REFUSED } push_off_outcome;
push_off_outcome push_off_scale_checked(prof_profile *p, double factor, float hw_max_nm,
                                        prof_error *e, int *where);

#endif
