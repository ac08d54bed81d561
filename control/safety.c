/* SPDX-License-Identifier: Apache-2.0 */
#include "safety.h"

#include <math.h>
#include <stddef.h>

#include "timebase.h"

/* Used only when the parameters themselves are invalid (SAFE_F_CONFIG). */
#define SAFE_FALLBACK_KD_NM_S_PER_RAD 2.0f

static const char *const fault_names[SAFE_NUM_FAULTS] = {
    "stale_driver", "stale_load", "nonfinite",  "angle",  "velocity", "driver_error", "overtemp",
    "time",         "profile",    "load_stuck", "config", "comms",    "driver_stuck",
};

const char *safe_fault_name(uint32_t bit)
{
    for (int i = 0; i < SAFE_NUM_FAULTS; i++)
        if (bit == (1u << i))
            return fault_names[i];
    return "unknown";
}

static float clampf(float x, float lo, float hi)
{
    return x < lo ? lo : (x > hi ? hi : x);
}

/* The smaller of two finite values (every caller's are): fminf's NaN rules
 * cost a library call and two classifications per use. */
static float min_finite(float a, float b)
{
    return b < a ? b : a;
}

static bool pos_finite(float x)
{
    return isfinite(x) && x > 0.0f;
}

bool safe_params_valid(const safe_params *p)
{
    return pos_finite(p->hw_torque_max_nm) && pos_finite(p->velocity_max_rad_s) &&
           isfinite(p->driver_stuck_torque_nm) && p->driver_stuck_torque_nm >= 0.0f &&
           isfinite(p->temp_max_c) && pos_finite(p->kd_safe_nm_s_per_rad) &&
           pos_finite(p->safe_torque_max_nm) && isfinite(p->soft_start_s) &&
           p->soft_start_s >= 0.0f && pos_finite(p->max_dt_s) && p->glitch_cycles <= 2 &&
           p->glitch_window_cycles >= 1 && p->glitch_window_cycles <= SAFE_GLITCH_WINDOW_MAX &&
           p->glitch_cycles < p->glitch_window_cycles;
}

bool safe_limits_valid(const safe_limits *l, float hw_torque_max_nm)
{
    return pos_finite(l->torque_max_nm) && l->torque_max_nm <= hw_torque_max_nm &&
           pos_finite(l->torque_rate_nm_per_s) && isfinite(l->angle_min_rad) &&
           isfinite(l->angle_max_rad) && l->angle_max_rad > l->angle_min_rad;
}

/* Field by field: a struct literal would make the compiler call memset,
 * which a freestanding build does not have. */
void safe_init(safe_state *s)
{
    s->latched = 0;
    s->first_fault = 0;
    s->enabled = false;
    s->have_t = false;
    s->t_prev_us = 0;
    s->t_enable_us = 0;
    s->last_good_angle_rad = 0.0f;
    s->last_good_velocity_rad_s = 0.0f;
    s->angle_bad_hist = 0;
    s->velocity_bad_hist = 0;
    s->angle_bad_in_window = 0;
    s->velocity_bad_in_window = 0;
    s->last_load_n = 0.0f;
    s->load_same_cycles = 0;
    s->have_reply = false;
    for (int i = 0; i < 3; i++)
        s->reply_bits[i] = 0;
    s->reply_same_cycles = 0;
    s->torque_prev_nm = 0.0f;
    s->glitches = 0;
    s->clamps = 0;
    s->clip_limit_nm = 0.0f;
    s->clip_rate_nm = 0.0f;
}

static void set_command(safe_command *c, float tau_nm, float kp, float kd, float theta_ref_rad,
                        float omega_ref_rad_s, float ff_nm, bool safe)
{
    c->torque_nm = tau_nm;
    c->kp_nm_per_rad = kp;
    c->kd_nm_s_per_rad = kd;
    c->theta_ref_rad = theta_ref_rad;
    c->omega_ref_rad_s = omega_ref_rad_s;
    c->torque_ff_nm = ff_nm;
    c->safe = safe;
}

/* One signal's excursion history: the last `window` cycles, one bit each, and
 * how many of them were bad. O(1) per cycle: the bit leaving the window is
 * subtracted, the new one added. */
typedef struct {
    uint32_t *hist;
    uint16_t *in_window;
    float *last_good;
} excursion;

