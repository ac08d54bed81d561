/* SPDX-License-Identifier: Apache-2.0 */
/*
 * Pylon load cell on CAN: an ADC node sends a frame with a signed raw count
 * at a configurable ID and byte offset; load_n = scale_n_per_count * (raw -
 * offset_counts), compression positive. The SIL plant sends the same frame,
 * so the firmware reads the load through one path on hardware and in SIL.
 */
#ifndef HAL_LOADCELL_H
#define HAL_LOADCELL_H

#include <stdbool.h>
#include <stdint.h>

#include "hal/can.h"

typedef struct {
    uint32_t can_id;
    bool extended;
    uint8_t byte_offset; /* first byte of the value */
    uint8_t width;       /* 2 or 4 bytes, signed */
    bool big_endian;
    float scale_n_per_count;
    int32_t offset_counts;
} loadcell_config;

#define LOADCELL_DEFAULT_ID 0x120u

/* The device's default: ID LOADCELL_DEFAULT_ID, a little-endian int32 count at byte 0,
 * 0.01 N per count. */
void loadcell_default(loadcell_config *c);

bool loadcell_config_valid(const loadcell_config *c);

/* True if f is this load cell's data frame (not an error or remote frame) and long
 * enough; *load_n is then set. */
bool loadcell_decode(const loadcell_config *c, const can_frame *f, float *load_n);

/* The frame an ADC node (or the plant) sends for load_n; the count saturates. */
void loadcell_encode(const loadcell_config *c, float load_n, uint64_t t_us, can_frame *f);

#endif
