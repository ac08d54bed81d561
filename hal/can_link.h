/* SPDX-License-Identifier: Apache-2.0 */
/*
 * A framed serial link that carries CAN frames and the processor-in-the-loop
 * (PIL) lockstep messages between an MCU's USART and a host. Pure codec: no
 * I/O, no heap, no globals; the decoder is a byte-at-a-time state machine.
 *
 * One message on the wire:
 *   0    CANLINK_SOF (0xA5)
 *   1    kind (canlink_kind)
 *   2    payload length n, 0..CANLINK_MAX_PAYLOAD
 *   3    n payload bytes
 *   3+n  CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, no reflection, no final
 *        xor; "123456789" gives 0x29B1) of bytes 1..2+n, little-endian
 * Multi-byte payload fields are little-endian; a float is its IEEE-754 bits.
 *
 * Payloads:
 *   FRAME  u32 id | CANLINK_ID_EXT | CANLINK_ID_RTR | CANLINK_ID_ERR, u8 len
 *          (0..8), len data bytes (a remote frame carries none): 5..13 bytes
 *   TICK   host -> MCU: u32 tick number, u8 fw_request: run that tick now
 *   DONE   MCU -> host: canlink_report (CANLINK_REPORT_SIZE bytes)
 *   TEXT   MCU -> host: 1..CANLINK_MAX_PAYLOAD bytes of ASCII (boot, refusals)
 *   CRASH  host -> MCU, PIL builds only: provoke a hard fault (the fault path's test)
 * A message whose kind is unknown, whose payload does not have its kind's
 * length, or whose CRC fails is refused and counted; the decoder then looks
 * for the next SOF byte.
 */
#ifndef HAL_CAN_LINK_H
#define HAL_CAN_LINK_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "hal/can.h"

#define CANLINK_SOF         0xA5u
#define CANLINK_MAX_PAYLOAD 48u
#define CANLINK_OVERHEAD    5u /* SOF, kind, length, two CRC bytes */
#define CANLINK_MAX_MSG     (CANLINK_MAX_PAYLOAD + CANLINK_OVERHEAD)
#define CANLINK_ID_EXT      (1u << 31)
#define CANLINK_ID_RTR      (1u << 30)
#define CANLINK_ID_ERR      (1u << 29)
#define CANLINK_TICK_SIZE   5u

typedef enum {
    CANLINK_FRAME = 1,
    CANLINK_TICK = 2,
    CANLINK_DONE = 3,
    CANLINK_TEXT = 4,
    CANLINK_CRASH = 5,
} canlink_kind;

/* What the MCU reports at the end of each tick. */
typedef struct {
    uint32_t tick;        /* the tick number it ran */
    uint32_t tick_counts; /* SysTick counts fw_tick took (core clock) */
    uint8_t mode;         /* fw_mode after the tick */
    uint8_t flags;        /* CANLINK_R_* */
    uint32_t faults;      /* the controller's latched safe_fault mask */
    uint32_t fw_faults;
    float torque_cmd_nm;
    float phase;
    float angle_rad;
    float load_n;
    uint32_t heel_strikes; /* detected by the firmware */
    uint32_t glitches;
    uint32_t frames_tx;
} canlink_report;

#define CANLINK_REPORT_SIZE 46u
#define CANLINK_R_WALKING   (1u << 0)
#define CANLINK_R_HEEL      (1u << 1)
#define CANLINK_R_SAFE      (1u << 2) /* the command sent this tick was the safe output */

/* CRC-16/CCITT-FALSE of n bytes, continuing from crc (start with 0xFFFF):
 * table-driven; canlink_crc16_bitwise is the same by definition (for tests). */
uint16_t canlink_crc16(uint16_t crc, const uint8_t *data, size_t n);
uint16_t canlink_crc16_bitwise(uint16_t crc, const uint8_t *data, size_t n);

/* One message of kind with n payload bytes into out (at least
 * n + CANLINK_OVERHEAD bytes); returns its length, 0 if n > CANLINK_MAX_PAYLOAD. */
size_t canlink_encode(canlink_kind kind, const uint8_t *payload, size_t n, uint8_t *out);

/* A CAN frame as a FRAME message; 0 if the frame is not valid (can_frame_valid). */
size_t canlink_encode_frame(const can_frame *f, uint8_t out[CANLINK_MAX_MSG]);

/* The payload of a FRAME message back to a frame stamped t_us; false if it
 * is malformed (length, DLC, an ID beyond its width). */
bool canlink_decode_frame(const uint8_t *payload, size_t n, uint64_t t_us, can_frame *f);

void canlink_pack_tick(uint32_t tick, uint8_t request, uint8_t out[CANLINK_TICK_SIZE]);
void canlink_unpack_tick(const uint8_t in[CANLINK_TICK_SIZE], uint32_t *tick, uint8_t *request);
void canlink_pack_report(const canlink_report *r, uint8_t out[CANLINK_REPORT_SIZE]);
void canlink_unpack_report(const uint8_t in[CANLINK_REPORT_SIZE], canlink_report *r);

typedef struct {
    uint8_t state; /* internal */
    uint8_t kind;
    uint8_t len;
    uint8_t got;
    uint8_t crc_lo;
    uint8_t payload[CANLINK_MAX_PAYLOAD];
    uint32_t messages;  /* accepted */
    uint32_t bad_crc;   /* refused: CRC */
    uint32_t bad_shape; /* refused: unknown kind, a length not its kind's */
    uint32_t skipped;   /* bytes outside a message (noise before a SOF) */
} canlink_decoder;

void canlink_decoder_init(canlink_decoder *d);

/* Feed one received byte. True when it completed a valid message: its kind
 * and payload are then d->kind, d->payload[0..d->len), valid until the next
 * call. */
bool canlink_decoder_push(canlink_decoder *d, uint8_t byte);

#endif
