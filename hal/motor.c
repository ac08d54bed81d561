/* SPDX-License-Identifier: Apache-2.0 */
#include "hal/motor.h"

#include <math.h>

bool motor_transmission_valid(const motor_transmission *t)
{
    return isfinite(t->ratio) && t->ratio > 0.0f &&
           (t->direction == 1.0f || t->direction == -1.0f) && isfinite(t->zero_rad);
}

void motor_cmd_to_driver(const motor_transmission *t, const motor_command *joint,
                         motor_command *drv)
{
    const float r = t->ratio, s = t->direction;
    drv->torque_nm = s * joint->torque_nm / r;
    drv->pd = joint->pd;
    drv->position_rad = t->zero_rad + s * r * joint->position_rad;
    drv->velocity_rad_s = s * r * joint->velocity_rad_s;
    /* tau_j = r * tau_d and q_d = r * q_j, so gains scale by 1 / r^2. */
    drv->kp_nm_per_rad = joint->kp_nm_per_rad / (r * r);
    drv->kd_nm_s_per_rad = joint->kd_nm_s_per_rad / (r * r);
}

void motor_state_to_joint(const motor_transmission *t, const motor_state *drv, motor_state *joint)
{
    const float r = t->ratio, s = t->direction;
    *joint = *drv;
    joint->angle_rad = s * (drv->angle_rad - t->zero_rad) / r;
    joint->velocity_rad_s = s * drv->velocity_rad_s / r;
    joint->torque_nm = s * r * drv->torque_nm;
}

void motor_joint_range(const motor_driver *d, motor_range *joint)
{
    const float r = d->tx.ratio;
    joint->angle_rad = fmaxf(0.0f, (d->range.angle_rad - fabsf(d->tx.zero_rad)) / r);
    joint->velocity_rad_s = d->range.velocity_rad_s / r;
    joint->torque_nm = d->range.torque_nm * r;
}

int motor_send(motor_driver *d, const motor_command *joint, uint64_t t_us, can_frame *out, int max)
{
    motor_command drv;
    motor_cmd_to_driver(&d->tx, joint, &drv);
    return d->ops->command(d, &drv, t_us, out, max);
}

motor_rx motor_offer(motor_driver *d, const can_frame *f, motor_state *joint)
{
    const motor_rx rx = d->ops->receive(d, f);
    if (rx == MOTOR_RX_STATE)
        motor_state_to_joint(&d->tx, &d->state, joint);
    return rx;
}

bool motor_receive(motor_driver *d, const can_frame *f, motor_state *joint)
{
    return motor_offer(d, f, joint) == MOTOR_RX_STATE;
}
