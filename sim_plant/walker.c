/* SPDX-License-Identifier: Apache-2.0 */
#include "sim_plant/walker.h"

#include <math.h>
#include <string.h>

#define G   9.80665
#define DEG (M_PI / 180.0)

/* Bodies: 0 HAT (pelvis + torso, origin at the hip joint), 1..3 right femur,
 * tibia, foot, 4..6 left. H0918 masses and inertias; HAT combined from the
 * pelvis and the welded torso. */
static void skeleton(mb_model *m)
{
    *m = (mb_model){.n_bodies = 7, .gravity = G};
    m->body[0] = (mb_body){-1, 0, 0, -0.0446, 0.3648, 46.0137, 2.933};
    const double shank_mass[2] = {1.9, 3.7075}, foot_mass[2] = {0.726, 1.25};
    const double shank_i[2] = {0.02, 0.0511}, foot_i[2] = {0.0025, 0.0041};
    for (int leg = 0; leg < 2; leg++) {
        const int f = 1 + 3 * leg;
        m->body[f] = (mb_body){0, 0, 0, 0, -0.17, 9.3014, 0.1412};
        m->body[f + 1] = (mb_body){f, 0, -0.396, 0, -0.1867, shank_mass[leg], shank_i[leg]};
        m->body[f + 2] = (mb_body){f + 1, 0, -0.43, 0.0512, -0.012, foot_mass[leg], foot_i[leg]};
    }
}

static void muscle(wk_muscle *w, const char *name, int leg, double rh, double rk, double ra,
                   double l0, double fmax, double lopt, double lslack)
{
    *w = (wk_muscle){
        .name = name, .leg = leg, .r_hip_m = rh, .r_knee_m = rk, .r_ankle_m = ra, .l0_m = l0};
    mus_gh2010(&w->mp, fmax, lopt, 10.0, lslack);
}

void wk_default_params(wk_params *p)
{
    memset(p, 0, sizeof *p);
    skeleton(&p->mb);
    hc_study_params(&p->contact);
    p->heel_x = -0.0338;
    p->toe_x = 0.136;
    p->sphere_y = -0.027;
    p->prosthesis_min_rad = -30 * DEG;
    p->prosthesis_max_rad = 35 * DEG;
    /* H0918M parameters and neutral-pose moment arms (cm -> m) */
    int i = 0;
    for (int leg = 0; leg < 2; leg++) {
        muscle(&p->muscle[i++], "hams", leg, -0.0577, -0.0294, 0, 0.402, 2594, 0.109, 0.310);
        muscle(&p->muscle[i++], "gmax", leg, -0.0581, 0, 0, 0.197, 1944, 0.147, 0.127);
        muscle(&p->muscle[i++], "ilps", leg, 0.0358, 0, 0, 0.253, 2342, 0.100, 0.163);
        muscle(&p->muscle[i++], "vas", leg, 0, 0.0410, 0, 0.179, 4530, 0.087, 0.136);
    }
    muscle(&p->muscle[i++], "gas", 1, 0, -0.0206, -0.0480, 0.452, 2241, 0.060, 0.390);
    muscle(&p->muscle[i++], "sol", 1, 0, 0, -0.0464, 0.291, 3549, 0.050, 0.250);
    muscle(&p->muscle[i++], "ta", 1, 0, 0, 0.0461, 0.302, 1759, 0.098, 0.223);
    p->body_mass_kg = 0;
    for (int b = 0; b < p->mb.n_bodies; b++)
        p->body_mass_kg += p->mb.body[b].mass_kg;
}

static double mtu_length(const wk_muscle *w, const double *q)
{
    const int o = w->leg ? WK_HIP_L : WK_HIP_R;
    return w->l0_m - w->r_hip_m * q[o] - w->r_knee_m * q[o + 1] - w->r_ankle_m * q[o + 2];
}

/* SCONE's walking initial state; the root here is the hip joint, not the pelvis origin. */
void wk_init(wk_state *s, const wk_params *p, double a0)
{
    memset(s, 0, sizeof *s);
    const double tilt = -0.1058, ty = 0.900;
    const double hx = -0.0707, hy = -0.0661; /* the hip in the pelvis frame, from its origin */
    s->q[WK_TILT] = tilt;
    s->q[WK_X] = cos(tilt) * hx - sin(tilt) * hy;
    s->q[WK_Y] = ty + sin(tilt) * hx + cos(tilt) * hy;
    const double q0[] = {0.439, -0.394, 0.105, 0.199, -1.038, -0.348};
    const double v0[] = {-1.36, 0.268, 0.840, 3.34, -3.15, 1.27};
    for (int j = 0; j < 6; j++) {
        s->q[WK_HIP_R + j] = q0[j];
        s->qd[WK_HIP_R + j] = v0[j];
    }
    s->qd[WK_X] = 1.076;
    s->qd[WK_Y] = 0.154;
    for (int m = 0; m < WK_MUSCLES; m++)
        mus_init(&s->ms[m], &p->muscle[m].mp, mtu_length(&p->muscle[m], s->q), a0);
}

