/* SPDX-License-Identifier: Apache-2.0 */
#include <string.h>

#include "control/safety.h"
#include "firmware/device.h"
#include "tests/test_util.h"

/* The device's supervisor parameters (firmware/device.c) at 1 kHz, with a
 * lower hardware limit and a shorter stuck-load time so the table reaches
 * them quickly, and a velocity limit above safe_torque_max / kd_safe so the
 * damping clamp can be reached with a valid velocity. */
static safe_params P;

static void load_params(void)
{
    ctl_config c;
    device_default_config(&c, 1000.0f);
    P = c.safety;
    P.hw_torque_max_nm = 120.0f;
    P.load_stuck_cycles = 500;
    P.velocity_max_rad_s = 15.0f;
}
static const safe_limits L = {
    .torque_max_nm = 110.0f,
    .torque_rate_nm_per_s = 20000.0f,
    .angle_min_rad = -0.5f,
    .angle_max_rad = 0.4f,
};

typedef struct {
    safe_state st;
    safe_input in;
    int cycle;
    test_rng rng;
} rig;

static void rig_init(rig *r)
{
    safe_init(&r->st);
    r->in = (safe_input){.t_us = 5000000u,
                         .angle_rad = 0.0f,
                         .velocity_rad_s = 0.0f,
                         .load_n = 300.0f,
                         .temp_c = 40.0f,
                         .profile_valid = true,
                         .config_valid = true};
    r->cycle = 0;
    r->rng.s = 99;
}

/* One cycle with the request req under the limits lim; the normal inputs
 * advance (time, a little load noise). */
static safe_command rig_cycle_req(rig *r, const safe_limits *lim, const safe_command *req,
                                  bool enable, bool reset)
{
    safe_checked chk;
    safe_check(&r->st, &P, lim, &r->in, 0.001f, &chk);
    safe_request(&r->st, &r->in, &chk, enable, reset);
    safe_command out;
    safe_output(&r->st, &P, lim, &chk, req, &out);
    assert_true(isfinite(out.torque_nm) && isfinite(out.kp_nm_per_rad) &&
                isfinite(out.kd_nm_s_per_rad) && isfinite(out.torque_ff_nm));
    assert_true(fabsf(out.torque_nm) <= fminf(lim->torque_max_nm, P.hw_torque_max_nm));
    r->in.t_us += 1000u;
    r->in.load_n = 300.0f + (float)rng_uniform(&r->rng, -5, 5);
    /* a live drive: its torque estimate follows the command, with current noise */
    r->in.torque_cmd_prev_nm = out.torque_nm;
    r->in.torque_meas_nm = out.torque_nm + (float)rng_uniform(&r->rng, -0.2, 0.2);
    r->cycle++;
    return out;
}

/* One cycle with a torque request of tau_nm under L. */
static safe_command rig_cycle(rig *r, float tau_nm, bool enable, bool reset)
{
    const safe_command req = {.torque_nm = tau_nm};
    return rig_cycle_req(r, &L, &req, enable, reset);
}

/* Enable and run past the soft start with a steady 60 N*m request. */
static void rig_run_active(rig *r)
{
    for (int i = 0; i < 700; i++)
        rig_cycle(r, 60.0f, true, false);
    const safe_command out = rig_cycle(r, 60.0f, true, false);
    assert_false(out.safe);
    assert_near(out.torque_nm, 60.0, 1e-4);
}

static void test_names(void **state)
{
    (void)state;
    assert_string_equal(safe_fault_name(SAFE_F_STALE_DRIVER), "stale_driver");
    assert_string_equal(safe_fault_name(SAFE_F_COMMS), "comms");
    assert_string_equal(safe_fault_name(SAFE_F_DRIVER_STUCK), "driver_stuck");
    assert_int_equal(SAFE_F_DRIVER_STUCK, 1u << (SAFE_NUM_FAULTS - 1));
    assert_string_equal(safe_fault_name(1u << SAFE_NUM_FAULTS), "unknown");
    assert_string_equal(safe_fault_name(3u), "unknown");
}

static void test_disabled_is_damping(void **state)
{
    (void)state;
    rig r;
    rig_init(&r);
    r.in.velocity_rad_s = 2.0f;
    const safe_command out = rig_cycle(&r, 50.0f, false, false);
    assert_true(out.safe);
    assert_near(out.torque_nm, -P.kd_safe_nm_s_per_rad * 2.0, 1e-5);
    assert_near(out.kp_nm_per_rad, 0.0, 0.0);
    assert_near(out.kd_nm_s_per_rad, P.kd_safe_nm_s_per_rad, 0.0);
    r.in.velocity_rad_s = 14.0f; /* bounded damping torque */
    assert_near(rig_cycle(&r, 50.0f, false, false).torque_nm, -P.safe_torque_max_nm, 1e-5);
}

