/* SPDX-License-Identifier: Apache-2.0 */
/*
 * The firmware core (firmware/fw.c) on its own: every state transition, the
 * calibration and its timeout, STOP from every state, the latch and the reset
 * rule, the profile swap only at a heel strike or outside ACTIVE, the comms
 * fault rules, and the exact bytes of the safe-state command. A fake CAN
 * port records what is sent and delivers what the test queues; a fake driver
 * makes the drive's answers explicit (the MIT codec is used where the bytes
 * matter).
 */
#include <string.h>

#include "firmware/fw.h"
#include "hal/loadcell.h"
#include "hal/motor_mit.h"
#include "tests/control/fixtures.h"
#include "tests/test_util.h"

#define PERIOD_US 1000u

/* ---- fake CAN port ---------------------------------------------------------- */

#define FAKE_RX 64
#define FAKE_TX 64

typedef struct {
    can_port port;
    can_frame rx[FAKE_RX];
    int rx_n, rx_next;
    can_frame tx[FAKE_TX];
    int tx_n;
    can_status send_status;
} fake_can;

static can_status fake_send(can_port *p, const can_frame *f)
{
    fake_can *c = (fake_can *)p;
    if (c->send_status != CAN_OK)
        return c->send_status;
    if (c->tx_n < FAKE_TX)
        c->tx[c->tx_n++] = *f;
    return CAN_OK;
}

static can_status fake_recv(can_port *p, can_frame *f, int timeout_us)
{
    (void)timeout_us;
    fake_can *c = (fake_can *)p;
    if (c->rx_next >= c->rx_n)
        return CAN_E_AGAIN;
    *f = c->rx[c->rx_next++];
    return CAN_OK;
}

static void fake_stats(const can_port *p, can_stats *out)
{
    (void)p;
    memset(out, 0, sizeof *out);
}

static void fake_close(can_port *p)
{
    (void)p;
}

static const can_port_ops fake_can_ops = {fake_send, fake_recv, fake_stats, fake_close};

static void queue_rx(fake_can *c, const can_frame *f)
{
    if (c->rx_next >= c->rx_n)
        c->rx_n = c->rx_next = 0;
    assert_true(c->rx_n < FAKE_RX);
    c->rx[c->rx_n++] = *f;
}

/* ---- fake driver -------------------------------------------------------------
 * Replies on FAKE_REPLY_ID carry the angle as a float in bytes 0..3. Each
 * operation sends one frame on its own ID, so the test can see what happened. */

#define FAKE_REPLY_ID   0x07u
#define FAKE_START_ID   0x7Au
#define FAKE_STOP_ID    0x7Bu
#define FAKE_COMMAND_ID 0x7Cu

typedef struct {
    motor_driver base;
    int starts, stops, commands;
    motor_command last;
} fake_drv;

static int fake_start(motor_driver *d, uint64_t t_us, can_frame *out, int max, bool *ready)
{
    fake_drv *f = (fake_drv *)d;
    assert_true(max >= 1);
    f->starts++;
    can_frame_make(out, FAKE_START_ID, false, NULL, 0, t_us);
    *ready = d->state.replies > 0;
    return 1;
}

static int fake_command(motor_driver *d, const motor_command *cmd, uint64_t t_us, can_frame *out,
                        int max)
{
    fake_drv *f = (fake_drv *)d;
    assert_true(max >= 1);
    f->commands++;
    f->last = *cmd;
    can_frame_make(out, FAKE_COMMAND_ID, false, NULL, 0, t_us);
    return 1;
}

static int fake_stop(motor_driver *d, uint64_t t_us, can_frame *out, int max)
{
    fake_drv *f = (fake_drv *)d;
    assert_true(max >= 1);
    f->stops++;
    can_frame_make(out, FAKE_STOP_ID, false, NULL, 0, t_us);
    return 1;
}

static motor_rx fake_receive(motor_driver *d, const can_frame *f)
{
    if (f->id != FAKE_REPLY_ID || f->len != 4)
        return MOTOR_RX_NOT_MINE;
    memcpy(&d->state.angle_rad, f->data, sizeof(float));
    d->state.velocity_rad_s = 0.0f;
    d->state.temp_c = 30.0f;
    d->state.t_us = f->t_us;
    d->state.replies++;
    return MOTOR_RX_STATE;
}

