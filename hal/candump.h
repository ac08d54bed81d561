/* SPDX-License-Identifier: Apache-2.0 */
/*
 * can-utils candump log lines: "(SEC.USEC) IFACE ID#DATA".
 * ID is 3 hex digits for a standard frame, 8 for an extended one (an error
 * frame is 8 digits with bit 0x20000000 set); DATA is 0..8 bytes as hex
 * pairs. The time stamp is the frame's t_us. Classic CAN only (no "##").
 */
#ifndef HAL_CANDUMP_H
#define HAL_CANDUMP_H

#include <stdbool.h>
#include <stddef.h>

#include "hal/can.h"

#define CANDUMP_LINE_MAX  80
#define CANDUMP_IFACE_MAX 16 /* including the terminating 0 */

/* Write one line with a trailing newline into buf; returns its length, or
 * 0 if the frame is invalid or buf too small. */
size_t candump_format(const can_frame *f, const char *iface, char *buf, size_t n);

/* Parse one line (a trailing "\n" or "\r\n" is allowed). Strict: anything
 * else than the format above is refused. iface gets the interface name. */
bool candump_parse(const char *line, size_t len, can_frame *f, char iface[CANDUMP_IFACE_MAX]);

#endif
