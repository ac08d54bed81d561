/* SPDX-License-Identifier: Apache-2.0 */
#include "sim_plant/walker/walker.h"

#include <math.h>
#include <string.h>

#define G   9.80665
#define DEG (M_PI / 180.0)

/* Bodies: 0 HAT (pelvis + torso, origin at the hip joint), 1..3 right femur,
 * tibia, foot, 4..6 left. H0918 masses and inertias; HAT combined from the
 * pelvis and the welded torso. */
static void skeleton(mbody_model *m)
{
    *m = (mbody_model){.n_bodies = 7, .gravity = G};
    m->body[0] = (mbody_body){-1, 0, 0, -0.0446, 0.3648, 46.0137, 2.933};
    const double shank_mass[2] = {1.9, 3.7075}, foot_mass[2] = {0.726, 1.25};
    const double shank_i[2] = {0.02, 0.0511}, foot_i[2] = {0.0025, 0.0041};
    for (int leg = 0; leg < 2; leg++) {
        const int f = 1 + 3 * leg;
        m->body[f] = (mbody_body){0, 0, 0, 0, -0.17, 9.3014, 0.1412};
        m->body[f + 1] = (mbody_body){f, 0, -0.396, 0, -0.1867, shank_mass[leg], shank_i[leg]};
        m->body[f + 2] = (mbody_body){f + 1, 0, -0.43, 0.0512, -0.012, foot_mass[leg], foot_i[leg]};
    }
}

/* H0914 gives via points relative to each body's centre of mass; these are
 * the offsets from the COM to this model's body origins. */
enum { PEL, FEM, TIB, CAL };
static const double com_to_origin[4][2] = {
    {0.0, 0.0661},      /* pelvis COM -> hip: the hip is 0.0661 m below the pelvis COM */
    {0.0, -0.17},       /* femur COM is 0.17 m below the hip */
    {0.0, -0.1867},     /* tibia COM is 0.1867 m below the knee */
    {0.05123, -0.01195} /* the ankle in the calcaneus COM frame is at (-0.05123, 0.01195) */
};

typedef struct {
    const char *name;
    double fmax_n, lopt_m, lslack_m, vmax_lopt_s;
    int n;
    struct {
        int seg;
        double x, y;
    } pt[WALKER_MAX_POINTS];
} muscle_row;

/* H0914.hfd: Fmax, lopt, lslack and the path points (sagittal coordinates);
 * vmax from GH2010 (SOL 6, others 12 lopt/s). The first four are on both
 * legs, the last three on the intact leg only. */
static const muscle_row h0914_table[] = {
    {"hams",
     2594,
     0.109,
     0.310,
     12,
     3,
     {{PEL, -0.05526, -0.10257}, {TIB, -0.028, 0.1667}, {TIB, -0.021, 0.1467}}},
    {"gmax",
     1944,
     0.147,
     0.127,
     12,
     4,
     {{PEL, -0.0642, 0.0176},
      {PEL, -0.0669, -0.052},
      {FEM, -0.0426, 0.117},
      {FEM, -0.0156, 0.0684}}},
    {"ilps",
     2342,
     0.100,
     0.163,
     12,
     4,
     {{PEL, 0.006, 0.0887}, {PEL, 0.0407, -0.01}, {FEM, 0.033, 0.135}, {FEM, -0.0188, 0.1103}}},
    {"vas",
     4530,
     0.087,
     0.136,
     12,
     3,
     {{FEM, 0.029, -0.0224}, {FEM, 0.0335, -0.0384}, {TIB, 0.04, 0.2117}}},
    {"gas", 2241, 0.060, 0.390, 12, 2, {{FEM, -0.02, -0.216}, {CAL, -0.1, 0.001}}},
    {"sol", 3549, 0.050, 0.250, 6, 2, {{TIB, -0.0024, 0.0334}, {CAL, -0.1, 0.001}}},
    {"ta",
     1759,
     0.098,
     0.223,
     12,
     3,
     {{TIB, 0.0179, 0.0243}, {TIB, 0.0329, -0.2084}, {CAL, 0.0166, -0.0122}}},
};

/* H0918v3.hfd (the study's model): the same skeleton and frames; BFSH and
 * RF added, and its own values for the others (pennation left out, as for
 * H0914). The first six are on both legs, the last three on the intact leg. */
