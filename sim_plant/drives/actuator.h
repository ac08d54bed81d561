/* SPDX-License-Identifier: Apache-2.0 */
/*
 * The physical actuator behind an emulated drive, at the drive output: a
 * torque limit that derates linearly from derate_start_c to 0 at fault_c
 * (where it reports over-temperature), a first-order current-loop lag, a
 * one-node thermal model with copper loss k * tau^2, and Coulomb plus
 * viscous friction. Rotor inertia is reported for the plant to add. The
 * torque a drive reports is its estimate from measured phase currents:
 * the delivered torque plus sensor noise (deterministic, uniform).
 */
#ifndef SIM_PLANT_ACTUATOR_H
#define SIM_PLANT_ACTUATOR_H

#include <stdbool.h>
#include <stdint.h>

typedef struct {
    float t_max_nm;           /* the drive's torque limit at its output */
    float rotor_inertia_kgm2; /* at the drive output */
    float friction_nm;        /* Coulomb, at the drive output */
    float viscous_nm_s_per_rad;
    float current_tau_s;  /* current-loop lag */
    float loss_w_per_nm2; /* copper loss = k * tau^2 */
    float thermal_r_c_per_w;
    float thermal_c_j_per_c;
    float ambient_c;
    float derate_start_c;
    float fault_c;
    float torque_noise_nm; /* +- bound of the noise on the reported torque */
} actuator_params;

typedef struct {
    float tau_nm; /* delivered (after the lag), before friction */
    float temp_c;
    uint64_t rng; /* the noise of the torque estimate */
} actuator_state;

void actuator_default_params(actuator_params *p, float t_max_nm);
void actuator_init(actuator_state *s, const actuator_params *p);

/* Advance dt_s with the requested torque and the output speed; returns the
 * torque at the output after friction. */
float actuator_step(actuator_state *s, const actuator_params *p, float tau_ref_nm, float v_rad_s,
                    float dt_s);

/* The torque the drive reports: tau_nm plus the current-sensing noise. It
 * affects only what is reported, never the delivered torque. */
float actuator_torque_estimate(actuator_state *s, const actuator_params *p);

/* True at or above the fault temperature. */
bool actuator_overtemp(const actuator_state *s, const actuator_params *p);

#endif
