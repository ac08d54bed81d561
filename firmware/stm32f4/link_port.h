/* SPDX-License-Identifier: Apache-2.0 */
/*
 * A can_port over the USART1 link (hal/can_link.h): a frame sent is one
 * FRAME message written at once (blocking until the transmit register takes
 * each byte); frames the link delivered wait in a queue until the tick reads
 * them. Used by the PIL image, whose CAN bus is the host's simulation.
 */
#ifndef FIRMWARE_STM32F4_LINK_PORT_H
#define FIRMWARE_STM32F4_LINK_PORT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "hal/can.h"
#include "hal/can_link.h"

#define LINK_RX_FRAMES 32

typedef struct {
    can_port base; /* first */
    can_frame rx[LINK_RX_FRAMES];
    uint32_t head, count;
    can_stats st;
} link_port;

void link_port_init(link_port *p);

/* A frame the link delivered; false (counted as dropped) when the queue is full. */
bool link_port_deliver(link_port *p, const can_frame *f);

/* One link message of kind with n payload bytes, written now. */
void link_write(canlink_kind kind, const uint8_t *payload, size_t n);

/* A line of text as TEXT messages (split at CANLINK_MAX_PAYLOAD bytes). */
void link_say(const char *text);

#endif
