/* SPDX-License-Identifier: Apache-2.0 */
/*
 * Hunt-Crossley sphere-plane contact with Stribeck-like friction, as
 * Simbody's HuntCrossleyForce computes it (facts in shared plant notes):
 *   k  = 0.5 * E^(2/3)  (two surfaces of stiffness E)
 *   fH = 4/3 * k * x * sqrt(R * k * x),  f = fH * (1 + 1.5 * c * xdot)  (f >= 0)
 *   Ft = f * (min(vr, 1) * (mu_d + 2 (mu_s - mu_d) / (1 + vr^2)) + mu_v * v), vr = v / v_t
 * with x the penetration, xdot its rate, v the slip speed. Pure functions.
 */
#ifndef SIM_PLANT_CONTACT_H
#define SIM_PLANT_CONTACT_H

typedef struct {
    double stiffness;   /* E, N/m (per the study: 2e6) */
    double dissipation; /* c, s/m (1.0) */
    double mu_s, mu_d, mu_v;
    double v_t;      /* transition velocity, m/s (0.15) */
    double radius_m; /* 0.03 */
} contact_params;

void contact_study_params(contact_params *p);

/* Normal force (N, >= 0) for penetration x (m) and penetration rate xdot (m/s). */
double contact_normal(const contact_params *p, double x, double xdot);

/* Friction force (N) along the ground for slip velocity v (m/s) and normal force f. */
double contact_friction(const contact_params *p, double f, double v);

#endif
