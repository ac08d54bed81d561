/* SPDX-License-Identifier: Apache-2.0 */
#include "sim_plant/walker/muscle.h"

#include <math.h>

void muscle_gh2010(muscle_params *p, double fmax_n, double lopt_m, double vmax_lopt_s,
                   double lslack_m)
{
    *p = (muscle_params){.fmax_n = fmax_n,
                         .lopt_m = lopt_m,
                         .vmax_lopt_s = vmax_lopt_s,
                         .lslack_m = lslack_m,
                         .w = 0.56,
                         .c = log(0.05),
                         .N = 1.5,
                         .K = 5.0,
                         .eps_ref = 0.04,
                         .tau_act_s = 0.01,
                         .a_min = 0.01};
}

double muscle_f_length(const muscle_params *p, double l_ce)
{
    const double x = fabs((l_ce - p->lopt_m) / (p->lopt_m * p->w));
    return exp(p->c * x * x * x);
}

double muscle_f_velocity(const muscle_params *p, double v)
{
    if (v <= 0.0)
        return v <= -1.0 ? 0.0 : (1.0 + v) / (1.0 - p->K * v);
    return p->N + (p->N - 1.0) * (1.0 - v) / (-7.56 * p->K * v - 1.0);
}

double muscle_v_from_f(const muscle_params *p, double f)
{
    if (f <= 0.0)
        return -1.0;
    if (f <= 1.0)
        return (f - 1.0) / (1.0 + p->K * f);
    /* the lengthening branch tends to N + (N - 1) / (7.56 K) */
    const double fmax = p->N + (p->N - 1.0) / (7.56 * p->K) - 1e-6;
    f = f > fmax ? fmax : f;
    return (f - 1.0) / ((p->N - 1.0) - 7.56 * p->K * (f - p->N));
}

double muscle_f_series(const muscle_params *p, double l_se)
{
    const double eps = (l_se - p->lslack_m) / p->lslack_m;
    return eps > 0.0 ? p->fmax_n * (eps / p->eps_ref) * (eps / p->eps_ref) : 0.0;
}

double muscle_f_parallel(const muscle_params *p, double l_ce)
{
    const double x = (l_ce / p->lopt_m - 1.0) / p->w;
    return l_ce > p->lopt_m ? p->fmax_n * x * x : 0.0;
}

double muscle_f_buffer(const muscle_params *p, double l_ce)
{
    const double l_min = (1.0 - p->w) * p->lopt_m;
    const double x = (l_min - l_ce) / (p->lopt_m * p->w / 2.0);
    return l_ce < l_min ? p->fmax_n * x * x : 0.0;
}

double muscle_force(const muscle_state *s, const muscle_params *p, double l_mtu)
{
    return muscle_f_series(p, l_mtu - s->l_ce_m);
}

/* The CE rate (m/s) that balances the series force at this state. */
static double ce_rate(const muscle_params *p, double a, double l_ce, double l_mtu)
{
    const double f_se = muscle_f_series(p, l_mtu - l_ce);
    const double den = a * p->fmax_n * muscle_f_length(p, l_ce) + muscle_f_parallel(p, l_ce);
    const double f_v = (f_se + muscle_f_buffer(p, l_ce)) / fmax(den, 1e-9 * p->fmax_n);
    return muscle_v_from_f(p, f_v) * p->vmax_lopt_s * p->lopt_m;
}

void muscle_init(muscle_state *s, const muscle_params *p, double l_mtu, double a)
{
    s->a = fmax(a, p->a_min);
    /* bisection for the l_ce at which the CE is isometric (f_V = 1) */
    double lo = 0.2 * p->lopt_m, hi = fmin(2.0 * p->lopt_m, l_mtu - 0.5 * p->lslack_m);
    if (hi <= lo)
        hi = lo + p->lopt_m;
    for (int i = 0; i < 80; i++) {
        const double mid = 0.5 * (lo + hi);
        if (ce_rate(p, s->a, mid, l_mtu) > 0.0)
            lo = mid; /* tendon pulls harder than the CE holds: the CE lengthens */
        else
            hi = mid;
    }
    s->l_ce_m = 0.5 * (lo + hi);
}

double muscle_step(muscle_state *s, const muscle_params *p, double u, double l_mtu, double dt)
{
    u = u < p->a_min ? p->a_min : (u > 1.0 ? 1.0 : u);
    s->a += dt / p->tau_act_s * (u - s->a);
    s->a = s->a < p->a_min ? p->a_min : (s->a > 1.0 ? 1.0 : s->a);
    /* backward Euler on l_ce: g(l) = l - l_old - dt v(l) increases with l (a
     * longer CE means a slacker tendon and a slower lengthening), so the
     * root is unique; Newton steps inside a shrinking bracket, bisection
     * when a step leaves it. Explicit rules blow up when a weakly activated
     * muscle is stretched fast. */
    const double l_old = s->l_ce_m;
    double lo = 0.05 * p->lopt_m, hi = fmax(l_old, l_mtu) + 0.01;
    const double h = 1e-7 * p->lopt_m, tol = 1e-10 * p->lopt_m;
    double l = fmin(fmax(l_old, lo), hi);
    for (int i = 0; i < 60; i++) {
        const double g = l - l_old - dt * ce_rate(p, s->a, l, l_mtu);
        if (g > 0)
            hi = l;
        else
            lo = l;
        const double dg = (l + h - l_old - dt * ce_rate(p, s->a, l + h, l_mtu) - g) / h;
        double next = dg > 0 ? l - g / dg : 0.5 * (lo + hi);
        if (!(next > lo && next < hi))
            next = 0.5 * (lo + hi);
        const double step = fabs(next - l);
        l = next;
        if (step < tol || hi - lo < tol)
            break;
    }
    s->l_ce_m = l;
    return muscle_force(s, p, l_mtu);
}
