/* SPDX-License-Identifier: Apache-2.0 */
/* The firmware tick (firmware/fw.c) with its real MIT driver on the
 * loopback bus, the host listening to every ID (as on a unix: link, which
 * has no kernel filter). A scripted drive answers each command with a reply
 * frame; the joint, the load cell and neighbours on the bus are scripted
 * too. Sensor failures that only show in the replies must reach the safe
 * state within the bound of control/safety.h. */
#include <string.h>

#include "firmware/fw.h"
#include "hal/can_loopback.h"
#include "hal/motor_cia402.h"
#include "hal/motor_mit.h"
#include "tests/control/fixtures.h"
#include "tests/test_util.h"

#define RATIO        8.0f
#define DRIVE_ID     1u
#define REPLY_ID     0x000u
#define NEIGHBOUR_ID 0x002u
#define PERIOD_US    1000u

typedef enum { DRIVE_LIVE, DRIVE_FROZEN, DRIVE_SILENT } drive_mode;

typedef struct {
    canlb_bus bus;
    canlb_node *host;  /* the firmware's port: accepts every ID */
    canlb_node *field; /* the drive, its neighbours and the load-cell ADC */
    mit_driver mit;
    fw_state fw;
    prof_profile prof;
    uint64_t t_us;
    test_rng rng;
    drive_mode mode;
    bool moving;                /* the joint swings; false: it stands still */
    float torque_noise_nm;      /* drive side: the current estimate's noise */
    float velocity_drive_rad_s; /* the velocity the drive reports; NAN: from the joint */
    float torque_reply_nm;      /* the torque the drive reports; NAN: what it produces */
    float angle_drive_rad;      /* the position the drive reports; NAN: from the joint */
    bool neighbour;             /* a node on NEIGHBOUR_ID sends the drive's payload each cycle */
    float tau_drive_nm;         /* what the drive produces (drive side), from the last command */
    can_frame last_reply;
    mit_command last_cmd;
} rig;

/* One rig at a time (static: a failed test leaks nothing). */
static rig *rig_new(void)
{
    static rig storage;
    rig *r = &storage;
    memset(r, 0, sizeof *r);
    canlb_init(&r->bus, 7);
    r->host = canlb_add_node(&r->bus, NULL, 0);
    r->field = canlb_add_node(&r->bus, NULL, 0);
    const motor_transmission tx = {RATIO, 1.0f, 0.0f};
    mit_driver_init(&r->mit, mit_model_ranges(MIT_AK80_9), DRIVE_ID, REPLY_ID, &tx);
    fw_config cfg;
    fw_default_config(&cfg, 1000.0f);
    r->prof = fixture_profile();
    fw_init(&r->fw, &cfg, &r->mit.base, &r->host->port, &r->prof);
    r->t_us = 1000000u;
    r->rng.s = 42;
    r->mode = DRIVE_LIVE;
    r->moving = true;
    r->torque_noise_nm = 0.03f; /* about 3 LSB of the 12-bit torque field */
    r->velocity_drive_rad_s = NAN;
    r->torque_reply_nm = NAN;
    r->angle_drive_rad = NAN;
    return r;
}

/* The joint: a slow swing about 0.1 rad (stand PD then commands about -15 N*m). */
static void joint_at(const rig *r, float *angle_rad, float *velocity_rad_s)
{
    const float w = 2.0f * 3.14159265f * 0.5f, t = (float)(r->t_us * 1e-6);
    *angle_rad = r->moving ? 0.1f + 0.02f * sinf(w * t) : 0.1f;
    *velocity_rad_s = r->moving ? 0.02f * w * cosf(w * t) : 0.0f;
}

static void drive_reads_commands(rig *r)
{
    can_frame f;
    while (can_recv(&r->field->port, &f, 0) == CAN_OK) {
        mit_command c;
        if (f.id == DRIVE_ID && mit_decode_command(&r->mit.ranges, f.data, f.len, &c)) {
            float q, w;
            joint_at(r, &q, &w);
            r->last_cmd = c;
            r->tau_drive_nm =
                c.kp * (c.p_des_rad - RATIO * q) + c.kd * (c.v_des_rad_s - RATIO * w) + c.t_ff_nm;
        }
    }
}

