/* SPDX-License-Identifier: Apache-2.0 */
/*
 * Safety supervisor: the last stage before a torque leaves the controller.
 *
 * Each cycle it (1) checks the inputs: freshness of the driver state and of
 * the load sample (ages in cycles, counted by the caller), finiteness of
 * every input, the driver's own fault flags and temperature, the joint
 * angle and velocity limits, time running forward, a load sample or a
 * driver reply that stops changing, and reply fields at the end of what the
 * drive can encode; (2) latches any fault in a sticky mask; (3) limits the
 * requested torque: finite, clamped to min(profile limit, hardware limit),
 * rate limited, scaled by a soft-start ramp after enabling.
 *
 * Saturated fields: a reply field at the end code of its range says only
 * that the true value is at least that far out. A saturated angle or
 * velocity is therefore an out-of-range sample (as below), whatever the
 * decoded number. A saturated torque beyond the permitted torque
 * (min(profile, hardware) limit) is SAFE_F_DRIVER: no command of ours
 * explains it; inside it, it is the drive at its own limit (a permitted
 * torque above what the drive can encode). velocity_max_rad_s must be
 * strictly inside what the drive can report at the joint, or the velocity
 * check could never trigger: the firmware refuses such a configuration
 * before the first cycle (fw_config_check).
 *
 * Safe state (any latched fault): joint damping, tau = -kd_safe * omega,
 * clamped to +-safe_torque_max_nm; for a driver that closes PD itself the
 * command is kp = 0, kd = kd_safe, t_ff = 0 so the driver damps with its own
 * fresh velocity. If omega itself is not finite the torque is 0 and only the
 * driver-side damping remains. It is never the last torque and never
 * free-wheel (kd is never 0 in the safe state).
 *
 * Latency (every bound is from the cycle whose inputs first show the cause
 * to the cycle whose output is the safe state):
 *  - a cause visible in one cycle's inputs (stale, non-finite, driver error
 *    or saturated torque beyond the limit, over-temperature, time, profile
 *    limits, a missing or invalid profile passed to the controller, config,
 *    comms): the same cycle;
 *  - a request with a negative gain (SAFE_F_PROFILE; no valid profile has
 *    one): the same cycle;
 *  - a valid profile changed in memory while in use: within GUARD_SLICES
 *    cycles of the write (at most 13; control/guard.h);
 *  - an angle or velocity out of range or saturated: each bad sample is
 *    replaced by the last good value and counted over the last
 *    glitch_window_cycles (W) cycles; the fault latches in the cycle of the
 *    (glitch_cycles + 1)-th bad sample within that window (N =
 *    glitch_cycles). A sustained excursion latches at most N cycles after it
 *    becomes visible; bad samples at most k cycles apart (N * k < W) latch
 *    at most N * k cycles after the first; a lone spike (no other bad sample
 *    of that signal within W cycles) never latches. Defaults N = 1, W = 16:
 *    1 cycle sustained, k cycles for bad samples k <= 15 cycles apart (2 for
 *    every other cycle);
 *  - load stuck: the load_stuck_cycles-th consecutive fresh load sample
 *    equal to its predecessor;
 *  - driver stuck: the driver_stuck_replies-th (K) consecutive fresh reply
 *    whose angle, velocity and measured torque are bit-identical to its
 *    predecessor's while the previous cycle's |commanded torque| exceeds
 *    driver_stuck_torque_nm. A drive that starts repeating itself under
 *    torque is safe K replies later (K cycles at one reply per cycle;
 *    defaults K = 20, 5 N*m). A live drive under torque does not repeat
 *    itself, even at rest: its torque estimate comes from measured phase
 *    currents and moves by a few LSB between replies. A saturated torque
 *    reading restarts the count (pinned at its end code, it says nothing
 *    about liveness), so a drive that freezes with its torque reading
 *    saturated inside the permitted torque is not seen as stuck.
 *
 * Reset: only by reset_request in a cycle where no fault cause is present
 * (an excursion stays a cause until its window holds at most N bad samples
 * again, a stuck driver until a reply changes); the soft start then begins
 * again.
 */