static const muscle_row h0918_table[] = {
    {"hams",
     2594,
     0.0976,
     0.319,
     12,
     3,
     {{PEL, -0.05526, -0.10257}, {TIB, -0.028, 0.1667}, {TIB, -0.021, 0.1467}}},
    {"bfsh",
     804,
     0.1103,
     0.095,
     12,
     3,
     {{FEM, 0.005, -0.0411}, {TIB, -0.028, 0.1667}, {TIB, -0.021, 0.1467}}},
    {"gmax",
     1944,
     0.1569,
     0.111,
     12,
     4,
     {{PEL, -0.0642, 0.0176},
      {PEL, -0.0669, -0.052},
      {FEM, -0.0426, 0.117},
      {FEM, -0.0156, 0.0684}}},
    {"ilps",
     2186,
     0.1066,
     0.152,
     12,
     4,
     {{PEL, 0.006, 0.0887}, {PEL, 0.0407, -0.01}, {FEM, 0.033, 0.135}, {FEM, -0.0188, 0.1103}}},
    {"rf",
     1169,
     0.0759,
     0.3449,
     12,
     3,
     {{PEL, 0.0412, -0.0311}, {FEM, 0.038, -0.17}, {TIB, 0.038, 0.2117}}},
    {"vas",
     4530,
     0.0993,
     0.1231,
     12,
     3,
     {{FEM, 0.029, -0.0224}, {FEM, 0.038, -0.17}, {TIB, 0.038, 0.2117}}},
    {"gas", 2241, 0.051, 0.384, 12, 2, {{FEM, -0.02, -0.218}, {CAL, -0.095, 0.001}}},
    {"sol", 3549, 0.044, 0.248, 6, 2, {{TIB, -0.0024, 0.0334}, {CAL, -0.095, 0.001}}},
    {"ta",
     1579,
     0.0683,
     0.243,
     12,
     3,
     {{TIB, 0.0179, 0.0243}, {TIB, 0.0329, -0.2084}, {CAL, 0.0166, -0.0122}}},
};

/* Each set's table and how many of its rows are on both legs (the rest are
 * on the intact leg only: the residual leg has no ankle muscles). */
static const struct {
    const char *name;
    const muscle_row *rows;
    int n_rows, both_legs;
} muscle_sets[WALKER_MUSCLE_SETS] = {
    [WALKER_H0914] = {"H0914", h0914_table, 7, 4},
    [WALKER_H0918] = {"H0918", h0918_table, 9, 6},
};

const char *walker_muscle_set_name(walker_muscle_set set)
{
    return (unsigned)set < WALKER_MUSCLE_SETS ? muscle_sets[set].name : NULL;
}

static void muscle(walker_muscle *w, const muscle_row *r, int leg)
{
    *w = (walker_muscle){.name = r->name, .leg = leg, .n_points = r->n};
    for (int i = 0; i < r->n; i++) {
        const int seg = r->pt[i].seg;
        w->pt[i] =
            (walker_point){seg == PEL ? WALKER_B_HAT : seg + 3 * leg,
                           r->pt[i].x + com_to_origin[seg][0], r->pt[i].y + com_to_origin[seg][1]};
    }
    muscle_gh2010(&w->mp, r->fmax_n, r->lopt_m, r->vmax_lopt_s, r->lslack_m);
}

void walker_default_model(walker_model *p)
{
    walker_model_init(p, WALKER_H0914);
}

void walker_model_init(walker_model *p, walker_muscle_set set)
{
    memset(p, 0, sizeof *p);
    skeleton(&p->mb);
    contact_study_params(&p->contact);
    p->heel_x = -0.0338;
    p->toe_x = 0.136;
    p->sphere_y = -0.027;
    p->prosthesis_min_rad = -30 * DEG;
    p->prosthesis_max_rad = 35 * DEG;
    p->fall_height_m = 0.6;
    const muscle_row *rows = muscle_sets[set].rows;
    const int both = muscle_sets[set].both_legs;
    int i = 0;
    for (int leg = 0; leg < 2; leg++)
        for (int r = 0; r < both; r++)
            muscle(&p->muscle[i++], &rows[r], leg);
    for (int r = both; r < muscle_sets[set].n_rows; r++)
        muscle(&p->muscle[i++], &rows[r], 1);
    p->n_muscles = i;
    p->muscle_set = set;
    p->body_mass_kg = 0;
    for (int b = 0; b < p->mb.n_bodies; b++)
        p->body_mass_kg += p->mb.body[b].mass_kg;
}

/* A muscle's path in the world: its points and the length of each segment
 * (seg_m[i] from point i - 1 to i), measured once per step. */
