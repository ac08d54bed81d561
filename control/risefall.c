/* SPDX-License-Identifier: Apache-2.0 */
#include "risefall.h"

#include <math.h>

static float wrap_unit(float x)
{
    float w = x - floorf(x);
    /* floorf can leave w == 1.0f for tiny negative x in float. */
    return (w >= 1.0f) ? 0.0f : w;
}

float rf_quarter_sine(float x)
{
    /* Least squares on 400 Chebyshev nodes of [0, 1] (odd, degree 9). */
    static const float c1 = 1.570796297f, c3 = -0.6459634395f, c5 = 0.07968873792f,
                       c7 = -0.004672548101f, c9 = 0.0001509560861f;
    x = x > 0.0f ? x : 0.0f; /* NaN as well */
    if (x >= 1.0f)
        return 1.0f; /* the peak exactly: the polynomial gives 1 - 2^-24 */
    const float x2 = x * x;
    const float s = x * (c1 + x2 * (c3 + x2 * (c5 + x2 * (c7 + x2 * c9))));
    return s < 1.0f ? s : 1.0f;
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

/* The shape at u = (phase - start) mod 1, for phase in [0, 1). A pattern
 * that is not valid gives a value between 0 and its peak (or 0): whatever
 * a division gives (an infinity for a zero rise and a start out of range,
 * NaN), the quarter sine's argument is clamped to [0, 1]. */
static float shape(const rf_pattern *p, float phase01)
{
    float u = phase01 - p->start;
    u = u < 0.0f ? u + 1.0f : u;
    if (u < p->rise)
        return p->peak * rf_quarter_sine(u / p->rise);
    const float v = u - p->rise;
    if (v < p->fall)
        return p->peak * rf_quarter_sine(1.0f - v / p->fall);
    return 0.0f;
}

float rf_value(const rf_pattern *p, float phase)
{
    if (!isfinite(phase) || !rf_pattern_valid(p))
        return 0.0f;
    return shape(p, wrap_unit(phase));
}

float rf_sum(const rf_pattern pats[RF_NUM_PATTERNS], float phase)
{
    if (!isfinite(phase))
        return 0.0f;
    const float phase01 = phase >= 0.0f && phase < 1.0f ? phase : wrap_unit(phase);
    float sum = 0.0f;
    for (int i = 0; i < RF_NUM_PATTERNS; i++)
        sum += shape(&pats[i], phase01);
    return sum;
}
