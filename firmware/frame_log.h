/* SPDX-License-Identifier: Apache-2.0 */
/*
 * A can_port that records every frame sent and received through it into a
 * fixed ring (no I/O, no allocation in the control tick), and writes the
 * ring out in candump log format when asked, outside the tick.
 */
#ifndef FIRMWARE_FRAME_LOG_H
#define FIRMWARE_FRAME_LOG_H

#include <stdint.h>
#include <stdio.h>

#include "hal/can.h"

#define FRAME_LOG_RING 8192

typedef struct {
    can_port port; /* first: a frame_log is a can_port */
    can_port *inner;
    can_frame ring[FRAME_LOG_RING];
    uint32_t head, count;
    uint64_t lost; /* frames that did not fit before a flush */
} frame_log;

void frame_log_init(frame_log *l, can_port *inner);

/* Write and drop the recorded frames; returns how many were written. */
size_t frame_log_flush(frame_log *l, FILE *f, const char *iface);

#endif
