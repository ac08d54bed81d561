/* SPDX-License-Identifier: Apache-2.0 */
/*
 * can-utils candump log lines: "(SEC.USEC) IFACE ID#DATA".
 * ID is 3 hex digits for a standard frame, 8 for an extended one (an error
 * frame is 8 digits with bit 0x20000000 set); DATA is 0..8 bytes as hex
 * pairs; IFACE is 1..15 printable ASCII bytes, no blank. The time stamp is
 * the frame's t_us: SEC * 1000000 + USEC must fit in 64 bits (the last
 * representable time is 18446744073709.551615). Classic CAN only (no "##").
 */
#ifndef HAL_CANDUMP_H
#define HAL_CANDUMP_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "hal/can.h"

/* Room for the longest line candump_format writes (67 bytes with its
 * newline and the terminating 0) and for any line candump_parse accepts
 * without leading zeros. */
#define CANDUMP_LINE_MAX  80
#define CANDUMP_IFACE_MAX 16 /* including the terminating 0 */

/* Write one line with a trailing newline into buf; returns its length, or
 * 0 if the frame is invalid, iface is not a name candump_parse accepts or
 * n < CANDUMP_LINE_MAX (then buf is left alone). */
size_t candump_format(const can_frame *f, const char *iface, char *buf, size_t n);

/* Parse one line of len bytes (a trailing "\n" or "\r\n" is allowed; a NUL
 * byte is not). Strict: anything else than the format above is refused,
 * and so is a time stamp that does not fit t_us. iface gets the interface
 * name (at most CANDUMP_IFACE_MAX bytes written). */
bool candump_parse(const char *line, size_t len, can_frame *f, char iface[CANDUMP_IFACE_MAX]);

typedef enum {
    CANDUMP_LINE_OK,       /* one whole line in buf, with its newline if it had one */
    CANDUMP_LINE_TOO_LONG, /* the line had more than n - 1 bytes: buf holds its first n - 1,
                              the rest was read and dropped */
    CANDUMP_LINE_EOF,      /* nothing left to read */
    CANDUMP_LINE_ERROR,    /* a read error on the stream */
} candump_line_status;

/* Read the next line of a log: its bytes up to and including the newline
 * go into buf (n >= 2), 0-terminated; *len is the number of bytes stored,
 * NUL bytes included. A line that does not fit is read to its end, so each
 * call consumes exactly one line whatever its length: a caller counting
 * calls counts lines, and the tail of a long line is never seen as a line.
 * Memory use is buf only. */
candump_line_status candump_read_line(FILE *in, char *buf, size_t n, size_t *len);

#endif