static void field_sends(rig *r)
{
    float q, w;
    joint_at(r, &q, &w);
    const float v = isnan(r->velocity_drive_rad_s) ? RATIO * w : r->velocity_drive_rad_s;
    const double noise = (double)r->torque_noise_nm;
    const float t = r->tau_drive_nm + (float)rng_uniform(&r->rng, -noise, noise);
    const float zero = r->mit.base.tx.zero_rad;
    const mit_reply rep = {.id = DRIVE_ID,
                           .p_rad =
                               isnan(r->angle_drive_rad) ? zero + RATIO * q : r->angle_drive_rad,
                           .v_rad_s = v,
                           .t_nm = isnan(r->torque_reply_nm) ? t : r->torque_reply_nm,
                           .temp_c = 40.0f};
    can_frame f = {.id = REPLY_ID, .len = 8, .t_us = r->t_us};
    mit_encode_reply(&r->mit.ranges, &rep, f.data);
    if (r->mode == DRIVE_LIVE)
        r->last_reply = f;
    if (r->mode != DRIVE_SILENT)
        can_send(&r->field->port, &r->last_reply);
    if (r->neighbour) {
        f.id = NEIGHBOUR_ID; /* the drive's payload, byte 0 = its ID, on another arbitration ID */
        can_send(&r->field->port, &f);
    }
    can_frame lf;
    loadcell_encode(&r->fw.cfg.loadcell, 700.0f + (float)rng_uniform(&r->rng, -5, 5), r->t_us, &lf);
    can_send(&r->field->port, &lf);
}

static void tick(rig *r)
{
    r->t_us += PERIOD_US;
    canlb_tick(&r->bus, r->t_us);
    drive_reads_commands(r);
    field_sends(r);
    fw_tick(&r->fw, r->t_us);
}

/* Start, calibrate, activate and run past the soft start. */
static void run_active(rig *r)
{
    fw_request_mode(&r->fw, FW_REQ_START);
    for (int i = 0; i < 100 && r->fw.mode != FW_STANDBY; i++)
        tick(r);
    assert_int_equal(r->fw.mode, FW_STANDBY);
    fw_request_mode(&r->fw, FW_REQ_ACTIVATE);
    for (int i = 0; i < 700; i++)
        tick(r);
    assert_int_equal(r->fw.mode, FW_ACTIVE);
    assert_int_equal(r->fw.out.faults, 0);
    assert_true(fabsf(r->fw.out.cmd.torque_nm) > 10.0f); /* the stand PD holds the joint */
}

/* Tick until FAULT (at most max_cycles); the cycle count, or -1. */
static int cycles_to_fault(rig *r, int max_cycles)
{
    for (int c = 0; c < max_cycles; c++) {
        tick(r);
        if (r->fw.mode == FW_FAULT)
            return c;
    }
    return -1;
}

/* The frame on the bus after a fault is the drive's own damping: kp = 0,
 * kd = kd_safe at the joint, no feed-forward torque; never the last torque. */
static void assert_damping_sent(rig *r)
{
    tick(r);
    drive_reads_commands(r);
    assert_true(r->fw.out.cmd.safe);
    const mit_ranges *g = &r->mit.ranges;
    const float kd_lsb = (g->kd_max - g->kd_min) / 4095.0f,
                t_lsb = (g->t_max_nm - g->t_min_nm) / 4095.0f;
    assert_near(r->last_cmd.kp, 0.0, 0.0);
    assert_near(r->last_cmd.kd, r->fw.cfg.ctl.safety.kd_safe_nm_s_per_rad / (RATIO * RATIO),
                kd_lsb);
    assert_near(r->last_cmd.t_ff_nm, 0.0, t_lsb);
}

/* The fault stays latched with the cause gone, and a reset clears it. */
static void assert_latched_until_reset(rig *r, uint32_t bit)
{
    r->mode = DRIVE_LIVE;
    r->neighbour = false;
    r->velocity_drive_rad_s = NAN;
    r->torque_reply_nm = NAN;
    r->angle_drive_rad = NAN;
    for (int i = 0; i < 100; i++) {
        tick(r);
        assert_int_equal(r->fw.mode, FW_FAULT);
        assert_true(r->fw.out.faults & bit);
    }
    fw_request_mode(&r->fw, FW_REQ_RESET);
    tick(r);
    assert_int_equal(r->fw.mode, FW_STANDBY);
    assert_int_equal(r->fw.out.faults, 0);
}

static void test_live_drive_runs_without_faults(void **state)
{
    (void)state;
    rig *r = rig_new();
    run_active(r);
    for (int i = 0; i < 3000; i++)
        tick(r);
    assert_int_equal(r->fw.mode, FW_ACTIVE);
    assert_int_equal(r->fw.out.faults, 0);
}

/* A real encoder at rest repeats its position and the velocity reads 0, but
 * the torque estimate under a commanded torque is noisy: not a stuck drive. */