static const motor_driver_ops fake_drv_ops = {fake_start, fake_command, fake_stop, fake_receive};

/* ---- rig -------------------------------------------------------------------- */

typedef struct {
    fake_can can;
    fake_drv drv;
    fw_state fw;
    uint64_t t_us;
    float angle_rad; /* what the drive reports */
    float load_n;    /* what the load cell reports */
    bool drive_answers, load_answers;
} rig;

static void rig_init(rig *r)
{
    memset(r, 0, sizeof *r);
    r->can.port.ops = &fake_can_ops;
    r->drv.base.ops = &fake_drv_ops;
    r->drv.base.tx = (motor_transmission){1.0f, 1.0f, 0.0f};
    fw_config cfg;
    fw_default_config(&cfg, 1000.0f);
    const prof_profile p = fixture_profile();
    fw_init(&r->fw, &cfg, &r->drv.base, &r->can.port, &p);
    r->t_us = 1000000;
    r->drive_answers = r->load_answers = true;
}

/* One cycle: the drive's reply and the load sample arrive, then the tick. */
static void step(rig *r)
{
    r->t_us += PERIOD_US;
    if (r->drive_answers) {
        can_frame f;
        can_frame_make(&f, FAKE_REPLY_ID, false, NULL, 4, r->t_us);
        memcpy(f.data, &r->angle_rad, sizeof(float));
        queue_rx(&r->can, &f);
    }
    if (r->load_answers) {
        can_frame f;
        loadcell_encode(&r->fw.cfg.loadcell, r->load_n, r->t_us, &f);
        queue_rx(&r->can, &f);
    }
    r->can.tx_n = 0;
    fw_tick(&r->fw, r->t_us);
}

static void steps(rig *r, int n)
{
    for (int i = 0; i < n; i++)
        step(r);
}

static int sent_on(const rig *r, uint32_t id)
{
    int n = 0;
    for (int i = 0; i < r->can.tx_n; i++)
        n += r->can.tx[i].id == id;
    return n;
}

/* BOOT -> IDLE -> CALIBRATE -> STANDBY with the default calibration. */
static void bring_to_standby(rig *r)
{
    fw_request_mode(&r->fw, FW_REQ_START);
    for (int i = 0; i < 200 && r->fw.mode != FW_STANDBY; i++)
        step(r);
    assert_int_equal(r->fw.mode, FW_STANDBY);
}

/* ---- tests ------------------------------------------------------------------- */

static void test_boot_and_idle_send_nothing(void **state)
{
    (void)state;
    static rig r;
    rig_init(&r);
    assert_int_equal(r.fw.mode, FW_BOOT);
    step(&r);
    assert_int_equal(r.fw.mode, FW_IDLE);
    assert_int_equal(r.can.tx_n, 0);
    steps(&r, 50);
    assert_int_equal(r.fw.mode, FW_IDLE);
    assert_int_equal(r.can.tx_n, 0);
    assert_int_equal(r.drv.starts + r.drv.commands + r.drv.stops, 0);
}

static void test_request_before_first_tick_is_kept(void **state)
{
    (void)state;
    static rig r;
    rig_init(&r);
    fw_request_mode(&r.fw, FW_REQ_START);
    step(&r); /* BOOT -> IDLE, the request carried over */
    assert_int_equal(r.fw.mode, FW_IDLE);
    step(&r);
    assert_int_equal(r.fw.mode, FW_CALIBRATE);
}

static void test_calibration_counts_fresh_replies_only(void **state)
{
    (void)state;
    static rig r;
    rig_init(&r);
    fw_request_mode(&r.fw, FW_REQ_START);
    steps(&r, 2); /* IDLE, then CALIBRATE */
    assert_int_equal(r.fw.mode, FW_CALIBRATE);
    r.drive_answers = false;
    steps(&r, 100); /* no replies: nothing counted, still calibrating */
    assert_int_equal(r.fw.mode, FW_CALIBRATE);
    assert_int_equal(sent_on(&r, FAKE_START_ID), 1);
    assert_int_equal(r.drv.commands, 0); /* nothing but the start step before a reply */
    r.drive_answers = true;
    const uint16_t need = r.fw.cfg.calibrate_replies;
    steps(&r, need - 1);
    assert_int_equal(r.fw.mode, FW_CALIBRATE);
    /* once the drive answers it damps the joint: kd_safe, no torque, no spring */
    assert_true(r.drv.commands > 0);
    assert_true(r.drv.last.pd);
    assert_near(r.drv.last.kd_nm_s_per_rad, r.fw.cfg.ctl.safety.kd_safe_nm_s_per_rad, 0.0);
    assert_near(r.drv.last.kp_nm_per_rad, 0.0, 0.0);
    assert_near(r.drv.last.torque_nm, 0.0, 0.0);
    step(&r);
    assert_int_equal(r.fw.mode, FW_STANDBY);
}

