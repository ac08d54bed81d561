/* SPDX-License-Identifier: Apache-2.0 */
#include "firmware/fw.h"

#include <stdio.h>
#include <string.h>

#include "firmware/device.h"

#define MAX_RX_PER_TICK            32
#define MAX_TX_PER_TICK            4
#define AGE_MAX                    UINT16_MAX
#define FW_CALIBRATE_TIMEOUT_MAX_S 60.0f

const char *fw_mode_name(fw_mode m)
{
    static const char *const names[] = {"BOOT", "IDLE", "CALIBRATE", "STANDBY", "ACTIVE", "FAULT"};
    return (unsigned)m <= FW_FAULT ? names[m] : "UNKNOWN";
}

const char *fw_fault_name(uint32_t bit)
{
    static const char *const names[FW_NUM_FAULTS] = {"bringup"};
    for (int i = 0; i < FW_NUM_FAULTS; i++)
        if (bit == (1u << i))
            return names[i];
    return "unknown";
}

void fw_default_config(fw_config *c, float rate_hz)
{
    memset(c, 0, sizeof *c);
    device_default_config(&c->ctl, rate_hz);
    c->rate_hz = rate_hz;
    loadcell_default(&c->loadcell);
    c->calibrate_replies = 20;
    c->zero_on_calibrate = false;
    c->driver_pd = false;
    c->max_tx_full = 3;
    c->bus_errors_per_s = FW_BUS_ERRORS_PER_S;
    c->calibrate_timeout_s = 2.0f;
}

bool fw_config_check(const fw_config *c, const motor_driver *drv, char *err, size_t n)
{
    const safe_params *s = &c->ctl.safety;
    if (!safe_params_valid(s)) {
        snprintf(err, n, "supervisor parameters out of range (control/safety.h)");
        return false;
    }
    if (!(c->rate_hz >= FW_RATE_MIN_HZ && c->rate_hz <= FW_RATE_MAX_HZ) ||
        c->bus_errors_per_s > FW_BUS_ERRORS_MAX_PER_S) {
        snprintf(err, n, "loop rate %g Hz (%d..%d) or error budget %u per s (0..%d) out of range",
                 (double)c->rate_hz, FW_RATE_MIN_HZ, FW_RATE_MAX_HZ, (unsigned)c->bus_errors_per_s,
                 FW_BUS_ERRORS_MAX_PER_S);
        return false;
    }
    if (!motor_transmission_valid(&drv->tx)) {
        snprintf(err, n, "transmission invalid: ratio %g, direction %g", (double)drv->tx.ratio,
                 (double)drv->tx.direction);
        return false;
    }
    motor_range joint;
    motor_joint_range(drv, &joint);
    if (!(s->velocity_max_rad_s < joint.velocity_rad_s)) {
        snprintf(
            err, n,
            "velocity limit %.3g rad/s is not inside what the drive can report at the "
            "joint (+-%.4g rad/s: +-%.4g rad/s at the drive / ratio %g), so it could never "
            "trigger; lower the limit or the ratio, or use a drive with a wider velocity range",
            (double)s->velocity_max_rad_s, (double)joint.velocity_rad_s,
            (double)drv->range.velocity_rad_s, (double)drv->tx.ratio);
        return false;
    }
    return true;
}

void fw_init(fw_state *fw, const fw_config *cfg, motor_driver *drv, can_port *can,
             const prof_profile *initial)
{
    memset(fw, 0, sizeof *fw);
    fw->cfg = *cfg;
    fw->drv = drv;
    fw->can = can;
    fw->mode = FW_BOOT;
    ctl_init(&fw->ctl);
    fw->profiles[0] = *initial;
    ctl_seal(&fw->ctl, &fw->cfg.ctl, &fw->profiles[0]); /* not in the first tick */
    fw->driver_age = AGE_MAX;
    fw->load_age = AGE_MAX;
}

