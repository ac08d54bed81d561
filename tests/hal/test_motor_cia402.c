/* SPDX-License-Identifier: Apache-2.0 */
#include <string.h>

#include "hal/motor_cia402.h"
#include "tests/test_util.h"

static void test_statusword_table(void **state)
{
    (void)state;
    static const struct {
        uint16_t sw;
        cia402_state want;
    } cases[] = {
        {0x0000, CIA402_NOT_READY},
        {0x0040, CIA402_SWITCH_ON_DISABLED},
        {0x0250, CIA402_SWITCH_ON_DISABLED},
        {0x0021, CIA402_READY_TO_SWITCH_ON},
        {0x0231, CIA402_READY_TO_SWITCH_ON},
        {0x0023, CIA402_SWITCHED_ON},
        {0x0027, CIA402_OPERATION_ENABLED},
        {0x0637, CIA402_OPERATION_ENABLED},
        {0x0007, CIA402_QUICK_STOP_ACTIVE},
        {0x000F, CIA402_FAULT_REACTION_ACTIVE},
        {0x0008, CIA402_FAULT},
        {0x0218, CIA402_FAULT},
        {0x0041, CIA402_UNKNOWN},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++)
        if (cia402_decode_statusword(cases[i].sw) != cases[i].want)
            fail_msg("statusword 0x%04x: %s, want %s", cases[i].sw,
                     cia402_state_name(cia402_decode_statusword(cases[i].sw)),
                     cia402_state_name(cases[i].want));
}

static void test_statusword_encoding_round_trips(void **state)
{
    (void)state;
    for (int st = CIA402_NOT_READY; st < CIA402_UNKNOWN; st++)
        assert_int_equal(cia402_decode_statusword(cia402_encode_statusword((cia402_state)st)), st);
    assert_int_equal(cia402_encode_statusword(CIA402_UNKNOWN), 0);
}

static void test_torque_per_mille(void **state)
{
    (void)state;
    int16_t pm;
    assert_true(cia402_torque_to_pm(0.5f, 1.0f, 3000, &pm));
    assert_int_equal(pm, 500);
    assert_true(cia402_torque_to_pm(-0.0014f, 1.0f, 3000, &pm));
    assert_int_equal(pm, -1);
    assert_true(cia402_torque_to_pm(1e9f, 1.0f, 3000, &pm));
    assert_int_equal(pm, 3000);
    assert_true(cia402_torque_to_pm(-1e9f, 1.0f, 3000, &pm));
    assert_int_equal(pm, -3000);
    assert_false(cia402_torque_to_pm(NAN, 1.0f, 3000, &pm));
    uint8_t out[4];
    cia402_encode_rpdo1(0x000F, -500, out);
    const uint8_t want[4] = {0x0F, 0x00, 0x0C, 0xFE};
    assert_memory_equal(out, want, 4);
    uint16_t cw;
    assert_true(cia402_decode_rpdo1(out, 4, &cw, &pm));
    assert_int_equal(cw, 0x000F);
    assert_int_equal(pm, -500);
}

static void test_decoders_check_length(void **state)
{
    (void)state;
    const uint8_t d[8] = {0x30, 0x81, 0x11, 1, 2, 3, 4, 5};
    cia402_emcy e;
    assert_true(cia402_decode_emcy(d, 8, &e));
    assert_int_equal(e.code, 0x8130);
    assert_int_equal(e.error_register, 0x11);
    assert_false(cia402_decode_emcy(d, 7, &e));
    uint16_t sw;
    int16_t pm;
    assert_false(cia402_decode_tpdo1(d, 3, &sw, &pm));
    int32_t p, v;
    const uint8_t t2[8] = {0x00, 0x10, 0x00, 0x00, 0xFF, 0xFF, 0xFF, 0xFF};
    assert_true(cia402_decode_tpdo2(t2, 8, &p, &v));
    assert_int_equal(p, 4096);
    assert_int_equal(v, -1);
    uint8_t s;
    assert_false(cia402_decode_heartbeat(d, 2, &s));
}

/* A minimal drive: the CiA 402 state machine answering controlwords. */
typedef struct {
    cia402_state st;
    uint16_t last_cw;
    bool cst_mode, started, sdo_pending;
    int16_t torque_pm;
} fake_drive;