static void test_standstill_under_torque_is_not_stuck(void **state)
{
    (void)state;
    rig *r = rig_new();
    r->moving = false;
    run_active(r);
    for (int i = 0; i < 5000; i++)
        tick(r);
    assert_int_equal(r->fw.mode, FW_ACTIVE);
    assert_int_equal(r->fw.out.faults, 0);
}

/* The drive keeps answering, but every reply is the same frame (a hung drive
 * whose CAN controller repeats its last message) while torque is commanded. */
static void test_frozen_replies_under_torque_latch_driver_stuck(void **state)
{
    (void)state;
    rig *r = rig_new();
    run_active(r);
    r->mode = DRIVE_FROZEN;
    const uint16_t k = r->fw.cfg.ctl.safety.driver_stuck_replies;
    const int c = cycles_to_fault(r, 500);
    if (c < 0 || c > k)
        fail_msg("frozen replies: FAULT after %d cycles, bound %u", c, k);
    assert_true(r->fw.out.faults & SAFE_F_DRIVER_STUCK);
    assert_damping_sent(r);
    assert_latched_until_reset(r, SAFE_F_DRIVER_STUCK);
}

/* The drive reports the top code of its velocity field: the joint moves at
 * least v_max / ratio, whatever the decoded value says. */
static void test_saturated_velocity_code_latches(void **state)
{
    (void)state;
    rig *r = rig_new();
    run_active(r);
    r->velocity_drive_rad_s = 80.0f; /* beyond +-50 rad/s: encoded as 4095 */
    const uint16_t n = r->fw.cfg.ctl.safety.glitch_cycles;
    const int c = cycles_to_fault(r, 100);
    if (c < 0 || c > n)
        fail_msg("saturated velocity: FAULT after %d cycles, bound %u", c, n);
    assert_true(r->fw.out.faults & SAFE_F_VELOCITY);
    assert_damping_sent(r);
    assert_latched_until_reset(r, SAFE_F_VELOCITY);
}

/* Defence in depth: even with a velocity limit the drive cannot report (a
 * caller that skipped fw_config_check), a saturated velocity latches. */
static void test_saturated_velocity_latches_above_an_unreachable_limit(void **state)
{
    (void)state;
    rig *r = rig_new();
    r->fw.cfg.ctl.safety.velocity_max_rad_s = 15.0f; /* the old default: never reached */
    run_active(r);
    r->velocity_drive_rad_s = 200.0f; /* 25 rad/s at the joint; decoded as 6.25 */
    const int c = cycles_to_fault(r, 100);
    if (c < 0 || c > r->fw.cfg.ctl.safety.glitch_cycles)
        fail_msg("saturated velocity above an unreachable limit: FAULT after %d cycles", c);
    assert_true(r->fw.out.faults & SAFE_F_VELOCITY);
    assert_damping_sent(r);
}

/* With the joint zero far from the drive's, the end of the position field
 * decodes inside the profile's angle limits: only the saturation says the
 * joint is beyond. */
static void test_saturated_angle_latches_inside_the_limits(void **state)
{
    (void)state;
    rig *r = rig_new();
    r->mit.base.tx.zero_rad = 11.0f; /* the top code, 12.5 rad, is 0.1875 rad at the joint */
    run_active(r);
    r->angle_drive_rad = 13.0f;
    const int c = cycles_to_fault(r, 100);
    if (c < 0 || c > r->fw.cfg.ctl.safety.glitch_cycles)
        fail_msg("saturated angle: FAULT after %d cycles", c);
    assert_true(r->fw.out.faults & SAFE_F_ANGLE);
    assert_true(r->fw.joint.angle_rad < r->prof.limits.angle_max_rad);
    assert_damping_sent(r);
    assert_latched_until_reset(r, SAFE_F_ANGLE);
}

/* The drive reports the end code of its torque field, 18 N*m = 144 N*m at the
 * joint, beyond the profile's 130 N*m: torque no command of ours explains. */
static void test_saturated_torque_beyond_the_limit_latches(void **state)
{
    (void)state;
    rig *r = rig_new();
    run_active(r);
    r->torque_reply_nm = -25.0f; /* encoded as code 0: -18 N*m */
    const int c = cycles_to_fault(r, 100);
    if (c != 0)
        fail_msg("saturated torque: FAULT after %d cycles, bound 0", c);
    assert_true(r->fw.out.faults & SAFE_F_DRIVER);
    assert_damping_sent(r);
    assert_latched_until_reset(r, SAFE_F_DRIVER);
}

/* The drive goes silent while a neighbour keeps sending the drive's payload
 * (byte 0 = the drive's ID) on another arbitration ID: the driver state must
 * age and the firmware fault stale_driver within max_driver_age_cycles + 1. */
