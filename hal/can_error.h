/* SPDX-License-Identifier: Apache-2.0 */
/*
 * CAN controller error frames: what a frame with can_frame.error set says,
 * sorted into classes, and what the firmware does about each class.
 *
 * The wire format is SocketCAN's (linux/can/error.h, which the SocketCAN
 * backend checks these values against at compile time): the frame's id holds
 * the class bits CAN_ERRF_*; for a controller problem (CAN_ERRF_CRTL) data[1]
 * holds CAN_ERRF_CRTL_* bits; for a transceiver problem data[4] is nonzero.
 *
 * The policy, one row per class (can_error_policy):
 *
 *   class            what happened                         action
 *   rx_overrun       the controller or the socket lost a   tolerated, counted against
 *                    received frame                        the budget
 *   tx_overflow      the controller's transmit buffer      tolerated, budget
 *                    overflowed
 *   warning          an error counter reached 96           tolerated, budget
 *   passive          an error counter reached 128: frames  tolerated, budget (the
 *                    are not acknowledged (the drive off?) freshness limits act on a
 *                                                          drive that stopped answering)
 *   active           back to error-active                  information (no budget)
 *   lost_arbitration another node won arbitration          information
 *   protocol         a bus error (bit, stuff, form, CRC)   tolerated, budget
 *   no_ack           a frame nobody acknowledged           tolerated, budget
 *   tx_timeout       a frame was not sent in time          tolerated, budget
 *   restarted        the controller restarted after a      tolerated, budget (the bus-off
 *                    bus-off (restart-ms)                  before it is a fault)
 *   bus_off          the controller left the bus           safe state
 *   transceiver      CANH/CANL shorted or open             safe state
 *   controller       a controller problem of no other      safe state
 *                    class
 *
 * The budget: more than `bus_errors_per_s` tolerated error frames within
 * about one second (a leaky bucket draining bus_errors_per_s per second) is
 * a comms fault, as is a single frame of a safe-state class.
 */
#ifndef HAL_CAN_ERROR_H
#define HAL_CAN_ERROR_H

#include <stdint.h>

#include "hal/can.h"

/* Class bits of an error frame's id (linux/can/error.h CAN_ERR_*). */
#define CAN_ERRF_TX_TIMEOUT 0x001u
#define CAN_ERRF_LOSTARB    0x002u
#define CAN_ERRF_CRTL       0x004u
#define CAN_ERRF_PROT       0x008u
#define CAN_ERRF_TRX        0x010u
#define CAN_ERRF_ACK        0x020u
#define CAN_ERRF_BUSOFF     0x040u
#define CAN_ERRF_BUSERROR   0x080u
#define CAN_ERRF_RESTARTED  0x100u
#define CAN_ERRF_CNT        0x200u

/* data[1] of a controller-problem frame (CAN_ERR_CRTL_*). */
#define CAN_ERRF_CRTL_RX_OVERFLOW 0x01u
#define CAN_ERRF_CRTL_TX_OVERFLOW 0x02u
#define CAN_ERRF_CRTL_RX_WARNING  0x04u
#define CAN_ERRF_CRTL_TX_WARNING  0x08u
#define CAN_ERRF_CRTL_RX_PASSIVE  0x10u
#define CAN_ERRF_CRTL_TX_PASSIVE  0x20u
#define CAN_ERRF_CRTL_ACTIVE      0x40u
#define CAN_ERRF_CRTL_BYTE        1

typedef enum {
    CAN_EC_RX_OVERRUN,
    CAN_EC_TX_OVERFLOW,
    CAN_EC_WARNING,
    CAN_EC_PASSIVE,
    CAN_EC_ACTIVE,
    CAN_EC_LOST_ARBITRATION,
    CAN_EC_PROTOCOL,
    CAN_EC_NO_ACK,
    CAN_EC_TX_TIMEOUT,
    CAN_EC_RESTARTED,
    CAN_EC_BUS_OFF,
    CAN_EC_TRANSCEIVER,
    CAN_EC_CONTROLLER,
    CAN_EC_COUNT
} can_error_class;

typedef enum {
    CAN_EA_INFO,       /* counted only */
    CAN_EA_TOLERATE,   /* counted against the budget */
    CAN_EA_SAFE_STATE, /* a comms fault at once */
} can_error_action;

/* The classes an error frame carries, as bits 1u << can_error_class (a frame
 * can carry several). 0 for a frame that is not an error frame; an error
 * frame with no known bit is CAN_EC_CONTROLLER. */
uint32_t can_error_classes(const can_frame *f);

/* The table above. */
can_error_action can_error_policy(can_error_class c);

/* The most severe action among the classes of a can_error_classes mask. */
can_error_action can_error_mask_action(uint32_t classes);

/* "rx_overrun", ...; "unknown" outside the enum. */
const char *can_error_class_name(can_error_class c);

#endif