typedef struct {
    double x[WALKER_MAX_POINTS], y[WALKER_MAX_POINTS], seg_m[WALKER_MAX_POINTS];
} muscle_path;

static void path_points(const walker_muscle *w, const mbody_kin *k, muscle_path *mp)
{
    for (int i = 0; i < w->n_points; i++) {
        const int b = w->pt[i].body;
        const double c = k->cos_a[b], s = k->sin_a[b];
        mp->x[i] = k->ox[b] + c * w->pt[i].x - s * w->pt[i].y;
        mp->y[i] = k->oy[b] + s * w->pt[i].x + c * w->pt[i].y;
        if (i > 0) { /* segments are centimetres to a metre: no need for hypot's scaling */
            const double dx = mp->x[i] - mp->x[i - 1], dy = mp->y[i] - mp->y[i - 1];
            mp->seg_m[i] = sqrt(dx * dx + dy * dy);
        }
    }
}

static double path_length(const walker_muscle *w, const muscle_path *mp)
{
    double l = 0;
    for (int i = 1; i < w->n_points; i++)
        l += mp->seg_m[i];
    return l;
}

static void apply_tension(const walker_model *p, const mbody_kin *k, const walker_muscle *w,
                          const muscle_path *mp, double f, double *Q)
{
    for (int i = 1; i < w->n_points; i++) {
        if (w->pt[i].body == w->pt[i - 1].body)
            continue; /* internal to one body */
        const double dx = mp->x[i] - mp->x[i - 1], dy = mp->y[i] - mp->y[i - 1];
        const double l = mp->seg_m[i];
        if (!(l > 1e-9))
            continue;
        const double ux = f * dx / l, uy = f * dy / l;
        mbody_apply_force(&p->mb, k, w->pt[i - 1].body, mp->x[i - 1], mp->y[i - 1], ux, uy, Q);
        mbody_apply_force(&p->mb, k, w->pt[i].body, mp->x[i], mp->y[i], -ux, -uy, Q);
    }
}

double walker_mtu_length(const walker_model *p, int m, const double *q)
{
    double qd[MBODY_MAX_DOF] = {0};
    muscle_path mp;
    mbody_kin k;
    mbody_kinematics(&p->mb, q, qd, &k);
    path_points(&p->muscle[m], &k, &mp);
    return path_length(&p->muscle[m], &mp);
}

void walker_muscle_force(const walker_model *p, int m, const double *q, double f, double *Q)
{
    double qd[MBODY_MAX_DOF] = {0};
    muscle_path mp;
    mbody_kin k;
    mbody_kinematics(&p->mb, q, qd, &k);
    path_points(&p->muscle[m], &k, &mp);
    apply_tension(p, &k, &p->muscle[m], &mp, f, Q);
}

static double lowest_sphere(const walker_model *p, const double *q)
{
    double qd[MBODY_MAX_DOF] = {0}, lowest = INFINITY;
    mbody_kin k;
    mbody_kinematics(&p->mb, q, qd, &k);
    for (int foot = WALKER_B_FOOT_R; foot <= WALKER_B_FOOT_L; foot += 3)
        for (int i = 0; i < 2; i++) {
            double x, y, vx, vy;
            mbody_point(&p->mb, &k, foot, i ? p->toe_x : p->heel_x, p->sphere_y, &x, &y, &vx, &vy);
            lowest = fmin(lowest, y - p->contact.radius_m);
        }
    return lowest;
}

