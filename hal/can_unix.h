/* SPDX-License-Identifier: Apache-2.0 */
/*
 * A two-node CAN bus between processes on one host, over AF_UNIX datagram
 * sockets: for running the firmware against the drive emulator on a machine
 * without CAN (benchmarks, development). Each frame travels as a Linux
 * struct can_frame (16 bytes). Node `role` 0 binds PATH.0 and sends to
 * PATH.1; role 1 the other way round. Not for hardware: no arbitration,
 * no error frames.
 */
#ifndef HAL_CAN_UNIX_H
#define HAL_CAN_UNIX_H

#include <stddef.h>

#include "hal/can.h"

/* NULL on failure with the reason in err. The socket file is removed on close. */
can_port *can_unix_open(const char *path, int role, char *err, size_t err_len);

#endif