static void test_foreign_id_does_not_refresh_the_driver(void **state)
{
    (void)state;
    rig *r = rig_new();
    r->neighbour = true;
    run_active(r);
    r->mode = DRIVE_SILENT;
    const int bound = r->fw.cfg.ctl.safety.max_driver_age_cycles;
    const int c = cycles_to_fault(r, 100);
    if (c < 0 || c > bound)
        fail_msg("silent drive, chatty neighbour: FAULT after %d cycles, bound %d", c, bound);
    assert_true(r->fw.out.faults & SAFE_F_STALE_DRIVER);
    assert_true(r->fw.driver_age > r->fw.cfg.ctl.safety.max_driver_age_cycles);
    assert_true(r->mit.foreign_ids > 0);
    assert_damping_sent(r);
    assert_latched_until_reset(r, SAFE_F_STALE_DRIVER);
}

/* The velocity limit must be strictly inside what the drive can report at
 * the joint, or the velocity check could never trigger: refused before the
 * first tick, with the numbers in the message. */
static void test_config_check_refuses_an_unreachable_velocity_limit(void **state)
{
    (void)state;
    fw_config cfg;
    fw_default_config(&cfg, 1000.0f);
    char err[300];
    static const struct {
        mit_model model;
        float ratio, limit_rad_s;
        bool ok;
    } cases[] = {
        {MIT_AK80_9, 8.0f, 6.0f, true},   /* the defaults: 6 < 50 / 8 = 6.25 */
        {MIT_AK80_9, 8.0f, 6.25f, false}, /* not strictly inside */
        {MIT_AK80_9, 8.0f, 15.0f, false}, /* the old default */
        {MIT_AK80_9, 9.0f, 6.0f, false},  /* 5.56 rad/s */
        {MIT_AK80_64, 1.0f, 6.0f, true},  /* +-8 rad/s */
        {MIT_AK80_64, 2.0f, 6.0f, false}, /* 4 rad/s */
        {MIT_AK80_6, 12.0f, 6.0f, true},  /* 76 / 12 = 6.33 */
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        mit_driver d;
        const motor_transmission tx = {cases[i].ratio, 1.0f, 0.0f};
        mit_driver_init(&d, mit_model_ranges(cases[i].model), 1, 0x000, &tx);
        cfg.ctl.safety.velocity_max_rad_s = cases[i].limit_rad_s;
        const bool ok = fw_config_check(&cfg, &d.base, err, sizeof err);
        if (ok != cases[i].ok)
            fail_msg("%s, ratio %g, limit %g: %s (%s)", mit_model_name(cases[i].model),
                     (double)cases[i].ratio, (double)cases[i].limit_rad_s,
                     ok ? "accepted" : "refused", ok ? "" : err);
        if (!ok)
            assert_non_null(strstr(err, "is not inside what the drive can report"));
    }
    /* CiA 402: 32-bit velocity in 0.1 rpm at the motor, behind 100:1 */
    fw_default_config(&cfg, 1000.0f);
    const cia402_config c4 = {.node = 1,
                              .host_node = 0x7F,
                              .rated_torque_nm = 1.5f,
                              .max_torque_pm = 1000,
                              .counts_per_rad = 2607.6f,
                              .velocity_units_per_rad_s = 95.49f,
                              .heartbeat_period_us = 100000,
                              .heartbeat_timeout_us = 300000};
    cia402_driver cd;
    const motor_transmission tx100 = {100.0f, 1.0f, 0.0f};
    cia402_driver_init(&cd, &c4, &tx100);
    assert_true(fw_config_check(&cfg, &cd.base, err, sizeof err));
    /* and the rest of the supervisor's parameters and the transmission */
    cfg.ctl.safety.glitch_window_cycles = 0;
    assert_false(fw_config_check(&cfg, &cd.base, err, sizeof err));
    fw_default_config(&cfg, 1000.0f);
    cd.base.tx.ratio = 0.0f;
    assert_false(fw_config_check(&cfg, &cd.base, err, sizeof err));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_live_drive_runs_without_faults),
        cmocka_unit_test(test_standstill_under_torque_is_not_stuck),
        cmocka_unit_test(test_frozen_replies_under_torque_latch_driver_stuck),
        cmocka_unit_test(test_saturated_velocity_code_latches),
        cmocka_unit_test(test_saturated_velocity_latches_above_an_unreachable_limit),
        cmocka_unit_test(test_saturated_angle_latches_inside_the_limits),
        cmocka_unit_test(test_saturated_torque_beyond_the_limit_latches),
        cmocka_unit_test(test_foreign_id_does_not_refresh_the_driver),
        cmocka_unit_test(test_config_check_refuses_an_unreachable_velocity_limit),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