/* Soft joint limit: stiffness beyond [lo, hi] plus damping while beyond. */
static double limit(double q, double qd, double lo, double hi, double k, double c)
{
    if (q > hi)
        return -k * (q - hi) - c * qd;
    if (q < lo)
        return -k * (q - lo) - c * qd;
    return 0.0;
}

void wk_step(wk_state *s, const wk_params *p, const double *u, double tau_pf, double dt)
{
    double Q[MB_MAX_DOF] = {0};
    mb_kin k;
    mb_kinematics(&p->mb, s->q, s->qd, &k);

    for (int m = 0; m < WK_MUSCLES; m++) {
        const wk_muscle *w = &p->muscle[m];
        const double f = mus_step(&s->ms[m], &w->mp, u[m], mtu_length(w, s->q), dt);
        s->muscle_force[m] = f;
        const int o = w->leg ? WK_HIP_L : WK_HIP_R;
        Q[o] += w->r_hip_m * f;
        Q[o + 1] += w->r_knee_m * f;
        Q[o + 2] += w->r_ankle_m * f;
    }
    for (int leg = 0; leg < 2; leg++) {
        const int o = leg ? WK_HIP_L : WK_HIP_R;
        Q[o] += limit(s->q[o], s->qd[o], -40 * DEG, 120 * DEG, 2 / DEG, 0.2 / DEG);
        Q[o + 1] += limit(s->q[o + 1], s->qd[o + 1], -120 * DEG, -5 * DEG, 2 / DEG, 0.2 / DEG);
    }
    Q[WK_ANKLE_L] +=
        limit(s->q[WK_ANKLE_L], s->qd[WK_ANKLE_L], -60 * DEG, 60 * DEG, 2 / DEG, 0.2 / DEG);
    /* the prosthesis: the actuator torque and its hard stops (dorsiflexion + coordinate) */
    const double pf = -s->q[WK_ANKLE_R], pfd = -s->qd[WK_ANKLE_R];
    const double stop = limit(pf, pfd, p->prosthesis_min_rad, p->prosthesis_max_rad, 3000, 10);
    Q[WK_ANKLE_R] += -(tau_pf + stop);

    for (int leg = 0; leg < 2; leg++) {
        const int foot = 3 + 3 * leg;
        s->grf[leg][0] = s->grf[leg][1] = 0;
        const double sx[2] = {p->heel_x, p->toe_x};
        for (int i = 0; i < 2; i++) {
            double x, y, vx, vy;
            mb_point(&p->mb, &k, foot, sx[i], p->sphere_y, &x, &y, &vx, &vy);
            const double pen = p->contact.radius_m - y;
            if (pen <= 0)
                continue;
            const double fn = hc_normal(&p->contact, pen, -vy);
            const double ft =
                hc_friction(&p->contact, fn, vx + k.omega[foot] * p->contact.radius_m);
            mb_apply_force(&p->mb, &k, foot, x, y - p->contact.radius_m, ft, fn, Q);
            s->grf[leg][0] += ft;
            s->grf[leg][1] += fn;
        }
    }
    double qdd[MB_MAX_DOF];
    if (mb_accel(&p->mb, s->q, s->qd, Q, qdd) != 0) {
        s->fell = true;
        return;
    }
    for (int i = 0; i < WK_DOF; i++) {
        s->qd[i] += qdd[i] * dt;
        s->q[i] += s->qd[i] * dt;
    }
    s->t_s += dt;
    bool finite = true;
    for (int i = 0; i < WK_DOF; i++)
        finite = finite && isfinite(s->q[i]) && isfinite(s->qd[i]);
    if (!s->fell && (!finite || s->q[WK_Y] < 0.6)) {
        s->fell = true;
        s->t_fell_s = s->t_s;
    }
}

double wk_prosthesis_angle_rad(const wk_state *s)
{
    return -s->q[WK_ANKLE_R];
}
double wk_prosthesis_velocity_rad_s(const wk_state *s)
{
    return -s->qd[WK_ANKLE_R];
}

double wk_pylon_load_n(const wk_state *s, const wk_params *p)
{
    mb_kin k;
    mb_kinematics(&p->mb, s->q, s->qd, &k);
    const double a = k.angle[2]; /* the right shank: its axis is the body's y axis */
    return -sin(a) * s->grf[0][0] + cos(a) * s->grf[0][1];
}
