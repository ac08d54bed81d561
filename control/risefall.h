/* SPDX-License-Identifier: Apache-2.0 */
/*
 * Rise-fall torque patterns over the gait cycle (the shape of SCONE's
 * RaiseFallProfileFunction, Ding et al. 2018).
 *
 * A pattern is defined on the stride phase (0 <= phase < 1) by its start,
 * rise and fall (fractions of the stride) and its peak. With
 * u = (phase - start) mod 1, so that u is in [0, 1):
 *   peak * sin(pi/2 * u / rise)            0 <= u < rise
 *   peak * cos(pi/2 * (u - rise) / fall)   rise <= u < rise + fall
 * (evaluated as rf_quarter_sine(u / rise) and rf_quarter_sine(1 - v / fall))
 *   0                                      otherwise
 * Taking u modulo 1 is how a pattern wraps: start 0.9, rise 0.2 rises over
 * phase 0.9..1 and continues over 0..0.1 of the next stride. A pattern whose
 * rise + fall exceeds 1 would overlap itself and is invalid. A zero rise
 * (or fall) is allowed and means a step to (or from) the peak.
 */
#ifndef CONTROL_RISEFALL_H
#define CONTROL_RISEFALL_H

#include <stdbool.h>

#define RF_NUM_PATTERNS 11

typedef struct {
    float start; /* phase of onset, [0, 1) */
    float rise;  /* phase span from onset to peak, >= 0 */
    float fall;  /* phase span from peak to offset, >= 0; rise + fall <= 1 */
    float peak;  /* value at the peak (N*m or N*m/kg, as the profile says) */
} rf_pattern;

/* True when all fields are finite and within the ranges above. */
bool rf_pattern_valid(const rf_pattern *p);

/* Value of one pattern at phase (any finite phase; it is taken modulo 1).
 * A pattern that is not valid evaluates to 0. A non-finite phase gives 0. */
float rf_value(const rf_pattern *p, float phase);

/* Sum of RF_NUM_PATTERNS patterns at phase (any finite phase; a non-finite
 * one gives 0). The patterns are not validated here (the controller
 * validates a profile once, control/guard.h): each valid pattern adds what
 * rf_value gives, and one that is not valid adds a value between 0 and its
 * peak (the sum of finite peaks can still overflow: the output stage
 * latches SAFE_F_NONFINITE on a non-finite request). */
float rf_sum(const rf_pattern pats[RF_NUM_PATTERNS], float phase);

/* sin(pi/2 * x) for x in [0, 1] by a polynomial (x is clamped to [0, 1], NaN
 * to 0): within 2.5e-7 of sin, 0 at 0 and 1 at 1
 * (tests/control/test_risefall.c). Cheaper than sinf and cosf with their
 * range reduction, which the controller ran for every active pattern. */
float rf_quarter_sine(float x);

#endif