static void test_soft_start_and_rate_limit(void **state)
{
    (void)state;
    rig r;
    rig_init(&r);
    float prev = 0.0f;
    for (int i = 0; i < 600; i++) {
        const safe_command out = rig_cycle(&r, 100.0f, true, false);
        /* ramp: at most 100 N*m * t / 0.5 s, rate at most 20 N*m per cycle */
        assert_true(out.torque_nm <= 100.0f * (float)i * 0.001f / 0.5f + 1e-3f);
        assert_true(fabsf(out.torque_nm - prev) <= 20.0f + 1e-3f);
        prev = out.torque_nm;
    }
    assert_near(prev, 100.0, 1e-3);
    /* A step in the request is rate limited: 20 N*m per 1 ms cycle. */
    assert_near(rig_cycle(&r, -100.0f, true, false).torque_nm, 80.0, 1e-3);
    assert_near(rig_cycle(&r, -100.0f, true, false).torque_nm, 60.0, 1e-3);
}

static void test_clamp_to_limit(void **state)
{
    (void)state;
    rig r;
    rig_init(&r);
    rig_run_active(&r);
    safe_command out = {0};
    for (int i = 0; i < 50; i++)
        out = rig_cycle(&r, 5000.0f, true, false);
    assert_near(out.torque_nm, 110.0, 1e-4);
    for (int i = 0; i < 50; i++)
        out = rig_cycle(&r, -5000.0f, true, false);
    assert_near(out.torque_nm, -110.0, 1e-4);
    assert_true(r.st.clamps > 0);
    assert_int_equal(r.st.latched, 0);
}

/* What the output stage took off, by cause: the limit's excess, then what
 * the rate held back; nothing in a steady state or in the safe state. */
static void test_clip_amounts_say_why(void **state)
{
    (void)state;
    rig r;
    rig_init(&r);
    rig_run_active(&r);
    assert_near(r.st.clip_limit_nm, 0.0, 0.0);
    assert_near(r.st.clip_rate_nm, 0.0, 0.0);
    safe_command out = rig_cycle(&r, 150.0f, true, false); /* 60 -> 150: limit 110, rate 20 */
    assert_near(out.torque_nm, 80.0, 1e-4);
    assert_near(r.st.clip_limit_nm, 40.0, 1e-4);
    assert_near(r.st.clip_rate_nm, 30.0, 1e-4);
    for (int i = 0; i < 10; i++)
        out = rig_cycle(&r, 150.0f, true, false);
    assert_near(out.torque_nm, 110.0, 1e-4);
    assert_near(r.st.clip_limit_nm, 40.0, 1e-4);
    assert_near(r.st.clip_rate_nm, 0.0, 1e-4);
    out = rig_cycle(&r, 100.0f, true, false);
    assert_near(r.st.clip_limit_nm, 0.0, 0.0);
    assert_near(r.st.clip_rate_nm, 0.0, 1e-4);
    out = rig_cycle(&r, 100.0f, false, false); /* damping */
    assert_true(out.safe);
    assert_near(r.st.clip_limit_nm, 0.0, 0.0);
    assert_near(r.st.clip_rate_nm, 0.0, 0.0);
}

/* How to cause each fault, and within how many cycles the output must be safe.
 * The cause is injected every period_cycles cycles (0 or 1: every cycle). */
typedef struct {
    const char *name;
    uint32_t bit;
    int bound_cycles;
    void (*inject)(safe_input *in);
    int period_cycles;
} fault_case;

static void inj_stale_driver(safe_input *in)
{
    in->driver_age_cycles = 3;
}
static void inj_stale_load(safe_input *in)
{
    in->load_age_cycles = 6;
}
static void inj_nan_angle(safe_input *in)
{
    in->angle_rad = NAN;
}
static void inj_inf_velocity(safe_input *in)
{
    in->velocity_rad_s = -INFINITY;
}
static void inj_nan_load(safe_input *in)
{
    in->load_n = NAN;
}
static void inj_angle_range(safe_input *in)
{
    in->angle_rad = 0.6f;
}
static void inj_angle_below(safe_input *in)
{
    in->angle_rad = -0.6f;
}
static void inj_velocity(safe_input *in)
{
    in->velocity_rad_s = 20.0f;
}
static void inj_velocity_backwards(safe_input *in)
{
    in->velocity_rad_s = -20.0f;
}
static void inj_nan_temp(safe_input *in)
{
    in->temp_c = NAN;
}
static void inj_driver_error(safe_input *in)
{
    in->driver_error = true;
}
static void inj_overtemp(safe_input *in)
{
    in->temp_c = 95.0f;
}
static void inj_time_back(safe_input *in)
{
    in->t_us -= 5000u;
}
static void inj_time_jump(safe_input *in)
{
    in->t_us += 100000u;
}
/* The same time as the cycle before (the rig keeps it frozen while injecting). */
static void inj_time_still(safe_input *in)
{
    in->t_us -= 1000u;
}
static void inj_profile(safe_input *in)
{
    in->profile_valid = false;
}
static void inj_config(safe_input *in)
{
    in->config_valid = false;
}
static void inj_comms(safe_input *in)
{
    in->comms_fault = true;
}
/* The drive repeats one reply (the rig's angle and velocity stand still). */
static void inj_frozen_reply(safe_input *in)
{
    in->torque_meas_nm = 58.25f;
}
static void inj_nan_torque(safe_input *in)
{
    in->torque_meas_nm = NAN;
}
/* The reply's field at the end of its code range; the decoded values look fine. */
static void inj_velocity_saturated(safe_input *in)
{
    in->velocity_saturated = true;
}
static void inj_angle_saturated(safe_input *in)
{
    in->angle_saturated = true;
}
static void inj_torque_saturated(safe_input *in)
{
    in->torque_saturated = true;
    in->torque_meas_nm = -115.0f; /* at least that much: beyond the 110 N*m permitted */
}

