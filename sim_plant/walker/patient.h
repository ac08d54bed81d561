/* SPDX-License-Identifier: Apache-2.0 */
/*
 * The simulated patient: the walker (sim_plant/walker/walker.h) under gait-state
 * reflex control (sim_plant/walker/reflex.h) with its parameters from YAML
 * (sim_plant/walker/walker_params.h), plus the study's measures.
 *
 * Per control step call patient_control (sensors -> reflexes -> excitations),
 * then patient_substep one or more times with the prosthesis torque. Sensors:
 * leg load = ground force magnitude / body weight; foot position = foot COM
 * minus pelvis COM, sagittal, in leg lengths; muscle F/Fmax, l_ce/lopt,
 * v_ce/lopt; pelvis tilt and rate; knee angles; each leg's gait phase
 * (time since its heel strike over its last stride). With sensor_noise > 0
 * each reading but the phase gets additive Gaussian noise (a load stays
 * at or above 0), drawn afresh
 * every control step from the state's own stream (seeded by noise_seed, so
 * a run is repeatable): sensor_noise times the SD of patient_noise_sd's
 * table, a level of 1 being about 1 % of each channel's range in walking.
 *
 * Measures (patient_result) are taken from patient_measure_from on: walking speed
 * (pelvis travel / time), metabolic cost per kg and metre by Wang et al. 2012
 * (SCONE's Wang2012; metabolic_model) with its basal 1.51 W/kg and without
 * it, and by Uchida et al. 2016 (SCONE's Uchida2016) with its basal 1.2 W/kg
 * and without it (sim_plant/walker/metabolics.h), knee joint reaction
 * peaks in body weights (mean over strides of each stride's peak), sagittal
 * whole-body angular momentum about the COM / (mass height speed) with its
 * range in the first and second half of each prosthetic-side stride,
 * joint-angle and ground-force RMSE and the study's SD-normalised tracking
 * error (patient_tracking) against Bovi 2011 over the gait cycle, the
 * pelvis tilt (mean of its magnitude: Eq. 1's upright-posture term),
 * the step-length asymmetry (residual - intact) / mean, and the stride
 * durations' spread (SD over mean: how far the gait is from repeating).
 */
#ifndef SIM_PLANT_PATIENT_H
#define SIM_PLANT_PATIENT_H

#include <stdbool.h>
#include <stdint.h>

#include "sim_plant/walker/reflex.h"
#include "sim_plant/walker/walker.h"
#include "sim_plant/walker/walker_params.h"

#define PATIENT_BINS       50
#define PATIENT_BASAL_W_KG 1.51 /* Wang 2012's basal rate, in the metabolic cost */
#define PATIENT_MAX_STEPS  400

typedef struct {
    walker_model wk;
    reflex_params rx;
    double init_offsets_rad[7];
    double leg_length_m;                    /* hip height standing, for the foot-position sensor */
    double height_m;                        /* for the angular momentum normalisation */
    double a0;                              /* initial activation */
    double slow_twitch[WALKER_MAX_MUSCLES]; /* each muscle's slow-twitch fraction (Uchida 2016) */
    double sensor_noise;                    /* 0: exact sensors; else the level (see above) */
    uint64_t noise_seed;
    double init_speed_m_s; /* the pelvis COM's forward speed at the start: walker_init's
                              velocities times init_speed_m_s / WALKER_INIT_SPEED_M_S (the same
                              gait, faster; patient_params_from: WALKER_INIT_SPEED_M_S) */
} patient_params;

/* The noise SDs at level 1 (patient_params.sensor_noise), one per kind of reading. */
typedef struct {
    double load_bw, foot_pos_leg, force_fmax, length_lopt, velocity_lopt_s;
    double tilt_rad, tilt_rate_rad_s, knee_rad;
} patient_noise_sd;
extern const patient_noise_sd patient_noise_level1;

/* Per leg, one gait cycle binned by phase (heel strike to heel strike). */
typedef struct {
    double sum[6]
              [PATIENT_BINS]; /* hip, knee, ankle (deg, Bovi signs), vGRF, apGRF (BW), knee load */
    double u_sum[WALKER_MAX_MUSCLES][PATIENT_BINS]; /* excitations */
    int count[PATIENT_BINS];
} patient_cycle_bins;

/* The binned cycles against Bovi 2011: the first PATIENT_TRACKED channels of
 * patient_cycle_bins (hip, knee, ankle angles; vertical and fore-aft ground
 * force) of both legs, each bin's mean against the data at the bin's centre. */
