/* SPDX-License-Identifier: Apache-2.0 */
/*
 * A can_port on the STM32F4's bxCAN (CAN1, RM0090 section 32), polled.
 *
 * NOT YET RUN ON SILICON. It is written against the reference manual and
 * tested on the host against a register-level model of the documented
 * behaviour (tests/firmware/stm32f4/bxcan_model.c): initialisation request
 * and acknowledge, bit timing, identifier-list filters, the three transmit
 * mailboxes, receive FIFO 0 and its overrun, bus-off. QEMU does not model
 * bxCAN. Run it against a real bus before trusting it on an ankle.
 *
 * Set-up: leave sleep, request initialisation and wait (bounded) for its
 * acknowledge; automatic bus-off recovery (ABOM), automatic retransmission,
 * transmit in request order (TXFP), FIFO overwrite off (RFLM: a full FIFO
 * keeps its 3 oldest frames and flags the overrun); bit timing from the
 * APB1 clock (bxcan_bit_timing); identifier-list filters that pass only the
 * configured IDs, to FIFO 0; leave initialisation (bounded).
 *
 * Status and errors, as the HAL's (hal/can.h, hal/can_error.h):
 *   send    CAN_E_DOWN while bus-off; CAN_E_FULL when all 3 mailboxes are
 *           pending (the firmware counts it; max_tx_full in a row is a
 *           comms fault); CAN_E_ARG for an invalid frame
 *   recv    a lost frame (FIFO overrun) or entering bus-off, error-passive
 *           or error-warning is reported once as an error frame (the
 *           SocketCAN classes: CRTL + RX_OVERFLOW, BUSOFF, CRTL + passive or
 *           warning) before the next data frame; CAN_E_AGAIN when nothing waits
 * The register access goes through bxcan_read / bxcan_write (bxcan_io.c on
 * the target; the model in the tests).
 */
#ifndef FIRMWARE_STM32F4_BXCAN_H
#define FIRMWARE_STM32F4_BXCAN_H

#include <stdbool.h>
#include <stdint.h>

#include "hal/can.h"

#define BXCAN_MAX_IDS         8       /* 2 per filter bank in 32-bit list mode */
#define BXCAN_SAMPLE_PERMILLE 875     /* CiA 301's 87.5 % at 1 Mbit/s */
#define BXCAN_INIT_POLLS      100000u /* acknowledge waits: RM0090 needs 11 recessive bits */

uint32_t bxcan_read(uint32_t offset);
void bxcan_write(uint32_t offset, uint32_t value);

typedef struct {
    uint32_t apb1_hz;
    uint32_t bitrate;
    uint32_t ids[BXCAN_MAX_IDS]; /* the only identifiers received */
    bool extended[BXCAN_MAX_IDS];
    int n_ids;
} bxcan_config;

/* Time quanta of one bit: 1 (sync) + ts1 + ts2; prescaler brp. */
typedef struct {
    uint32_t brp, ts1, ts2, sjw;
    uint32_t sample_permille;
} bxcan_timing;

/* The timing for bitrate from apb1_hz: an integer prescaler (1..1024) and
 * 8..25 quanta per bit (TS1 1..16, TS2 1..8), the sample point nearest
 * BXCAN_SAMPLE_PERMILLE, more quanta on a tie; SJW 1. False when no
 * prescaler divides the clock exactly. 42 MHz, 1 Mbit/s: brp 3, 14 quanta,
 * ts1 11, ts2 2 (85.7 %). */
bool bxcan_bit_timing(uint32_t apb1_hz, uint32_t bitrate, bxcan_timing *t);

/* The BTR value of t (normal mode). */
uint32_t bxcan_btr(const bxcan_timing *t);

typedef struct {
    can_port base; /* first */
    can_stats st;
    uint32_t esr_seen;     /* BOFF/EPVF/EWGF already reported */
    uint32_t overruns;     /* FIFO 0 overruns seen */
    uint32_t pending_errs; /* error frames to report: CAN_ERRF_* class bits */
    uint8_t pending_crtl;  /* their CAN_ERRF_CRTL_* byte */
} bxcan_port;

/* Set up CAN1 (clock and pins not included: board code). CAN_OK; CAN_E_ARG
 * for a bit rate the clock cannot make or more than BXCAN_MAX_IDS IDs;
 * CAN_E_IO when the peripheral does not acknowledge (no clock, or a bus
 * stuck dominant) within BXCAN_INIT_POLLS. */
can_status bxcan_init(bxcan_port *p, const bxcan_config *c);

/* Write frames straight into free mailboxes, for the fault path (no
 * can_port state is trusted); the number queued. */
int bxcan_send_raw(const can_frame *f, int n);

#endif