static const fault_case faults[] = {
    {"stale driver", SAFE_F_STALE_DRIVER, 0, inj_stale_driver, 1},
    {"stale load", SAFE_F_STALE_LOAD, 0, inj_stale_load, 1},
    {"nan angle", SAFE_F_NONFINITE, 0, inj_nan_angle, 1},
    {"inf velocity", SAFE_F_NONFINITE, 0, inj_inf_velocity, 1},
    {"nan load", SAFE_F_NONFINITE, 0, inj_nan_load, 1},
    {"nan temperature", SAFE_F_NONFINITE, 0, inj_nan_temp, 1},
    {"angle out of range", SAFE_F_ANGLE, 1, inj_angle_range, 1},
    {"angle below the minimum", SAFE_F_ANGLE, 1, inj_angle_below, 1},
    {"velocity too high", SAFE_F_VELOCITY, 1, inj_velocity, 1},
    {"velocity too high backwards", SAFE_F_VELOCITY, 1, inj_velocity_backwards, 1},
    {"driver error", SAFE_F_DRIVER, 0, inj_driver_error, 1},
    {"over temperature", SAFE_F_OVERTEMP, 0, inj_overtemp, 1},
    {"time backwards", SAFE_F_TIME, 0, inj_time_back, 1},
    {"time jump", SAFE_F_TIME, 0, inj_time_jump, 1},
    {"time stands still", SAFE_F_TIME, 0, inj_time_still, 1},
    {"profile invalid", SAFE_F_PROFILE, 0, inj_profile, 1},
    {"config invalid", SAFE_F_CONFIG, 0, inj_config, 1},
    {"comms fault", SAFE_F_COMMS, 0, inj_comms, 1},
    /* intermittent: more than glitch_cycles (1) bad samples within glitch_window_cycles (16)
     * latch at the second bad sample */
    {"velocity bad every other cycle", SAFE_F_VELOCITY, 2, inj_velocity, 2},
    {"angle bad every other cycle", SAFE_F_ANGLE, 2, inj_angle_range, 2},
    {"velocity bad every 15th cycle", SAFE_F_VELOCITY, 15, inj_velocity, 15},
    {"nan measured torque", SAFE_F_NONFINITE, 0, inj_nan_torque, 1},
    /* saturated codes are excursions (like values out of range), torque beyond the limit at once */
    {"velocity code saturated", SAFE_F_VELOCITY, 1, inj_velocity_saturated, 1},
    {"velocity code saturated every other cycle", SAFE_F_VELOCITY, 2, inj_velocity_saturated, 2},
    {"angle code saturated", SAFE_F_ANGLE, 1, inj_angle_saturated, 1},
    {"torque saturated beyond the permitted torque", SAFE_F_DRIVER, 0, inj_torque_saturated, 1},
    /* 20 replies identical to the one before, under 60 N*m */
    {"driver replies frozen under torque", SAFE_F_DRIVER_STUCK, 20, inj_frozen_reply, 1},
};

/* Run one fault case from the steady active state; 0 if it behaves, else a message is printed. */
static int run_fault_case(const fault_case *f)
{
    rig r;
    rig_init(&r);
    rig_run_active(&r);
    r.in.velocity_rad_s = 1.0f; /* so the damping torque is visible */
    int safe_after = -1;
    bool reset_tried = false;
    for (int c = 0; c < 40; c++) {
        const safe_input saved = r.in;
        const bool injected = f->period_cycles <= 1 || c % f->period_cycles == 0;
        if (injected)
            f->inject(&r.in);
        /* once latched, a reset in a cycle with the cause present is refused (a time
         * jump is present in one cycle only: after the rig restores the time, the
         * next injection is no jump) */
        const bool reset =
            injected && safe_after >= 0 && !reset_tried && f->inject != inj_time_jump;
        const safe_command out = rig_cycle(&r, 60.0f, true, reset);
        if (reset) {
            reset_tried = true;
            if (!out.safe || (r.st.latched & f->bit) == 0) {
                print_error("%s: reset accepted with the cause present\n", f->name);
                return 1;
            }
        }
        /* keep the cause present; restore the rest (time keeps advancing, except
         * while it is to stand still) */
        const uint64_t t = r.in.t_us;
        r.in = saved;
        r.in.t_us =
            (f->inject == inj_time_back || f->inject == inj_time_jump) ? saved.t_us + 1000u : t;
        if (f->inject == inj_time_still)
            r.in.t_us = saved.t_us;
        if (out.safe && safe_after < 0) {
            safe_after = c;
            /* the safe state: damping on the last good velocity, never the last torque */
            assert_near(out.kd_nm_s_per_rad, P.kd_safe_nm_s_per_rad, 0.0);
            assert_near(out.kp_nm_per_rad, 0.0, 0.0);
            assert_true(fabsf(out.torque_nm) <= P.safe_torque_max_nm);
            assert_true(fabsf(out.torque_nm - 60.0f) > 1.0f);
        }
    }
    if (safe_after < 0 || safe_after > f->bound_cycles) {
        print_error("%s: safe after %d cycles, bound %d\n", f->name, safe_after, f->bound_cycles);
        return 1;
    }
    if ((r.st.latched & f->bit) == 0) {
        print_error("%s: bit %s not latched (mask 0x%x)\n", f->name, safe_fault_name(f->bit),
                    r.st.latched);
        return 1;
    }
    /* latched with the cause gone, until a reset in a cycle with no cause */
    if (r.in.t_us <= r.st.t_prev_us) /* after a time jump, time goes on from there */
        r.in.t_us = r.st.t_prev_us + 1000u;
    for (int c = 0; c < 40; c++)
        if (!rig_cycle(&r, 60.0f, true, false).safe) {
            print_error("%s: left the safe state without a reset\n", f->name);
            return 1;
        }
    rig_cycle(&r, 60.0f, true, true);
    if (r.st.latched != 0 || rig_cycle(&r, 60.0f, true, false).safe) {
        print_error("%s: reset with no cause present refused (mask 0x%x)\n", f->name, r.st.latched);
        return 1;
    }
    return 0;
}