static void drive_rx(fake_drive *fd, const can_frame *f, uint8_t node)
{
    if (f->id == 0x600u + node && f->data[0] == 0x2F && f->data[1] == 0x60 && f->data[2] == 0x60) {
        fd->cst_mode = f->data[4] == 10;
        fd->sdo_pending = true;
    }
    if (f->id == 0x000 && f->data[0] == 1 && f->data[1] == node)
        fd->started = true;
    uint16_t cw;
    int16_t pm;
    if (f->id == 0x200u + node && cia402_decode_rpdo1(f->data, f->len, &cw, &pm)) {
        if (fd->st == CIA402_SWITCH_ON_DISABLED && (cw & 0x87) == 0x06)
            fd->st = CIA402_READY_TO_SWITCH_ON;
        else if (fd->st == CIA402_READY_TO_SWITCH_ON && (cw & 0x8F) == 0x07)
            fd->st = CIA402_SWITCHED_ON;
        else if (fd->st == CIA402_SWITCHED_ON && (cw & 0x8F) == 0x0F)
            fd->st = CIA402_OPERATION_ENABLED;
        else if (fd->st == CIA402_FAULT && (cw & 0x80) && !(fd->last_cw & 0x80))
            fd->st = CIA402_SWITCH_ON_DISABLED;
        fd->last_cw = cw;
        fd->torque_pm = pm;
    }
}

static void drive_tx(const fake_drive *fd, cia402_driver *d, uint64_t t, int32_t pos);

/* The drive's answers: the SDO confirmation, then (operational only) its PDOs. */
static void drive_answer(fake_drive *fd, cia402_driver *d, uint64_t t)
{
    motor_state joint;
    if (fd->sdo_pending) {
        can_frame ack = {
            .id = 0x580u + d->cfg.node, .len = 8, .t_us = t, .data = {0x60, 0x60, 0x60}};
        assert_int_equal(motor_offer(&d->base, &ack, &joint), MOTOR_RX_TAKEN);
        fd->sdo_pending = false;
    }
    if (fd->started)
        drive_tx(fd, d, t, 0);
}

static void drive_tx(const fake_drive *fd, cia402_driver *d, uint64_t t, int32_t pos)
{
    can_frame f = {.id = 0x180u + d->cfg.node, .len = 4, .t_us = t};
    const uint16_t sw = cia402_encode_statusword(fd->st);
    f.data[0] = (uint8_t)sw;
    f.data[1] = (uint8_t)(sw >> 8);
    f.data[2] = (uint8_t)fd->torque_pm;
    f.data[3] = (uint8_t)((uint16_t)fd->torque_pm >> 8);
    motor_state joint;
    assert_int_equal(motor_offer(&d->base, &f, &joint), MOTOR_RX_TAKEN);
    f = (can_frame){.id = 0x280u + d->cfg.node, .len = 8, .t_us = t};
    memcpy(f.data, &pos, 4);
    assert_int_equal(motor_offer(&d->base, &f, &joint), MOTOR_RX_STATE);
}

static const cia402_config cfg = {.node = 5,
                                  .host_node = 1,
                                  .rated_torque_nm = 0.5f,
                                  .max_torque_pm = 3000,
                                  .counts_per_rad = 4096.0f / 6.2831853f,
                                  .velocity_units_per_rad_s = 1000.0f,
                                  .heartbeat_period_us = 100000,
                                  .heartbeat_timeout_us = 300000};

