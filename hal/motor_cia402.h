/* SPDX-License-Identifier: Apache-2.0 */
/*
 * CANopen CiA 402 cyclic-synchronous-torque (CST) master subset, for drives
 * like Maxon EPOS4. The drive must be configured (SDO or its own tool) with:
 *   RPDO1 (0x200 + node): 0x6040 controlword (u16), 0x6071 target torque (i16, per mille
 *                         of 0x6076 rated torque); transmission type 1 (on SYNC)
 *   TPDO1 (0x180 + node): 0x6041 statusword (u16), 0x6077 torque actual (i16, per mille);
 *                         transmission type 1
 *   TPDO2 (0x280 + node): 0x6064 position actual (i32, increments),
 *                         0x606C velocity actual (i32, velocity units); transmission type 1
 *   0x1016 heartbeat consumer of the host's node ID, 0x6007 abort connection option 3
 *   (quick stop) or 2, 0x1017 its own heartbeat producer time.
 * The master sets 0x6060 = 10 (CST) by an expedited SDO at start, then NMT
 * start, then the controlword sequence 0x0006, 0x0007, 0x000F; a FAULT is
 * reset by a rising edge of bit 7. Every cycle it sends RPDO1 then SYNC, and
 * its own heartbeat every heartbeat_period_us.
 */
#ifndef HAL_MOTOR_CIA402_H
#define HAL_MOTOR_CIA402_H

#include <stdbool.h>
#include <stdint.h>

#include "hal/motor.h"

typedef enum {
    CIA402_NOT_READY,
    CIA402_SWITCH_ON_DISABLED,
    CIA402_READY_TO_SWITCH_ON,
    CIA402_SWITCHED_ON,
    CIA402_OPERATION_ENABLED,
    CIA402_QUICK_STOP_ACTIVE,
    CIA402_FAULT_REACTION_ACTIVE,
    CIA402_FAULT,
    CIA402_UNKNOWN,
} cia402_state;

enum {
    CIA402_NMT_START = 1,
    CIA402_NMT_STOP = 2,
    CIA402_NMT_PREOP = 128,
    CIA402_NMT_RESET_NODE = 129,
    CIA402_NMT_RESET_COMM = 130,
};

cia402_state cia402_decode_statusword(uint16_t sw);

/* The statusword a drive reports in state s (the defining bits only; for
 * emulators and tests). 0 for CIA402_UNKNOWN. */
uint16_t cia402_encode_statusword(cia402_state s);
const char *cia402_state_name(cia402_state s);

/* The controlword that moves a drive in state s towards OPERATION ENABLED
 * (fault: the reset edge is 0x0080 after 0x0000, chosen by *fault_phase). */
uint16_t cia402_next_controlword(cia402_state s, bool *fault_phase);

typedef struct {
    uint16_t code;
    uint8_t error_register;
    uint8_t vendor[5];
} cia402_emcy;

/* Decoders of what the drive sends. false: wrong length. */
bool cia402_decode_emcy(const uint8_t *d, uint8_t len, cia402_emcy *out);
bool cia402_decode_tpdo1(const uint8_t *d, uint8_t len, uint16_t *statusword, int16_t *torque_pm);
bool cia402_decode_tpdo2(const uint8_t *d, uint8_t len, int32_t *position, int32_t *velocity);
bool cia402_decode_heartbeat(const uint8_t *d, uint8_t len, uint8_t *nmt_state);
/* Encoder of the cyclic command (and decoder, for logs and emulators). */
void cia402_encode_rpdo1(uint16_t controlword, int16_t torque_pm, uint8_t out[4]);
bool cia402_decode_rpdo1(const uint8_t *d, uint8_t len, uint16_t *controlword, int16_t *torque_pm);
/* Torque in N*m to per mille of rated torque, clamped to +-max_pm and rounded; false if not finite.
 */
bool cia402_torque_to_pm(float torque_nm, float rated_nm, int16_t max_pm, int16_t *out);

typedef struct {
    uint8_t node;          /* 1..127 */
    uint8_t host_node;     /* the host's node ID for its heartbeat */
    float rated_torque_nm; /* 0x6076 at the drive output */
    int16_t max_torque_pm; /* command clamp, per mille */
    float counts_per_rad;  /* position actual increments per rad */
    float velocity_units_per_rad_s;
    uint32_t heartbeat_period_us;  /* the host's heartbeat */
    uint32_t heartbeat_timeout_us; /* the drive's heartbeat, consumed */
} cia402_config;

typedef struct {
    motor_driver base; /* first */
    cia402_config cfg;
    int start_step;
    bool fault_phase;
    cia402_state state;
    uint16_t statusword;
    uint8_t nmt_state;
    uint64_t t_heartbeat_rx_us, t_heartbeat_tx_us;
    bool heartbeat_seen;
    cia402_emcy last_emcy;
    uint32_t emcy_count, bad_frames, refused_commands, clamped_commands;
    uint32_t foreign_frames; /* frames on no COB-ID of this node (another node's PDOs...) */
} cia402_driver;

void cia402_driver_init(cia402_driver *d, const cia402_config *cfg, const motor_transmission *tx);

#endif
