/* SPDX-License-Identifier: Apache-2.0 */
/*
 * Linux SocketCAN raw-socket backend.
 *  - kernel filters pass only the configured IDs (standard or extended,
 *    exact match: CAN_EFF_FLAG is part of the mask, so an 11-bit filter
 *    does not also match a 29-bit ID) and only data frames (CAN_RTR_FLAG
 *    is in the mask too);
 *  - a remote frame (CAN_RTR_FLAG) is can_frame.remote both ways, with its
 *    DLC in len and no data;
 *  - error frames for TX timeout, controller problems, no-ACK, bus-off and
 *    restarted, not for every bus error;
 *  - non-blocking I/O with poll; ENOBUFS is CAN_E_FULL (counted, never
 *    retried: the caller sends the next cycle's fresh command instead);
 *  - the socket's drop counter (SO_RXQ_OVFL) is read into rx_dropped;
 *  - receive timestamps are CLOCK_MONOTONIC, taken when the frame is read.
 */
#ifndef HAL_CAN_SOCKETCAN_H
#define HAL_CAN_SOCKETCAN_H

#include <stddef.h>
#include <stdint.h>

#include "hal/can.h"

#define CAN_SOCKETCAN_MAX_IDS 16

typedef struct {
    uint32_t id;
    bool extended;
} can_socketcan_id;

/* Open ifname accepting the given IDs (n = 0: every ID). On failure returns
 * NULL and writes a clear reason to err ("no such CAN interface 'can1'",
 * "permission denied", "this kernel has no CAN support", ...). */
can_port *can_socketcan_open(const char *ifname, const can_socketcan_id *ids, size_t n, char *err,
                             size_t err_len);

/* Wrap an already open and configured CAN_RAW socket (for example one a
 * privileged launcher opened). The port owns fd from now on and makes it
 * non-blocking. NULL when out of memory or fcntl fails. */
can_port *can_socketcan_adopt(int fd);

#endif