static void window_push(const excursion *e, bool bad, uint16_t window)
{
    const uint32_t leaving = (*e->hist >> (window - 1u)) & 1u;
    const uint32_t mask = window >= SAFE_GLITCH_WINDOW_MAX ? UINT32_MAX : (1u << window) - 1u;
    *e->hist = ((*e->hist << 1) | (bad ? 1u : 0u)) & mask;
    *e->in_window = (uint16_t)(*e->in_window - leaving + (bad ? 1u : 0u));
}

/* A bad sample is replaced by the last good value. The fault bit is a cause
 * while more than `allowed` of the last `window` samples were bad, so a reset
 * needs the window clear again. With invalid parameters (window out of
 * range) the history is not kept: SAFE_F_CONFIG already holds. */
static uint32_t filter_excursion(const excursion *e, bool bad, float value, uint16_t allowed,
                                 uint16_t window, uint32_t *glitches, float *used, uint32_t bit)
{
    if (window >= 1 && window <= SAFE_GLITCH_WINDOW_MAX)
        window_push(e, bad, window);
    if (bad) {
        (*glitches)++;
        *used = *e->last_good;
    } else {
        *e->last_good = value;
        *used = value;
    }
    return *e->in_window > allowed ? bit : 0;
}

static uint32_t float_bits(float x)
{
    const union {
        float f;
        uint32_t u;
    } v = {.f = x};
    return v.u;
}

/* A drive that answers with the same frame over and over (hung firmware, a
 * CAN controller repeating its last message) keeps the age at 0 and passes
 * every range check. A live drive under a commanded torque does not repeat
 * itself: its torque estimate comes from measured phase currents and moves
 * by a few LSB from one reply to the next even when the joint stands still
 * and the encoder repeats its position. So only fresh replies under torque
 * count, and any change (or a command below the threshold) restarts it. A
 * saturated torque reading is pinned at its end code and says nothing about
 * liveness (a drive at its own limit against a resting joint): it restarts
 * the count too. */
static uint32_t check_driver_stuck(safe_state *s, const safe_params *p, const safe_input *in)
{
    if (in->driver_age_cycles == 0) {
        const uint32_t now[3] = {float_bits(in->angle_rad), float_bits(in->velocity_rad_s),
                                 float_bits(in->torque_meas_nm)};
        const bool same = s->have_reply && !in->torque_saturated && now[0] == s->reply_bits[0] &&
                          now[1] == s->reply_bits[1] && now[2] == s->reply_bits[2];
        const bool under_torque = fabsf(in->torque_cmd_prev_nm) > p->driver_stuck_torque_nm;
        if (same && under_torque) {
            if (s->reply_same_cycles < UINT16_MAX)
                s->reply_same_cycles++;
        } else {
            s->reply_same_cycles = 0;
        }
        for (int i = 0; i < 3; i++)
            s->reply_bits[i] = now[i];
        s->have_reply = true;
    }
    return p->driver_stuck_replies > 0 && s->reply_same_cycles >= p->driver_stuck_replies
               ? SAFE_F_DRIVER_STUCK
               : 0;
}

static uint32_t check_config(const safe_input *in, bool params_ok, bool limits_ok)
{
    uint32_t c = 0;
    if (!params_ok || !in->config_valid)
        c |= SAFE_F_CONFIG;
    if (!in->profile_valid || !limits_ok)
        c |= SAFE_F_PROFILE;
    return c;
}

/* Time must advance, by at most max_dt_s (unchecked without valid
 * parameters: SAFE_F_CONFIG holds). In a cycle where it does not, *dt_s is
 * left as it is (nominal); t_prev_us keeps the latest time seen. */
static uint32_t check_time(safe_state *s, const safe_params *p, const safe_input *in,
                           bool params_ok, float *dt_s)
{
    uint32_t c = 0;
    if (s->have_t) {
        if (in->t_us <= s->t_prev_us) {
            c |= SAFE_F_TIME;
        } else {
            const float step_s = tb_us_to_s(in->t_us - s->t_prev_us);
            if (params_ok && step_s > p->max_dt_s)
                c |= SAFE_F_TIME;
            else
                *dt_s = step_s;
        }
    }
    if (!s->have_t || in->t_us > s->t_prev_us)
        s->t_prev_us = in->t_us;
    s->have_t = true;
    return c;
}

static uint32_t check_freshness(const safe_params *p, const safe_input *in)
{
    uint32_t c = 0;
    if (in->driver_age_cycles > p->max_driver_age_cycles)
        c |= SAFE_F_STALE_DRIVER;
    if (in->load_age_cycles > p->max_load_age_cycles)
        c |= SAFE_F_STALE_LOAD;
    return c;
}