static void test_each_fault_reaches_safe_state_within_bound(void **state)
{
    (void)state;
    int failed = 0;
    for (size_t k = 0; k < sizeof faults / sizeof faults[0]; k++)
        failed += run_fault_case(&faults[k]);
    assert_int_equal(failed, 0);
}

static void test_faults_latch_until_reset_when_clear(void **state)
{
    (void)state;
    rig r;
    rig_init(&r);
    rig_run_active(&r);
    r.in.driver_error = true;
    assert_true(rig_cycle(&r, 60.0f, true, false).safe);
    r.in.driver_error = false;
    for (int i = 0; i < 100; i++)
        assert_true(rig_cycle(&r, 60.0f, true, false).safe); /* sticky */
    r.in.temp_c = 99.0f;
    assert_true(rig_cycle(&r, 60.0f, true, true).safe); /* reset refused: a cause is present */
    assert_true(r.st.latched & SAFE_F_OVERTEMP);
    assert_int_equal(r.st.first_fault, SAFE_F_DRIVER);
    r.in.temp_c = 40.0f;
    rig_cycle(&r, 60.0f, true, true); /* reset accepted */
    assert_int_equal(r.st.latched, 0);
    /* after a reset the torque comes back through the soft start */
    const safe_command out = rig_cycle(&r, 60.0f, true, false);
    assert_false(out.safe);
    assert_true(out.torque_nm < 1.0f);
}

static void test_single_spike_tolerated(void **state)
{
    (void)state;
    rig r;
    rig_init(&r);
    rig_run_active(&r);
    r.in.angle_rad = 0.1f;
    rig_cycle(&r, 60.0f, true, false);
    r.in.angle_rad = 3.0f; /* one-cycle spike */
    safe_checked chk;
    safe_check(&r.st, &P, &L, &r.in, 0.001f, &chk);
    assert_int_equal(chk.causes, 0);
    assert_near(chk.angle_rad, 0.1, 1e-6); /* replaced by the last good value */
    assert_int_equal(r.st.glitches, 1);
    r.in.t_us += 1000u;
    r.in.angle_rad = 0.1f;
    assert_false(rig_cycle(&r, 60.0f, true, false).safe);
    assert_int_equal(r.st.latched, 0);
}

/* The window is exact: bad samples 16 cycles apart never share a 16-cycle
 * window and are each tolerated, for as long as they come; 15 apart latch. */
static void test_spikes_outside_the_window_tolerated(void **state)
{
    (void)state;
    for (int gap = 15; gap <= 16; gap++) {
        rig r;
        rig_init(&r);
        rig_run_active(&r);
        r.in.velocity_rad_s = 1.0f;
        bool safe = false;
        for (int c = 0; c < 50 * gap && !safe; c++) {
            r.in.velocity_rad_s = c % gap == 0 ? 40.0f : 1.0f;
            safe = rig_cycle(&r, 60.0f, true, false).safe;
        }
        if (gap == 16) {
            assert_false(safe);
            assert_int_equal(r.st.latched, 0);
            assert_int_equal(r.st.glitches, 50);
        } else {
            assert_true(safe);
            assert_int_equal(r.st.latched, SAFE_F_VELOCITY);
        }
    }
}

static void test_glitch_window_params_validated(void **state)
{
    (void)state;
    safe_params p = P;
    assert_true(safe_params_valid(&p));
    p.glitch_window_cycles = 0;
    assert_false(safe_params_valid(&p));
    p.glitch_window_cycles = SAFE_GLITCH_WINDOW_MAX + 1;
    assert_false(safe_params_valid(&p));
    p.glitch_window_cycles = SAFE_GLITCH_WINDOW_MAX;
    assert_true(safe_params_valid(&p));
    p.glitch_window_cycles = 1; /* nothing can be tolerated within one cycle... */
    assert_false(safe_params_valid(&p));
    p.glitch_cycles = 0; /* ...unless nothing is */
    assert_true(safe_params_valid(&p));
    p.glitch_window_cycles = 16;
    p.glitch_cycles = 3;
    assert_false(safe_params_valid(&p));
}

