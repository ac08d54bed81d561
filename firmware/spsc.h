/* SPDX-License-Identifier: Apache-2.0 */
/*
 * Single-producer single-consumer ring of fixed-size records over a buffer
 * the caller owns. Exactly one thread (or interrupt) pushes and exactly one
 * other pops; neither ever waits: a push into a full ring returns false and
 * writes nothing (the producer counts it), a pop from an empty ring returns
 * false. Wait-free, no allocation, no locks, C11 atomics only, so the
 * real-time tick can be the producer (frame log, telemetry) or the consumer.
 *
 * Indices are free-running 32-bit counters; capacity is a power of two in
 * [2, 2^30].
 */
#ifndef FIRMWARE_SPSC_H
#define FIRMWARE_SPSC_H

#include <stdatomic.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

typedef struct {
    unsigned char *buf;
    size_t elem_size;
    uint32_t capacity;
    _Atomic uint32_t head; /* next slot to write; written by the producer only */
    _Atomic uint32_t tail; /* next slot to read; written by the consumer only */
} spsc_ring;

/* buf holds capacity * elem_size bytes. False (r unusable) when capacity is
 * not a power of two in range or elem_size is 0. Call before either thread
 * starts. */
bool spsc_init(spsc_ring *r, void *buf, size_t elem_size, uint32_t capacity);

/* Producer: copy one record in. False when full (nothing written). */
bool spsc_push(spsc_ring *r, const void *elem);

/* Consumer: copy the oldest record out. False when empty. */
bool spsc_pop(spsc_ring *r, void *elem);

/* Records waiting; exact for either side's own view, a snapshot otherwise. */
uint32_t spsc_count(spsc_ring *r);

#endif
