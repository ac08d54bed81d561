/* SPDX-License-Identifier: Apache-2.0 */
#include "firmware/spsc.h"

#include <string.h>

#define SPSC_MAX_CAPACITY (1u << 30)

bool spsc_init(spsc_ring *r, void *buf, size_t elem_size, uint32_t capacity)
{
    const bool pow2 =
        capacity >= 2 && capacity <= SPSC_MAX_CAPACITY && (capacity & (capacity - 1u)) == 0;
    if (!pow2 || elem_size == 0 || buf == NULL)
        return false;
    r->buf = buf;
    r->elem_size = elem_size;
    r->capacity = capacity;
    atomic_init(&r->head, 0u);
    atomic_init(&r->tail, 0u);
    return true;
}

static unsigned char *slot(const spsc_ring *r, uint32_t index)
{
    return r->buf + (size_t)(index & (r->capacity - 1u)) * r->elem_size;
}

bool spsc_push(spsc_ring *r, const void *elem)
{
    const uint32_t head = atomic_load_explicit(&r->head, memory_order_relaxed);
    const uint32_t tail = atomic_load_explicit(&r->tail, memory_order_acquire);
    if (head - tail >= r->capacity)
        return false;
    memcpy(slot(r, head), elem, r->elem_size);
    atomic_store_explicit(&r->head, head + 1u, memory_order_release);
    return true;
}

bool spsc_pop(spsc_ring *r, void *elem)
{
    const uint32_t tail = atomic_load_explicit(&r->tail, memory_order_relaxed);
    const uint32_t head = atomic_load_explicit(&r->head, memory_order_acquire);
    if (head == tail)
        return false;
    memcpy(elem, slot(r, tail), r->elem_size);
    atomic_store_explicit(&r->tail, tail + 1u, memory_order_release);
    return true;
}

uint32_t spsc_count(spsc_ring *r)
{
    const uint32_t tail = atomic_load_explicit(&r->tail, memory_order_acquire);
    const uint32_t head = atomic_load_explicit(&r->head, memory_order_acquire);
    return head - tail;
}
