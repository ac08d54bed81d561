/* SPDX-License-Identifier: Apache-2.0 */
#include "hal/motor_cia402.h"

#include <math.h>
#include <string.h>

/* Statusword patterns (mask, value), in the order they are tested. */
static const struct {
    uint16_t mask, value;
    cia402_state state;
} sw_table[] = {
    {0x004F, 0x0000, CIA402_NOT_READY},
    {0x004F, 0x0040, CIA402_SWITCH_ON_DISABLED},
    {0x006F, 0x0021, CIA402_READY_TO_SWITCH_ON},
    {0x006F, 0x0023, CIA402_SWITCHED_ON},
    {0x006F, 0x0027, CIA402_OPERATION_ENABLED},
    {0x006F, 0x0007, CIA402_QUICK_STOP_ACTIVE},
    {0x004F, 0x000F, CIA402_FAULT_REACTION_ACTIVE},
    {0x004F, 0x0008, CIA402_FAULT},
};

cia402_state cia402_decode_statusword(uint16_t sw)
{
    for (size_t i = 0; i < sizeof sw_table / sizeof sw_table[0]; i++)
        if ((sw & sw_table[i].mask) == sw_table[i].value)
            return sw_table[i].state;
    return CIA402_UNKNOWN;
}

uint16_t cia402_encode_statusword(cia402_state s)
{
    for (size_t i = 0; i < sizeof sw_table / sizeof sw_table[0]; i++)
        if (sw_table[i].state == s)
            return sw_table[i].value;
    return 0;
}

const char *cia402_state_name(cia402_state s)
{
    static const char *const names[] = {"not_ready_to_switch_on",
                                        "switch_on_disabled",
                                        "ready_to_switch_on",
                                        "switched_on",
                                        "operation_enabled",
                                        "quick_stop_active",
                                        "fault_reaction_active",
                                        "fault",
                                        "unknown"};
    return (unsigned)s <= CIA402_UNKNOWN ? names[s] : "unknown";
}

uint16_t cia402_next_controlword(cia402_state s, bool *fault_phase)
{
    switch (s) {
    case CIA402_SWITCH_ON_DISABLED:
    case CIA402_QUICK_STOP_ACTIVE:
        return CIA402_CW_SHUTDOWN;
    case CIA402_READY_TO_SWITCH_ON:
        return CIA402_CW_SWITCH_ON;
    case CIA402_SWITCHED_ON:
    case CIA402_OPERATION_ENABLED:
        return CIA402_CW_ENABLE;
    case CIA402_FAULT:
        *fault_phase = !*fault_phase;
        return *fault_phase ? CIA402_CW_DISABLE_VOLTAGE : CIA402_CW_FAULT_RESET; /* rising edge */
    default:
        return CIA402_CW_DISABLE_VOLTAGE;
    }
}

static uint16_t u16le(const uint8_t *d)
{
    return (uint16_t)(d[0] | (d[1] << 8));
}

static int32_t i32le(const uint8_t *d)
{
    return (int32_t)((uint32_t)d[0] | ((uint32_t)d[1] << 8) | ((uint32_t)d[2] << 16) |
                     ((uint32_t)d[3] << 24));
}

bool cia402_decode_emcy(const uint8_t *d, uint8_t len, cia402_emcy *out)
{
    if (len != 8)
        return false;
    out->code = u16le(d);
    out->error_register = d[2];
    memcpy(out->vendor, d + 3, 5);
    return true;
}

bool cia402_decode_tpdo1(const uint8_t *d, uint8_t len, uint16_t *statusword, int16_t *torque_pm)
{
    if (len != 4)
        return false;
    *statusword = u16le(d);
    *torque_pm = (int16_t)u16le(d + 2);
    return true;
}

bool cia402_decode_tpdo2(const uint8_t *d, uint8_t len, int32_t *position, int32_t *velocity)
{
    if (len != 8)
        return false;
    *position = i32le(d);
    *velocity = i32le(d + 4);
    return true;
}

bool cia402_decode_heartbeat(const uint8_t *d, uint8_t len, uint8_t *nmt_state)
{
    if (len != 1)
        return false;
    *nmt_state = d[0] & CIA402_NMT_STATE_MASK;
    return true;
}

