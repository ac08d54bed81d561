/* SPDX-License-Identifier: Apache-2.0 */
#include "pd.h"

#include <math.h>

bool pd_segment_valid(const pd_segment *s)
{
    if (!isfinite(s->phase_start) || !isfinite(s->kp_nm_per_rad) || !isfinite(s->kd_nm_s_per_rad) ||
        !isfinite(s->theta_ref_rad) || !isfinite(s->omega_ref_rad_s))
        return false;
    if (s->phase_start < 0.0f || s->phase_start >= 1.0f)
        return false;
    return s->kp_nm_per_rad >= 0.0f && s->kd_nm_s_per_rad >= 0.0f;
}

bool pd_schedule_valid(const pd_schedule *s)
{
    if (s->n < 1 || s->n > PD_MAX_SEGMENTS)
        return false;
    for (int i = 0; i < s->n; i++) {
        if (!pd_segment_valid(&s->seg[i]))
            return false;
        if (i > 0 && !(s->seg[i].phase_start > s->seg[i - 1].phase_start))
            return false;
    }
    return true;
}

const pd_segment *pd_lookup(const pd_schedule *s, float phase)
{
    if (!isfinite(phase))
        return &s->seg[0];
    const float p = phase >= 0.0f && phase < 1.0f ? phase : phase - floorf(phase);
    /* n is trusted no further than the array: the guard sees a corrupted n
     * within its bound, and until then no read leaves seg[]. */
    const int n = s->n < 1 ? 1 : (s->n > PD_MAX_SEGMENTS ? PD_MAX_SEGMENTS : s->n);
    /* Before the first start the last segment is still in force (wrap). */
    int idx = n - 1;
    for (int i = 0; i < n; i++) {
        if (p >= s->seg[i].phase_start)
            idx = i;
    }
    return &s->seg[idx];
}

float pd_torque_nm(const pd_segment *g, float theta_rad, float omega_rad_s)
{
    return g->kp_nm_per_rad * (g->theta_ref_rad - theta_rad) +
           g->kd_nm_s_per_rad * (g->omega_ref_rad_s - omega_rad_s);
}