static void test_calibration_timeout_is_a_bringup_fault(void **state)
{
    (void)state;
    static rig r;
    rig_init(&r);
    r.drive_answers = false;
    fw_request_mode(&r.fw, FW_REQ_START);
    steps(&r, 2);
    const uint64_t t_cal = r.t_us;
    assert_int_equal(r.fw.mode, FW_CALIBRATE);
    const uint64_t limit_us = (uint64_t)(r.fw.cfg.calibrate_timeout_s * 1e6f);
    while (r.t_us + PERIOD_US - t_cal <= limit_us)
        step(&r);
    assert_int_equal(r.fw.mode, FW_CALIBRATE); /* exactly at the limit: still waiting */
    step(&r);
    assert_int_equal(r.fw.mode, FW_FAULT);
    assert_int_equal(r.fw.fw_faults, FW_FAULT_BRINGUP);
    assert_int_equal(r.fw.rec.fw_faults, FW_FAULT_BRINGUP);
    /* the drive answers now, but a reset does not undo a bring-up fault */
    r.drive_answers = true;
    steps(&r, 5);
    fw_request_mode(&r.fw, FW_REQ_RESET);
    steps(&r, 5);
    assert_int_equal(r.fw.mode, FW_FAULT);
    assert_true(r.fw.out.faults != 0); /* the reset reached nothing: the record still says why */
    /* STOP, then START: a fresh calibration */
    fw_request_mode(&r.fw, FW_REQ_STOP);
    step(&r);
    assert_int_equal(r.fw.mode, FW_IDLE);
    bring_to_standby(&r);
    assert_int_equal(r.fw.fw_faults, 0);
}

/* A timeout outside (0, 60] s times out at once: bring-up never waits
 * unbounded, nor for an hour. */
static void test_invalid_timeout_never_waits(void **state)
{
    (void)state;
    static const float bad[] = {NAN, 0.0f, -1.0f, 60.5f, 3600.0f};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        static rig r;
        rig_init(&r);
        r.fw.cfg.calibrate_timeout_s = bad[i];
        r.drive_answers = false;
        fw_request_mode(&r.fw, FW_REQ_START);
        steps(&r, 3);
        if (r.fw.mode != FW_FAULT || r.fw.fw_faults != FW_FAULT_BRINGUP)
            fail_msg("timeout %g s: mode %s after 3 cycles", (double)bad[i],
                     fw_mode_name(r.fw.mode));
    }
}

/* A drive that answers but never completes bring-up (too few ready replies
 * within the timeout) is a bring-up fault too, and it stays FAULT although
 * the controller sees no cause: neither ACTIVATE nor RESET give torque. */
static void test_bringup_fault_holds_with_a_talking_drive(void **state)
{
    (void)state;
    static rig r;
    rig_init(&r);
    r.fw.cfg.calibrate_replies = 60000;
    r.fw.cfg.calibrate_timeout_s = 0.2f;
    fw_request_mode(&r.fw, FW_REQ_START);
    for (int i = 0; i < 300 && r.fw.mode != FW_FAULT; i++)
        step(&r);
    assert_int_equal(r.fw.mode, FW_FAULT);
    assert_int_equal(r.fw.fw_faults, FW_FAULT_BRINGUP);
    const fw_request reqs[] = {FW_REQ_NONE, FW_REQ_ACTIVATE, FW_REQ_RESET, FW_REQ_ACTIVATE};
    for (size_t k = 0; k < sizeof reqs / sizeof reqs[0]; k++) {
        fw_request_mode(&r.fw, reqs[k]);
        for (int i = 0; i < 20; i++) {
            step(&r);
            assert_int_equal(r.fw.mode, FW_FAULT);
            assert_true(r.fw.out.cmd.safe);
        }
    }
}

