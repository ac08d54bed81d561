/* SPDX-License-Identifier: Apache-2.0 */
#include "risefall.h"

#include <math.h>

#define RF_HALF_PI 1.57079632679489662f

static float wrap_unit(float x)
{
    float w = x - floorf(x);
    /* floorf can leave w == 1.0f for tiny negative x in float. */
    return (w >= 1.0f) ? 0.0f : w;
}

bool rf_pattern_valid(const rf_pattern *p)
{
    if (!isfinite(p->start) || !isfinite(p->rise) || !isfinite(p->fall) || !isfinite(p->peak))
        return false;
    if (p->start < 0.0f || p->start >= 1.0f)
        return false;
    if (p->rise < 0.0f || p->fall < 0.0f)
        return false;
    return p->rise + p->fall <= 1.0f;
}

float rf_value(const rf_pattern *p, float phase)
{
    if (!isfinite(phase) || !rf_pattern_valid(p))
        return 0.0f;
    const float u = wrap_unit(phase - p->start);
    if (u < p->rise)
        return p->peak * sinf(RF_HALF_PI * u / p->rise);
    const float v = u - p->rise;
    if (v < p->fall)
        return p->peak * cosf(RF_HALF_PI * v / p->fall);
    return 0.0f;
}

float rf_sum(const rf_pattern pats[RF_NUM_PATTERNS], float phase)
{
    float sum = 0.0f;
    for (int i = 0; i < RF_NUM_PATTERNS; i++)
        sum += rf_value(&pats[i], phase);
    return sum;
}
