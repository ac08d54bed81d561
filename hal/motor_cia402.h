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
 * Bring-up (the driver's start, called each cycle until ready):
 *   1. an expedited SDO download 0x6060 = 10 (CST), repeated every
 *      CIA402_SDO_RETRY_US until the drive confirms it (0x60); an abort is
 *      kept (sdo_abort_code) and the download repeated, so a drive powered
 *      after the host, or one still booting, comes up;
 *   2. NMT start of its node, repeated every CIA402_SDO_RETRY_US until a
 *      status PDO arrives (PDOs only flow in OPERATIONAL);
 *   3. the controlword sequence 0x0006, 0x0007, 0x000F with RPDO1 + SYNC
 *      each cycle; a FAULT is reset by a rising edge of bit 7.
 * A drive that never answers is the firmware's to time out (its calibration
 * timeout, then a bring-up fault naming what was heard). Every cycle it
 * sends RPDO1 then SYNC, and its own heartbeat every heartbeat_period_us.
 * The drive's heartbeat is consumed (heartbeat_timeout_us): a silence sets
 * MOTOR_ERR_HEARTBEAT. An EMCY with a code sets MOTOR_ERR_OTHER and one with
 * code 0 (error reset) clears it.
 */
#ifndef HAL_MOTOR_CIA402_H
#define HAL_MOTOR_CIA402_H

#include <stdbool.h>
#include <stdint.h>

#include "hal/motor.h"

/* ---- the wire: CANopen (CiA 301) identifiers, command bytes and codes ------
 * Every COB-ID is a function code plus the node ID (1..127), standard 11-bit:
 *
 *   COB-ID            from -> to        bytes
 *   0x000             master -> all     NMT: [command, node (0: all nodes)]
 *   0x080             master -> all     SYNC: none
 *   0x080 + node      drive -> master   EMCY: [code lo, code hi, error register, vendor x5]
 *   0x180 + node      drive -> master   TPDO1: [statusword lo, hi, torque actual lo, hi]
 *   0x200 + node      master -> drive   RPDO1: [controlword lo, hi, target torque lo, hi]
 *   0x280 + node      drive -> master   TPDO2: [position actual x4 LE, velocity actual x4 LE]
 *   0x580 + node      drive -> master   SDO response: [command, index lo, hi, sub, data x4]
 *   0x600 + node      master -> drive   SDO request: same layout
 *   0x700 + node      any -> all        heartbeat: [NMT state]
 */
#define CIA402_COB_NMT       0x000u
#define CIA402_COB_SYNC      0x080u
#define CIA402_COB_EMCY      0x080u
#define CIA402_COB_TPDO1     0x180u
#define CIA402_COB_RPDO1     0x200u
#define CIA402_COB_TPDO2     0x280u
#define CIA402_COB_SDO_TX    0x580u /* the drive's SDO responses */
#define CIA402_COB_SDO_RX    0x600u /* the master's SDO requests */
#define CIA402_COB_HEARTBEAT 0x700u
#define CIA402_NODE_MAX      0x7Fu
#define CIA402_NODE_ALL      0x00u /* NMT to every node */

/* SDO byte 0 (CiA 301 7.2.4.3). */
#define CIA402_SDO_DOWNLOAD_1B     0x2Fu /* expedited download, 1 data byte */
#define CIA402_SDO_DOWNLOAD_2B     0x2Bu
#define CIA402_SDO_DOWNLOAD_4B     0x23u
#define CIA402_SDO_DOWNLOAD_ACK    0x60u       /* the drive's answer to a download */
#define CIA402_SDO_UPLOAD          0x40u       /* upload request */
#define CIA402_SDO_ABORT           0x80u       /* abort; bytes 4..7 hold the abort code */
#define CIA402_SDO_ABORT_NO_OBJECT 0x06020000u /* object does not exist */

/* Objects the master writes or the PDOs carry. */
#define CIA402_OBJ_CONTROLWORD   0x6040u
#define CIA402_OBJ_STATUSWORD    0x6041u
#define CIA402_OBJ_MODE          0x6060u /* modes of operation, i8 */
#define CIA402_OBJ_TARGET_TORQUE 0x6071u
#define CIA402_OBJ_TORQUE_ACTUAL 0x6077u
#define CIA402_OBJ_POSITION      0x6064u
#define CIA402_OBJ_VELOCITY      0x606Cu
#define CIA402_MODE_CST          10 /* cyclic synchronous torque */

/* Bring-up: a request not answered within this is sent again. */
#define CIA402_SDO_RETRY_US 100000u

/* Controlword commands (CiA 402 fig. 9) and bits. */
#define CIA402_CW_DISABLE_VOLTAGE 0x0000u
#define CIA402_CW_QUICK_STOP      0x0002u /* bit 2 low, bit 1 high */
#define CIA402_CW_SHUTDOWN        0x0006u
#define CIA402_CW_SWITCH_ON       0x0007u
#define CIA402_CW_ENABLE          0x000Fu
#define CIA402_CW_FAULT_RESET     0x0080u /* on its rising edge */
#define CIA402_CW_BIT_VOLTAGE     0x0002u
#define CIA402_CW_BIT_QUICK_STOP  0x0004u
#define CIA402_CW_COMMAND_MASK    0x000Fu

/* NMT states in a heartbeat (CiA 301 7.2.8.3.2.1). */
#define CIA402_NMT_STATE_BOOTUP      0u
#define CIA402_NMT_STATE_STOPPED     4u
#define CIA402_NMT_STATE_OPERATIONAL 5u
#define CIA402_NMT_STATE_PREOP       127u
#define CIA402_NMT_STATE_MASK        0x7Fu /* bit 7 is a toggle in node guarding */

/* EMCY error codes (CiA 301 table 21, CiA 402) the emulators and tests use. */
#define CIA402_EMCY_NONE              0x0000u /* error reset or no error */
#define CIA402_EMCY_GENERIC           0x1000u /* generic error */
#define CIA402_EMCY_OVERCURRENT       0x2310u /* continuous over-current */
#define CIA402_EMCY_OVERTEMP          0x4310u /* excess temperature, drive */
#define CIA402_EMCY_HEARTBEAT         0x8130u /* life guard or heartbeat error */
#define CIA402_EMCY_ERROR_REG_GENERIC 0x01u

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
    int start_step;          /* CIA402_STEP_* */
    uint64_t t_step_us;      /* when the step's request was last sent */
    bool sdo_confirmed;      /* the drive confirmed 0x6060 = CST */
    uint32_t sdo_abort_code; /* the last abort the drive answered (0: none) */
    uint32_t sdo_requests, nmt_starts;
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