void cia402_encode_rpdo1(uint16_t controlword, int16_t torque_pm, uint8_t out[4])
{
    out[0] = (uint8_t)controlword;
    out[1] = (uint8_t)(controlword >> 8);
    out[2] = (uint8_t)((uint16_t)torque_pm);
    out[3] = (uint8_t)((uint16_t)torque_pm >> 8);
}

bool cia402_decode_rpdo1(const uint8_t *d, uint8_t len, uint16_t *controlword, int16_t *torque_pm)
{
    if (len != 4)
        return false;
    *controlword = u16le(d);
    *torque_pm = (int16_t)u16le(d + 2);
    return true;
}

bool cia402_torque_to_pm(float torque_nm, float rated_nm, int16_t max_pm, int16_t *out)
{
    if (!isfinite(torque_nm) || !(rated_nm > 0.0f) || max_pm <= 0)
        return false;
    double pm = round((double)torque_nm / (double)rated_nm * 1000.0);
    pm = pm > max_pm ? max_pm : (pm < -max_pm ? -max_pm : pm);
    *out = (int16_t)pm;
    return true;
}

/* ---- driver ------------------------------------------------------------------ */

static int heartbeat_frame(cia402_driver *d, uint64_t t_us, can_frame *out)
{
    if (d->t_heartbeat_tx_us != 0 && t_us - d->t_heartbeat_tx_us < d->cfg.heartbeat_period_us)
        return 0;
    d->t_heartbeat_tx_us = t_us;
    const uint8_t operational = 5;
    can_frame_make(out, CIA402_COB_HEARTBEAT + d->cfg.host_node, false, &operational, 1, t_us);
    return 1;
}

enum { CIA402_STEP_SDO, CIA402_STEP_NMT, CIA402_STEP_ENABLE };

/* now - then, or 0 when then is later (a frame stamped after the cycle began). */
static uint64_t elapsed_us(uint64_t now, uint64_t then)
{
    return now > then ? now - then : 0;
}

static bool step_due(const cia402_driver *d, uint64_t t_us)
{
    return d->t_step_us == 0 || elapsed_us(t_us, d->t_step_us) >= CIA402_SDO_RETRY_US;
}

/* Expedited SDO download, 1 byte: modes of operation = CST. */
static int sdo_mode_request(cia402_driver *d, uint64_t t_us, can_frame *out)
{
    const uint8_t sdo[8] = {CIA402_SDO_DOWNLOAD_1B,
                            CIA402_OBJ_MODE & 0xFFu,
                            CIA402_OBJ_MODE >> 8,
                            0,
                            CIA402_MODE_CST,
                            0,
                            0,
                            0};
    can_frame_make(out, CIA402_COB_SDO_RX + d->cfg.node, false, sdo, 8, t_us);
    d->t_step_us = t_us;
    d->sdo_requests++;
    return 1;
}

static int nmt_start_request(cia402_driver *d, uint64_t t_us, can_frame *out)
{
    const uint8_t nmt[2] = {CIA402_NMT_START, d->cfg.node};
    can_frame_make(out, CIA402_COB_NMT, false, nmt, 2, t_us);
    d->t_step_us = t_us;
    d->nmt_starts++;
    return 1;
}

/* The controlword towards OPERATION ENABLED, with SYNC and the heartbeat. */
static int enable_frames(cia402_driver *d, uint64_t t_us, can_frame *out)
{
    uint8_t pdo[4];
    cia402_encode_rpdo1(cia402_next_controlword(d->state, &d->fault_phase), 0, pdo);
    int n = 0;
    can_frame_make(&out[n++], CIA402_COB_RPDO1 + d->cfg.node, false, pdo, 4, t_us);
    can_frame_make(&out[n++], CIA402_COB_SYNC, false, NULL, 0, t_us);
    n += heartbeat_frame(d, t_us, &out[n]);
    return n;
}