static void test_load_stuck_detected(void **state)
{
    (void)state;
    rig r;
    rig_init(&r);
    rig_run_active(&r);
    int safe_at = -1;
    for (int i = 0; i < 600 && safe_at < 0; i++) {
        safe_checked chk;
        r.in.load_n = 512.0f;
        safe_check(&r.st, &P, &L, &r.in, 0.001f, &chk);
        r.in.t_us += 1000u;
        if (chk.causes & SAFE_F_LOAD_STUCK)
            safe_at = i;
    }
    assert_int_equal(safe_at, 500);
}

/* Frozen replies count only under torque and only when fresh; a change restarts the count. */
static void test_driver_stuck_needs_torque_and_fresh_replies(void **state)
{
    (void)state;
    rig r;
    rig_init(&r);
    rig_run_active(&r);
    safe_checked chk;
    r.in.torque_meas_nm = 3.0f;
    r.in.torque_cmd_prev_nm = 4.9f; /* below driver_stuck_torque_nm */
    for (int i = 0; i < 100; i++) {
        r.in.load_n = 300.0f + (float)(i % 7);
        safe_check(&r.st, &P, &L, &r.in, 0.001f, &chk);
        r.in.t_us += 1000u;
        assert_int_equal(chk.causes, 0);
    }
    r.in.torque_cmd_prev_nm = -5.1f; /* the magnitude counts */
    int at = -1;
    for (int i = 0; i < 60 && at < 0; i++) {
        r.in.load_n = 300.0f + (float)(i % 7);
        /* every other cycle without a reply: held, neither counted nor cleared */
        r.in.driver_age_cycles = (uint16_t)(i % 2);
        safe_check(&r.st, &P, &L, &r.in, 0.001f, &chk);
        r.in.t_us += 1000u;
        if (chk.causes & SAFE_F_DRIVER_STUCK)
            at = i;
    }
    assert_int_equal(at, 2 * 20 - 2); /* the 20th fresh identical reply */
    /* one changed reply and the cause is gone */
    r.in.driver_age_cycles = 0;
    r.in.angle_rad += 1e-6f;
    safe_check(&r.st, &P, &L, &r.in, 0.001f, &chk);
    assert_int_equal(chk.causes & SAFE_F_DRIVER_STUCK, 0);
    assert_true(r.st.latched & SAFE_F_DRIVER_STUCK);
}

/* A torque reading saturated inside the permitted torque is the drive at its
 * own limit (a profile limit above what the drive can encode): no fault. */
static void test_torque_saturated_inside_the_limit_is_no_fault(void **state)
{
    (void)state;
    rig r;
    rig_init(&r);
    rig_run_active(&r);
    for (int i = 0; i < 50; i++) {
        r.in.torque_saturated = true;
        r.in.torque_meas_nm = 110.0f; /* min(profile 110, hardware 120) */
        safe_checked chk;
        safe_check(&r.st, &P, &L, &r.in, 0.001f, &chk);
        r.in.t_us += 1000u;
        r.in.load_n += i % 2 ? 1.0f : -1.0f;
        assert_int_equal(chk.causes, 0);
    }
}

/* A negative gain (no valid profile has one) is refused at once. */
static void test_negative_gain_request_latches(void **state)
{
    (void)state;
    for (int k = 0; k < 2; k++) {
        rig r;
        rig_init(&r);
        rig_run_active(&r);
        const safe_command req = {.torque_nm = 10.0f,
                                  .kp_nm_per_rad = k == 0 ? -5.0f : 20.0f,
                                  .kd_nm_s_per_rad = k == 1 ? -60.0f : 1.0f};
        const safe_command out = rig_cycle_req(&r, &L, &req, true, false);
        assert_true(out.safe);
        assert_true(r.st.latched & SAFE_F_PROFILE);
        assert_true(out.kd_nm_s_per_rad > 0.0f && out.kp_nm_per_rad == 0.0f);
    }
}

static void test_nonfinite_request_latches(void **state)
{
    (void)state;
    rig r;
    rig_init(&r);
    rig_run_active(&r);
    const safe_command out = rig_cycle(&r, NAN, true, false);
    assert_true(out.safe);
    assert_true(r.st.latched & SAFE_F_NONFINITE);
}