/* The joint zero becomes the drive's present output angle, through any
 * transmission: the joint then reads 0 where it stands. */
static void test_zero_on_calibrate(void **state)
{
    (void)state;
    static const struct {
        motor_transmission tx;
        float drive_angle_rad;
    } cases[] = {
        {{1.0f, 1.0f, 0.0f}, 0.25f},
        {{8.0f, -1.0f, 0.3f}, 2.0f},
        {{6.0f, 1.0f, -1.0f}, -3.5f},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        static rig r;
        rig_init(&r);
        r.drv.base.tx = cases[i].tx;
        r.fw.cfg.zero_on_calibrate = true;
        r.angle_rad = cases[i].drive_angle_rad;
        bring_to_standby(&r);
        assert_near(r.fw.drv->tx.zero_rad, cases[i].drive_angle_rad, 1e-6);
        step(&r);
        assert_near(r.fw.joint.angle_rad, 0.0, 1e-6);
    }
}

static void test_active_and_standby_only_on_request(void **state)
{
    (void)state;
    static rig r;
    rig_init(&r);
    bring_to_standby(&r);
    steps(&r, 100);
    assert_int_equal(r.fw.mode, FW_STANDBY);
    assert_true(r.fw.out.cmd.safe); /* STANDBY damps */
    fw_request_mode(&r.fw, FW_REQ_ACTIVATE);
    step(&r);
    assert_int_equal(r.fw.mode, FW_ACTIVE);
    steps(&r, 100);
    assert_int_equal(r.fw.mode, FW_ACTIVE);
    assert_false(r.fw.out.cmd.safe);
    fw_request_mode(&r.fw, FW_REQ_STANDBY);
    step(&r);
    assert_int_equal(r.fw.mode, FW_STANDBY);
    assert_true(r.fw.out.cmd.safe);
    /* requests that do not apply to a state change nothing */
    fw_request_mode(&r.fw, FW_REQ_RESET);
    step(&r);
    assert_int_equal(r.fw.mode, FW_STANDBY);
    fw_request_mode(&r.fw, FW_REQ_START);
    step(&r);
    assert_int_equal(r.fw.mode, FW_STANDBY);
}

typedef void (*reach_fn)(rig *r);

static void reach_calibrate(rig *r)
{
    r->drive_answers = false;
    fw_request_mode(&r->fw, FW_REQ_START);
    steps(r, 2);
    assert_int_equal(r->fw.mode, FW_CALIBRATE);
}
static void reach_standby(rig *r)
{
    bring_to_standby(r);
}
static void reach_active(rig *r)
{
    bring_to_standby(r);
    fw_request_mode(&r->fw, FW_REQ_ACTIVATE);
    steps(r, 10);
    assert_int_equal(r->fw.mode, FW_ACTIVE);
}
static void reach_fault(rig *r)
{
    reach_active(r);
    r->drive_answers = false; /* stale driver */
    steps(r, 10);
    assert_int_equal(r->fw.mode, FW_FAULT);
}

static void test_stop_from_every_running_state(void **state)
{
    (void)state;
    static const reach_fn reach[] = {reach_calibrate, reach_standby, reach_active, reach_fault};
    for (size_t i = 0; i < sizeof reach / sizeof reach[0]; i++) {
        static rig r;
        rig_init(&r);
        reach[i](&r);
        const int stops = r.drv.stops;
        fw_request_mode(&r.fw, FW_REQ_STOP);
        step(&r);
        assert_int_equal(r.fw.mode, FW_IDLE);
        assert_int_equal(r.drv.stops, stops + 1);
        assert_int_equal(sent_on(&r, FAKE_STOP_ID), 1);
        steps(&r, 5); /* IDLE sends nothing */
        assert_int_equal(r.can.tx_n, 0);
    }
    static rig idle;
    rig_init(&idle);
    step(&idle);
    fw_request_mode(&idle.fw, FW_REQ_STOP);
    step(&idle);
    assert_int_equal(idle.fw.mode, FW_IDLE);
    assert_int_equal(idle.drv.stops, 0); /* the motor is already off */
}

/* A load cell that goes silent is stale_load within max_load_age_cycles + 1
 * cycles. */
