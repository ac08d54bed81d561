/* SPDX-License-Identifier: Apache-2.0 */
/*
 * The reduced musculoskeletal patient's body (the neural control is in
 * patient.h): a sagittal 9-DOF skeleton after SCONE's H0918 (pelvis x, y,
 * tilt; hip, knee, ankle on each side, OpenSim sign conventions: hip
 * flexion +, knee extension +, ankle dorsiflexion +), heel and toe contact
 * spheres with the study's Hunt-Crossley parameters, passive joint limits,
 * and H0914's muscles with Geyer-Herr dynamics: 7 on the intact (left) leg
 * (HAMS, GMAX, ILPS, VAS, GAS, SOL, TA), 4 on the residual (right) leg
 * (HAMS, GMAX, ILPS, VAS). The right ankle is the prosthesis: its torque is
 * an input (plantarflexion +, the firmware's convention).
 * Muscle paths are H0914's via points in 2D (so moment arms change with
 * the angles as in the model); no pennation; GH2010 muscle dynamics with
 * H0914's Fmax, lopt, lslack and GH2010's vmax. The residual shank and the
 * prosthetic foot weigh 1.9 and 0.726 kg so the model weighs 72.2 kg; the
 * prosthesis joint carries the actuator's reflected rotor inertia.
 */
#ifndef SIM_PLANT_WALKER_H
#define SIM_PLANT_WALKER_H

#include <stdbool.h>

#include "sim_plant/contact.h"
#include "sim_plant/mbody.h"
#include "sim_plant/muscle.h"

enum {
    WK_X,
    WK_Y,
    WK_TILT,
    WK_HIP_R,
    WK_KNEE_R,
    WK_ANKLE_R,
    WK_HIP_L,
    WK_KNEE_L,
    WK_ANKLE_L,
    WK_DOF
};

#define WK_MUSCLES 11

#define WK_MAX_POINTS 4

/* Bodies of the skeleton. */
enum { WK_B_HAT, WK_B_FEMUR_R, WK_B_TIBIA_R, WK_B_FOOT_R, WK_B_FEMUR_L, WK_B_TIBIA_L, WK_B_FOOT_L };

typedef struct {
    int body;
    double x, y; /* in the body's frame (origin at its proximal joint; HAT: the hip) */
} wk_point;

/* A musculotendon path: straight lines through via points (H0914's paths). */
typedef struct {
    const char *name;
    int leg; /* 0 right (residual), 1 left (intact) */
    int n_points;
    wk_point pt[WK_MAX_POINTS];
    mus_params mp;
} wk_muscle;

typedef struct {
    mb_model mb;
    hc_params contact;
    double heel_x, toe_x, sphere_y; /* sphere centres in the foot frame (origin at the ankle) */
    wk_muscle muscle[WK_MUSCLES];
    double body_mass_kg;
    double prosthesis_min_rad, prosthesis_max_rad; /* hard stops, plantarflexion + */
    double fall_height_m;                          /* hip below this: fallen */
} wk_params;

typedef struct {
    double t_s;
    double q[WK_DOF], qd[WK_DOF];
    mus_state ms[WK_MUSCLES];
    double grf[2][2];      /* [leg][x, y] ground force on each foot */
    double knee_load_n[2]; /* knee joint reaction force magnitude (muscles included), per leg */
    double prev_v[MB_MAX_BODIES][2]; /* COM velocities at the previous step */
    double muscle_force[WK_MUSCLES];
    double ce_velocity_m_s[WK_MUSCLES]; /* over the last step */
    bool fell;
    double t_fell_s;
} wk_state;

void wk_default_params(wk_params *p);

/* Musculotendon length of muscle m at pose q, and the generalised force
 * of a tension f_n along its path added to Q. */
double wk_mtu_length(const wk_params *p, int m, const double *q);
void wk_muscle_force(const wk_params *p, int m, const double *q, double f_n, double *Q);

/* SCONE's H0914 InitStateGait10 pose and velocities (right leg in stance,
 * left in swing), plus offsets (rad) on [tilt, hip_r, knee_r, ankle_r,
 * hip_l, knee_l, ankle_l] (NULL: none), lowered until the lowest contact
 * sphere just touches the ground; muscles in equilibrium at activation a0. */
void wk_init(wk_state *s, const wk_params *p, const double *offsets, double a0);

/* Advance dt_s with muscle excitations u[WK_MUSCLES] and the prosthesis
 * torque (N*m, plantarflexion +). Semi-implicit Euler; take dt_s <= 0.5 ms.
 * A fall (pelvis below 0.6 m) is latched in s->fell. */
void wk_step(wk_state *s, const wk_params *p, const double *u, double prosthesis_tau_pf_nm,
             double dt_s);

/* The prosthesis joint angle and velocity in the firmware's convention (plantarflexion +). */
double wk_prosthesis_angle_rad(const wk_state *s);
double wk_prosthesis_velocity_rad_s(const wk_state *s);

/* Axial load on the residual shank (pylon), compression +. */
double wk_pylon_load_n(const wk_state *s, const wk_params *p);

#endif