static void test_invalid_params_still_finite_and_damped(void **state)
{
    (void)state;
    safe_params bad = P;
    bad.kd_safe_nm_s_per_rad = NAN;
    bad.hw_torque_max_nm = -1.0f;
    safe_state st;
    safe_init(&st);
    safe_input in = {.t_us = 1000, .profile_valid = true, .config_valid = true, .temp_c = 20};
    safe_checked chk;
    safe_check(&st, &bad, &L, &in, 0.001f, &chk);
    assert_true(chk.causes & SAFE_F_CONFIG);
    safe_request(&st, &in, &chk, true, false);
    const safe_command req = {.torque_nm = 50.0f};
    safe_command out;
    safe_output(&st, &bad, &L, &chk, &req, &out);
    assert_true(out.safe);
    assert_near(out.torque_nm, 0.0, 0.0);
    assert_true(out.kd_nm_s_per_rad > 0.0f);
}

/* Thousands of random input vectors: whatever arrives, the output is finite and within limits. */
static void test_random_inputs_never_escape_limits(void **state)
{
    (void)state;
    test_rng rng = {0xC0FFEEu};
    static const float specials[] = {NAN, INFINITY, -INFINITY, 1e30f, -1e30f, 0.0f, -0.0f, 1e-40f};
    const int n_specials = (int)(sizeof specials / sizeof specials[0]);
    rig r;
    rig_init(&r);
    for (int i = 0; i < 200000; i++) {
        if (i % 5000 == 0)
            rig_init(&r);
        const uint64_t kind = rng_next(&rng) % 16;
        r.in.angle_rad =
            kind == 0 ? specials[rng_next(&rng) % n_specials] : (float)rng_uniform(&rng, -0.6, 0.5);
        r.in.velocity_rad_s =
            kind == 1 ? specials[rng_next(&rng) % n_specials] : (float)rng_uniform(&rng, -16, 16);
        r.in.temp_c =
            kind == 2 ? specials[rng_next(&rng) % n_specials] : (float)rng_uniform(&rng, 20, 91);
        r.in.driver_age_cycles = (uint16_t)(rng_next(&rng) % 4);
        r.in.load_age_cycles = (uint16_t)(rng_next(&rng) % 7);
        r.in.driver_error = (rng_next(&rng) % 200) == 0;
        r.in.comms_fault = (rng_next(&rng) % 300) == 0;
        if (rng_next(&rng) % 500 == 0)
            r.in.t_us -= 2000u;
        const float req =
            kind == 3 ? specials[rng_next(&rng) % n_specials] : (float)rng_uniform(&rng, -500, 500);
        const bool reset = (rng_next(&rng) % 50) == 0;
        const safe_command out = rig_cycle(&r, req, true, reset); /* asserts the bounds */
        if (r.st.latched)
            assert_true(out.safe && fabsf(out.torque_nm) <= P.safe_torque_max_nm);
    }
}

/* Every supervisor parameter out of its range makes the set invalid (the
 * supervisor then latches SAFE_F_CONFIG and damps with a fallback kd). */
static void test_params_out_of_range_refused(void **state)
{
    (void)state;
    static const struct {
        const char *name;
        size_t off;
        float value;
    } cases[] = {
        {"hw torque 0", offsetof(safe_params, hw_torque_max_nm), 0.0f},
        {"hw torque nan", offsetof(safe_params, hw_torque_max_nm), NAN},
        {"velocity limit 0", offsetof(safe_params, velocity_max_rad_s), 0.0f},
        {"velocity limit inf", offsetof(safe_params, velocity_max_rad_s), INFINITY},
        {"temperature limit nan", offsetof(safe_params, temp_max_c), NAN},
        {"safe kd 0", offsetof(safe_params, kd_safe_nm_s_per_rad), 0.0f},
        {"safe kd negative", offsetof(safe_params, kd_safe_nm_s_per_rad), -4.0f},
        {"safe torque 0", offsetof(safe_params, safe_torque_max_nm), 0.0f},
        {"safe torque negative", offsetof(safe_params, safe_torque_max_nm), -40.0f},
        {"safe torque nan", offsetof(safe_params, safe_torque_max_nm), NAN},
        {"soft start negative", offsetof(safe_params, soft_start_s), -0.1f},
        {"soft start nan", offsetof(safe_params, soft_start_s), NAN},
        {"max dt 0", offsetof(safe_params, max_dt_s), 0.0f},
        {"stuck torque negative", offsetof(safe_params, driver_stuck_torque_nm), -1.0f},
        {"stuck torque nan", offsetof(safe_params, driver_stuck_torque_nm), NAN},
    };
    assert_true(safe_params_valid(&P));
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        safe_params p = P;
        memcpy((char *)&p + cases[i].off, &cases[i].value, sizeof(float));
        if (safe_params_valid(&p))
            fail_msg("%s: accepted", cases[i].name);
    }
    safe_params p = P;
    p.soft_start_s = 0.0f; /* no soft start is allowed */
    assert_true(safe_params_valid(&p));
}

/* Profile limits: finite, positive, an angle range that is not empty, and a
 * torque limit at most the hardware's (which is allowed). */
