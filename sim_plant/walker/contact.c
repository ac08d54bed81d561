/* SPDX-License-Identifier: Apache-2.0 */
#include "sim_plant/walker/contact.h"

#include <math.h>

void contact_study_params(contact_params *p)
{
    *p = (contact_params){.stiffness = 2e6,
                          .dissipation = 1.0,
                          .mu_s = 0.9,
                          .mu_d = 0.6,
                          .mu_v = 0.6,
                          .v_t = 0.15,
                          .radius_m = 0.03};
}

double contact_normal(const contact_params *p, double x, double xdot)
{
    if (x <= 0.0)
        return 0.0;
    const double k = 0.5 * pow(p->stiffness, 2.0 / 3.0);
    const double fh = 4.0 / 3.0 * k * x * sqrt(p->radius_m * k * x);
    const double f = fh * (1.0 + 1.5 * p->dissipation * xdot);
    return f > 0.0 ? f : 0.0;
}

double contact_friction(const contact_params *p, double f, double v)
{
    const double speed = fabs(v);
    if (f <= 0.0 || speed == 0.0)
        return 0.0;
    const double vr = speed / p->v_t;
    const double mu =
        fmin(vr, 1.0) * (p->mu_d + 2.0 * (p->mu_s - p->mu_d) / (1.0 + vr * vr)) + p->mu_v * speed;
    return -copysign(f * mu, v);
}