/* What the driver and the transport report about themselves. A torque
 * reading at the end of the drive's range means at least that much torque.
 * Beyond min(profile, hardware) limit no command of ours explains it:
 * uncommanded torque. Inside it (a limit above what the drive can encode)
 * it is the drive at its own limit. */
static uint32_t check_reported(const safe_params *p, const safe_limits *l, const safe_input *in,
                               bool limits_ok)
{
    uint32_t c = 0;
    if (in->driver_error)
        c |= SAFE_F_DRIVER;
    const float permitted_nm =
        limits_ok ? min_finite(l->torque_max_nm, p->hw_torque_max_nm) : p->hw_torque_max_nm;
    if (in->torque_saturated && !(fabsf(in->torque_meas_nm) <= permitted_nm))
        c |= SAFE_F_DRIVER;
    if (in->comms_fault)
        c |= SAFE_F_COMMS;
    return c;
}

static uint32_t check_finite_and_temp(const safe_params *p, const safe_input *in)
{
    uint32_t c = 0;
    const bool finite = isfinite(in->angle_rad) && isfinite(in->velocity_rad_s) &&
                        isfinite(in->load_n) && isfinite(in->temp_c) &&
                        isfinite(in->torque_meas_nm);
    if (!finite)
        c |= SAFE_F_NONFINITE;
    if (isfinite(in->temp_c) && !(in->temp_c <= p->temp_max_c))
        c |= SAFE_F_OVERTEMP;
    return c;
}

/* A non-finite angle or velocity is a bad sample for the filter but only
 * SAFE_F_NONFINITE as a fault: the excursion bit is dropped. Without valid
 * limits the profile fault already holds: the range is not checked. */
static uint32_t check_angle(safe_state *s, const safe_params *p, const safe_limits *l,
                            const safe_input *in, bool limits_ok, float *angle_rad)
{
    const bool bad =
        !isfinite(in->angle_rad) || in->angle_saturated ||
        (limits_ok && (in->angle_rad < l->angle_min_rad || in->angle_rad > l->angle_max_rad));
    const excursion angle = {&s->angle_bad_hist, &s->angle_bad_in_window, &s->last_good_angle_rad};
    const uint32_t c =
        filter_excursion(&angle, bad, in->angle_rad, p->glitch_cycles, p->glitch_window_cycles,
                         &s->glitches, angle_rad, SAFE_F_ANGLE);
    return isfinite(in->angle_rad) ? c : 0;
}

static uint32_t check_velocity(safe_state *s, const safe_params *p, const safe_input *in,
                               float *velocity_rad_s)
{
    const bool bad = !isfinite(in->velocity_rad_s) || in->velocity_saturated ||
                     !(fabsf(in->velocity_rad_s) <= p->velocity_max_rad_s);
    const excursion velocity = {&s->velocity_bad_hist, &s->velocity_bad_in_window,
                                &s->last_good_velocity_rad_s};
    const uint32_t c =
        filter_excursion(&velocity, bad, in->velocity_rad_s, p->glitch_cycles,
                         p->glitch_window_cycles, &s->glitches, velocity_rad_s, SAFE_F_VELOCITY);
    return isfinite(in->velocity_rad_s) ? c : 0;
}

/* Only fresh, finite samples count: a stale one repeats by nature. */
static uint32_t check_load_stuck(safe_state *s, const safe_params *p, const safe_input *in)
{
    if (in->load_age_cycles == 0 && isfinite(in->load_n)) {
        if (in->load_n == s->last_load_n) {
            if (s->load_same_cycles < UINT16_MAX)
                s->load_same_cycles++;
        } else {
            s->load_same_cycles = 0;
        }
        s->last_load_n = in->load_n;
    }
    return p->load_stuck_cycles > 0 && s->load_same_cycles >= p->load_stuck_cycles
               ? SAFE_F_LOAD_STUCK
               : 0;
}

static void latch_faults(safe_state *s, uint32_t causes)
{
    if (causes != 0 && s->latched == 0)
        s->first_fault = causes;
    s->latched |= causes;
}

