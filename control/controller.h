/* SPDX-License-Identifier: Apache-2.0 */
/*
 * The ankle controller: one step per control cycle, in a fixed order:
 *   1. safety check of the inputs (freshness, finiteness, limits, time)
 *   2. gait phase from the foot load
 *   3. enable / reset requests
 *   4. feed-forward torque (11 rise-fall patterns) while walking, ramped to
 *      zero over toe_off_ramp_s after toe-off: no pattern torque drives an
 *      unloaded foot in swing, whatever the phase estimate says (a late
 *      phase would otherwise fling the foot into plantarflexion); and the
 *      plantarflexion pattern torque never exceeds ff_load_lever_m x the foot
 *      load: the ankle can only push off against the ground, any excess
 *      would spin the foot
 *   5. PD law from the walk schedule (walking) or the stand segment
 *   6. safety output stage (clamp, rate limit, soft start, safe state)
 * Time is an input (t_us, monotonic); nothing here reads a clock.
 *
 * A profile is validated in full in the first cycle that passes it (a boot,
 * a swap: a new pointer), and then guarded (control/guard.h): a missing or
 * invalid profile latches SAFE_F_PROFILE in that first cycle, one changed in
 * memory within GUARD_SLICES cycles of the change. The config is checked
 * every cycle: an invalid one latches SAFE_F_CONFIG at once.
 */
#ifndef CONTROL_CONTROLLER_H
#define CONTROL_CONTROLLER_H

#include <stdbool.h>
#include <stdint.h>

#include "gait.h"
#include "guard.h"
#include "profile.h"
#include "safety.h"

typedef struct {
    gait_params gait;
    safe_params safety;
    float dt_nominal_s;    /* the control period, 1/rate */
    float toe_off_ramp_s;  /* >= 0: pattern torque fades to 0 this long after toe-off */
    float ff_load_lever_m; /* >= 0: plantarflexion pattern torque <= this x load; 0: off */
} ctl_config;

typedef struct {
    uint64_t t_us;   /* monotonic time of this cycle */
    float angle_rad; /* joint angle, plantarflexion positive */
    float velocity_rad_s;
    float temp_c;               /* driver temperature */
    float load_n;               /* axial foot load, compression positive */
    float torque_meas_nm;       /* the drive's torque estimate from its last reply, joint side */
    float torque_cmd_prev_nm;   /* out->cmd.torque_nm of the previous step (0 if none) */
    uint16_t driver_age_cycles; /* cycles since the last driver reply (0 = this cycle) */
    uint16_t load_age_cycles;   /* cycles since the last load sample */
    bool driver_error;          /* the driver reports a fault */
    bool angle_saturated;       /* the reply's angle, velocity, torque field sat at the */
    bool velocity_saturated;    /* end of what the drive can encode (safe_input) */
    bool torque_saturated;
    bool comms_fault; /* the transport reports a fault */
    bool enable;      /* request torque (ACTIVE); false = damping */
    bool reset;       /* request to clear latched faults */
} ctl_input;

typedef struct {
    gait_state gait;
    safe_state safe;
    prof_guard guard;
    uint32_t steps;
} ctl_state;

typedef struct {
    safe_command cmd; /* what goes to the driver; cmd.torque_nm is the total */
    float phase;      /* gait phase, 0 when not walking */
    float period_s;   /* stride period estimate, 0 if none */
    bool walking;
    bool heel_strike;   /* detected this cycle (profile swaps happen here) */
    bool stance;        /* heel strike to toe-off */
    float torque_ff_nm; /* pattern torque requested */
    float torque_pd_nm; /* PD torque requested */
    /* N*m taken off this cycle (>= 0): the pattern torque by the load lever
     * (step 4), the total by the torque limit and by the rate limit (step 6,
     * safe_state's clip_limit_nm and clip_rate_nm) */
    float clip_lever_nm, clip_limit_nm, clip_rate_nm;
    uint32_t faults; /* latched fault mask (safe_fault bits) */
    uint32_t causes; /* fault causes seen this cycle */
} ctl_output;

/* Fresh state: gait and supervisor initialised, torque path disabled, no
 * profile sealed. */
void ctl_init(ctl_state *s);

/* As ctl_init, but a profile sealed stays sealed (and guarded): for a
 * restart of the control law with the same profile. */
void ctl_restart(ctl_state *s);

/* Validate and seal prof now, which the first ctl_step with it would
 * otherwise do in its cycle (a boot's first cycle then costs no more than
 * any other). False when prof is NULL or invalid. */
bool ctl_seal(ctl_state *s, const ctl_config *cfg, const prof_profile *prof);

/* Run one control cycle. Never fails: a problem latches a fault and the
 * output is the safe state. out->cmd.torque_nm is always finite and within
 * min(profile limit, cfg->safety.hw_torque_max_nm). */
void ctl_step(ctl_state *s, const ctl_config *cfg, const prof_profile *prof, const ctl_input *in,
              ctl_output *out);

#endif
