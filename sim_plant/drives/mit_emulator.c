/* SPDX-License-Identifier: Apache-2.0 */
#include "sim_plant/drives/mit_emulator.h"

#include <math.h>
#include <string.h>

void mit_emu_default_params(mit_emu_params *p, mit_model model, uint8_t id)
{
    memset(p, 0, sizeof *p);
    p->ranges = *mit_model_ranges(model);
    p->id = id;
    p->reply_can_id = MIT_DEFAULT_REPLY_ID;
    /* A belt or screw stage after the AK gearbox: 18 N*m x 8 = 144 N*m at the ankle. */
    p->tx = (motor_transmission){.ratio = 8.0f, .direction = 1.0f, .zero_rad = 0.0f};
    actuator_default_params(&p->act, p->ranges.t_max_nm);
    p->timeout_s = 0.025f;
    p->encoder_sign = 1.0f;
}

void mit_emu_init(mit_emu_state *s, const mit_emu_params *p)
{
    memset(s, 0, sizeof *s);
    actuator_init(&s->act, &p->act);
}

static void make_reply(mit_emu_state *s, const mit_emu_params *p, uint64_t t_us, can_frame *reply)
{
    const mit_reply rep = {.id = p->id,
                           .p_rad = s->p_rad - s->p_offset_rad,
                           .v_rad_s = s->v_rad_s,
                           .t_nm = actuator_torque_estimate(&s->act, &p->act),
                           .temp_c = s->act.temp_c,
                           .error = s->error ? s->error : s->forced_error};
    memset(reply, 0, sizeof *reply);
    reply->id = p->reply_can_id;
    reply->len = 8;
    reply->t_us = t_us;
    mit_encode_reply(&p->ranges, &rep, reply->data);
}

bool mit_emu_receive(mit_emu_state *s, const mit_emu_params *p, const can_frame *in, uint64_t t_us,
                     can_frame *reply)
{
    if (in->error || in->extended || in->remote || in->id != p->id || in->len != 8)
        return false;
    mit_special kind;
    if (mit_is_special(in->data, in->len, &kind)) {
        s->specials++;
        if (kind == MIT_SPECIAL_ENTER) {
            s->enabled = true;
        } else if (kind == MIT_SPECIAL_EXIT) {
            s->enabled = false;
            s->have_cmd = false;
            s->error = 0;
        } else {
            s->p_offset_rad = s->p_rad;
        }
    } else if (mit_decode_command(&p->ranges, in->data, in->len, &s->cmd)) {
        s->have_cmd = true;
        s->t_cmd_us = t_us;
        s->commands++;
    }
    make_reply(s, p, t_us, reply);
    return true;
}

float mit_emu_reflected_inertia(const mit_emu_params *p)
{
    return p->act.rotor_inertia_kgm2 * p->tx.ratio * p->tx.ratio;
}

float mit_emu_step(mit_emu_state *s, const mit_emu_params *p, float joint_angle_rad,
                   float joint_velocity_rad_s, float dt_s, uint64_t t_us)
{
    const motor_transmission *t = &p->tx;
    const float motor_v_rad_s = t->direction * t->ratio * joint_velocity_rad_s;
    s->p_rad = t->zero_rad + p->encoder_sign * t->direction * t->ratio * joint_angle_rad;
    s->v_rad_s = p->encoder_sign * motor_v_rad_s;

    float tau_ref = 0.0f;
    const bool timed_out =
        s->have_cmd && t_us > s->t_cmd_us && (float)(t_us - s->t_cmd_us) * 1e-6f > p->timeout_s;
    if (timed_out && s->enabled) {
        s->timeouts++;
        s->have_cmd = false; /* the reference firmware zeroes kp, kd and t_ff */
    }
    if (s->enabled && s->have_cmd && s->error == 0) {
        const mit_command *c = &s->cmd;
        tau_ref = c->kp * (c->p_des_rad - (s->p_rad - s->p_offset_rad)) +
                  c->kd * (c->v_des_rad_s - s->v_rad_s) + c->t_ff_nm;
    }
    if (actuator_overtemp(&s->act, &p->act))
        s->error = 1;
    if (s->error)
        tau_ref = 0.0f;
    const float tau_out = actuator_step(&s->act, &p->act, tau_ref, motor_v_rad_s, dt_s);
    return t->direction * t->ratio * tau_out;
}
