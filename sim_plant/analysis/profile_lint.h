/* SPDX-License-Identifier: Apache-2.0 */
/*
 * Warnings for a profile that loads and validates (profile_yaml.h) but may
 * still hurt: every rule of the loader holds, and yet
 *   - the patterns together exceed the torque limit (each is checked alone);
 *   - patterns plus PD on the able-bodied path exceed it (profile_metrics.h:
 *     an estimate, the closed loop measures the rest);
 *   - a value looks like a unit mistake: radians typed as degrees in the
 *     angle limits, a fraction typed as a percent in a pattern's timing,
 *     N*m typed as N*m/kg (or the reverse) in a peak;
 *   - two patterns of the same sign are more than LINT_OVERLAP_FRACTION the
 *     same (the integral of the smaller of the two against the larger's
 *     own; the study's layered and handing-over patterns stay under 0.4).
 * The firmware would clamp, or run what was typed; the warning says which
 * and where: each names the node it is about (line and column, 1-based).
 */
#ifndef SIM_PLANT_ANALYSIS_PROFILE_LINT_H
#define SIM_PLANT_ANALYSIS_PROFILE_LINT_H

#include <stddef.h>

#include "control/profile.h"

#define LINT_MAX_WARNINGS      32
#define LINT_MSG_LEN           240
#define LINT_OVERLAP_FRACTION  0.5 /* of the larger pattern's integral */
#define LINT_ANGLE_RAD_MAX_DEG 2.0 /* an angle limit this small was typed in radians */
#define LINT_PCT_MIN           1.0 /* a start, rise or fall under 1 % was typed as a fraction */
#define LINT_PEAK_NM_KG_MAX    4.0 /* N*m/kg: able-bodied peaks are about 1.6 */
#define LINT_PEAK_NM_MIN       3.0 /* N*m: a powered peak this small was typed per kg */
#define LINT_STRIDE_S          1.1 /* the able-bodied path's stride time */

typedef struct {
    int line, col;
    char msg[LINT_MSG_LEN];
} lint_warning;

/* The warnings of profile p, loaded from the YAML text buf[0..len) (for the
 * positions). Returns how many (at most max; the rest are dropped). */
int profile_lint(const prof_profile *p, const char *buf, size_t len, lint_warning *w, int max);

#endif
