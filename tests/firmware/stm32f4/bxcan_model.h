/* SPDX-License-Identifier: Apache-2.0 */
/*
 * A register-level model of the STM32F4's bxCAN (CAN1), for testing the
 * driver on the host: bxcan_read and bxcan_write act on it as RM0090
 * documents the peripheral:
 *   - reset values of MCR (SLEEP, DBF), MSR (SLAK), TSR (3 mailboxes
 *     empty), BTR, FMR (FINIT, CAN2SB 14)
 *   - MCR.INRQ with SLEEP clear is acknowledged in MSR.INAK (unless
 *     ack_init is false); INRQ clear leaves it (unless rx_stuck: the bus never
 *     shows the 11 recessive bits); BTR is written only while INAK
 *   - filter mode, scale and FIFO registers only while FMR.FINIT; a bank's
 *     values only while FINIT or the bank is inactive; 32-bit identifier-list
 *     matching of active banks
 *   - a TIR write with TXRQ to an empty mailbox makes it pending (TME clear);
 *     model_transmit sends the pending ones unless the bus is stalled or the
 *     controller is bus-off (RQCP, TXOK, TME set again)
 *   - receive FIFO 0 holds 3 frames; a 4th is discarded (RFLM set) or
 *     replaces the newest (RFLM clear), and sets FOVR (write 1 to clear);
 *     RFOM releases the output mailbox
 *   - ESR is whatever the test sets (BOFF, EPVF, EWGF)
 * Writes the peripheral would ignore are counted (refused_writes).
 */
#ifndef TESTS_FIRMWARE_STM32F4_BXCAN_MODEL_H
#define TESTS_FIRMWARE_STM32F4_BXCAN_MODEL_H

#include <stdbool.h>
#include <stdint.h>

#include "hal/can.h"

#define MODEL_BANKS 28
#define MODEL_SENT  64

typedef struct {
    uint32_t mcr, msr, tsr, rf0r, esr, btr, fmr, fm1r, fs1r, ffa1r, fa1r;
    uint32_t fr[MODEL_BANKS][2];
    uint32_t tir[3], tdtr[3], tdlr[3], tdhr[3];
    uint32_t rir[3], rdtr[3], rdlr[3], rdhr[3]; /* FIFO 0, oldest first */
    int fifo_n;
    bool ack_init; /* the peripheral acknowledges initialisation requests */
    bool rx_stuck; /* RX held dominant: init is never left (11 recessive bits needed) */
    bool stalled;  /* nothing on the bus acknowledges: pending mailboxes stay */
    can_frame sent[MODEL_SENT];
    int n_sent;
    uint32_t refused_writes;
    uint32_t btr_written_in_init; /* BTR writes accepted */
} bxcan_model;

extern bxcan_model model;

void model_reset(void);
void model_transmit(void);
/* A frame on the bus; true if a filter accepted it into FIFO 0 (or its overrun). */
bool model_deliver(const can_frame *f);

#endif
