/* SPDX-License-Identifier: Apache-2.0 */
/*
 * CubeMars / T-Motor AK "MIT mode" protocol (Mini Cheetah driver lineage).
 * Classic CAN, standard ID = driver ID, DLC 8. Fields are unsigned
 * offset-binary, big-endian: p 16 bits, v, kp, kd, t_ff 12 bits.
 *   encode u = floor((clamp(x, min, max) - min) * (2^n - 1) / (max - min))
 *   decode x = u * (max - min) / (2^n - 1) + min
 * Command bytes: p[15:8] p[7:0] v[11:4] v[3:0]|kp[11:8] kp[7:0] kd[11:4]
 * kd[3:0]|t[11:8] t[7:0]. Reply: id, p[15:8], p[7:0], v[11:4], v[3:0]|t[11:8],
 * t[7:0], temperature, error (DLC 6..8: the last two are optional).
 * Ranges are configuration (they differ between firmware versions).
 */
#ifndef HAL_MOTOR_MIT_H
#define HAL_MOTOR_MIT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "hal/motor.h"

typedef struct {
    float p_min_rad, p_max_rad;
    float v_min_rad_s, v_max_rad_s;
    float kp_min, kp_max; /* N*m/rad */
    float kd_min, kd_max; /* N*m*s/rad */
    float t_min_nm, t_max_nm;
    float temp_offset_c; /* added to the raw temperature byte */
} mit_ranges;

typedef enum {
    MIT_AK80_9,
    MIT_AK70_10,
    MIT_AK10_9,
    MIT_AK60_6,
    MIT_AK80_6,
    MIT_AK80_64,
    MIT_NUM_MODELS
} mit_model;

/* Vendor manual V1.0.8 ranges of a model; NULL for an unknown model. */
const mit_ranges *mit_model_ranges(mit_model m);
const char *mit_model_name(mit_model m); /* "ak80-9", ... */
bool mit_model_from_name(const char *name, mit_model *m);
#define MIT_RANGE_MAX 1e6f /* |end| of any range: far beyond a drive's, finite in float */
bool mit_ranges_valid(const mit_ranges *r);

/* Override ranges for a firmware version: "v=22.5,t=18" sets p, v, t to
 * +-value, kp and kd to 0..value, temp to the temperature offset. Keys:
 * p, v, t, kp, kd, temp. False (r untouched) with a reason in err. */
bool mit_ranges_override(mit_ranges *r, const char *spec, char *err, size_t n);

typedef struct {
    float p_des_rad, v_des_rad_s, kp, kd, t_ff_nm;
} mit_command;

/* Bits of mit_reply.saturated: the field's code is 0 or 2^n - 1, the ends
 * of its range, so the drive's value may lie anywhere beyond. */
enum { MIT_SAT_P = 1, MIT_SAT_V = 2, MIT_SAT_T = 4 };

typedef struct {
    uint8_t id;
    float p_rad, v_rad_s, t_nm;
    bool has_temp, has_error;
    float temp_c;
    uint8_t error;     /* 0 none, 1..6 see mit_error_name */
    uint8_t saturated; /* MIT_SAT_* (decoding only) */
} mit_reply;

/* Bits of *clamped: which fields were outside their range and clamped. */
enum { MIT_CLAMP_P = 1, MIT_CLAMP_V = 2, MIT_CLAMP_KP = 4, MIT_CLAMP_KD = 8, MIT_CLAMP_T = 16 };

typedef enum {
    MIT_SPECIAL_ENTER = 0xFC,
    MIT_SPECIAL_EXIT = 0xFD,
    MIT_SPECIAL_ZERO = 0xFE
} mit_special;

/* Pack a command. A non-finite field refuses the whole command (returns
 * false, out untouched); out-of-range fields are clamped, never wrapped. */
bool mit_encode_command(const mit_ranges *r, const mit_command *c, uint8_t out[8],
                        uint32_t *clamped);

/* Unpack a command (for the emulator and the log decoder). len must be 8
 * and the frame not a special one. */
bool mit_decode_command(const mit_ranges *r, const uint8_t *data, size_t len, mit_command *c);

/* Unpack a reply of 6..8 bytes; false for any other length. */
bool mit_decode_reply(const mit_ranges *r, const uint8_t *data, size_t len, mit_reply *out);

/* Pack an 8-byte reply (for the emulator); fields are clamped. */
void mit_encode_reply(const mit_ranges *r, const mit_reply *rep, uint8_t out[8]);

void mit_special_frame(mit_special kind, uint8_t out[8]);
bool mit_is_special(const uint8_t *data, size_t len, mit_special *kind);

/* "none", "over_temperature", ...; "unknown" past 6. */
const char *mit_error_name(uint8_t code);

/* Low-level field codec, exposed for tests. */
uint32_t mit_float_to_uint(float x, float min, float max, int bits);
float mit_uint_to_float(uint32_t u, float min, float max, int bits);

/* The enter-motor-mode command is repeated at this interval until the
 * drive replies (a drive powered after the host, or a wrong ID, must not
 * leave bring-up waiting for a frame that was sent once). */
#define MIT_ENTER_RETRY_US 100000u

/* The arbitration ID the drives reply on unless configured otherwise (their
 * master's ID). */
#define MIT_DEFAULT_REPLY_ID 0x000u
#define MIT_MOTOR_ID_MAX     0xFFu /* a reply names its motor in one byte */

/* The MIT driver behind hal/motor.h. start sends the enter command, and
 * again every MIT_ENTER_RETRY_US while no reply has arrived since; it is
 * ready once a reply arrived after an enter command. A reply is this
 * drive's only when it arrives on reply_id (the drives answer on their
 * master's ID, 0 by default) and its byte 0 is id: a transport without a
 * kernel filter (a unix: link, the loopback bus) hands the driver every
 * frame on the bus, and another node's frame must never refresh this
 * drive's state. */
typedef struct {
    motor_driver base; /* first: a mit_driver is a motor_driver */
    mit_ranges ranges;
    uint8_t id;                /* CAN ID of the drive's commands (1..MIT_MOTOR_ID_MAX); also
                                  byte 0 of its replies */
    uint32_t reply_id;         /* standard (11-bit) arbitration ID of its replies */
    bool entered;              /* an enter command was sent and not undone by stop */
    uint64_t t_enter_us;       /* when the last enter command was sent */
    uint32_t replies_at_enter; /* base.state.replies then */
    uint32_t enter_commands;   /* enter commands sent (retries included) */
    uint32_t clamped_commands;
    uint32_t refused_commands; /* non-finite */
    uint32_t foreign_ids;      /* frames on another arbitration ID than reply_id */
    uint32_t foreign_replies;  /* replies on reply_id carrying another motor ID */
    uint32_t bad_replies;      /* wrong length */
} mit_driver;

/* The zero command to this drive: from its next reply on, the present
 * position reads 0 at the drive (CubeMars keeps it across power cycles on
 * the firmware versions that store it). Send it in motor mode, with the
 * joint held still. */
void mit_driver_zero_frame(const mit_driver *d, uint64_t t_us, can_frame *out);

void mit_driver_init(mit_driver *d, const mit_ranges *r, uint8_t id, uint32_t reply_id,
                     const motor_transmission *tx);

#endif