static int c4_start(motor_driver *base, uint64_t t_us, can_frame *out, int max, bool *ready)
{
    cia402_driver *d = (cia402_driver *)base;
    *ready = false;
    if (max < 3)
        return 0;
    if (d->start_step == CIA402_STEP_SDO && d->sdo_confirmed) {
        d->start_step = CIA402_STEP_NMT;
        d->t_step_us = 0;
    }
    if (d->start_step == CIA402_STEP_SDO)
        return step_due(d, t_us) ? sdo_mode_request(d, t_us, out) : 0;
    if (d->start_step == CIA402_STEP_NMT && d->state != CIA402_UNKNOWN)
        d->start_step = CIA402_STEP_ENABLE; /* a status PDO came: the node is operational */
    if (d->start_step == CIA402_STEP_NMT) {
        int n = step_due(d, t_us) ? nmt_start_request(d, t_us, out) : 0;
        /* SYNC too: a node already operational answers it with its PDOs */
        can_frame_make(&out[n++], CIA402_COB_SYNC, false, NULL, 0, t_us);
        return n + heartbeat_frame(d, t_us, &out[n]);
    }
    if (d->state == CIA402_OPERATION_ENABLED) {
        *ready = true;
        return 0;
    }
    return enable_frames(d, t_us, out);
}

static int c4_command(motor_driver *base, const motor_command *cmd, uint64_t t_us, can_frame *out,
                      int max)
{
    cia402_driver *d = (cia402_driver *)base;
    if (max < 3)
        return 0;
    int16_t pm;
    if (!cia402_torque_to_pm(cmd->torque_nm, d->cfg.rated_torque_nm, d->cfg.max_torque_pm, &pm)) {
        d->refused_commands++;
        return -1;
    }
    if (pm == d->cfg.max_torque_pm || pm == -d->cfg.max_torque_pm)
        d->clamped_commands++;
    if (d->heartbeat_seen && elapsed_us(t_us, d->t_heartbeat_rx_us) > d->cfg.heartbeat_timeout_us)
        d->base.state.error |= MOTOR_ERR_HEARTBEAT;
    uint8_t pdo[4];
    cia402_encode_rpdo1(CIA402_CW_ENABLE, pm, pdo);
    int n = 0;
    can_frame_make(&out[n++], CIA402_COB_RPDO1 + d->cfg.node, false, pdo, 4, t_us);
    can_frame_make(&out[n++], CIA402_COB_SYNC, false, NULL, 0, t_us);
    n += heartbeat_frame(d, t_us, &out[n]);
    return n;
}

static int c4_stop(motor_driver *base, uint64_t t_us, can_frame *out, int max)
{
    cia402_driver *d = (cia402_driver *)base;
    if (max < 2)
        return 0;
    uint8_t pdo[4];
    cia402_encode_rpdo1(CIA402_CW_QUICK_STOP, 0, pdo);
    can_frame_make(&out[0], CIA402_COB_RPDO1 + d->cfg.node, false, pdo, 4, t_us);
    can_frame_make(&out[1], CIA402_COB_SYNC, false, NULL, 0, t_us);
    d->start_step = CIA402_STEP_ENABLE;
    return 2;
}