static void test_limits_out_of_range_refused(void **state)
{
    (void)state;
    static const struct {
        const char *name;
        safe_limits l;
    } cases[] = {
        {"torque 0", {0.0f, 20000.0f, -0.5f, 0.4f}},
        {"torque above the hardware", {120.5f, 20000.0f, -0.5f, 0.4f}},
        {"torque nan", {NAN, 20000.0f, -0.5f, 0.4f}},
        {"rate 0", {110.0f, 0.0f, -0.5f, 0.4f}},
        {"rate inf", {110.0f, INFINITY, -0.5f, 0.4f}},
        {"angle min nan", {110.0f, 20000.0f, NAN, 0.4f}},
        {"angle max nan", {110.0f, 20000.0f, -0.5f, NAN}},
        {"empty angle range", {110.0f, 20000.0f, 0.4f, 0.4f}},
        {"inverted angle range", {110.0f, 20000.0f, 0.4f, -0.5f}},
    };
    assert_true(safe_limits_valid(&L, P.hw_torque_max_nm));
    const safe_limits at_hw = {P.hw_torque_max_nm, 20000.0f, -0.5f, 0.4f};
    assert_true(safe_limits_valid(&at_hw, P.hw_torque_max_nm));
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++)
        if (safe_limits_valid(&cases[i].l, P.hw_torque_max_nm))
            fail_msg("%s: accepted", cases[i].name);
}

/* An accepted reset always goes through the soft start again, even when
 * nothing was latched: the torque falls at the rate limit (20 N*m per
 * cycle) to the start of the ramp, then ramps up again. */
static void test_reset_restarts_the_soft_start(void **state)
{
    (void)state;
    rig r;
    rig_init(&r);
    rig_run_active(&r);
    assert_near(rig_cycle(&r, 60.0f, true, true).torque_nm, 40.0, 1e-3);
    assert_near(rig_cycle(&r, 60.0f, true, false).torque_nm, 20.0, 1e-3);
    const safe_command out = rig_cycle(&r, 60.0f, true, false);
    assert_false(out.safe);
    assert_true(out.torque_nm < 1.0f);
    safe_command later = out;
    for (int i = 0; i < 600; i++)
        later = rig_cycle(&r, 60.0f, true, false);
    assert_near(later.torque_nm, 60.0, 1e-4);
}

/* While a fault is latched an enable request does not enable: the request
 * itself leaves the supervisor disabled (not only the output stage after
 * it), until a reset. */
static void test_enable_refused_while_latched(void **state)
{
    (void)state;
    rig r;
    rig_init(&r);
    rig_run_active(&r);
    r.in.driver_error = true;
    rig_cycle(&r, 60.0f, true, false);
    r.in.driver_error = false;
    for (int i = 0; i < 20; i++) {
        safe_checked chk;
        safe_check(&r.st, &P, &L, &r.in, 0.001f, &chk);
        assert_int_equal(chk.causes, 0);
        safe_request(&r.st, &r.in, &chk, true, false);
        assert_false(r.st.enabled);
        const safe_command req = {.torque_nm = 60.0f};
        safe_command out;
        safe_output(&r.st, &P, &L, &chk, &req, &out);
        assert_true(out.safe);
        r.in.t_us += 1000u;
        r.in.load_n += i % 2 ? 1.0f : -1.0f;
    }
    rig_cycle(&r, 60.0f, true, true);
    assert_int_equal(r.st.latched, 0);
    assert_true(r.st.enabled);
}

/* The latch alone makes the output safe: a caller that enables once and
 * then only checks and outputs each cycle gets the safe state in the cycle
 * a fault latches, and keeps it after the cause is gone. */
static void test_latched_fault_is_safe_without_a_new_request(void **state)
{
    (void)state;
    rig r;
    rig_init(&r);
    rig_run_active(&r);
    const safe_command req = {.torque_nm = 60.0f};
    for (int c = 0; c < 30; c++) {
        r.in.driver_error = c == 10;
        safe_checked chk;
        safe_check(&r.st, &P, &L, &r.in, 0.001f, &chk);
        safe_command out;
        safe_output(&r.st, &P, &L, &chk, &req, &out);
        r.in.t_us += 1000u;
        r.in.load_n += c % 2 ? 1.0f : -1.0f;
        if (c < 10) {
            assert_false(out.safe);
            assert_near(out.torque_nm, 60.0, 1e-4);
        } else {
            assert_true(out.safe);
            assert_near(out.kd_nm_s_per_rad, P.kd_safe_nm_s_per_rad, 0.0);
        }
    }
}

/* A lower torque limit (a profile swapped at a heel strike) holds from its
 * first cycle: the rate limit never keeps the torque above it. */
static void test_lower_torque_limit_holds_at_once(void **state)
{
    (void)state;
    rig r;
    rig_init(&r);
    rig_run_active(&r);
    const safe_command req = {.torque_nm = 100.0f};
    for (int i = 0; i < 20; i++)
        rig_cycle_req(&r, &L, &req, true, false);
    safe_limits low = L;
    low.torque_max_nm = 50.0f;
    low.torque_rate_nm_per_s = 1000.0f;                                  /* 1 N*m per cycle */
    const safe_command out = rig_cycle_req(&r, &low, &req, true, false); /* asserts |tau| <= 50 */
    assert_false(out.safe);
    assert_near(out.torque_nm, 50.0, 1e-4);
    assert_int_equal(r.st.latched, 0);
}

/* The output stage keeps its own promise: never above the hardware limit,
 * whatever limits it is handed. */
