/* SPDX-License-Identifier: Apache-2.0 */
#include "sim_plant/bench/bench.h"

#include <math.h>
#include <string.h>

#include "sim_plant/analysis/refdata.h"
#include "sim_plant/rng/rng.h"

#define G       9.80665
#define DEG     (M_PI / 180.0)
#define STOP_AT 0.30 /* mid-stance, where a stop holds the posture */
#define DPHASE  0.002

void bench_default_params(bench_params *p)
{
    contact_params hc;
    contact_study_params(&hc);
    *p = (bench_params){
        .body_mass_kg = 72.2,
        .stride_length_m = 1.326, /* Bovi adult natural */
        .thigh_m = 0.396,         /* H0918 */
        .shank_m = 0.43,
        .shank_mass_kg = 3.0,
        .foot_mass_kg = 1.25,
        .foot_inertia_kgm2 = 0.0041,
        .foot_com_x = 0.051,
        .foot_com_y = -0.012,
        .heel_x = -0.034,
        .toe_x = 0.136,
        .sphere_y = -0.027,
        .contact = hc,
        .robot_kx = 20000.0,
        .robot_cx = 400.0,
        .robot_ky = 0.0, /* in stance the pressing force alone sets the ground force */
        .robot_cy = 50.0,
        .robot_ky_swing = 30000.0,
        .robot_cy_swing = 500.0,
        .stop_min_rad = -30.0 * DEG,
        .stop_max_rad = 35.0 * DEG,
        .stop_k_nm_per_rad = 3000.0,
        .stop_c_nm_s_per_rad = 10.0,
        .load_noise_n = 2.0,
        .hip_bob_m = 0.04,
        .swing_lift_m = 0.02,
    };
}

/* Shank angle from vertical (ankle forward +) and knee flexion, rad. */
static void leg_angles(double phase, double *psi, double *knee)
{
    *psi = ref_interp(REF_FIELD(shank_angle_deg), phase) * DEG;
    *knee = ref_interp(REF_FIELD(knee_angle_deg), phase) * DEG;
}

/* Ankle relative to the hip, and the shank's absolute angle (CCW from +x). */
static void kin(const bench_params *p, double phase, double *ax, double *ay, double *phi_s)
{
    double psi, k;
    leg_angles(phase, &psi, &k);
    *ax = p->thigh_m * sin(psi + k) + p->shank_m * sin(psi);
    *ay = -(p->thigh_m * cos(psi + k) + p->shank_m * cos(psi));
    *phi_s = M_PI / 2.0 + psi;
}

static void rot(double phi, double x, double y, double *rx, double *ry)
{
    *rx = cos(phi) * x - sin(phi) * y;
    *ry = sin(phi) * x + cos(phi) * y;
}

void bench_init(bench_state *s, const bench_params *p, uint64_t seed)
{
    memset(s, 0, sizeof *s);
    s->rng = seed ? seed : 1;
    double ax, ay, phi_s;
    kin(p, 0.0, &ax, &ay, &phi_s);
    s->hip_x = 0.0;
    s->x = ax;
    s->theta = ref_ankle_pf_rad(0.0);
    s->phi = phi_s - M_PI / 2.0 - s->theta;
    /* heel just touching the ground */
    double hx, hy, tx, ty;
    rot(s->phi, p->heel_x, p->sphere_y, &hx, &hy);
    rot(s->phi, p->toe_x, p->sphere_y, &tx, &ty);
    s->y = p->contact.radius_m - fmin(hy, ty);
    s->vx = p->stride_length_m / REF_STRIDE_S;
    /* the hip height that puts the heel on the ground at heel strike */
    s->hip_y = s->y - ay;
}

/* Solve the 3x3 system m q = f (m symmetric positive definite). */
static void solve3(double m[3][3], double f[3], double q[3])
{
    for (int c = 0; c < 3; c++)
        for (int r = c + 1; r < 3; r++) {
            const double k = m[r][c] / m[c][c];
            for (int j = c; j < 3; j++)
                m[r][j] -= k * m[c][j];
            f[r] -= k * f[c];
        }
    for (int r = 2; r >= 0; r--) {
        double v = f[r];
        for (int j = r + 1; j < 3; j++)
            v -= m[r][j] * q[j];
        q[r] = v / m[r][r];
    }
}

