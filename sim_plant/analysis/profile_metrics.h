/* SPDX-License-Identifier: Apache-2.0 */
/*
 * What a profile does on the able-bodied reference trajectory: the walking
 * torque (patterns + PD on the reference ankle angle and rate), its peak,
 * and the ankle work per stride. An estimate: a real ankle does not follow
 * the reference exactly, the closed loop (ankle-sil) measures the rest.
 * Conventions: angle and torque positive in plantarflexion, so power is
 * tau * omega and positive work is energy given to the body.
 */
#ifndef TOOLS_PROFILE_METRICS_H
#define TOOLS_PROFILE_METRICS_H

#include "control/profile.h"

#define METRICS_SAMPLES 2000

typedef struct {
    double peak_torque_nm; /* max over the stride (plantarflexor) */
    double peak_phase;     /* where it occurs */
    double min_torque_nm;
    double net_work_j; /* per stride */
    double positive_work_j;
    double negative_work_j;
    double rmse_vs_reference_nm; /* against the able-bodied moment x mass */
} prof_metrics;

/* Total walking torque (N*m) at phase on the reference trajectory. */
double metrics_torque_nm(const prof_profile *p, double phase, double stride_s);

/* mass_kg scales the reference moment (use the profile's mass when it has one). */
void metrics_compute(const prof_profile *p, double stride_s, double mass_kg, prof_metrics *m);

#endif
