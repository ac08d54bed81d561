/* SPDX-License-Identifier: Apache-2.0 */
/*
 * can-utils candump log lines, classic CAN only (no "##" CAN FD, no CAN XL).
 *
 * candump_format writes what `candump -L` writes (can-utils candump.c,
 * sprint_timestamp, and lib.c, snprintf_canframe):
 *   (SSSSSSSSSS.UUUUUU) IFACE ID#DATA
 * seconds zero-padded to 10 digits (more from 2286 on), 6 digits of
 * microseconds; ID 3 upper-case hex digits for a standard frame, 8 for an
 * extended one and for an error frame (bit 0x20000000 set, the low 29 bits
 * its class); DATA 0..8 bytes as upper-case hex pairs. A remote frame is
 * "ID#R", followed by its DLC as one digit when that is 1..8 ("123#R8").
 * With a direction (`candump -L -x`) the line ends in " R" (received) or
 * " T" (sent). The time stamp is the frame's t_us.
 *
 * candump_parse reads those lines and what other writers of the format
 * write, nothing else:
 *  - seconds as `candump -L` writes them ("%010"), as `candump -L -t z`
 *    does ("%03", relative time) and without padding (python-can 4.1's
 *    "%f", ankle-* logs before the padding): exactly 3 or 10 digits, or any
 *    number of digits without a leading zero; SEC * 1000000 + USEC must fit
 *    64 bits (the last representable time is 18446744073709.551615);
 *  - the interface name right-aligned with blanks, as candump pads it when
 *    it listens on several interfaces: blanks and name 1..15 bytes together,
 *    the name printable ASCII without the blank;
 *  - hex digits in either case;
 *  - remote frames "ID#R" and "ID#R1".."ID#R8";
 *  - the direction suffix " R" or " T" (candump -x, python-can 4.1 on every
 *    frame but error frames);
 *  - python-can 4.1's error frames ("20000080#", class CAN_ERR_BUSERROR).
 * A line may end in "\n" or "\r\n". Everything else is refused with a
 * reason (candump_error_text): leading blanks, a padding width candump
 * never writes ("(01.000000)"), 5 or 9 digits of a fraction, CAN FD, a raw
 * DLC ("_9"), "R0", a remote error frame, anything after the frame but the
 * direction.
 */
#ifndef HAL_CANDUMP_H
#define HAL_CANDUMP_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "hal/can.h"

/* Room for the longest line candump_format writes (69 bytes with the
 * direction, its newline and the terminating 0) and for any line
 * candump_parse accepts (70 bytes with "\r\n" and the 0). */
#define CANDUMP_LINE_MAX  80
#define CANDUMP_IFACE_MAX 16 /* including the terminating 0 */

typedef enum {
    CANDUMP_DIR_NONE, /* no suffix: `candump -L` */
    CANDUMP_DIR_RX,   /* " R": received */
    CANDUMP_DIR_TX,   /* " T": sent by this host */
} candump_dir;

/* One parsed line. */
typedef struct {
    can_frame frame;               /* a remote frame's data is all zero */
    char iface[CANDUMP_IFACE_MAX]; /* the name without candump's padding */
    candump_dir dir;
} candump_record;

typedef enum {
    CANDUMP_OK = 0,
    CANDUMP_E_NUL,          /* a NUL byte in the line */
    CANDUMP_E_TIME,         /* not "(SECONDS.MICROSECONDS) " */
    CANDUMP_E_TIME_PADDING, /* seconds zero-padded to a width no writer uses */
    CANDUMP_E_TIME_RANGE,   /* beyond 64 bits of microseconds */
    CANDUMP_E_IFACE,        /* no interface name, or one too long or not printable */
    CANDUMP_E_ID,           /* not 3 or 8 hex digits and '#' */
    CANDUMP_E_ID_RANGE,     /* 3 digits above 7FF, or 8 above 1FFFFFFF without the error bit */
    CANDUMP_E_FD,           /* "##": a CAN FD frame */
    CANDUMP_E_DATA,         /* not 0..8 bytes as hex pairs */
    CANDUMP_E_RAW_DLC,      /* "_X" behind 8 bytes: a raw DLC 9..15 */
    CANDUMP_E_REMOTE,       /* a remote frame not "R" or "R1".."R8", or one with the error bit */
    CANDUMP_E_SUFFIX,       /* after the frame, something else than " R" or " T" */
} candump_error;

/* What e means, in a few words ("the time stamp is not (SECONDS.MICROSECONDS)"). */
const char *candump_error_text(candump_error e);

/* Write one line with a trailing newline into buf: the `candump -L` line
 * of f, with dir's suffix; returns its length, or 0 if the frame is
 * invalid, iface is not a name candump_parse accepts, dir is not a
 * candump_dir or n < CANDUMP_LINE_MAX (then buf is left alone). */
size_t candump_format(const can_frame *f, const char *iface, candump_dir dir, char *buf, size_t n);

/* Parse one line of len bytes into *out. Strict: the forms above and no
 * other; on a refusal *out is unspecified. */
candump_error candump_parse(const char *line, size_t len, candump_record *out);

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
