/* SPDX-License-Identifier: Apache-2.0 */
/*
 * The device: limits of the actuator at the ankle and the default
 * configuration of the controller for it. One place for these numbers.
 */
#ifndef FIRMWARE_DEVICE_H
#define FIRMWARE_DEVICE_H

#include "control/controller.h"

/* Peak joint torque the actuator and transmission may deliver (N*m). The
 * study's powered peaks were about 104..127 N*m; commercial devices reach
 * 120..140 N*m (seeds/004). */
#define DEVICE_HW_TORQUE_MAX_NM 150.0f

/* Default controller configuration at control rate rate_hz (500..2000). */
void device_default_config(ctl_config *cfg, float rate_hz);

#endif