#define PATIENT_TRACKED 5
typedef struct {
    double kinematics_rmse_deg, grf_rmse_bw;
    /* the study's tracking term (seeds/004, Eq. 1) per sample: the mean over
     * legs, bins and channels of ((mean - data) / SD)^2, the SD floored at
     * 2 deg and 0.05 BW (forces have no SD in swing); 1 = one SD off everywhere */
    double sd_normalised_error;
    int samples; /* bins x channels that had data */
    /* per leg (0 residual, 1 intact) and channel, in patient_tracked_name's
     * order and units: where the RMSEs above come from; NaN for a leg with
     * no bin sampled (--json: null) */
    double channel_rmse[2][PATIENT_TRACKED];
} patient_tracking;

/* "hip_deg", "knee_deg", "ankle_deg", "vgrf_bw", "apgrf_bw" */
extern const char *const patient_tracked_name[PATIENT_TRACKED];

typedef struct {
    walker_state w;
    reflex_state rx;
    double u[WALKER_MAX_MUSCLES];
    int last_state[2];
    /* measures */
    double t_from_s;
    bool measuring;
    double x_from_m, x_start_m;
    double energy_j;                /* Wang 2012, basal rate included */
    double energy_uchida2016_net_j; /* Uchida 2016, the muscles only */
    int strikes[2];
    double strike_t[2][PATIENT_MAX_STEPS], strike_x[2][PATIENT_MAX_STEPS];
    double knee_peak_cycle[2], knee_peak_sum[2];
    int knee_peak_n[2];
    double wbam_lo[2], wbam_hi[2], wbam_sum[2];
    int wbam_n;
    double tilt_abs_sum_rad;
    long tilt_n;
    patient_cycle_bins bins[2];
    uint64_t noise_rng;
} patient_state;

typedef struct {
    bool fell;
    double t_fell_s;
    double walking_speed_m_s;
    double metabolic_cost_j_per_kg_m;     /* basal rate included */
    double metabolic_cost_net_j_per_kg_m; /* without it */
    /* Uchida et al. 2016 (SCONE's Uchida2016), its basal 1.2 W/kg included and without it */
    double metabolic_cost_uchida2016_j_per_kg_m;
    double metabolic_cost_uchida2016_net_j_per_kg_m;
    const char *metabolic_model;
    double knee_load_peak_bw_intact, knee_load_peak_bw_residual;
    double wbam_range_first_half, wbam_range_second_half, wbam_range_difference;
    double kinematics_rmse_deg, grf_rmse_bw;
    patient_tracking tracking;
    double pelvis_tilt_mean_abs_deg; /* from upright, sampled once per control step */
    double step_length_asymmetry;
    double stride_time_intact_s, stride_time_residual_s;
    double stride_time_cv; /* the stride durations' SD over their mean, mean of both legs: 0 for
                              a gait that repeats itself, larger the less it does */
    int strides_intact, strides_residual;
    double sim_s;      /* walker time (from release) */
    double distance_m; /* pelvis travel from the start */
} patient_result;

/* Walker defaults plus the parameter set; dt_ctl_s is the control step.
 * Exact sensors, the model's initial speed. */
void patient_params_from(patient_params *p, const walker_params_set *w, double dt_ctl_s);

void patient_init(patient_state *s, const patient_params *p);

/* What the reflexes read now: the sensors above, with their noise (which
 * advances the state's noise stream). */
void patient_sense(patient_state *s, const patient_params *p, reflex_sensors *in);

/* patient_sense -> reflexes -> excitations (once per control step). */
void patient_control(patient_state *s, const patient_params *p);

/* Advance the plant by h_s with the prosthesis torque (N*m, plantarflexion +). */
void patient_substep(patient_state *s, const patient_params *p, double tau_pf_nm, double h_s);

/* Time since a leg's last heel strike (its reflex state entering
 * EarlyStance) and the duration of the stride before; false before two
 * strikes. */
bool patient_stride_timing(const patient_state *s, int leg, double *since_s, double *prev_stride_s);

/* Sample the slower measures (angular momentum) once per control step. */
void patient_sample(patient_state *s, const patient_params *p);

/* Start measuring now. */
void patient_measure_from(patient_state *s);

void patient_tracking_of(const patient_cycle_bins bins[2], patient_tracking *t);

void patient_finish(const patient_state *s, const patient_params *p, patient_result *r);

/* The sagittal whole-body angular momentum about the COM (kg m^2/s). */
double patient_wbam(const patient_state *s, const patient_params *p);

/* The excitations' gait state per leg (reflex_gait_state_name). */
int patient_gait_state(const patient_state *s, int leg);

#endif
