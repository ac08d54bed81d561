/* SPDX-License-Identifier: Apache-2.0 */
#include "sim_plant/analysis/push_off.h"

#include <math.h>

double push_off_peak_phase(const rf_pattern *r)
{
    const double peak_at = (double)r->start + (double)r->rise;
    return peak_at - floor(peak_at);
}

bool push_off_pattern(const prof_profile *p, int k)
{
    const double peak_at = push_off_peak_phase(&p->patterns[k]);
    return peak_at >= PUSH_OFF_FROM && peak_at < PUSH_OFF_TO;
}

int push_off_scale(prof_profile *p, double factor)
{
    int n = 0;
    for (int k = 0; k < RF_NUM_PATTERNS; k++)
        if (push_off_pattern(p, k)) {
            p->patterns[k].peak = (float)((double)p->patterns[k].peak * factor);
            n++;
        }
    return n;
}

push_off_outcome push_off_scale_checked(prof_profile *p, double factor, float hw_max_nm,
                                        prof_error *e, int *where)
{
    if (push_off_scale(p, factor) == 0)
        return PUSH_OFF_NONE;
    *e = prof_validate(p, hw_max_nm, where);
    return *e == PROF_OK ? PUSH_OFF_SCALED : PUSH_OFF_REFUSED;
}
