/* SPDX-License-Identifier: Apache-2.0 */
/*
 * The reduced musculoskeletal patient's body (the neural control is in
 * patient.h): a sagittal 9-DOF skeleton after SCONE's H0918 (pelvis x, y,
 * tilt; hip, knee, ankle on each side, OpenSim sign conventions: hip
 * flexion +, knee extension +, ankle dorsiflexion +), heel and toe contact
 * spheres with the study's Hunt-Crossley parameters, passive joint limits,
 * and muscles with Geyer-Herr dynamics, one of two sets (walker_model_init):
 * H0914's, 7 on the intact (left) leg (HAMS, GMAX, ILPS, VAS, GAS, SOL, TA)
 * and 4 on the residual (right) leg (HAMS, GMAX, ILPS, VAS), the default; or
 * H0918's, BFSH and RF added on both legs (9 and 6). The right ankle is the
 * prosthesis: its torque is an input (plantarflexion +, the firmware's
 * convention). Muscle paths are the model's via points in 2D (so moment
 * arms change with the angles as in the model); no pennation; GH2010 muscle
 * dynamics with the model's Fmax, lopt, lslack and GH2010's vmax. The residual shank and the
 * prosthetic foot weigh 1.9 and 0.726 kg so the model weighs 72.2 kg; the
 * prosthesis joint carries the actuator's reflected rotor inertia.
 */
#ifndef SIM_PLANT_WALKER_H
#define SIM_PLANT_WALKER_H

#include <stdbool.h>

#include "sim_plant/walker/contact.h"
#include "sim_plant/walker/mbody.h"
#include "sim_plant/walker/muscle.h"

enum {
    WALKER_X,
    WALKER_Y,
    WALKER_TILT,
    WALKER_HIP_R,
    WALKER_KNEE_R,
    WALKER_ANKLE_R,
    WALKER_HIP_L,
    WALKER_KNEE_L,
    WALKER_ANKLE_L,
    WALKER_DOF
};

/* The muscle sets: H0914's 7 intact and 4 residual muscles (the default),
 * or H0918's 9 and 6 (BFSH and RF added on both legs). */
typedef enum { WALKER_H0914, WALKER_H0918, WALKER_MUSCLE_SETS } walker_muscle_set;
#define WALKER_MAX_MUSCLES 15

#define WALKER_MAX_POINTS 4

/* Bodies of the skeleton. */
enum {
    WALKER_B_HAT,
    WALKER_B_FEMUR_R,
    WALKER_B_TIBIA_R,
    WALKER_B_FOOT_R,
    WALKER_B_FEMUR_L,
    WALKER_B_TIBIA_L,
    WALKER_B_FOOT_L
};

typedef struct {
    int body;
    double x, y; /* in the body's frame (origin at its proximal joint; HAT: the hip) */
} walker_point;

/* A musculotendon path: straight lines through via points (the model's paths). */
typedef struct {
    const char *name;
    int leg; /* 0 right (residual), 1 left (intact) */
    int n_points;
    walker_point pt[WALKER_MAX_POINTS];
    muscle_params mp;
} walker_muscle;

typedef struct {
    mbody_model mb;
    contact_params contact;
    double heel_x, toe_x, sphere_y; /* sphere centres in the foot frame (origin at the ankle) */
    walker_muscle muscle[WALKER_MAX_MUSCLES];
    int n_muscles; /* the set's: those of both legs (right, then left), then the intact leg's
                      ankle muscles */
    walker_muscle_set muscle_set;
    double body_mass_kg;
    double prosthesis_min_rad, prosthesis_max_rad; /* hard stops, plantarflexion + */
    double fall_height_m;                          /* hip below this: fallen */
} walker_model;

typedef struct {
    double t_s;
    double q[WALKER_DOF], qd[WALKER_DOF];
    muscle_state ms[WALKER_MAX_MUSCLES];
    double grf[2][2];      /* [leg][x, y] ground force on each foot */
    double knee_load_n[2]; /* knee joint reaction force magnitude (muscles included), per leg */
    double prev_v[MBODY_MAX_BODIES][2]; /* COM velocities at the previous step */
    double muscle_force[WALKER_MAX_MUSCLES];
    double ce_velocity_m_s[WALKER_MAX_MUSCLES]; /* over the last step */
    bool fell;
    double t_fell_s;
} walker_state;

/* The model with H0914's muscles (walker_model_init with WALKER_H0914). */
void walker_default_model(walker_model *p);
/* The model with the given muscle set. */
void walker_model_init(walker_model *p, walker_muscle_set set);
/* "H0914", "H0918" (NULL for anything else). */
const char *walker_muscle_set_name(walker_muscle_set set);

/* Musculotendon length of muscle m at pose q, and the generalised force
 * of a tension f_n along its path added to Q. */
double walker_mtu_length(const walker_model *p, int m, const double *q);
void walker_muscle_force(const walker_model *p, int m, const double *q, double f_n, double *Q);

#define WALKER_INIT_SPEED_M_S 1.0 /* the pelvis COM's forward speed in walker_init */

/* SCONE's H0914 InitStateGait10 pose and velocities (right leg in stance,
 * left in swing), plus offsets (rad) on [tilt, hip_r, knee_r, ankle_r,
 * hip_l, knee_l, ankle_l] (NULL: none), lowered until the lowest contact
 * sphere just touches the ground; muscles in equilibrium at activation a0. */
void walker_init(walker_state *s, const walker_model *p, const double *offsets, double a0);

/* Advance dt_s with muscle excitations u[p->n_muscles] and the prosthesis
 * torque (N*m, plantarflexion +). Semi-implicit Euler; take dt_s <= 0.5 ms.
 * A fall (pelvis below 0.6 m) is latched in s->fell. */
void walker_step(walker_state *s, const walker_model *p, const double *u,
                 double prosthesis_tau_pf_nm, double dt_s);

/* The prosthesis joint angle and velocity in the firmware's convention (plantarflexion +). */
double walker_prosthesis_angle_rad(const walker_state *s);
double walker_prosthesis_velocity_rad_s(const walker_state *s);

/* Axial load on the residual shank (pylon), compression +. */
double walker_pylon_load_n(const walker_state *s, const walker_model *p);

#endif