void fw_request_mode(fw_state *fw, fw_request r)
{
    fw->req = r;
}

const prof_profile *fw_active_profile(const fw_state *fw)
{
    return &fw->profiles[fw->active];
}

prof_error fw_stage_profile(fw_state *fw, const prof_profile *p)
{
    int where;
    const prof_error e = prof_validate(p, fw->cfg.ctl.safety.hw_torque_max_nm, &where);
    if (e != PROF_OK) {
        fw->n.profile_rejects++;
        return e;
    }
    prof_profile *slot = &fw->profiles[!fw->active];
    if (fw->ctl.guard.prof == slot)
        guard_init(&fw->ctl.guard); /* sealed before two swaps without a cycle: seal it anew */
    *slot = *p;
    fw->staged = true;
    return PROF_OK;
}

static uint16_t age_next(uint16_t a)
{
    return a == AGE_MAX ? AGE_MAX : (uint16_t)(a + 1);
}

/* The error frame's classes counted, then the policy of hal/can_error.h. */
static void count_error_frame(fw_state *fw, const can_frame *f)
{
    fw->n.error_frames++;
    const uint32_t classes = can_error_classes(f);
    for (int c = 0; c < CAN_EC_COUNT; c++)
        fw->n.error_classes[c] += (classes >> c) & 1u;
    const can_error_action a = can_error_mask_action(classes);
    if (a == CAN_EA_SAFE_STATE) {
        fw->comms_fault = true;
    } else if (a == CAN_EA_TOLERATE) {
        const uint32_t per_error = (uint32_t)fw->cfg.rate_hz;
        const uint32_t limit = (uint32_t)fw->cfg.bus_errors_per_s * per_error;
        fw->bus_error_level += per_error;
        if (fw->bus_error_level > limit) {
            fw->bus_error_level = limit + per_error; /* saturates: a flood cannot wrap it */
            fw->comms_fault = true;
            fw->n.bus_budget_faults++;
        }
    }
}

/* The error budget drains bus_errors_per_s per second. */
static void drain_error_budget(fw_state *fw)
{
    const uint32_t d = fw->cfg.bus_errors_per_s;
    fw->bus_error_level = fw->bus_error_level > d ? fw->bus_error_level - d : 0;
}

static void count_drive_frame(fw_state *fw, const can_frame *f, motor_rx rx, bool *fresh_drive)
{
    if (rx == MOTOR_RX_NOT_MINE) {
        fw->n.foreign_frames++;
        fw->n.last_foreign_id = f->id;
        return;
    }
    fw->n.driver_frames++;
    *fresh_drive |= rx == MOTOR_RX_STATE;
}

static void read_inputs(fw_state *fw)
{
    bool fresh_drive = false, fresh_load = false;
    drain_error_budget(fw);
    for (int i = 0; i < MAX_RX_PER_TICK; i++) {
        can_frame f;
        if (can_recv(fw->can, &f, 0) != CAN_OK)
            break;
        fw->n.frames_rx++;
        if (f.error) {
            count_error_frame(fw, &f);
            continue;
        }
        float load;
        if (loadcell_decode(&fw->cfg.loadcell, &f, &load)) {
            fw->load_n = load;
            fresh_load = true;
            fw->n.loadcell_frames++;
        } else {
            count_drive_frame(fw, &f, motor_offer(fw->drv, &f, &fw->joint), &fresh_drive);
        }
    }
    fw->driver_age = fresh_drive ? 0 : age_next(fw->driver_age);
    fw->load_age = fresh_load ? 0 : age_next(fw->load_age);
}

static void send_frames(fw_state *fw, const can_frame *f, int n)
{
    for (int i = 0; i < n; i++) {
        const can_status s = can_send(fw->can, &f[i]);
        if (s == CAN_OK) {
            fw->n.frames_tx++;
            fw->tx_full_run = 0;
        } else if (s == CAN_E_FULL) {
            /* never resend: the next cycle carries a fresh command */
            fw->n.tx_full++;
            if (++fw->tx_full_run >= fw->cfg.max_tx_full)
                fw->comms_fault = true;
        } else {
            fw->n.tx_failed++;
            fw->comms_fault = true;
        }
    }
}