static void test_enable_sequence_and_fault_reset(void **state)
{
    (void)state;
    cia402_driver d;
    const motor_transmission tx = {.ratio = 100.0f, .direction = 1.0f, .zero_rad = 0.0f};
    cia402_driver_init(&d, &cfg, &tx);
    fake_drive fd = {.st = CIA402_SWITCH_ON_DISABLED};
    can_frame out[4];
    bool ready = false;
    uint64_t t = 1000;
    int cycles = 0;
    uint16_t cws[8];
    int n_cw = 0;
    while (!ready && cycles < 20) {
        const int n = d.base.ops->start(&d.base, t, out, 4, &ready);
        for (int i = 0; i < n; i++) {
            drive_rx(&fd, &out[i], cfg.node);
            if (out[i].id == 0x205 && n_cw < 8)
                cws[n_cw++] = (uint16_t)(out[i].data[0] | out[i].data[1] << 8);
        }
        drive_answer(&fd, &d, t);
        t += 1000;
        cycles++;
    }
    assert_true(ready);
    assert_true(fd.cst_mode && fd.started);
    assert_int_equal(fd.st, CIA402_OPERATION_ENABLED);
    assert_true(n_cw >= 3);
    assert_int_equal(cws[0], 0x0006);
    assert_int_equal(cws[1], 0x0007);
    assert_int_equal(cws[2], 0x000F);

    /* the cyclic command: RPDO1 with the torque in per mille, then SYNC */
    const motor_command cmd = {.torque_nm = 25.0f}; /* joint: 0.25 N*m at the drive = 500 pm */
    const int n = motor_send(&d.base, &cmd, t, out, 4);
    assert_true(n >= 2);
    assert_int_equal(out[0].id, 0x205);
    assert_int_equal(out[1].id, 0x080);
    assert_int_equal(out[1].len, 0);
    drive_rx(&fd, &out[0], cfg.node);
    assert_int_equal(fd.torque_pm, 500);

    /* the drive faults: the state says so, and the reset edge brings it back */
    fd.st = CIA402_FAULT;
    drive_tx(&fd, &d, t, 0);
    assert_true(d.base.state.error & MOTOR_ERR_FAULT_STATE);
    ready = false;
    for (int i = 0; i < 10 && !ready; i++) {
        const int k = d.base.ops->start(&d.base, t, out, 4, &ready);
        for (int j = 0; j < k; j++)
            drive_rx(&fd, &out[j], cfg.node);
        drive_tx(&fd, &d, t, 0);
        t += 1000;
    }
    assert_true(ready);
    assert_int_equal(d.base.state.error & MOTOR_ERR_FAULT_STATE, 0);
}

static void test_position_transmission_and_heartbeat_timeout(void **state)
{
    (void)state;
    cia402_driver d;
    const motor_transmission tx = {.ratio = 100.0f, .direction = -1.0f, .zero_rad = 0.0f};
    cia402_driver_init(&d, &cfg, &tx);
    fake_drive fd = {.st = CIA402_OPERATION_ENABLED};
    drive_tx(&fd, &d, 5000, -4096 * 10); /* -10 turns at the drive */
    motor_state joint;
    motor_state_to_joint(&d.base.tx, &d.base.state, &joint);
    assert_near(joint.angle_rad, 10.0 * 6.2831853 / 100.0, 1e-4);

    can_frame hb = {.id = 0x705, .len = 1, .data = {5}, .t_us = 10000};
    assert_false(motor_receive(&d.base, &hb, &joint));
    assert_int_equal(d.nmt_state, 5);
    can_frame out[4];
    const motor_command cmd = {0};
    motor_send(&d.base, &cmd, 200000, out, 4);
    assert_int_equal(d.base.state.error & MOTOR_ERR_HEARTBEAT, 0);
    motor_send(&d.base, &cmd, 400000, out, 4); /* 390 ms without a heartbeat */
    assert_true(d.base.state.error & MOTOR_ERR_HEARTBEAT);
    const motor_command nan = {.torque_nm = NAN};
    assert_int_equal(motor_send(&d.base, &nan, 400000, out, 4), -1);
    /* EMCY: heartbeat-loss code 0x8130 */
    can_frame em = {.id = 0x085, .len = 8, .data = {0x30, 0x81, 0x11}, .t_us = 1};
    motor_receive(&d.base, &em, &joint);
    assert_int_equal(d.last_emcy.code, 0x8130);
    assert_true(d.base.state.error & MOTOR_ERR_OTHER);
}

/* The COB-IDs are node-based: another node's PDOs, heartbeat or EMCY (or
 * this node's payload on any other ID) never refresh this drive's state. */
