/* SPDX-License-Identifier: Apache-2.0 */
#include "sim_plant/sil/fault_driver.h"

#include <math.h>

static int fd_start(motor_driver *b, uint64_t t, can_frame *out, int max, bool *ready)
{
    motor_driver *in = ((fault_driver *)b)->inner;
    return in->ops->start(in, t, out, max, ready);
}

static int fd_command(motor_driver *b, const motor_command *c, uint64_t t, can_frame *out, int max)
{
    motor_driver *in = ((fault_driver *)b)->inner;
    return in->ops->command(in, c, t, out, max);
}

static int fd_stop(motor_driver *b, uint64_t t, can_frame *out, int max)
{
    motor_driver *in = ((fault_driver *)b)->inner;
    return in->ops->stop(in, t, out, max);
}

static motor_rx fd_receive(motor_driver *b, const can_frame *f)
{
    fault_driver *d = (fault_driver *)b;
    const motor_rx rx = d->inner->ops->receive(d->inner, f);
    if (rx != MOTOR_RX_STATE)
        return rx;
    d->base.state = d->inner->state;
    if (d->nan_angle)
        d->base.state.angle_rad = NAN;
    return rx;
}

static const motor_driver_ops fd_ops = {fd_start, fd_command, fd_stop, fd_receive};

void fault_driver_init(fault_driver *d, motor_driver *inner)
{
    d->base.ops = &fd_ops;
    d->base.tx = inner->tx;
    d->base.state = inner->state;
    d->base.range = inner->range;
    d->inner = inner;
    d->nan_angle = false;
}
