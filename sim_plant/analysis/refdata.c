/* SPDX-License-Identifier: Apache-2.0 */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "sim_plant/analysis/refdata.h"

double ref_interp(size_t field_offset, double phase)
{
    if (!isfinite(phase))
        return 0.0;
    const double p = (phase - floor(phase)) * (REF_N - 1);
    int i = (int)p;
    if (i >= REF_N - 1)
        i = REF_N - 2;
    const double w = p - i;
    float a, b;
    memcpy(&a, (const char *)&ref_bovi2011_natural[i] + field_offset, sizeof a);
    memcpy(&b, (const char *)&ref_bovi2011_natural[i + 1] + field_offset, sizeof b);
    return (1.0 - w) * (double)a + w * (double)b;
}

double ref_ankle_pf_rad(double phase)
{
    const double raw = ref_interp(REF_FIELD(ankle_angle_deg), phase);
    return -(raw + REF_ANKLE_OFFSET_DEG) * M_PI / 180.0;
}

double ref_ankle_pf_rate_rad_s(double phase, double stride_s)
{
    const double h = 0.005;
    return (ref_ankle_pf_rad(phase + h) - ref_ankle_pf_rad(phase - h)) / (2.0 * h * stride_s);
}

double ref_ankle_moment_nm_kg(double phase)
{
    return ref_interp(REF_FIELD(ankle_moment_nm_kg), phase);
}

double ref_ankle_moment_sd_nm_kg(double phase)
{
    return ref_interp(REF_FIELD(ankle_moment_sd), phase);
}
