/* SPDX-License-Identifier: Apache-2.0 */
/*
 * libankle: the C API of the ankle controller for other languages (the
 * Python module ankle_ctl, sim_plant/api/python/). A thin wrapper: the profile
 * loader (firmware/host/profile_yaml.h), the controller (ctl_step,
 * control/controller.h, with the device's default configuration,
 * firmware/device.h) and the SIL (sim_plant/sil/sil.h) are the one
 * implementation; nothing here computes a torque or a measure itself.
 *
 * Contract for every function:
 *  - handles are opaque, made by a *_new or *_load function and released by
 *    the matching *_free (NULL is accepted there); no global state: handles
 *    are independent, and a handle may be used by one thread at a time;
 *  - a function that can fail returns an ankle_status; on failure, if err is
 *    not NULL, err[0..err_len) gets a terminated message naming the cause
 *    (a profile error reads "FILE:LINE:COL: error: MESSAGE"), and the out
 *    parameters are left untouched;
 *  - units are in the names, angle and torque positive in plantarflexion.
 *  - a function without an err parameter fails only on a NULL handle or
 *    pointer (ANKLE_E_ARG);
 * Only the functions named ankle_* are exported (sim_plant/api/libankle.map).
 */
#ifndef API_ANKLE_API_H
#define API_ANKLE_API_H

#include <stddef.h>
#include <stdint.h>

/* The API version: a new minor adds functions or result measures; a new
 * major changes or removes something. */
#define ANKLE_API_VERSION_MAJOR 1
#define ANKLE_API_VERSION_MINOR 1

/* (ANKLE_API_VERSION_MAJOR << 16) | ANKLE_API_VERSION_MINOR of the library. */
uint32_t ankle_api_version(void);

/* The firmware version the library was built from (`git describe`). */
const char *ankle_build_version(void);

typedef enum {
    ANKLE_OK = 0,
    ANKLE_E_ARG = 1,     /* a NULL handle or pointer, or a value out of range */
    ANKLE_E_PROFILE = 2, /* the profile file was refused (FILE:LINE:COL in err) */
    ANKLE_E_SIL = 3,     /* the SIL run could not run (the reason in err) */
    ANKLE_E_NOMEM = 4,
} ankle_status;

/* Size in bytes of the public structs below, for bindings to check their
 * own declarations against: which is 0 (ankle_input) or 1 (ankle_output);
 * 0 for anything else. */
size_t ankle_api_sizeof(int which);

/* ---- profiles ------------------------------------------------------------------ */
typedef struct ankle_profile ankle_profile;

/* Load and check a profile file with the firmware's strict loader, against
 * the device's hardware torque limit: a regular file, schema, ranges and
 * the checksum trailer (profiles/README.md). */
ankle_status ankle_profile_load(const char *path, ankle_profile **out, char *err, size_t err_len);
void ankle_profile_free(ankle_profile *p);

/* The profile's name (never NULL for a loaded profile). */
const char *ankle_profile_name(const ankle_profile *p);

/* The profile's torque limit (N*m, > 0): no commanded torque exceeds it. */
double ankle_profile_torque_max_nm(const ankle_profile *p);

/* ---- the controller --------------------------------------------------------------- */
typedef struct ankle_controller ankle_controller;

/* One cycle's sensor readings. */
typedef struct {
    double t_s;            /* monotonic time, s, >= 0; advancing by about 1/rate per step
                              (more than 5/rate after the previous step is a time fault) */
    double angle_rad;      /* joint angle */
    double velocity_rad_s; /* joint velocity */
    double load_n;         /* axial foot load, compression positive */
    double torque_meas_nm; /* the drive's torque estimate (or the last command if none) */
    double temp_c;         /* the drive's temperature */
} ankle_input;

/* The controller's state (ankle_output.state). */
typedef enum {
    ANKLE_STATE_DAMPING = 0, /* not enabled: the safe damping torque, no fault */
    ANKLE_STATE_ACTIVE = 1,  /* enabled: the profile's torque (after the soft start) */
    ANKLE_STATE_FAULT = 2,   /* a fault latched: the safe damping torque until a reset */
} ankle_state;

typedef struct {
    double torque_nm;         /* the command: always finite, |torque_nm| <= torque limit */
    double torque_ff_nm;      /* the pattern (feed-forward) part of the request */
    double torque_pd_nm;      /* the PD (impedance) part of the request */
    double torque_request_nm; /* torque_ff_nm + torque_pd_nm, before the safety stage
                                 (limit, rate limit, soft start, safe state) */
    double phase;             /* gait phase [0, 1), 0 when not walking */
    double period_s;          /* stride period estimate, 0 if none */
    uint32_t faults;          /* latched fault mask (ankle_fault_name per bit) */
    int32_t state;            /* ankle_state */
    int32_t walking;          /* 1: walking (phase valid) */
    int32_t stance;           /* 1: between heel strike and toe-off */
    int32_t heel_strike;      /* 1: a heel strike was detected in this step */
} ankle_output;

/* A controller for profile p (copied: p may be freed afterwards) at
 * rate_hz in [500, 2000] (the step rate the caller keeps). It starts in
 * ANKLE_STATE_DAMPING. */
