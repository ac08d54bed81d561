/* SPDX-License-Identifier: Apache-2.0 */
/*
 * Compact binary form of a profile, for targets without libyaml.
 *
 * Layout, little-endian, PROF_BIN_SIZE bytes:
 *   0   "ANKP"                     magic
 *   4   u16 version                PROF_BIN_VERSION
 *   6   u16 payload bytes          PROF_BIN_PAYLOAD
 *   8   name[32], description[160] NUL-terminated, NUL-padded
 *   200 u8 mode, u8 units, u8 walk segments, u8 0
 *   204 f32 body mass, 11 x {start, rise, fall, peak},
 *       8 x {phase_start, kp, kd, theta_ref, omega_ref}, stand {same 5},
 *       limits {torque_max, torque_rate, angle_min, angle_max}
 *   580 u32 CRC-32 (IEEE 802.3, reflected, as zlib) of bytes 0..579
 * Pure C: no I/O, no heap.
 */
#ifndef FIRMWARE_PROFILE_BIN_H
#define FIRMWARE_PROFILE_BIN_H

#include <stddef.h>
#include <stdint.h>

#include "control/profile.h"

#define PROF_BIN_VERSION 1
#define PROF_BIN_PAYLOAD 572
#define PROF_BIN_SIZE    (8 + PROF_BIN_PAYLOAD + 4)

typedef enum {
    PROF_BIN_OK = 0,
    PROF_BIN_E_SIZE, /* length is not PROF_BIN_SIZE */
    PROF_BIN_E_MAGIC,
    PROF_BIN_E_VERSION, /* version or payload length unknown */
    PROF_BIN_E_CRC,
    PROF_BIN_E_INVALID, /* decodes, but prof_validate rejects it */
} prof_bin_error;

/* CRC-32 as zlib computes it ("123456789" gives 0xCBF43926). */
uint32_t prof_crc32(const uint8_t *data, size_t n);

/* Encode p into out; returns PROF_BIN_SIZE. */
size_t prof_bin_encode(const prof_profile *p, uint8_t out[PROF_BIN_SIZE]);

/* Decode and validate against the hardware limit; *out is written only on PROF_BIN_OK. */
prof_bin_error prof_bin_decode(const uint8_t *buf, size_t len, float hw_torque_max_nm,
                               prof_profile *out);

const char *prof_bin_error_text(prof_bin_error e);

#endif
