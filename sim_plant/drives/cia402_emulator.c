/* SPDX-License-Identifier: Apache-2.0 */
#include "sim_plant/drives/cia402_emulator.h"

#include <math.h>
#include <string.h>

void cia402_emu_default_params(cia402_emu_params *p, uint8_t node)
{
    memset(p, 0, sizeof *p);
    /* an EC motor with a 100:1 stage to the ankle: 1.5 N*m rated x 100 = 150 N*m */
    p->cfg = (cia402_config){.node = node,
                             .host_node = CIA402_NODE_MAX,
                             .rated_torque_nm = 1.5f,
                             .max_torque_pm = 1000,
                             .counts_per_rad = 4096.0f * 4.0f / (2.0f * 3.14159265f),
                             .velocity_units_per_rad_s = 60.0f / (2.0f * 3.14159265f),
                             .heartbeat_period_us = 100000,
                             .heartbeat_timeout_us = 300000};
    p->tx = (motor_transmission){.ratio = 100.0f, .direction = 1.0f, .zero_rad = 0.0f};
    actuator_default_params(&p->act, 1.5f);
    p->act.rotor_inertia_kgm2 = 3.5e-6f;
    p->act.friction_nm = 0.002f;
    p->act.viscous_nm_s_per_rad = 0.00005f;
    p->act.loss_w_per_nm2 = 40.0f;
    p->heartbeat_period_us = 100000;
    p->host_heartbeat_timeout_us = 300000;
    p->encoder_sign = 1.0f;
}

void cia402_emu_init(cia402_emu_state *s, const cia402_emu_params *p)
{
    memset(s, 0, sizeof *s);
    s->state = CIA402_SWITCH_ON_DISABLED;
    actuator_init(&s->act, &p->act);
}

static void put32(uint8_t *d, int32_t v)
{
    for (int i = 0; i < 4; i++)
        d[i] = (uint8_t)((uint32_t)v >> (8 * i));
}

static int to_fault(cia402_emu_state *s, const cia402_emu_params *p, uint16_t code, uint64_t t,
                    can_frame *out, int max)
{
    s->state = CIA402_FAULT;
    s->emcys++;
    if (max < 1)
        return 0;
    const uint8_t d[8] = {(uint8_t)code, (uint8_t)(code >> 8), CIA402_EMCY_ERROR_REG_GENERIC};
    can_frame_make(out, CIA402_COB_EMCY + p->cfg.node, false, d, 8, t);
    return 1;
}

/* The controlword moves the state machine (CiA 402 transitions used here). */
static void controlword(cia402_emu_state *s, uint16_t cw)
{
    const bool reset_edge = (cw & CIA402_CW_FAULT_RESET) && !(s->last_cw & CIA402_CW_FAULT_RESET);
    s->last_cw = cw;
    if (s->state == CIA402_FAULT) {
        if (reset_edge)
            s->state = CIA402_SWITCH_ON_DISABLED;
        return;
    }
    if (!(cw & CIA402_CW_BIT_VOLTAGE)) {
        s->state = CIA402_SWITCH_ON_DISABLED;
        return;
    }
    if (!(cw & CIA402_CW_BIT_QUICK_STOP)) {
        s->state = s->state == CIA402_OPERATION_ENABLED ? CIA402_QUICK_STOP_ACTIVE
                                                        : CIA402_SWITCH_ON_DISABLED;
        return;
    }
    switch (cw & CIA402_CW_COMMAND_MASK) {
    case CIA402_CW_SHUTDOWN:
        s->state = CIA402_READY_TO_SWITCH_ON;
        break;
    case CIA402_CW_SWITCH_ON:
        if (s->state == CIA402_READY_TO_SWITCH_ON || s->state == CIA402_OPERATION_ENABLED)
            s->state = CIA402_SWITCHED_ON;
        break;
    case CIA402_CW_ENABLE:
        if (s->state == CIA402_SWITCHED_ON || s->state == CIA402_OPERATION_ENABLED ||
            s->state == CIA402_QUICK_STOP_ACTIVE)
            s->state = CIA402_OPERATION_ENABLED;
        break;
    default:
        break;
    }
}

