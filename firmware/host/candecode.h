/* SPDX-License-Identifier: Apache-2.0 */
/*
 * ankle-candecode's core: a candump log (hal/candump.h) to JSON Lines, one
 * object per frame, written with jansson. Every object starts with
 *   "t_s"     the time stamp in seconds, a JSON number exact to the
 *             microsecond (its text is SEC.USEC without trailing zeros)
 *   "iface"   the interface name (without candump's padding), a JSON string
 *   "can_id"  the identifier, an integer
 *   "kind"    what the frame is for the chosen driver; "error_frame" and
 *             "remote" whatever the driver
 * then "dir": "rx" or "tx" when the line said (the " R"/" T" of candump -x
 * and python-can), and the kind's decoded fields, units in their names (see
 * tools/ankle_candecode.c); a remote frame has "dlc" and no data. A decoded
 * value that is not finite is null.
 */
#ifndef TOOLS_CANDECODE_H
#define TOOLS_CANDECODE_H

#include <jansson.h>
#include <stdbool.h>
#include <stdio.h>

#include "hal/can.h"
#include "hal/candump.h"
#include "hal/motor_mit.h"

/* The last time stamp whose seconds a JSON number (a double) carries to
 * the microsecond with the digits printed: 2^32 s (the year 2106). */
#define CANDECODE_T_US_LIMIT (4294967296ull * 1000000ull) /* first refused t_us */

typedef struct {
    bool cia402; /* false: MIT */
    mit_ranges ranges;
    unsigned id, reply_id, node; /* MIT command and reply IDs; CiA 402 node */
} candecode_options;

/* The fields of one parsed line after "t_s": a new object, NULL when out of memory. */
json_t *candecode_frame_fields(const candecode_options *o, const candump_record *r);

/* Write one JSON line: "t_s" from f->t_us (< CANDECODE_T_US_LIMIT), then the fields.
 * 0, or -1 if a write failed (or fields is NULL). */
int candecode_write_frame(FILE *out, const can_frame *f, const json_t *fields);

/* Decode the log in `in` (called `name` in messages) to `out`, one line per
 * frame, in input order. A line that is not a frame (malformed, longer than
 * a candump line can be, a time stamp from CANDECODE_T_US_LIMIT on) is reported on
 * errs as "NAME:LINE: error: not a candump line: REASON" (candump_error_text) or
 * "NAME:LINE: error: WHAT" and skipped; an empty line and a line
 * starting with '#' are skipped silently, whatever their length. Returns the
 * number of refused lines, or -1 after a read error or a failed write (the
 * message on errs; out is not closed here). */
long candecode_decode_log(const candecode_options *o, FILE *in, const char *name, FILE *out,
                          FILE *errs);

#endif