ankle_status ankle_controller_new(const ankle_profile *p, double rate_hz, ankle_controller **out,
                                  char *err, size_t err_len);
void ankle_controller_free(ankle_controller *c);

/* Request the torque path on (1) or off (0) from the next step on; the soft
 * start ramps the torque up after enabling. */
ankle_status ankle_controller_enable(ankle_controller *c, int enable);

/* Request a reset of the latched faults at the next step; ctl_step clears
 * them only if no fault cause is present in that step. */
ankle_status ankle_controller_reset(ankle_controller *c);

/* One control cycle (ctl_step). Never fails for a valid c and pointers: a
 * bad reading (NaN, out of range, stale, time not advancing: a t_s that is
 * not finite, negative or not after the previous one) latches a fault and
 * *out is the safe state. Every reading counts as fresh. */
ankle_status ankle_controller_step(ankle_controller *c, const ankle_input *in, ankle_output *out);

/* Short name of one fault bit ("nonfinite", "angle", ...), "unknown" if none. */
const char *ankle_fault_name(uint32_t bit);

/* ---- the SIL (ankle-sil) ------------------------------------------------------------- */
typedef struct ankle_sil_options ankle_sil_options;
typedef struct ankle_sil_result ankle_sil_result;

/* ankle-sil's defaults: the walker plant, the MIT driver, profiles/pow.yaml,
 * 20 s, 1000 Hz, seed 1; the walker parameters of the profile as ankle-sil
 * chooses them (paths relative to the working directory, as ankle-sil's). */
ankle_status ankle_sil_options_new(ankle_sil_options **out);
void ankle_sil_options_free(ankle_sil_options *o);

/* Set one option by its ankle-sil name without the dashes, the value as on
 * the command line, with ankle-sil's checks and messages:
 *   plant, walker-params, driver, profile, push-off-scale, sensor-noise,
 *   init-speed, out, strides, duration, rate, seed, stride-time, stop-at,
 *   speed-change (repeatable), fault (repeatable), pil, qemu. */
ankle_status ankle_sil_options_set(ankle_sil_options *o, const char *name, const char *value,
                                   char *err, size_t err_len);

/* Run (sil_run) and give the result: ANKLE_E_ARG for a fault the run cannot
 * reach (sil_check_faults), ANKLE_E_SIL for a run that could not run. */
ankle_status ankle_sil_run(const ankle_sil_options *o, ankle_sil_result **out, char *err,
                           size_t err_len);
void ankle_sil_result_free(ankle_sil_result *r);

/* A summary measure by its ankle-sil --json name ("peak_torque_nm",
 * "strides", "walking_speed_m_s", ...; ankle_sil_result_measure lists
 * them); a yes/no measure is 1 or 0, and one that --json writes as null
 * (t_fell_s when the walker did not fall) is NaN. ANKLE_E_ARG for a name
 * that is not a measure of this run (the walker's measures exist only on
 * the walker plant). */
ankle_status ankle_sil_result_get(const ankle_sil_result *r, const char *name, double *value,
                                  char *err, size_t err_len);

/* The i-th measure name this run has (0-based), NULL past the last. */
const char *ankle_sil_result_measure(const ankle_sil_result *r, size_t i);

/* One injected fault of the run (the i-th "fault" option set, 0-based),
 * as ankle-sil --json's time_to_safe_ms entries: its name ("angle-nan",
 * ...) and time T (s; 0 for can-drop and can-delay), when it took effect
 * (t_applied_s, s; < 0: never, the run ended first), whether the firmware
 * was already in its safe state then (already_safe, 1 or 0: no verdict),
 * and the time from taking effect to the safe state (time_to_safe_ms; < 0:
 * never safe). ANKLE_E_ARG past the last (or a NULL pointer). */
ankle_status ankle_sil_result_fault(const ankle_sil_result *r, size_t i, const char **name,
                                    double *t_s, double *t_applied_s, int *already_safe,
                                    double *time_to_safe_ms);

/* The controller faults latched in the run (mask, ankle_fault_name). */
uint32_t ankle_sil_result_faults(const ankle_sil_result *r);

/* The firmware's final mode ("ACTIVE", "FAULT", ...). */
const char *ankle_sil_result_final_state(const ankle_sil_result *r);

/* How the run ended, as ankle-sil's --json "outcome" ("walked", "fault",
 * "fell"; NULL for a NULL r), its exit status (0, 3, 4) into *exit_status
 * and its "outcome_why" sentence into *why (owned by r); either pointer may
 * be NULL. Since API 1.1. */
const char *ankle_sil_result_outcome(const ankle_sil_result *r, int *exit_status, const char **why);

/* What the controller took off its requests, by cause, as --json's
 * "clipped": cause i (0-based: load_lever, rate_limit, torque_limit) into
 * *name, with the cycles it took something in, their share of the run's
 * cycles, the most and the mean N*m it took. ANKLE_E_ARG past the last, for
 * a --pil run (the image does not report it) or a NULL pointer. Since 1.1. */
ankle_status ankle_sil_result_clipped(const ankle_sil_result *r, size_t i, const char **name,
                                      double *cycles, double *fraction, double *max_nm,
                                      double *mean_nm);

#endif