static uint32_t u32le(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

/* The drive's answer to the mode download: a confirmation or an abort. */
static void sdo_answer(cia402_driver *d, const can_frame *f)
{
    const bool about_mode = f->len == 8 && f->data[1] == (CIA402_OBJ_MODE & 0xFFu) &&
                            f->data[2] == CIA402_OBJ_MODE >> 8 && f->data[3] == 0;
    if (!about_mode) {
        d->bad_frames++;
        return;
    }
    if (f->data[0] == CIA402_SDO_DOWNLOAD_ACK)
        d->sdo_confirmed = true;
    else if (f->data[0] == CIA402_SDO_ABORT)
        d->sdo_abort_code = u32le(f->data + 4);
    else
        d->bad_frames++;
}

static motor_rx c4_receive(motor_driver *base, const can_frame *f)
{
    cia402_driver *d = (cia402_driver *)base;
    if (f->error || f->extended || f->remote)
        return MOTOR_RX_NOT_MINE;
    const uint32_t node = d->cfg.node;
    motor_state *st = &d->base.state;
    if (f->id == CIA402_COB_TPDO1 + node) {
        uint16_t sw;
        int16_t pm;
        if (!cia402_decode_tpdo1(f->data, f->len, &sw, &pm)) {
            d->bad_frames++;
            return MOTOR_RX_TAKEN;
        }
        d->statusword = sw;
        d->state = cia402_decode_statusword(sw);
        st->torque_nm = (float)pm * d->cfg.rated_torque_nm / 1000.0f;
        st->saturated &= ~(uint32_t)MOTOR_SAT_TORQUE;
        if (pm == INT16_MIN || pm == INT16_MAX)
            st->saturated |= MOTOR_SAT_TORQUE;
        st->error &= ~(uint32_t)(MOTOR_ERR_FAULT_STATE | MOTOR_ERR_NOT_ENABLED);
        if (d->state == CIA402_FAULT || d->state == CIA402_FAULT_REACTION_ACTIVE)
            st->error |= MOTOR_ERR_FAULT_STATE;
        else if (d->start_step == CIA402_STEP_ENABLE && d->state != CIA402_OPERATION_ENABLED)
            st->error |= MOTOR_ERR_NOT_ENABLED;
        return MOTOR_RX_TAKEN; /* a fresh state needs the position too: TPDO2 completes it */
    }
    if (f->id == CIA402_COB_TPDO2 + node) {
        int32_t pos, vel;
        if (!cia402_decode_tpdo2(f->data, f->len, &pos, &vel)) {
            d->bad_frames++;
            return MOTOR_RX_TAKEN;
        }
        st->angle_rad = (float)pos / d->cfg.counts_per_rad;
        st->velocity_rad_s = (float)vel / d->cfg.velocity_units_per_rad_s;
        st->saturated &= ~(uint32_t)(MOTOR_SAT_ANGLE | MOTOR_SAT_VELOCITY);
        if (pos == INT32_MIN || pos == INT32_MAX)
            st->saturated |= MOTOR_SAT_ANGLE;
        if (vel == INT32_MIN || vel == INT32_MAX)
            st->saturated |= MOTOR_SAT_VELOCITY;
        st->t_us = f->t_us;
        st->replies++;
        return MOTOR_RX_STATE;
    }
    if (f->id == CIA402_COB_EMCY + node && f->len > 0) {
        if (cia402_decode_emcy(f->data, f->len, &d->last_emcy)) {
            d->emcy_count++;
            if (d->last_emcy.code != CIA402_EMCY_NONE)
                st->error |= MOTOR_ERR_OTHER;
            else
                st->error &= ~(uint32_t)MOTOR_ERR_OTHER; /* the drive's error reset */
        } else {
            d->bad_frames++;
        }
        return MOTOR_RX_TAKEN;
    }
    if (f->id == CIA402_COB_SDO_TX + node) {
        sdo_answer(d, f);
        return MOTOR_RX_TAKEN;
    }
    if (f->id == CIA402_COB_HEARTBEAT + node) {
        uint8_t s;
        if (!cia402_decode_heartbeat(f->data, f->len, &s)) {
            d->bad_frames++;
            return MOTOR_RX_TAKEN;
        }
        d->nmt_state = s;
        d->heartbeat_seen = true;
        d->t_heartbeat_rx_us = f->t_us;
        st->error &= ~(uint32_t)MOTOR_ERR_HEARTBEAT;
        return MOTOR_RX_TAKEN;
    }
    /* the COB-IDs are node-based: a frame on any other ID is not this drive's */
    d->foreign_frames++;
    return MOTOR_RX_NOT_MINE;
}

static const motor_driver_ops c4_ops = {c4_start, c4_command, c4_stop, c4_receive};

void cia402_driver_init(cia402_driver *d, const cia402_config *cfg, const motor_transmission *tx)
{
    memset(d, 0, sizeof *d);
    d->base.ops = &c4_ops;
    d->base.tx = *tx;
    d->cfg = *cfg;
    d->state = CIA402_UNKNOWN;
    /* 32-bit position and velocity, 16-bit torque in per mille of the rated torque */
    d->base.range =
        (motor_range){.angle_rad = (float)INT32_MAX / cfg->counts_per_rad,
                      .velocity_rad_s = (float)INT32_MAX / cfg->velocity_units_per_rad_s,
                      .torque_nm = (float)INT16_MAX / 1000.0f * cfg->rated_torque_nm};
}