void bench_step(bench_state *s, const bench_params *p, double dt, double tau_pf, double inertia,
                double stride_s, bool stop)
{
    if (stop && !s->stopping && s->phase < STOP_AT)
        s->stopping = true;
    const bool holding = s->stopping && s->phase >= STOP_AT;
    const double rate = holding ? 0.0 : 1.0 / stride_s; /* phase per second */
    const double v_hip = holding ? 0.0 : p->stride_length_m / stride_s;

    /* the hip robot's target path and its derivatives */
    double ax, ay, phi_s, ax1, ay1, ps1, ax0, ay0, ps0;
    kin(p, s->phase, &ax, &ay, &phi_s);
    kin(p, s->phase + DPHASE, &ax1, &ay1, &ps1);
    kin(p, s->phase - DPHASE, &ax0, &ay0, &ps0);
    /* the hip rises by hip_bob_m at each mid-stance (25 % and 75 %) */
    const double bob = 0.5 * p->hip_bob_m * (1.0 - cos(4.0 * M_PI * s->phase));
    const double bob_rate = 2.0 * M_PI * p->hip_bob_m * sin(4.0 * M_PI * s->phase) * rate;
    /* and lifts the foot by swing_lift_m in swing (toe-off to heel strike) */
    double lift = 0.0, lift_rate = 0.0;
    if (s->phase > 0.62) {
        const double u = (s->phase - 0.62) / 0.38;
        lift = p->swing_lift_m * sin(M_PI * u) * sin(M_PI * u);
        lift_rate = p->swing_lift_m * M_PI * sin(2.0 * M_PI * u) / 0.38 * rate;
    }
    const double tx = s->hip_x + ax, ty = s->hip_y + bob + lift + ay;
    const double tvx = v_hip + (ax1 - ax0) / (2 * DPHASE) * rate;
    const double tvy = (ay1 - ay0) / (2 * DPHASE) * rate + bob_rate + lift_rate;
    const double w_s = (ps1 - ps0) / (2 * DPHASE) * rate;
    const double a_s = (ps1 - 2 * phi_s + ps0) / (DPHASE * DPHASE) * rate * rate;
    const double bw = p->body_mass_kg * G;
    const double m = p->shank_mass_kg + p->foot_mass_kg;
    const double press = holding ? ref_interp(REF_FIELD(vgrf_bw), STOP_AT)
                                 : ref_interp(REF_FIELD(vgrf_bw), s->phase);
    const double fx_robot = p->robot_kx * (tx - s->x) + p->robot_cx * (tvx - s->vx);
    /* stiff in swing (the foot follows the able-bodied path to heel strike),
     * soft in stance (the pressing force sets the ground force) */
    const double blend = fmin(1.0, press / 0.2);
    const double ky = blend * p->robot_ky + (1.0 - blend) * p->robot_ky_swing;
    const double cyr = blend * p->robot_cy + (1.0 - blend) * p->robot_cy_swing;
    const double fy_robot = -bw * press + ky * (ty - s->y) + cyr * (tvy - s->vy) + m * G;

    /* contacts */
    double fcx = 0, fcy = 0, mc = 0;
    const double sx[2] = {p->heel_x, p->toe_x};
    for (int i = 0; i < 2; i++) {
        double dx, dy;
        rot(s->phi, sx[i], p->sphere_y, &dx, &dy);
        const double cy = s->y + dy;
        const double pen = p->contact.radius_m - cy;
        if (pen <= 0)
            continue;
        const double vcx = s->vx - s->w * dy, vcy = s->vy + s->w * dx;
        const double f = contact_normal(&p->contact, pen, -vcy);
        const double ft = contact_friction(&p->contact, f, vcx + s->w * p->contact.radius_m);
        const double px = dx, py = dy - p->contact.radius_m; /* contact point from the ankle */
        fcx += ft;
        fcy += f;
        mc += px * f - py * ft;
    }

    /* joint torque on the foot: the actuator and the hard stops */
    const double theta = phi_s - s->phi - M_PI / 2.0;
    const double omega = w_s - s->w;
    double tau_stop = 0;
    if (theta > p->stop_max_rad)
        tau_stop =
            -p->stop_k_nm_per_rad * (theta - p->stop_max_rad) - p->stop_c_nm_s_per_rad * omega;
    else if (theta < p->stop_min_rad)
        tau_stop =
            -p->stop_k_nm_per_rad * (theta - p->stop_min_rad) - p->stop_c_nm_s_per_rad * omega;

    double dxc, dyc;
    rot(s->phi, p->foot_com_x, p->foot_com_y, &dxc, &dyc);
    const double mf = p->foot_mass_kg;
    double M[3][3] = {
        {m, 0, -mf * dyc},
        {0, m, mf * dxc},
        {-mf * dyc, mf * dxc, mf * (dxc * dxc + dyc * dyc) + p->foot_inertia_kgm2 + inertia}};
    double F[3] = {
        fx_robot + fcx + mf * s->w * s->w * dxc,
        fy_robot + fcy - m * G + mf * s->w * s->w * dyc,
        mc + dxc * (-mf * G) - (tau_pf + tau_stop) + inertia * a_s,
    };
    double acc[3] = {0, 0, 0};
    solve3(M, F, acc);

    s->vx += acc[0] * dt;
    s->vy += acc[1] * dt;
    s->w += acc[2] * dt;
    s->x += s->vx * dt;
    s->y += s->vy * dt;
    s->phi += s->w * dt;

    s->t_s += dt;
    s->hip_x += v_hip * dt;
    s->phase += rate * dt;
    if (s->phase >= 1.0) {
        s->phase -= 1.0;
        s->strides++;
    }
    double ps_now, axn, ayn;
    kin(p, s->phase, &axn, &ayn, &ps_now);
    s->theta = ps_now - s->phi - M_PI / 2.0;
    s->omega = w_s - s->w;
    s->grf_x = fcx;
    s->grf_y = fcy;
    /* the pylon is along the shank: compression is the contact force along it */
    s->load_n = fcx * cos(ps_now) + fcy * sin(ps_now) + p->load_noise_n * rng_symmetric(&s->rng);
}

double bench_energy(const bench_state *s, const bench_params *p)
{
    double dxc, dyc;
    rot(s->phi, p->foot_com_x, p->foot_com_y, &dxc, &dyc);
    const double vcx = s->vx - s->w * dyc, vcy = s->vy + s->w * dxc;
    const double ke = 0.5 * p->shank_mass_kg * (s->vx * s->vx + s->vy * s->vy) +
                      0.5 * p->foot_mass_kg * (vcx * vcx + vcy * vcy) +
                      0.5 * p->foot_inertia_kgm2 * s->w * s->w;
    const double pe = G * (p->shank_mass_kg * s->y + p->foot_mass_kg * (s->y + dyc));
    return ke + pe;
}
