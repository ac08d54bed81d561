/* SPDX-License-Identifier: Apache-2.0 */
/*
 * The reduced musculoskeletal patient, first assembly (issue 6, not yet
 * walking): a sagittal 9-DOF skeleton after SCONE's H0918 (pelvis x, y,
 * tilt; hip, knee, ankle on each side, OpenSim sign conventions: hip
 * flexion +, knee extension +, ankle dorsiflexion +), heel and toe contact
 * spheres with the study's Hunt-Crossley parameters, passive joint limits,
 * and H0914's muscles with Geyer-Herr dynamics: 7 on the intact (left) leg
 * (HAMS, GMAX, ILPS, VAS, GAS, SOL, TA), 4 on the residual (right) leg
 * (HAMS, GMAX, ILPS, VAS). The right ankle is the prosthesis: its torque is
 * an input (plantarflexion +, the firmware's convention).
 * Simplifications, to revisit: constant moment arms at the neutral pose
 * (musculotendon length L0 - sum r q), no pennation, the residual shank
 * and prosthetic foot as point-mass-like bodies of 1.9 and 0.726 kg so the
 * model weighs 72.2 kg.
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

typedef struct {
    const char *name;
    int leg;                             /* 0 right (residual), 1 left (intact) */
    double r_hip_m, r_knee_m, r_ankle_m; /* moment arms (+: pushes the coordinate +) */
    double l0_m;                         /* musculotendon length at the neutral pose */
    mus_params mp;
} wk_muscle;

typedef struct {
    mb_model mb;
    hc_params contact;
    double heel_x, toe_x, sphere_y; /* sphere centres in the foot frame (origin at the ankle) */
    wk_muscle muscle[WK_MUSCLES];
    double body_mass_kg;
    double prosthesis_min_rad, prosthesis_max_rad; /* hard stops, plantarflexion + */
} wk_params;

typedef struct {
    double t_s;
    double q[WK_DOF], qd[WK_DOF];
    mus_state ms[WK_MUSCLES];
    double grf[2][2]; /* [leg][x, y] ground force on each foot */
    double muscle_force[WK_MUSCLES];
    bool fell;
    double t_fell_s;
} wk_state;

void wk_default_params(wk_params *p);

/* SCONE's InitStateH0918Gait10 pose and velocities, muscles at activation a0. */
void wk_init(wk_state *s, const wk_params *p, double a0);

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