static void test_frames_of_other_nodes_are_not_this_drives(void **state)
{
    (void)state;
    cia402_driver d;
    const motor_transmission tx = {.ratio = 100.0f, .direction = 1.0f, .zero_rad = 0.0f};
    cia402_driver_init(&d, &cfg, &tx);
    motor_state joint = {0};
    const uint8_t tpdo2[8] = {0x00, 0x10, 0, 0, 0x10, 0, 0, 0};
    const uint8_t tpdo1[4] = {0x27, 0x00, 0x08, 0xFF}; /* operation enabled, -248 pm */
    const uint32_t node6[] = {0x280 + 6, 0x180 + 6, 0x080 + 6, 0x700 + 6, 0x281, 0x205};
    for (size_t i = 0; i < sizeof node6 / sizeof node6[0]; i++) {
        can_frame f = {.id = node6[i], .len = 8, .t_us = 10};
        memcpy(f.data, i == 1 ? tpdo1 : tpdo2, i == 1 ? 4 : 8);
        f.len = i == 1 ? 4 : (i == 3 ? 1 : 8);
        if (motor_receive(&d.base, &f, &joint))
            fail_msg("node %u accepted a frame on 0x%03x", cfg.node, (unsigned)node6[i]);
    }
    assert_int_equal(d.base.state.replies, 0);
    assert_int_equal(d.state, CIA402_UNKNOWN);
    assert_near(d.base.state.torque_nm, 0.0, 0.0);
    assert_int_equal(d.emcy_count, 0);
    assert_false(d.heartbeat_seen);
    assert_int_equal(d.foreign_frames, 6);
    can_frame f = {.id = 0x280 + cfg.node, .len = 8, .t_us = 11, .remote = true};
    memcpy(f.data, tpdo2, 8);
    assert_false(motor_receive(&d.base, &f, &joint)); /* a remote frame carries no TPDO */
    assert_int_equal(d.foreign_frames, 6);
    assert_int_equal(d.bad_frames, 0);
    f.remote = false;
    assert_true(motor_receive(&d.base, &f, &joint));
    assert_int_equal(joint.replies, 1);
}

/* Position and velocity at the ends of int32, torque actual at the ends of
 * int16, are reported as saturated; the range follows the configured units. */
static void test_saturation_and_range(void **state)
{
    (void)state;
    cia402_driver d;
    const motor_transmission tx = {.ratio = 100.0f, .direction = 1.0f, .zero_rad = 0.0f};
    cia402_driver_init(&d, &cfg, &tx);
    assert_near(d.base.range.velocity_rad_s, 2147483647.0 / 1000.0, 1.0);
    assert_near(d.base.range.torque_nm, 32.767 * 0.5, 1e-3);
    motor_range joint;
    motor_joint_range(&d.base, &joint);
    assert_near(joint.velocity_rad_s, 2147483647.0 / 1000.0 / 100.0, 0.01);
    static const struct {
        int32_t pos, vel;
        int16_t pm;
        uint32_t want;
    } cases[] = {
        {0, 0, 0, 0},
        {INT32_MAX, 0, 0, MOTOR_SAT_ANGLE},
        {INT32_MIN, 0, 0, MOTOR_SAT_ANGLE},
        {0, INT32_MAX, 0, MOTOR_SAT_VELOCITY},
        {0, INT32_MIN, 0, MOTOR_SAT_VELOCITY},
        {0, INT32_MAX - 1, INT16_MAX - 1, 0},
        {0, 0, INT16_MAX, MOTOR_SAT_TORQUE},
        {0, 0, INT16_MIN, MOTOR_SAT_TORQUE},
        {5, -7, 100, 0}, /* and everything clears again */
    };
    motor_state joint_state;
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        can_frame f = {.id = 0x180 + cfg.node, .len = 4, .t_us = 1};
        f.data[0] = 0x27; /* operation enabled */
        f.data[2] = (uint8_t)((uint16_t)cases[i].pm);
        f.data[3] = (uint8_t)((uint16_t)cases[i].pm >> 8);
        assert_false(motor_receive(&d.base, &f, &joint_state));
        f = (can_frame){.id = 0x280 + cfg.node, .len = 8, .t_us = 2};
        memcpy(f.data, &cases[i].pos, 4);
        memcpy(f.data + 4, &cases[i].vel, 4);
        assert_true(motor_receive(&d.base, &f, &joint_state));
        if (joint_state.saturated != cases[i].want)
            fail_msg("case %zu: saturated 0x%x, want 0x%x", i, joint_state.saturated,
                     cases[i].want);
    }
}