int cia402_emu_receive(cia402_emu_state *s, const cia402_emu_params *p, const can_frame *in,
                       uint64_t t, can_frame *out, int max)
{
    const uint32_t node = p->cfg.node;
    if (in->error || in->extended || in->remote)
        return 0;
    if (in->id == CIA402_COB_NMT && in->len == 2 &&
        (in->data[1] == node || in->data[1] == CIA402_NODE_ALL)) {
        if (in->data[0] == CIA402_NMT_START)
            s->operational = true;
        else if (in->data[0] == CIA402_NMT_STOP || in->data[0] == CIA402_NMT_PREOP)
            s->operational = false;
        return 0;
    }
    if (in->id == CIA402_COB_SDO_RX + node && in->len == 8 && max >= 1) {
        uint8_t ack[8] = {CIA402_SDO_DOWNLOAD_ACK, in->data[1], in->data[2], in->data[3]};
        const uint16_t index = (uint16_t)(in->data[1] | in->data[2] << 8);
        if (in->data[0] == CIA402_SDO_DOWNLOAD_1B && index == CIA402_OBJ_MODE) {
            s->mode = in->data[4];
        } else { /* only the mode of operation is emulated */
            ack[0] = CIA402_SDO_ABORT;
            for (int i = 0; i < 4; i++)
                ack[4 + i] = (uint8_t)(CIA402_SDO_ABORT_NO_OBJECT >> (8 * i));
        }
        can_frame_make(out, CIA402_COB_SDO_TX + node, false, ack, 8, t);
        return 1;
    }
    if (in->id == CIA402_COB_HEARTBEAT + p->cfg.host_node && in->len == 1) {
        s->host_hb_seen = true;
        s->t_host_hb_us = t;
        return 0;
    }
    uint16_t cw;
    int16_t pm;
    if (in->id == CIA402_COB_RPDO1 + node && s->operational &&
        cia402_decode_rpdo1(in->data, in->len, &cw, &pm)) {
        controlword(s, cw);
        s->target_pm = pm;
        return 0;
    }
    if (in->id == CIA402_COB_SYNC && in->len == 0 && s->operational && max >= 2) {
        s->syncs++;
        uint8_t d1[4], d2[8];
        const float tau_nm = actuator_torque_estimate(&s->act, &p->act);
        const int16_t actual = (int16_t)lroundf(tau_nm / p->cfg.rated_torque_nm * 1000.0f);
        cia402_encode_rpdo1(cia402_encode_statusword(s->state), actual,
                            d1); /* same layout as TPDO1 */
        can_frame_make(&out[0], CIA402_COB_TPDO1 + node, false, d1, 4, t);
        put32(d2, (int32_t)lroundf((s->p_rad + s->p_spike_rad) * p->cfg.counts_per_rad));
        put32(d2 + 4, (int32_t)lroundf(s->v_rad_s * p->cfg.velocity_units_per_rad_s));
        s->p_spike_rad = 0.0f;
        can_frame_make(&out[1], CIA402_COB_TPDO2 + node, false, d2, 8, t);
        return 2;
    }
    return 0;
}

int cia402_emu_poll(cia402_emu_state *s, const cia402_emu_params *p, uint64_t t, can_frame *out,
                    int max)
{
    int n = 0;
    if (s->state != CIA402_FAULT && s->forced_emcy)
        n += to_fault(s, p, s->forced_emcy, t, out + n, max - n);
    if (s->state != CIA402_FAULT && actuator_overtemp(&s->act, &p->act))
        n += to_fault(s, p, CIA402_EMCY_OVERTEMP, t, out + n, max - n);
    if (s->state != CIA402_FAULT && s->host_hb_seen &&
        t - s->t_host_hb_us > p->host_heartbeat_timeout_us)
        n += to_fault(s, p, CIA402_EMCY_HEARTBEAT, t, out + n, max - n);
    if (n < max && (s->t_hb_tx_us == 0 || t - s->t_hb_tx_us >= p->heartbeat_period_us)) {
        const uint8_t st = s->operational ? CIA402_NMT_STATE_OPERATIONAL : CIA402_NMT_STATE_PREOP;
        can_frame_make(&out[n++], CIA402_COB_HEARTBEAT + p->cfg.node, false, &st, 1, t);
        s->t_hb_tx_us = t;
    }
    return n;
}

float cia402_emu_reflected_inertia(const cia402_emu_params *p)
{
    return p->act.rotor_inertia_kgm2 * p->tx.ratio * p->tx.ratio;
}

float cia402_emu_step(cia402_emu_state *s, const cia402_emu_params *p, float joint_angle_rad,
                      float joint_velocity_rad_s, float dt_s)
{
    const motor_transmission *t = &p->tx;
    const float motor_v_rad_s = t->direction * t->ratio * joint_velocity_rad_s;
    s->p_rad = t->zero_rad + p->encoder_sign * t->direction * t->ratio * joint_angle_rad;
    s->v_rad_s = p->encoder_sign * motor_v_rad_s;
    float tau_ref = 0.0f;
    if (s->state == CIA402_OPERATION_ENABLED && s->mode == CIA402_MODE_CST)
        tau_ref = (float)s->target_pm * p->cfg.rated_torque_nm / 1000.0f;
    const float tau_out = actuator_step(&s->act, &p->act, tau_ref, motor_v_rad_s, dt_s);
    return t->direction * t->ratio * tau_out;
}