static void test_silent_load_cell_is_stale(void **state)
{
    (void)state;
    static rig r;
    rig_init(&r);
    reach_active(&r);
    r.load_answers = false;
    int c = 0;
    while (c < 100 && r.fw.mode != FW_FAULT) {
        step(&r);
        c++;
    }
    assert_int_equal(r.fw.mode, FW_FAULT);
    assert_true(c <= r.fw.cfg.ctl.safety.max_load_age_cycles + 1);
    assert_true(r.fw.out.faults & SAFE_F_STALE_LOAD);
}

/* A silent drive stays stale however long it is silent: the age saturates,
 * it never wraps to "fresh", so a reset stays refused. */
static void test_silent_drive_never_turns_fresh(void **state)
{
    (void)state;
    static rig r;
    rig_init(&r);
    reach_fault(&r);
    for (int i = 0; i < 70000; i++) {
        r.load_n = i % 2 ? 10.0f : 11.0f; /* a live load cell */
        fw_request_mode(&r.fw, FW_REQ_RESET);
        step(&r);
        if (r.fw.mode != FW_FAULT)
            fail_msg("left FAULT after %d silent cycles (driver age %u)", i, r.fw.rec.driver_age);
    }
    assert_int_equal(r.fw.rec.driver_age, UINT16_MAX);
}

static void test_fault_latches_until_reset_without_cause(void **state)
{
    (void)state;
    static rig r;
    rig_init(&r);
    reach_fault(&r);
    assert_true(r.fw.out.faults & SAFE_F_STALE_DRIVER);
    /* cause still present: a reset is refused */
    fw_request_mode(&r.fw, FW_REQ_RESET);
    step(&r);
    assert_int_equal(r.fw.mode, FW_FAULT);
    /* cause gone, no reset: stays latched */
    r.drive_answers = true;
    steps(&r, 50);
    assert_int_equal(r.fw.mode, FW_FAULT);
    assert_true(r.fw.out.cmd.safe);
    /* cause gone and a reset: STANDBY, never straight back to ACTIVE */
    fw_request_mode(&r.fw, FW_REQ_RESET);
    step(&r);
    assert_int_equal(r.fw.mode, FW_STANDBY);
    assert_int_equal(r.fw.out.faults, 0);
}

static void test_comms_fault_rules(void **state)
{
    (void)state;
    static rig r;
    rig_init(&r);
    reach_active(&r);
    r.can.send_status = CAN_E_FULL;
    steps(&r, r.fw.cfg.max_tx_full - 1);
    assert_int_equal(r.fw.mode, FW_ACTIVE); /* a few full queues are tolerated */
    r.can.send_status = CAN_OK;
    steps(&r, 5);
    r.can.send_status = CAN_E_FULL;
    steps(&r, r.fw.cfg.max_tx_full - 1);
    assert_int_equal(r.fw.mode, FW_ACTIVE); /* the run restarted after a good send */
    step(&r);
    step(&r);
    assert_int_equal(r.fw.mode, FW_FAULT);
    assert_true(r.fw.out.faults & SAFE_F_COMMS);
    /* a comms fault is an event: once the link works again, a reset clears it */
    fw_request_mode(&r.fw, FW_REQ_RESET);
    step(&r); /* the queue is still full: refused */
    assert_int_equal(r.fw.mode, FW_FAULT);
    r.can.send_status = CAN_OK;
    steps(&r, 3);
    assert_int_equal(r.fw.mode, FW_FAULT); /* latched without a reset */
    fw_request_mode(&r.fw, FW_REQ_RESET);
    step(&r);
    assert_int_equal(r.fw.mode, FW_STANDBY);

    static rig e;
    rig_init(&e);
    reach_active(&e);
    can_frame err = {.id = 0x40, .error = true, .len = 8};
    queue_rx(&e.can, &err);
    step(&e);
    assert_int_equal(e.fw.mode, FW_FAULT);
    assert_true(e.fw.out.faults & SAFE_F_COMMS);
    assert_int_equal(e.fw.n.error_frames, 1);

    static rig io;
    rig_init(&io);
    reach_active(&io);
    io.can.send_status = CAN_E_IO;
    step(&io);
    step(&io);
    assert_int_equal(io.fw.mode, FW_FAULT);
}

static void queue_error(rig *r, uint32_t id, uint8_t crtl)
{
    can_frame e = {.id = id, .error = true, .len = 8, .t_us = r->t_us};
    e.data[CAN_ERRF_CRTL_BYTE] = crtl;
    queue_rx(&r->can, &e);
}