void safe_check(safe_state *s, const safe_params *p, const safe_limits *l, const safe_input *in,
                float dt_nominal_s, safe_checked *chk)
{
    const bool params_ok = safe_params_valid(p);
    const bool limits_ok = params_ok && safe_limits_valid(l, p->hw_torque_max_nm);
    chk->dt_s = dt_nominal_s;
    uint32_t c = check_config(in, params_ok, limits_ok);
    c |= check_time(s, p, in, params_ok, &chk->dt_s);
    c |= check_freshness(p, in);
    c |= check_reported(p, l, in, limits_ok);
    c |= check_finite_and_temp(p, in);
    c |= check_angle(s, p, l, in, limits_ok, &chk->angle_rad);
    c |= check_velocity(s, p, in, &chk->velocity_rad_s);
    c |= check_load_stuck(s, p, in);
    c |= check_driver_stuck(s, p, in);
    latch_faults(s, c);
    chk->causes = c;
}

void safe_request(safe_state *s, const safe_input *in, const safe_checked *chk, bool enable,
                  bool reset)
{
    if (reset && chk->causes == 0) {
        s->latched = 0;
        s->first_fault = 0;
        s->enabled = false; /* a reset always goes through the soft start again */
    }
    if (enable && !s->enabled && s->latched == 0)
        s->t_enable_us = in->t_us;
    s->enabled = enable && s->latched == 0;
}

static void safe_state_command(const safe_params *p, const safe_checked *chk, safe_command *out)
{
    const bool ok = safe_params_valid(p);
    const float kd = ok ? p->kd_safe_nm_s_per_rad : SAFE_FALLBACK_KD_NM_S_PER_RAD;
    float tau = 0.0f;
    if (ok && isfinite(chk->velocity_rad_s)) {
        const float lim = min_finite(p->safe_torque_max_nm, p->hw_torque_max_nm);
        tau = clampf(-kd * chk->velocity_rad_s, -lim, lim);
    }
    set_command(out, tau, 0.0f, kd, 0.0f, 0.0f, 0.0f, true);
}

static void go_safe(safe_state *s, const safe_params *p, const safe_checked *chk, uint32_t cause,
                    safe_command *out)
{
    latch_faults(s, cause);
    s->enabled = false;
    s->clip_limit_nm = 0.0f;
    s->clip_rate_nm = 0.0f;
    safe_state_command(p, chk, out);
    s->torque_prev_nm = out->torque_nm;
}

void safe_output(safe_state *s, const safe_params *p, const safe_limits *l, const safe_checked *chk,
                 const safe_command *req, safe_command *out)
{
    if (!s->enabled || s->latched != 0) {
        go_safe(s, p, chk, 0, out);
        return;
    }
    const bool req_finite = isfinite(req->torque_nm) && isfinite(req->kp_nm_per_rad) &&
                            isfinite(req->kd_nm_s_per_rad) && isfinite(req->theta_ref_rad) &&
                            isfinite(req->omega_ref_rad_s);
    if (!req_finite) {
        go_safe(s, p, chk, SAFE_F_NONFINITE, out);
        return;
    }
    if (!(req->kp_nm_per_rad >= 0.0f && req->kd_nm_s_per_rad >= 0.0f)) {
        /* a gain the profile can never hold (corrupted before the guard saw
         * it): a drive-side PD with it would push, not damp, past the limit */
        go_safe(s, p, chk, SAFE_F_PROFILE, out);
        return;
    }

    const float lim = min_finite(l->torque_max_nm, p->hw_torque_max_nm);
    const float since_s = tb_us_to_s(s->t_prev_us - s->t_enable_us);
    const float ramp =
        (p->soft_start_s > 0.0f) ? clampf(since_s / p->soft_start_s, 0.0f, 1.0f) : 1.0f;
    const float limited = clampf(req->torque_nm, -lim, lim);
    const float target = ramp * limited;
    const float step = l->torque_rate_nm_per_s * chk->dt_s;
    const float tau =
        clampf(clampf(target, s->torque_prev_nm - step, s->torque_prev_nm + step), -lim, lim);

    const float kp = ramp * req->kp_nm_per_rad;
    const float kd = ramp * req->kd_nm_s_per_rad;
    const float pd_part = kp * (req->theta_ref_rad - chk->angle_rad) +
                          kd * (req->omega_ref_rad_s - chk->velocity_rad_s);
    if (!isfinite(pd_part)) {
        /* Gains so large that the split overflows: refuse it. */
        go_safe(s, p, chk, SAFE_F_NONFINITE, out);
        return;
    }
    if (tau != req->torque_nm)
        s->clamps++;
    s->clip_limit_nm = fabsf(req->torque_nm - limited);
    s->clip_rate_nm = fabsf(target - tau);
    s->torque_prev_nm = tau;
    set_command(out, tau, kp, kd, req->theta_ref_rad, req->omega_ref_rad_s, tau - pd_part, false);
}
