/* SPDX-License-Identifier: Apache-2.0 */
/* A motor_driver that wraps another and can poison what it decodes (a NaN
 * angle), for fault injection on the simulation side: the firmware keeps
 * talking to a motor_driver and does not know. */
#ifndef SIM_PLANT_FAULT_DRIVER_H
#define SIM_PLANT_FAULT_DRIVER_H

#include <stdbool.h>

#include "hal/motor.h"

typedef struct {
    motor_driver base; /* first */
    motor_driver *inner;
    bool nan_angle;
} fault_driver;

/* The wrapper takes over inner's transmission; inner's own is not used. */
void fault_driver_init(fault_driver *d, motor_driver *inner);

#endif