/* Step through bring-up with a drive that answers through answer(); the
 * frames the master sent, by COB-ID, over `cycles` cycles of 1 ms. */
typedef struct {
    int sdo, nmt, rpdo, sync;
} sent_count;

static void count_sent(sent_count *c, const can_frame *out, int n, uint8_t node)
{
    for (int i = 0; i < n; i++) {
        c->sdo += out[i].id == 0x600u + node;
        c->nmt += out[i].id == 0x000u;
        c->rpdo += out[i].id == 0x200u + node;
        c->sync += out[i].id == 0x080u;
    }
}

/* A drive that never answers: the mode download is repeated every
 * CIA402_SDO_RETRY_US (a drive powered after the host comes up) and
 * nothing else is asked of it; an abort is kept and the download repeated;
 * a confirmation moves on to NMT start, repeated until a PDO shows the node
 * operational; only then the controlword sequence. */
static void test_bringup_waits_for_each_answer(void **state)
{
    (void)state;
    cia402_driver d;
    const motor_transmission tx = {.ratio = 100.0f, .direction = 1.0f, .zero_rad = 0.0f};
    cia402_driver_init(&d, &cfg, &tx);
    can_frame out[4];
    bool ready = false;
    sent_count c = {0};
    uint64_t t = 1000;
    for (int k = 0; k < 350; k++, t += 1000) /* 350 ms of silence */
    {
        const int n = d.base.ops->start(&d.base, t, out, 4, &ready);
        count_sent(&c, out, n, cfg.node);
    }
    assert_false(ready);
    assert_int_equal(c.sdo, 4); /* at 0, 100, 200 and 300 ms */
    assert_int_equal(c.nmt + c.rpdo, 0);

    motor_state joint;
    can_frame abort_frame = {.id = 0x580u + cfg.node,
                             .len = 8,
                             .t_us = t,
                             .data = {0x80, 0x60, 0x60, 0x00, 0x00, 0x00, 0x02, 0x06}};
    assert_int_equal(motor_offer(&d.base, &abort_frame, &joint), MOTOR_RX_TAKEN);
    assert_int_equal(d.sdo_abort_code, 0x06020000u);
    c = (sent_count){0};
    for (int k = 0; k < 100; k++, t += 1000) {
        const int n = d.base.ops->start(&d.base, t, out, 4, &ready);
        count_sent(&c, out, n, cfg.node);
    }
    assert_int_equal(c.sdo, 1);
    assert_int_equal(c.nmt, 0);

    can_frame ack = {.id = 0x580u + cfg.node, .len = 8, .t_us = t, .data = {0x60, 0x60, 0x60}};
    assert_int_equal(motor_offer(&d.base, &ack, &joint), MOTOR_RX_TAKEN);
    c = (sent_count){0};
    for (int k = 0; k < 250; k++, t += 1000) /* no PDO: NMT start at 0, 100, 200 ms */
    {
        const int n = d.base.ops->start(&d.base, t, out, 4, &ready);
        count_sent(&c, out, n, cfg.node);
    }
    assert_int_equal(c.sdo, 0);
    assert_int_equal(c.nmt, 3);
    assert_int_equal(c.sync, 250);
    assert_int_equal(c.rpdo, 0);

    fake_drive fd = {.st = CIA402_SWITCH_ON_DISABLED, .started = true};
    c = (sent_count){0};
    for (int k = 0; k < 10 && !ready; k++, t += 1000) {
        drive_answer(&fd, &d, t);
        const int n = d.base.ops->start(&d.base, t, out, 4, &ready);
        count_sent(&c, out, n, cfg.node);
        for (int i = 0; i < n; i++)
            drive_rx(&fd, &out[i], cfg.node);
    }
    assert_true(ready);
    assert_int_equal(c.nmt, 0);
    assert_true(c.rpdo >= 3);
}

/* A confirmation of another object, or an unknown SDO command, is not taken
 * for the mode's. */