static void send_motor(fw_state *fw, const motor_command *m, uint64_t t_us)
{
    can_frame f[MAX_TX_PER_TICK];
    const int n = motor_send(fw->drv, m, t_us, f, MAX_TX_PER_TICK);
    if (n > 0)
        send_frames(fw, f, n);
}

/* Damping: the drive closes kd on its own, fresh velocity. */
static motor_command damping(float kd_nm_s_per_rad)
{
    return (motor_command){.torque_nm = 0.0f, .pd = true, .kd_nm_s_per_rad = kd_nm_s_per_rad};
}

static void send_command(fw_state *fw, uint64_t t_us)
{
    const safe_command *c = &fw->out.cmd;
    motor_command m;
    if (c->safe) {
        m = damping(c->kd_nm_s_per_rad);
    } else if (fw->cfg.driver_pd) {
        m = (motor_command){.torque_nm = c->torque_ff_nm,
                            .pd = true,
                            .position_rad = c->theta_ref_rad,
                            .velocity_rad_s = c->omega_ref_rad_s,
                            .kp_nm_per_rad = c->kp_nm_per_rad,
                            .kd_nm_s_per_rad = c->kd_nm_s_per_rad};
    } else {
        m = (motor_command){.torque_nm = c->torque_nm};
    }
    send_motor(fw, &m, t_us);
}

/* An invalid timeout times out at once: bring-up never waits unbounded. */
static bool calibrate_timed_out(const fw_state *fw, uint64_t t_us)
{
    const float s = fw->cfg.calibrate_timeout_s;
    if (!(s > 0.0f && s <= FW_CALIBRATE_TIMEOUT_MAX_S))
        return true;
    return t_us - fw->t_calibrate_us > (uint64_t)(s * 1e6f);
}

static void step_mode(fw_state *fw, uint64_t t_us, bool *enable, bool *reset)
{
    const fw_request r = fw->req;
    fw->req = FW_REQ_NONE;
    *enable = false;
    *reset = false;
    can_frame f[MAX_TX_PER_TICK];
    if (r == FW_REQ_STOP && fw->mode != FW_IDLE && fw->mode != FW_BOOT) {
        send_frames(fw, f, fw->drv->ops->stop(fw->drv, t_us, f, MAX_TX_PER_TICK));
        fw->mode = FW_IDLE;
        return;
    }
    switch (fw->mode) {
    case FW_BOOT:
        fw->mode = FW_IDLE;
        fw->req = r; /* a request made before the first tick is kept for IDLE */
        break;
    case FW_IDLE:
        if (r == FW_REQ_START) {
            fw->mode = FW_CALIBRATE;
            fw->calib_seen = 0;
            fw->t_calibrate_us = t_us;
            fw->fw_faults = 0;
        }
        break;
    case FW_CALIBRATE: {
        bool ready = false;
        const int n = fw->drv->ops->start(fw->drv, t_us, f, MAX_TX_PER_TICK, &ready);
        send_frames(fw, f, n);
        if (ready && fw->driver_age == 0)
            fw->calib_seen++;
        if (calibrate_timed_out(fw, t_us)) {
            fw->fw_faults |= FW_FAULT_BRINGUP;
            fw->mode = FW_FAULT;
        } else if (fw->calib_seen >= fw->cfg.calibrate_replies) {
            if (fw->cfg.zero_on_calibrate) {
                fw->drv->tx.zero_rad +=
                    fw->drv->tx.direction * fw->drv->tx.ratio * fw->joint.angle_rad;
                fw->joint.angle_rad = 0.0f;
            }
            fw->mode = FW_STANDBY;
        }
        break;
    }
    case FW_STANDBY:
        if (r == FW_REQ_ACTIVATE)
            fw->mode = FW_ACTIVE;
        break;
    case FW_ACTIVE:
        if (r == FW_REQ_STANDBY)
            fw->mode = FW_STANDBY;
        break;
    case FW_FAULT:
        *reset = r == FW_REQ_RESET && fw->fw_faults == 0;
        break;
    }
    *enable = fw->mode == FW_ACTIVE;
}