void walker_init(walker_state *s, const walker_model *p, const double *offsets, double a0)
{
    memset(s, 0, sizeof *s);
    /* H0914 InitStateGait10; the root here is the hip joint, not the pelvis origin */
    const double q0[7] = {-0.0336387, 0.165239, -0.0888009, 0.0197104,
                          0.232604,   -1.22703, -0.167279};
    const double v0[7] = {-0.572135, -0.576377, 0.175894, 0.988937, 4.90666, -3.59786, 0.633253};
    for (int j = 0; j < 7; j++) {
        s->q[WALKER_TILT + j] = q0[j] + (offsets ? offsets[j] : 0.0);
        s->qd[WALKER_TILT + j] = v0[j];
    }
    const double tilt = s->q[WALKER_TILT];
    const double hx = 0.0, hy = -0.0661; /* the hip from the pelvis COM, pelvis frame */
    s->q[WALKER_X] = cos(tilt) * hx - sin(tilt) * hy;
    s->q[WALKER_Y] = 0.931164 + sin(tilt) * hx + cos(tilt) * hy;
    /* the pelvis-COM velocity (1, 0.0546) plus the tilt rate's share at the hip */
    s->qd[WALKER_X] =
        WALKER_INIT_SPEED_M_S - s->qd[WALKER_TILT] * (sin(tilt) * hx + cos(tilt) * hy);
    s->qd[WALKER_Y] = 0.0545873 + s->qd[WALKER_TILT] * (cos(tilt) * hx - sin(tilt) * hy);
    s->q[WALKER_Y] -= lowest_sphere(p, s->q);
    for (int m = 0; m < p->n_muscles; m++)
        muscle_init(&s->ms[m], &p->muscle[m].mp, walker_mtu_length(p, m, s->q), a0);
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

/* The knee's reaction: what the shank and foot need beyond gravity, ground
 * and the muscles that pull on them from across the knee. This part is
 * their mass times (acceleration over the last step + gravity). */
static void knee_inertial_load(const walker_state *s, const walker_model *p, const mbody_kin *k,
                               double dt, double knee[2][2])
{
    for (int leg = 0; leg < 2; leg++)
        for (int b = WALKER_B_TIBIA_R + 3 * leg; b <= WALKER_B_FOOT_R + 3 * leg; b++) {
            const double m = p->mb.body[b].mass_kg;
            const double ax = s->t_s > 0 ? (k->vx[b] - s->prev_v[b][0]) / dt : 0.0;
            const double ay = s->t_s > 0 ? (k->vy[b] - s->prev_v[b][1]) / dt : 0.0;
            knee[leg][0] += m * ax;
            knee[leg][1] += m * (ay + p->mb.gravity);
        }
}

static void remember_com_velocities(walker_state *s, const walker_model *p, const mbody_kin *k)
{
    for (int b = 0; b < p->mb.n_bodies; b++) {
        s->prev_v[b][0] = k->vx[b];
        s->prev_v[b][1] = k->vy[b];
    }
}

/* A path segment with one end on the shank or foot and the other above the
 * knee pulls the lower leg toward its upper end; the knee carries the rest. */
static void knee_muscle_load(const walker_muscle *w, const muscle_path *mp, double f,
                             double knee[2])
{
    const int tib = WALKER_B_TIBIA_R + 3 * w->leg;
    for (int i = 1; i < w->n_points; i++) {
        const bool a_in = w->pt[i - 1].body >= tib, b_in = w->pt[i].body >= tib;
        if (a_in == b_in)
            continue;
        const int in = b_in ? i : i - 1, out = b_in ? i - 1 : i;
        const double dx = mp->x[out] - mp->x[in], dy = mp->y[out] - mp->y[in];
        const double l = mp->seg_m[i];
        if (l > 1e-9) {
            knee[0] -= f * dx / l;
            knee[1] -= f * dy / l;
        }
    }
}

static void muscles_step(walker_state *s, const walker_model *p, const mbody_kin *k,
                         const double *u, double dt, double *Q, double knee[2][2])
{
    for (int m = 0; m < p->n_muscles; m++) {
        const walker_muscle *w = &p->muscle[m];
        muscle_path mp;
        path_points(w, k, &mp);
        const double l_ce_before = s->ms[m].l_ce_m;
        const double f = muscle_step(&s->ms[m], &w->mp, u[m], path_length(w, &mp), dt);
        s->muscle_force[m] = f;
        s->ce_velocity_m_s[m] = (s->ms[m].l_ce_m - l_ce_before) / dt;
        apply_tension(p, k, w, &mp, f, Q);
        knee_muscle_load(w, &mp, f, knee[w->leg]);
    }
}

/* The biological joints' passive ranges (the prosthesis has its own stops). */
#define JOINT_LIMIT_K_NM_PER_RAD   (2 / DEG)
#define JOINT_LIMIT_C_NM_S_PER_RAD (0.2 / DEG)
static const struct {
    int dof;
    double lo_rad, hi_rad;
} joint_ranges[] = {
    {WALKER_HIP_R, -40 * DEG, 120 * DEG},  {WALKER_KNEE_R, -120 * DEG, -5 * DEG},
    {WALKER_HIP_L, -40 * DEG, 120 * DEG},  {WALKER_KNEE_L, -120 * DEG, -5 * DEG},
    {WALKER_ANKLE_L, -60 * DEG, 60 * DEG},
};

static void joint_limits(const walker_state *s, double *Q)
{
    for (size_t j = 0; j < sizeof joint_ranges / sizeof joint_ranges[0]; j++) {
        const int o = joint_ranges[j].dof;
        Q[o] += limit(s->q[o], s->qd[o], joint_ranges[j].lo_rad, joint_ranges[j].hi_rad,
                      JOINT_LIMIT_K_NM_PER_RAD, JOINT_LIMIT_C_NM_S_PER_RAD);
    }
}

/* The actuator torque and the hard stops act in plantarflexion; the
 * coordinate is dorsiflexion +. */
static void prosthesis_torque(const walker_state *s, const walker_model *p, double tau_pf,
                              double *Q)
{
    const double pf = -s->q[WALKER_ANKLE_R], pfd = -s->qd[WALKER_ANKLE_R];
    const double stop = limit(pf, pfd, p->prosthesis_min_rad, p->prosthesis_max_rad, 3000, 10);
    Q[WALKER_ANKLE_R] += -(tau_pf + stop);
}

/* Contact: normal forces explicit; friction linearised about the present
 * slip (phi + c * change of slip) and solved implicitly over the step with
 * the contact points' coupled effective masses (J M^-1 J^T), so the light
 * prosthetic foot does not chatter at a 0.5 ms step. */
enum { NC = 4 }; /* heel and toe of each foot */
typedef struct {
    double J[NC][MBODY_MAX_DOF]; /* a unit friction force in generalised coordinates */
    double phi[NC];              /* friction force at the present slip, N */
    double c[NC];                /* its slope over slip velocity, N*s/m */
    int leg_of[NC];
    int n;
} ground_contacts;

static void sphere_contact(walker_state *s, const walker_model *p, const mbody_kin *k, int leg,
                           double sphere_x, double *Q, ground_contacts *gc)
{
    const int foot = WALKER_B_FOOT_R + 3 * leg;
    double x, y, vx, vy;
    mbody_point(&p->mb, k, foot, sphere_x, p->sphere_y, &x, &y, &vx, &vy);
    const double pen = p->contact.radius_m - y;
    if (pen <= 0)
        return;
    const double fn = contact_normal(&p->contact, pen, -vy);
    const double slip = vx + k->omega[foot] * p->contact.radius_m;
    const double d = 1e-4;
    const int a = gc->n++;
    mbody_apply_force(&p->mb, k, foot, x, y - p->contact.radius_m, 0, fn, Q);
    mbody_apply_force(&p->mb, k, foot, x, y - p->contact.radius_m, 1, 0, gc->J[a]);
    gc->phi[a] = contact_friction(&p->contact, fn, slip);
    gc->c[a] = (contact_friction(&p->contact, fn, slip + d) -
                contact_friction(&p->contact, fn, slip - d)) /
               (2 * d);
    gc->leg_of[a] = leg;
    s->grf[leg][1] += fn;
}

static void contact_normals(walker_state *s, const walker_model *p, const mbody_kin *k, double *Q,
                            ground_contacts *gc)
{
    for (int leg = 0; leg < 2; leg++) {
        s->grf[leg][0] = s->grf[leg][1] = 0;
        sphere_contact(s, p, k, leg, p->heel_x, Q, gc);
        sphere_contact(s, p, k, leg, p->toe_x, Q, gc);
    }
}

static double dot_dof(const double *a, const double *b)
{
    double sum = 0;
    for (int i = 0; i < WALKER_DOF; i++)
        sum += a[i] * b[i];
    return sum;
}

/* qdd = M^-1 (Q + bias) */
static void accelerations(const mbody_factorization *fac, const double *Q, double *qdd)
{
    double rhs[MBODY_MAX_DOF];
    for (int i = 0; i < WALKER_DOF; i++)
        rhs[i] = Q[i] + fac->bias[i];
    mbody_solve(fac, rhs, qdd);
}

/* (I - dt C A) F = phi + dt C b, A = J M^-1 J^T, b = J M^-1 (Q + bias),
 * as the augmented matrix S. */
static void friction_system(const ground_contacts *gc, const mbody_factorization *fac,
                            const double *Q, double dt, double S[NC][NC + 1])
{
    const int nc = gc->n;
    double y[NC][MBODY_MAX_DOF], acc0[MBODY_MAX_DOF];
    accelerations(fac, Q, acc0);
    for (int a = 0; a < nc; a++)
        mbody_solve(fac, gc->J[a], y[a]);
    for (int a = 0; a < nc; a++) {
        const double b = dot_dof(gc->J[a], acc0);
        for (int e = 0; e < nc; e++)
            S[a][e] = (a == e ? 1.0 : 0.0) - dt * gc->c[a] * dot_dof(gc->J[a], y[e]);
        S[a][nc] = gc->phi[a] + dt * gc->c[a] * b;
    }
}

/* Gauss-Jordan with partial pivoting on n rows of S; a zero pivot leaves
 * its column as it is. */
static void gauss_jordan(double S[NC][NC + 1], int n)
{
    for (int col = 0; col < n; col++) {
        int piv = col;
        for (int r = col + 1; r < n; r++)
            if (fabs(S[r][col]) > fabs(S[piv][col]))
                piv = r;
        for (int e = 0; e <= n; e++) {
            const double t = S[col][e];
            S[col][e] = S[piv][e];
            S[piv][e] = t;
        }
        for (int r = 0; r < n; r++)
            if (r != col && S[col][col] != 0) {
                const double f = S[r][col] / S[col][col];
                for (int e = col; e <= n; e++)
                    S[r][e] -= f * S[col][e];
            }
    }
}

static void contact_friction_forces(walker_state *s, const ground_contacts *gc,
                                    const mbody_factorization *fac, double dt, double *Q)
{
    if (gc->n == 0)
        return;
    double S[NC][NC + 1];
    friction_system(gc, fac, Q, dt, S);
    gauss_jordan(S, gc->n);
    for (int a = 0; a < gc->n; a++) {
        const double F = S[a][a] != 0 ? S[a][gc->n] / S[a][a] : gc->phi[a];
        for (int i = 0; i < WALKER_DOF; i++)
            Q[i] += gc->J[a][i] * F;
        s->grf[gc->leg_of[a]][0] += F;
    }
}

static void knee_loads(walker_state *s, const double knee[2][2])
{
    for (int leg = 0; leg < 2; leg++)
        s->knee_load_n[leg] = hypot(knee[leg][0] - s->grf[leg][0], knee[leg][1] - s->grf[leg][1]);
}

/* Semi-implicit Euler: the position moves with the new velocity. */
static void integrate(walker_state *s, const mbody_factorization *fac, const double *Q, double dt)
{
    double qdd[MBODY_MAX_DOF];
    accelerations(fac, Q, qdd);
    for (int i = 0; i < WALKER_DOF; i++) {
        s->qd[i] += qdd[i] * dt;
        s->q[i] += s->qd[i] * dt;
    }
    s->t_s += dt;
}

static void latch_fall(walker_state *s, const walker_model *p)
{
    bool finite = true;
    for (int i = 0; i < WALKER_DOF; i++)
        finite = finite && isfinite(s->q[i]) && isfinite(s->qd[i]);
    if (!s->fell && (!finite || s->q[WALKER_Y] < p->fall_height_m)) {
        s->fell = true;
        s->t_fell_s = s->t_s;
    }
}

void walker_step(walker_state *s, const walker_model *p, const double *u, double tau_pf, double dt)
{
    double Q[MBODY_MAX_DOF] = {0};
    mbody_kin k;
    mbody_kinematics(&p->mb, s->q, s->qd, &k);
    double knee[2][2] = {{0}};
    knee_inertial_load(s, p, &k, dt, knee);
    remember_com_velocities(s, p, &k);
    muscles_step(s, p, &k, u, dt, Q, knee);
    joint_limits(s, Q);
    prosthesis_torque(s, p, tau_pf, Q);
    mbody_factorization fac;
    if (mbody_factor_kin(&p->mb, &k, &fac) != 0) {
        s->fell = true;
        return;
    }
    ground_contacts gc = {.n = 0};
    contact_normals(s, p, &k, Q, &gc);
    contact_friction_forces(s, &gc, &fac, dt, Q);
    knee_loads(s, knee);
    integrate(s, &fac, Q, dt);
    latch_fall(s, p);
}

double walker_prosthesis_angle_rad(const walker_state *s)
{
    return -s->q[WALKER_ANKLE_R];
}
double walker_prosthesis_velocity_rad_s(const walker_state *s)
{
    return -s->qd[WALKER_ANKLE_R];
}

double walker_pylon_load_n(const walker_state *s, const walker_model *p)
{
    const double a = mbody_angle(&p->mb, s->q, WALKER_B_TIBIA_R); /* its axis is its y axis */
    return -sin(a) * s->grf[0][0] + cos(a) * s->grf[0][1];
}
