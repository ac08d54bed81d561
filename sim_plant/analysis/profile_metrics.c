/* SPDX-License-Identifier: Apache-2.0 */
#include "sim_plant/analysis/profile_metrics.h"

#include <math.h>

#include "sim_plant/analysis/refdata.h"

double metrics_torque_nm(const prof_profile *p, double phase, double stride_s)
{
    const pd_segment *g = pd_lookup(&p->walk, (float)phase);
    const double pd = (double)pd_torque_nm(g, (float)ref_ankle_pf_rad(phase),
                                           (float)ref_ankle_pf_rate_rad_s(phase, stride_s));
    return (double)prof_ff_torque_nm(p, (float)phase) + pd;
}

void metrics_compute(const prof_profile *p, double stride_s, double mass_kg, prof_metrics *m)
{
    *m = (prof_metrics){.peak_torque_nm = -INFINITY, .min_torque_nm = INFINITY};
    double sq = 0.0;
    const double dt = stride_s / METRICS_SAMPLES;
    for (int i = 0; i < METRICS_SAMPLES; i++) {
        const double ph = (i + 0.5) / METRICS_SAMPLES;
        const double tau = metrics_torque_nm(p, ph, stride_s);
        const double power = tau * ref_ankle_pf_rate_rad_s(ph, stride_s);
        if (tau > m->peak_torque_nm) {
            m->peak_torque_nm = tau;
            m->peak_phase = ph;
        }
        m->min_torque_nm = fmin(m->min_torque_nm, tau);
        if (power > 0)
            m->positive_work_j += power * dt;
        else
            m->negative_work_j += power * dt;
        const double e = tau - mass_kg * ref_ankle_moment_nm_kg(ph);
        sq += e * e;
    }
    m->net_work_j = m->positive_work_j + m->negative_work_j;
    m->rmse_vs_reference_nm = sqrt(sq / METRICS_SAMPLES);
}