void fw_tick(fw_state *fw, uint64_t t_us)
{
    fw->cycle++;
    read_inputs(fw);
    const fw_mode before = fw->mode;
    bool enable, reset;
    step_mode(fw, t_us, &enable, &reset);

    const bool running = fw->mode == FW_STANDBY || fw->mode == FW_ACTIVE || fw->mode == FW_FAULT;
    if (running) {
        if (before == FW_CALIBRATE)
            ctl_restart(&fw->ctl); /* the controller starts with the drive up */
        const ctl_input in = {.t_us = t_us,
                              .angle_rad = fw->joint.angle_rad,
                              .velocity_rad_s = fw->joint.velocity_rad_s,
                              .temp_c = fw->joint.temp_c,
                              .load_n = fw->load_n,
                              .torque_meas_nm = fw->joint.torque_nm,
                              /* what the last tick commanded (cleared when it did not run) */
                              .torque_cmd_prev_nm = fw->out.cmd.torque_nm,
                              .driver_age_cycles = fw->driver_age,
                              .load_age_cycles = fw->load_age,
                              .driver_error = fw->joint.error != 0,
                              .angle_saturated = (fw->joint.saturated & MOTOR_SAT_ANGLE) != 0,
                              .velocity_saturated = (fw->joint.saturated & MOTOR_SAT_VELOCITY) != 0,
                              .torque_saturated = (fw->joint.saturated & MOTOR_SAT_TORQUE) != 0,
                              .comms_fault = fw->comms_fault,
                              .enable = enable,
                              .reset = reset};
        ctl_step(&fw->ctl, &fw->cfg.ctl, fw_active_profile(fw), &in, &fw->out);
        /* A cause of this cycle only: the supervisor latches it, and a reset
         * needs a cycle without new transport trouble. */
        fw->comms_fault = false;
        if (fw->out.faults != 0 || fw->fw_faults != 0) {
            fw->mode = FW_FAULT;
        } else if (fw->mode == FW_FAULT) {
            fw->mode = FW_STANDBY; /* reset accepted: no cause left */
        }
        send_command(fw, t_us);
    } else {
        memset(&fw->out, 0, sizeof fw->out);
        if (fw->mode == FW_CALIBRATE && fw->calib_seen > 0) {
            const motor_command m = damping(fw->cfg.ctl.safety.kd_safe_nm_s_per_rad);
            send_motor(fw, &m, t_us);
        }
    }

    if (fw->staged && (fw->out.heel_strike || fw->mode != FW_ACTIVE)) {
        fw->active = !fw->active;
        fw->staged = false;
        fw->n.profile_swaps++;
    }

    fw->rec = (fw_record){.t_us = t_us,
                          .cycle = fw->cycle,
                          .mode = fw->mode,
                          .phase = fw->out.phase,
                          .walking = fw->out.walking,
                          .heel_strike = fw->out.heel_strike,
                          .angle_rad = fw->joint.angle_rad,
                          .velocity_rad_s = fw->joint.velocity_rad_s,
                          .load_n = fw->load_n,
                          .torque_ff_nm = fw->out.torque_ff_nm,
                          .torque_pd_nm = fw->out.torque_pd_nm,
                          .torque_cmd_nm = fw->out.cmd.torque_nm,
                          .torque_drive_nm = fw->joint.torque_nm,
                          .temp_c = fw->joint.temp_c,
                          .faults = fw->out.faults,
                          .fw_faults = fw->fw_faults,
                          .driver_age = fw->driver_age};
}