static void test_sdo_answers_must_name_the_mode(void **state)
{
    (void)state;
    cia402_driver d;
    const motor_transmission tx = {.ratio = 100.0f, .direction = 1.0f, .zero_rad = 0.0f};
    cia402_driver_init(&d, &cfg, &tx);
    motor_state joint;
    const can_frame wrong[] = {
        {.id = 0x580u + cfg.node, .len = 8, .data = {0x60, 0x40, 0x60}},       /* 0x6040 */
        {.id = 0x580u + cfg.node, .len = 8, .data = {0x60, 0x60, 0x60, 0x01}}, /* sub 1 */
        {.id = 0x580u + cfg.node, .len = 8, .data = {0x4F, 0x60, 0x60}}, /* an upload answer */
        {.id = 0x580u + cfg.node, .len = 4, .data = {0x60, 0x60, 0x60}}, /* short */
    };
    for (size_t i = 0; i < sizeof wrong / sizeof wrong[0]; i++)
        assert_int_equal(motor_offer(&d.base, &wrong[i], &joint), MOTOR_RX_TAKEN);
    assert_false(d.sdo_confirmed);
    assert_int_equal(d.bad_frames, 4);
    const can_frame other = {.id = 0x580u + 6, .len = 8, .data = {0x60, 0x60, 0x60}};
    assert_int_equal(motor_offer(&d.base, &other, &joint), MOTOR_RX_NOT_MINE);
    assert_false(d.sdo_confirmed);
}

/* A heartbeat is stamped when it arrived, which can be after the time of the
 * cycle that reads it (SocketCAN stamps on reception): that is no timeout. */
static void test_heartbeat_stamped_after_the_cycle_is_fresh(void **state)
{
    (void)state;
    cia402_driver d;
    const motor_transmission tx = {.ratio = 100.0f, .direction = 1.0f, .zero_rad = 0.0f};
    cia402_driver_init(&d, &cfg, &tx);
    motor_state joint;
    can_frame hb = {.id = 0x700u + cfg.node, .len = 1, .data = {5}, .t_us = 1000250};
    assert_int_equal(motor_offer(&d.base, &hb, &joint), MOTOR_RX_TAKEN);
    can_frame out[4];
    const motor_command cmd = {0};
    motor_send(&d.base, &cmd, 1000000, out, 4);
    assert_int_equal(d.base.state.error & MOTOR_ERR_HEARTBEAT, 0);
    motor_send(&d.base, &cmd, 1000250 + 300001, out, 4);
    assert_true(d.base.state.error & MOTOR_ERR_HEARTBEAT);
}

/* An EMCY with a code is a drive error; the drive's error reset (code 0) clears it. */
static void test_emcy_error_reset_clears_the_error(void **state)
{
    (void)state;
    cia402_driver d;
    const motor_transmission tx = {.ratio = 100.0f, .direction = 1.0f, .zero_rad = 0.0f};
    cia402_driver_init(&d, &cfg, &tx);
    motor_state joint;
    const can_frame em = {.id = 0x080u + cfg.node, .len = 8, .data = {0x10, 0x43, 0x09}};
    assert_int_equal(motor_offer(&d.base, &em, &joint), MOTOR_RX_TAKEN);
    assert_true(d.base.state.error & MOTOR_ERR_OTHER);
    assert_int_equal(d.last_emcy.code, 0x4310);
    const can_frame reset = {.id = 0x080u + cfg.node, .len = 8};
    assert_int_equal(motor_offer(&d.base, &reset, &joint), MOTOR_RX_TAKEN);
    assert_int_equal(d.base.state.error & MOTOR_ERR_OTHER, 0);
    assert_int_equal(d.emcy_count, 2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_statusword_table),
        cmocka_unit_test(test_statusword_encoding_round_trips),
        cmocka_unit_test(test_torque_per_mille),
        cmocka_unit_test(test_decoders_check_length),
        cmocka_unit_test(test_enable_sequence_and_fault_reset),
        cmocka_unit_test(test_position_transmission_and_heartbeat_timeout),
        cmocka_unit_test(test_frames_of_other_nodes_are_not_this_drives),
        cmocka_unit_test(test_saturation_and_range),
        cmocka_unit_test(test_bringup_waits_for_each_answer),
        cmocka_unit_test(test_sdo_answers_must_name_the_mode),
        cmocka_unit_test(test_heartbeat_stamped_after_the_cycle_is_fresh),
        cmocka_unit_test(test_emcy_error_reset_clears_the_error),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