#ifndef CONTROL_SAFETY_H
#define CONTROL_SAFETY_H

#include <stdbool.h>
#include <stdint.h>

/* One bit per fault kind; the order here is the order of safe_fault_name. */
typedef enum {
    SAFE_F_STALE_DRIVER = 1u << 0,  /* driver state older than max_driver_age_cycles */
    SAFE_F_STALE_LOAD = 1u << 1,    /* load sample older than max_load_age_cycles */
    SAFE_F_NONFINITE = 1u << 2,     /* NaN or Inf in an input or the torque request */
    SAFE_F_ANGLE = 1u << 3,         /* angle outside the profile's range */
    SAFE_F_VELOCITY = 1u << 4,      /* |omega| above velocity_max_rad_s */
    SAFE_F_DRIVER = 1u << 5,        /* the driver reports an error, or a saturated torque
                                       reading beyond the permitted torque */
    SAFE_F_OVERTEMP = 1u << 6,      /* driver temperature above temp_max_c */
    SAFE_F_TIME = 1u << 7,          /* time did not advance, or jumped by more than max_dt_s */
    SAFE_F_PROFILE = 1u << 8,       /* no valid profile */
    SAFE_F_LOAD_STUCK = 1u << 9,    /* load bit-identical for load_stuck_cycles */
    SAFE_F_CONFIG = 1u << 10,       /* supervisor parameters invalid */
    SAFE_F_COMMS = 1u << 11,        /* transport reports a comms fault (bus-off, tx full) */
    SAFE_F_DRIVER_STUCK = 1u << 12, /* driver replies bit-identical under torque (see below) */
} safe_fault;

#define SAFE_NUM_FAULTS 13

/* Longest excursion window (cycles): one bit per cycle in a uint32_t. */
#define SAFE_GLITCH_WINDOW_MAX 32u

typedef struct {
    float hw_torque_max_nm;     /* actuator limit at the joint, > 0 */
    float velocity_max_rad_s;   /* > 0; strictly inside what the drive can report (the
                                   firmware's fw_config_check), or it could never trigger */
    float temp_max_c;           /* driver temperature limit */
    float kd_safe_nm_s_per_rad; /* > 0: damping of the safe state */
    float safe_torque_max_nm;   /* > 0: bound of the safe damping torque */
    float soft_start_s;         /* >= 0: ramp from 0 to full torque after enabling */
    float max_dt_s;             /* a time step longer than this is a fault */
    uint16_t max_driver_age_cycles;
    uint16_t max_load_age_cycles;
    /* Angle/velocity excursion filter: more than glitch_cycles bad samples of one
     * signal within the last glitch_window_cycles cycles latch. */
    uint16_t glitch_cycles;        /* 0..2, < glitch_window_cycles */
    uint16_t glitch_window_cycles; /* 1..SAFE_GLITCH_WINDOW_MAX */
    uint16_t load_stuck_cycles;    /* 0 disables the check */
    /* Driver stuck: driver_stuck_replies consecutive fresh replies whose angle,
     * velocity and torque are bit-identical to the previous reply's, each while
     * the previous cycle's |commanded torque| > driver_stuck_torque_nm, latch. */
    float driver_stuck_torque_nm;  /* >= 0, joint side */
    uint16_t driver_stuck_replies; /* 0 disables the check */
} safe_params;

/* Per-profile limits (from the profile file). */
typedef struct {
    float torque_max_nm;        /* > 0 */
    float torque_rate_nm_per_s; /* > 0 */
    float angle_min_rad;
    float angle_max_rad; /* > angle_min_rad */
} safe_limits;