/* An overrun or a warning is tolerated up to bus_errors_per_s within about a
 * second, counted by class; one more is a comms fault; the budget drains, so
 * the same errors spread out are fine; a return to error-active never counts. */
static void test_error_frames_within_the_budget(void **state)
{
    (void)state;
    static rig r;
    rig_init(&r);
    reach_active(&r);
    const int budget = r.fw.cfg.bus_errors_per_s;
    assert_true(budget > 0);
    for (int i = 0; i < budget; i++) {
        queue_error(&r, CAN_ERRF_CRTL,
                    i % 2 ? CAN_ERRF_CRTL_RX_OVERFLOW : CAN_ERRF_CRTL_RX_WARNING);
        step(&r);
    }
    for (int i = 0; i < 50; i++) {
        queue_error(&r, CAN_ERRF_CRTL, CAN_ERRF_CRTL_ACTIVE);
        step(&r);
    }
    assert_int_equal(r.fw.mode, FW_ACTIVE);
    assert_int_equal(r.fw.n.error_classes[CAN_EC_RX_OVERRUN], budget / 2);
    assert_int_equal(r.fw.n.error_classes[CAN_EC_WARNING], budget - budget / 2);
    assert_int_equal(r.fw.n.error_classes[CAN_EC_ACTIVE], 50);
    queue_error(&r, CAN_ERRF_CRTL, CAN_ERRF_CRTL_RX_OVERFLOW);
    step(&r);
    assert_int_equal(r.fw.mode, FW_FAULT);
    assert_true(r.fw.out.faults & SAFE_F_COMMS);
    assert_int_equal(r.fw.n.bus_budget_faults, 1);

    /* the same number of overruns, one every 2 s / budget: always within */
    static rig s;
    rig_init(&s);
    reach_active(&s);
    const int spacing = (int)(2.0f * s.fw.cfg.rate_hz) / budget;
    for (int i = 0; i < 4 * budget; i++) {
        queue_error(&s, CAN_ERRF_CRTL, CAN_ERRF_CRTL_RX_OVERFLOW);
        for (int k = 0; k < spacing; k++) {
            /* a live drive and load cell (8 s of identical samples would be stuck sensors) */
            s.angle_rad = 0.01f * (float)(k % 7);
            s.load_n = 5.0f * (float)(k % 3);
            step(&s);
        }
    }
    if (s.fw.mode != FW_ACTIVE)
        fail_msg("faults 0x%x", (unsigned)s.fw.out.faults);
    assert_int_equal(s.fw.n.bus_budget_faults, 0);
}

/* Bus-off, a transceiver fault or a controller problem of no known class:
 * the safe state in the same cycle. */
static void test_error_frames_that_are_faults_at_once(void **state)
{
    (void)state;
    static const struct {
        uint32_t id;
        uint8_t crtl;
    } cases[] = {{CAN_ERRF_BUSOFF, 0}, {CAN_ERRF_TRX, 0}, {CAN_ERRF_CRTL, 0}, {0x400, 0}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        static rig r;
        rig_init(&r);
        reach_active(&r);
        queue_error(&r, cases[i].id, cases[i].crtl);
        step(&r);
        if (r.fw.mode != FW_FAULT || !(r.fw.out.faults & SAFE_F_COMMS))
            fail_msg("error frame 0x%x: mode %s", (unsigned)cases[i].id, fw_mode_name(r.fw.mode));
        assert_int_equal(r.fw.n.bus_budget_faults, 0);
    }
}

/* A comms fault latches like any other and is reset like any other: once
 * the transport has been quiet for a cycle (no error frame, sends accepted),
 * a reset returns to STANDBY; while the trouble lasts the reset is refused. */