static void test_output_never_above_the_hardware_limit(void **state)
{
    (void)state;
    rig r;
    rig_init(&r);
    rig_run_active(&r);
    const safe_limits above_hw = {500.0f, 1e6f, -0.5f, 0.4f};
    const safe_command req = {.torque_nm = 5000.0f};
    for (int i = 0; i < 20; i++) {
        safe_checked chk;
        safe_check(&r.st, &P, &L, &r.in, 0.001f, &chk);
        safe_request(&r.st, &r.in, &chk, true, false);
        safe_command out;
        safe_output(&r.st, &P, &above_hw, &chk, &req, &out);
        r.in.t_us += 1000u;
        r.in.load_n += i % 2 ? 1.0f : -1.0f;
        assert_true(out.torque_nm <= P.hw_torque_max_nm);
    }
}

/* During the soft start the limit is ramped too: a request far above the
 * limit still reaches it only at the end of the ramp. */
static void test_soft_start_ramps_a_request_above_the_limit(void **state)
{
    (void)state;
    rig r;
    rig_init(&r);
    for (int i = 0; i < 600; i++) {
        const safe_command out = rig_cycle(&r, 5000.0f, true, false);
        assert_true(out.torque_nm <= 110.0f * (float)i * 0.001f / 0.5f + 1e-3f);
    }
}

/* Gains so large that the PD split overflows are refused: the safe state and
 * SAFE_F_NONFINITE, never an infinite feed-forward torque to the driver. */
static void test_overflowing_pd_split_is_refused(void **state)
{
    (void)state;
    rig r;
    rig_init(&r);
    rig_run_active(&r);
    const safe_command req = {.torque_nm = 60.0f, .kp_nm_per_rad = 1e38f, .theta_ref_rad = 10.0f};
    r.in.angle_rad = -0.4f;
    const safe_command out = rig_cycle_req(&r, &L, &req, true, false);
    assert_true(out.safe);
    assert_true(r.st.latched & SAFE_F_NONFINITE);
}

/* A non-finite angle or velocity is SAFE_F_NONFINITE and nothing else while
 * it lasts (its excursion bit is dropped); the last good value is used. */
static void test_nonfinite_sample_is_only_a_nonfinite_fault(void **state)
{
    (void)state;
    for (int k = 0; k < 2; k++) {
        rig r;
        rig_init(&r);
        rig_run_active(&r);
        r.in.angle_rad = 0.1f;
        r.in.velocity_rad_s = 0.5f;
        rig_cycle(&r, 60.0f, true, false);
        for (int i = 0; i < 5; i++) {
            if (k == 0)
                r.in.angle_rad = NAN;
            else
                r.in.velocity_rad_s = NAN;
            safe_checked chk;
            safe_check(&r.st, &P, &L, &r.in, 0.001f, &chk);
            r.in.t_us += 1000u;
            r.in.load_n += i % 2 ? 1.0f : -1.0f;
            assert_int_equal(chk.causes, SAFE_F_NONFINITE);
            assert_near(chk.angle_rad, 0.1f, 0.0);
            assert_near(chk.velocity_rad_s, 0.5f, 0.0);
        }
        assert_int_equal(r.st.latched, SAFE_F_NONFINITE);
    }
}

int main(void)
{
    load_params();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_names),
        cmocka_unit_test(test_disabled_is_damping),
        cmocka_unit_test(test_soft_start_and_rate_limit),
        cmocka_unit_test(test_clamp_to_limit),
        cmocka_unit_test(test_clip_amounts_say_why),
        cmocka_unit_test(test_each_fault_reaches_safe_state_within_bound),
        cmocka_unit_test(test_faults_latch_until_reset_when_clear),
        cmocka_unit_test(test_single_spike_tolerated),
        cmocka_unit_test(test_spikes_outside_the_window_tolerated),
        cmocka_unit_test(test_glitch_window_params_validated),
        cmocka_unit_test(test_load_stuck_detected),
        cmocka_unit_test(test_driver_stuck_needs_torque_and_fresh_replies),
        cmocka_unit_test(test_torque_saturated_inside_the_limit_is_no_fault),
        cmocka_unit_test(test_nonfinite_request_latches),
        cmocka_unit_test(test_negative_gain_request_latches),
        cmocka_unit_test(test_invalid_params_still_finite_and_damped),
        cmocka_unit_test(test_random_inputs_never_escape_limits),
        cmocka_unit_test(test_params_out_of_range_refused),
        cmocka_unit_test(test_limits_out_of_range_refused),
        cmocka_unit_test(test_reset_restarts_the_soft_start),
        cmocka_unit_test(test_enable_refused_while_latched),
        cmocka_unit_test(test_latched_fault_is_safe_without_a_new_request),
        cmocka_unit_test(test_lower_torque_limit_holds_at_once),
        cmocka_unit_test(test_output_never_above_the_hardware_limit),
        cmocka_unit_test(test_soft_start_ramps_a_request_above_the_limit),
        cmocka_unit_test(test_overflowing_pd_split_is_refused),
        cmocka_unit_test(test_nonfinite_sample_is_only_a_nonfinite_fault),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
