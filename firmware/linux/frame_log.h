/* SPDX-License-Identifier: Apache-2.0 */
/*
 * A can_port that records every frame sent and received through it into a
 * lock-free ring (firmware/spsc.h): the tick's thread is the only producer,
 * it never waits and never does I/O; a frame that does not fit is counted
 * in `lost`. A background thread drains the ring into a candump log.
 *
 * Each recorded frame is stamped by the clock given at init at the moment it
 * passes through the port (sent, or read), so the log is in time order:
 * a received frame keeps its read time, a sent one gets its send time.
 */
#ifndef FIRMWARE_FRAME_LOG_H
#define FIRMWARE_FRAME_LOG_H

#include <stdint.h>
#include <stdio.h>

#include "firmware/spsc.h"
#include "hal/can.h"

#define FRAME_LOG_RING 8192 /* 2.7 s of a 1 kHz MIT exchange with its load cell */

typedef uint64_t (*frame_log_clock)(void);

typedef struct {
    can_port port; /* first: a frame_log is a can_port */
    can_port *inner;
    frame_log_clock now_us;
    spsc_ring ring;
    can_frame storage[FRAME_LOG_RING];
    uint64_t lost; /* producer-owned; read it only after the producer stopped */
} frame_log;

/* now_us: a monotonic microsecond clock (the same one the tick uses). */
void frame_log_init(frame_log *l, can_port *inner, frame_log_clock now_us);

/* Consumer side: write the recorded frames to f (NULL: drop them) as
 * candump lines, with offset_us added to each time stamp (monotonic to wall
 * clock). Returns the number of frames taken, or -1 if a write failed (the
 * frames taken so far are gone). */
long frame_log_drain(frame_log *l, FILE *f, const char *iface, uint64_t offset_us);

#endif