static void test_comms_fault_reset_once_the_bus_is_quiet(void **state)
{
    (void)state;
    static rig r;
    for (int kind = 0; kind < 3; kind++) {
        rig_init(&r);
        reach_active(&r);
        if (kind == 0) {
            can_frame err = {.id = 0x40, .error = true, .len = 8};
            queue_rx(&r.can, &err);
            step(&r);
        } else {
            r.can.send_status = kind == 1 ? CAN_E_FULL : CAN_E_IO;
            steps(&r, r.fw.cfg.max_tx_full + 1);
        }
        assert_int_equal(r.fw.mode, FW_FAULT);
        assert_true(r.fw.out.faults & SAFE_F_COMMS);
        if (kind > 0) { /* still refused: the reset is refused while sends fail */
            fw_request_mode(&r.fw, FW_REQ_RESET);
            steps(&r, 2);
            assert_int_equal(r.fw.mode, FW_FAULT);
            r.can.send_status = CAN_OK;
        }
        steps(&r, 20); /* latched with the cause gone */
        assert_int_equal(r.fw.mode, FW_FAULT);
        assert_true(r.fw.out.cmd.safe);
        fw_request_mode(&r.fw, FW_REQ_RESET);
        step(&r);
        if (r.fw.mode != FW_STANDBY)
            fail_msg("comms fault %d: reset refused with the bus quiet (faults 0x%x)", kind,
                     r.fw.out.faults);
        steps(&r, 20);
        assert_int_equal(r.fw.mode, FW_STANDBY);
        assert_int_equal(r.fw.out.faults, 0);
    }
}

static void test_foreign_frames_counted(void **state)
{
    (void)state;
    static rig r;
    rig_init(&r);
    reach_standby(&r);
    can_frame f;
    can_frame_make(&f, 0x555, false, NULL, 2, r.t_us);
    queue_rx(&r.can, &f);
    step(&r);
    assert_int_equal(r.fw.n.foreign_frames, 1);
    assert_int_equal(r.fw.n.last_foreign_id, 0x555);
    assert_int_equal(r.fw.mode, FW_STANDBY);
}

/* A staged profile waits for a heel strike while ACTIVE, and is applied at
 * once outside ACTIVE. */
/* Two reloads taken before the drive is up (no controller cycle between the
 * swaps) bring the active slot back to the one sealed at boot, with new
 * contents: it is sealed anew, not seen as corrupted. (The guard alone would
 * have latched SAFE_F_PROFILE, and no reset clears that.) */
static void test_two_swaps_without_a_cycle_reseal_the_slot(void **state)
{
    (void)state;
    rig r;
    rig_init(&r);
    prof_profile b = fixture_profile(), c = fixture_profile();
    b.walk.seg[0].kd_nm_s_per_rad = 0.6f;
    c.walk.seg[0].kd_nm_s_per_rad = 0.7f;
    assert_int_equal(fw_stage_profile(&r.fw, &b), PROF_OK);
    step(&r);
    assert_int_equal(r.fw.active, 1);
    assert_int_equal(fw_stage_profile(&r.fw, &c), PROF_OK);
    step(&r);
    assert_int_equal(r.fw.active, 0);
    bring_to_standby(&r);
    steps(&r, 30);
    assert_int_equal(r.fw.out.faults, 0);
    assert_int_equal(r.fw.mode, FW_STANDBY);
    assert_near(fw_active_profile(&r.fw)->walk.seg[0].kd_nm_s_per_rad, 0.7, 1e-6);
}

static void test_profile_swap_only_at_heel_strike_or_outside_active(void **state)
{
    (void)state;
    static rig r;
    rig_init(&r);
    reach_active(&r);
    prof_profile next = fixture_profile();
    strcpy(next.name, "next");
    r.load_n = 10.0f; /* swing */
    steps(&r, 500);
    assert_int_equal(fw_stage_profile(&r.fw, &next), PROF_OK);
    steps(&r, 300); /* mid-stride, no heel strike */
    assert_string_equal(fw_active_profile(&r.fw)->name, "fixture");
    assert_int_equal(r.fw.n.profile_swaps, 0);
    r.load_n = 600.0f; /* heel strike after the debounce */
    bool swapped_at_strike = false;
    for (int i = 0; i < 50 && r.fw.n.profile_swaps == 0; i++) {
        step(&r);
        swapped_at_strike = r.fw.out.heel_strike;
    }
    assert_int_equal(r.fw.n.profile_swaps, 1);
    assert_true(swapped_at_strike);
    assert_string_equal(fw_active_profile(&r.fw)->name, "next");

    /* STANDBY: the next tick applies it */
    fw_request_mode(&r.fw, FW_REQ_STANDBY);
    step(&r);
    prof_profile third = fixture_profile();
    strcpy(third.name, "third");
    assert_int_equal(fw_stage_profile(&r.fw, &third), PROF_OK);
    step(&r);
    assert_string_equal(fw_active_profile(&r.fw)->name, "third");

    /* an invalid profile is refused and nothing is staged */
    prof_profile bad = fixture_profile();
    bad.walk.n = PD_MAX_SEGMENTS + 1;
    assert_int_not_equal(fw_stage_profile(&r.fw, &bad), PROF_OK);
    assert_false(r.fw.staged);
    assert_int_equal(r.fw.n.profile_rejects, 1);
}