typedef struct {
    uint64_t t_us;
    float angle_rad;
    float velocity_rad_s;
    float load_n;
    float temp_c;
    float torque_meas_nm;       /* the drive's own torque estimate from its reply, joint side */
    float torque_cmd_prev_nm;   /* the torque commanded in the previous cycle (0 if none) */
    uint16_t driver_age_cycles; /* 0: a reply arrived this cycle */
    uint16_t load_age_cycles;
    bool driver_error;
    bool comms_fault;
    bool profile_valid;
    bool config_valid; /* the caller's other parameters (e.g. gait) are valid */
    /* The reply's field sat at the end of what the drive can encode: the true
     * value is at least that far out, whatever the decoded number says. */
    bool angle_saturated;    /* an angle excursion, like one out of the limits */
    bool velocity_saturated; /* a velocity excursion, like one above the limit */
    bool torque_saturated;   /* SAFE_F_DRIVER if beyond the permitted torque */
} safe_input;

typedef struct {
    uint32_t latched;     /* sticky fault mask */
    uint32_t first_fault; /* the fault(s) of the first latching cycle */
    bool enabled;
    bool have_t;
    uint64_t t_prev_us;
    uint64_t t_enable_us;
    float last_good_angle_rad;
    float last_good_velocity_rad_s;
    uint32_t angle_bad_hist;    /* bit i: the angle was bad i cycles ago */
    uint32_t velocity_bad_hist; /* the same for the velocity */
    uint16_t angle_bad_in_window;
    uint16_t velocity_bad_in_window;
    float last_load_n;
    uint16_t load_same_cycles;
    bool have_reply;            /* a fresh reply has been seen: reply_bits holds it */
    uint32_t reply_bits[3];     /* angle, velocity, torque of the last fresh reply, as bits */
    uint16_t reply_same_cycles; /* consecutive identical fresh replies under torque */
    float torque_prev_nm;       /* last torque output, for the rate limit */
    uint32_t glitches;          /* tolerated angle/velocity excursions */
    uint32_t clamps;            /* cycles in which the request was clamped or rate limited */
    /* What this cycle's output stage took off the request, N*m (>= 0; 0 in
     * the safe state): beyond the torque limit, min(profile, hardware), and
     * then held back by the rate limit. The soft start's ramp is not counted. */
    float clip_limit_nm;
    float clip_rate_nm;
} safe_state;

/* Inputs after the check: the values the control law may use. */
typedef struct {
    float angle_rad;
    float velocity_rad_s;
    float dt_s;      /* time step; nominal on the first call and with SAFE_F_TIME */
    uint32_t causes; /* fault causes seen in this cycle */
} safe_checked;

typedef struct {
    float torque_nm;
    float kp_nm_per_rad;
    float kd_nm_s_per_rad;
    float theta_ref_rad;
    float omega_ref_rad_s;
    float torque_ff_nm;
    bool safe; /* the safe state is being output */
} safe_command;

/* True when every field is finite and in range. */
bool safe_params_valid(const safe_params *p);

/* True when the limits are finite, in range and torque_max_nm <= hw_torque_max_nm. */
bool safe_limits_valid(const safe_limits *l, float hw_torque_max_nm);

/* Disabled, no fault latched, no time seen yet (the first call uses the nominal dt). */
void safe_init(safe_state *s);

/* Check one cycle's inputs, latch faults, and give the values to control
 * with. dt_nominal_s is used on the first call. Call once per cycle before
 * safe_output. */
void safe_check(safe_state *s, const safe_params *p, const safe_limits *l, const safe_input *in,
                float dt_nominal_s, safe_checked *chk);

/* Enable (true) or disable the torque path; a rising edge starts the soft
 * start. reset clears the latched mask only if chk->causes is 0. */
void safe_request(safe_state *s, const safe_input *in, const safe_checked *chk, bool enable,
                  bool reset);

/* Turn the control law's request into the command that leaves the
 * controller. req is the PD split the driver should close (kp, kd, refs)
 * plus the total torque request at the current state. While disabled or
 * faulted the output is the safe state. The result is always finite and
 * |torque_nm| <= min(l->torque_max_nm, p->hw_torque_max_nm). */
void safe_output(safe_state *s, const safe_params *p, const safe_limits *l, const safe_checked *chk,
                 const safe_command *req, safe_command *out);

/* Short lower-case name of one fault bit ("stale_driver", ...), or "unknown". */
const char *safe_fault_name(uint32_t bit);

#endif
