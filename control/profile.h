/* SPDX-License-Identifier: Apache-2.0 */
/*
 * A torque profile: what the YAML file (profiles/) and its binary form hold,
 * in SI units (phase as a fraction of the stride, angles in radians).
 *
 * Feed-forward torque = sum of the 11 rise-fall patterns, in N*m, or in
 * N*m/kg times body_mass_kg when units is PROF_UNITS_NM_PER_KG. The PD
 * schedule `walk` applies while walking, the single segment `stand` while
 * standing (no pattern torque then).
 *
 * A passive profile must be unable to add net work: every pattern peak is 0
 * and the spring is one spring (the same kp and theta_ref in every walk
 * segment and in stand, omega_ref 0); only the damping kd may vary over the
 * phase. Then tau = kp*(theta_ref - theta) - kd(phase)*omega is a
 * conservative spring plus a dissipative damper.
 */
#ifndef CONTROL_PROFILE_H
#define CONTROL_PROFILE_H

#include <stdbool.h>
#include <stdint.h>

#include "pd.h"
#include "risefall.h"
#include "safety.h"

#define PROF_FORMAT_VERSION 1
#define PROF_NAME_LEN       32  /* including the terminating 0 */
#define PROF_DESC_LEN       160 /* including the terminating 0 */
#define PROF_MASS_MAX_KG    250.0f

typedef enum { PROF_MODE_POWERED = 0, PROF_MODE_PASSIVE = 1 } prof_mode;
typedef enum { PROF_UNITS_NM = 0, PROF_UNITS_NM_PER_KG = 1 } prof_units;

typedef struct {
    char name[PROF_NAME_LEN];
    char description[PROF_DESC_LEN];
    prof_mode mode;
    prof_units units;
    float body_mass_kg; /* > 0 when units is PROF_UNITS_NM_PER_KG, else 0 */
    rf_pattern patterns[RF_NUM_PATTERNS];
    pd_schedule walk;
    pd_segment stand; /* phase_start is 0 */
    safe_limits limits;
} prof_profile;

/* Which rule a profile breaks, for error messages. */
typedef enum {
    PROF_OK = 0,
    PROF_E_NAME,
    PROF_E_MODE,
    PROF_E_UNITS,
    PROF_E_MASS,
    PROF_E_PATTERN,      /* index in *where */
    PROF_E_PATTERN_PEAK, /* |peak| in N*m above the torque limit; index in *where */
    PROF_E_WALK,         /* index in *where, or -1 for the count/order */
    PROF_E_STAND,
    PROF_E_LIMITS,  /* limits invalid or above hw_torque_max_nm */
    PROF_E_PASSIVE, /* passive profile that could add energy; pattern index in *where or -1 */
} prof_error;

/* Check every rule of the schema against the hardware torque limit (N*m).
 * On failure *where is the index of the offending pattern or segment, or -1. */
prof_error prof_validate(const prof_profile *p, float hw_torque_max_nm, int *where);

/* Human-readable text for an error code. */
const char *prof_error_text(prof_error e);

/* Scale factor from pattern units to N*m (1, or the body mass). */
float prof_torque_scale(const prof_profile *p);

/* Feed-forward torque in N*m at phase (sum of the 11 patterns, scaled). */
float prof_ff_torque_nm(const prof_profile *p, float phase);

#endif