/* The safe state on an MIT drive: the frame is exactly damping (t_ff 0,
 * kp 0, kd = kd_safe through the transmission), never zero damping. */
static void test_safe_state_command_bytes_mit(void **state)
{
    (void)state;
    static fake_can can;
    memset(&can, 0, sizeof can);
    can.port.ops = &fake_can_ops;
    static mit_driver mit;
    const motor_transmission tx = {8.0f, 1.0f, 0.0f};
    mit_driver_init(&mit, mit_model_ranges(MIT_AK80_9), 1, 0x000, &tx);
    fw_config cfg;
    fw_default_config(&cfg, 1000.0f);
    const prof_profile p = fixture_profile();
    static fw_state fw;
    fw_init(&fw, &cfg, &mit.base, &can.port, &p);
    fw_request_mode(&fw, FW_REQ_START);
    uint64_t t = 1000000;
    for (int i = 0; i < 100 && fw.mode != FW_STANDBY; i++) {
        t += PERIOD_US;
        can_frame reply = {.id = 0, .len = 8, .t_us = t};
        const mit_reply rep = {.id = 1, .temp_c = 30};
        mit_encode_reply(&mit.ranges, &rep, reply.data);
        queue_rx(&can, &reply);
        can_frame load;
        loadcell_encode(&cfg.loadcell, 0.0f, t, &load);
        queue_rx(&can, &load);
        can.tx_n = 0;
        fw_tick(&fw, t);
    }
    assert_int_equal(fw.mode, FW_STANDBY);
    assert_int_equal(can.tx_n, 1);
    const mit_command expect = {.p_des_rad = 0.0f,
                                .v_des_rad_s = 0.0f,
                                .kp = 0.0f,
                                .kd = cfg.ctl.safety.kd_safe_nm_s_per_rad / (8.0f * 8.0f),
                                .t_ff_nm = 0.0f};
    uint8_t bytes[8];
    uint32_t clamped = 0;
    assert_true(mit_encode_command(&mit.ranges, &expect, bytes, &clamped));
    assert_int_equal(can.tx[0].id, 1);
    assert_memory_equal(can.tx[0].data, bytes, 8);
    mit_command got;
    assert_true(mit_decode_command(&mit.ranges, can.tx[0].data, 8, &got));
    assert_true(got.kd > 0.0f);
    assert_near(got.kp, 0.0, 0.0);
    assert_near(got.t_ff_nm, 0.0, 36.0 / 4095);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_boot_and_idle_send_nothing),
        cmocka_unit_test(test_request_before_first_tick_is_kept),
        cmocka_unit_test(test_calibration_counts_fresh_replies_only),
        cmocka_unit_test(test_calibration_timeout_is_a_bringup_fault),
        cmocka_unit_test(test_invalid_timeout_never_waits),
        cmocka_unit_test(test_bringup_fault_holds_with_a_talking_drive),
        cmocka_unit_test(test_silent_load_cell_is_stale),
        cmocka_unit_test(test_silent_drive_never_turns_fresh),
        cmocka_unit_test(test_zero_on_calibrate),
        cmocka_unit_test(test_active_and_standby_only_on_request),
        cmocka_unit_test(test_stop_from_every_running_state),
        cmocka_unit_test(test_fault_latches_until_reset_without_cause),
        cmocka_unit_test(test_comms_fault_rules),
        cmocka_unit_test(test_error_frames_within_the_budget),
        cmocka_unit_test(test_error_frames_that_are_faults_at_once),
        cmocka_unit_test(test_comms_fault_reset_once_the_bus_is_quiet),
        cmocka_unit_test(test_foreign_frames_counted),
        cmocka_unit_test(test_profile_swap_only_at_heel_strike_or_outside_active),
        cmocka_unit_test(test_two_swaps_without_a_cycle_reseal_the_slot),
        cmocka_unit_test(test_safe_state_command_bytes_mit),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
