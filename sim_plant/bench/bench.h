/* SPDX-License-Identifier: Apache-2.0 */
/*
 * The gait bench: a first plant for the prosthesis side. A "hip robot"
 * moves the hip forward at the walking speed and swings the leg through the
 * able-bodied hip/knee/shank kinematics (Bovi 2011) at any stride time; the
 * ankle follows that path through a horizontal spring-damper and is pressed
 * down with the able-bodied vertical ground force (x body weight) plus a
 * soft vertical spring-damper, so the ground force is about the able-bodied
 * one and the foot lifts in swing. The prosthetic foot is a rigid body on
 * the ankle joint with heel and toe contact spheres (Hunt-Crossley, the
 * study's parameters) and hard stops; the ankle torque comes from the
 * emulated actuator. Planar, SI units, x forward, y up, angles CCW.
 * The joint angle theta is plantarflexion positive (0: foot at right angles
 * to the shank); the pylon load cell reads the contact force along the shank.
 */
#ifndef SIM_PLANT_BENCH_H
#define SIM_PLANT_BENCH_H

#include <stdbool.h>
#include <stdint.h>

#include "sim_plant/walker/contact.h"

typedef struct {
    double body_mass_kg;
    double stride_length_m; /* at the reference stride; speed = length / stride time */
    double thigh_m, shank_m;
    double shank_mass_kg; /* pylon, socket and residual shank lumped at the ankle */
    double foot_mass_kg, foot_inertia_kgm2;
    double foot_com_x, foot_com_y;  /* from the ankle, foot frame, m */
    double heel_x, toe_x, sphere_y; /* sphere centres, foot frame, m */
    contact_params contact;
    double robot_kx, robot_cx, robot_ky, robot_cy; /* the hip robot's compliance in stance */
    double robot_ky_swing, robot_cy_swing;         /* and in swing */
    double stop_min_rad, stop_max_rad, stop_k_nm_per_rad, stop_c_nm_s_per_rad;
    double load_noise_n; /* uniform noise on the load cell reading */
    double hip_bob_m;    /* vertical hip excursion, up at each mid-stance */
    double swing_lift_m; /* extra foot clearance the robot gives in swing */
} bench_params;

typedef struct {
    double t_s;
    double phase;        /* the bench's own gait phase (truth), 0..1 */
    uint32_t strides;    /* completed cycles */
    double hip_x, hip_y; /* the hip robot's position */
    double x, y, vx, vy; /* ankle */
    double phi, w;       /* foot absolute angle and rate */
    double theta, omega; /* joint angle and velocity */
    double grf_x, grf_y; /* ground force on the foot */
    double load_n;       /* axial pylon load, compression + */
    bool stopping;       /* walking to a standstill at mid-stance */
    uint64_t rng;
} bench_state;

void bench_default_params(bench_params *p);

/* Start at heel strike with the leg in the reference posture. */
void bench_init(bench_state *s, const bench_params *p, uint64_t seed);

/* Advance dt_s. tau_pf_nm: actuator torque at the joint (plantarflexion +);
 * inertia_kgm2: rotor inertia reflected to the joint; stride_s: the stride
 * time now (it may change between calls); stop: finish this stride at
 * mid-stance and stand. */
void bench_step(bench_state *s, const bench_params *p, double dt_s, double tau_pf_nm,
                double inertia_kgm2, double stride_s, bool stop);

/* Total mechanical energy of the foot and ankle mass (for tests). */
double bench_energy(const bench_state *s, const bench_params *p);

#endif
