/* SPDX-License-Identifier: Apache-2.0 */
/*
 * Planar multibody dynamics for a tree of rigid bodies: a free root (x, y,
 * angle) and a revolute joint for every other body. Coordinates q = [x, y,
 * root angle, joint 1, ..., joint n-1]: joint angles are relative to the
 * parent. The equations of motion M(q) qdd = Q - b(q, qd) are assembled
 * from the body Jacobians (M = sum m J^T J + I Jw^T Jw, b the velocity
 * products) and solved by Cholesky. Frames: x forward, y up, angles CCW.
 */
#ifndef SIM_PLANT_MBODY_H
#define SIM_PLANT_MBODY_H

#define MB_MAX_BODIES 8
#define MB_MAX_DOF    (MB_MAX_BODIES + 2)

typedef struct {
    int parent;              /* -1 for the root (body 0 only) */
    double joint_x, joint_y; /* the joint in the parent's frame */
    double com_x, com_y;     /* the centre of mass in this body's frame (origin at its joint) */
    double mass_kg, inertia_kgm2;
} mb_body;

typedef struct {
    int n_bodies;
    mb_body body[MB_MAX_BODIES];
    double gravity;              /* m/s^2, acting along -y */
    double armature[MB_MAX_DOF]; /* extra inertia on a coordinate (e.g. a rotor), kg*m^2 */
} mb_model;

typedef struct {
    double angle[MB_MAX_BODIES], omega[MB_MAX_BODIES]; /* absolute */
    double ox[MB_MAX_BODIES], oy[MB_MAX_BODIES];       /* joint origins, world */
    double cx[MB_MAX_BODIES], cy[MB_MAX_BODIES];       /* centres of mass, world */
    double vx[MB_MAX_BODIES], vy[MB_MAX_BODIES];       /* COM velocities */
    double cos_a[MB_MAX_BODIES], sin_a[MB_MAX_BODIES]; /* of the absolute angles */
} mb_kin;

static inline int mb_dof(const mb_model *m)
{
    return m->n_bodies + 2;
}

/* Positions and velocities of every body. */
void mb_kinematics(const mb_model *m, const double *q, const double *qd, mb_kin *k);

/* World position and velocity of a point given in a body's frame. */
void mb_point(const mb_model *m, const mb_kin *k, int body, double px, double py, double *x,
              double *y, double *vx, double *vy);

/* Add the generalised force of a world force (fx, fy) applied at world
 * point (x, y) on body `body` to Q. */
void mb_apply_force(const mb_model *m, const mb_kin *k, int body, double x, double y, double fx,
                    double fy, double *Q);

/* Accelerations for generalised forces Q (joint torques go straight into
 * their coordinate; gravity is added here). Returns 0, or -1 if M is not
 * positive definite. */
int mb_accel(const mb_model *m, const double *q, const double *qd, const double *Q, double *qdd);

/* The mass matrix's Cholesky factor and the bias forces (gravity and
 * velocity products, on the right-hand side), for several solves at one
 * state: qdd = M^-1 (Q + bias). */
typedef struct {
    int n;
    double L[MB_MAX_DOF][MB_MAX_DOF];
    double bias[MB_MAX_DOF];
} mb_factorization;

int mb_factor(const mb_model *m, const double *q, const double *qd, mb_factorization *f);
/* The same from kinematics already computed for this state. */
int mb_factor_kin(const mb_model *m, const mb_kin *k, mb_factorization *f);
void mb_solve(const mb_factorization *f, const double *rhs, double *x);

/* Kinetic plus potential energy, and the total linear momentum. */
double mb_energy(const mb_model *m, const double *q, const double *qd);
void mb_momentum(const mb_model *m, const double *q, const double *qd, double *px, double *py);

#endif
