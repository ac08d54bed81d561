/* SPDX-License-Identifier: Apache-2.0 */
/*
 * In-process CAN bus for simulation and tests. Every node's sends reach
 * every other node whose accept list matches (empty list: all). The bus
 * runs in lockstep: canlb_tick advances it one cycle and releases delayed
 * frames. Fault injection is deterministic for a given seed:
 *   drop_prob       each delivery is lost with this probability
 *   delay_cycles    deliveries arrive this many ticks after the send
 *   corrupt_prob    one random payload bit is flipped (a remote frame has none)
 *   duplicate_prob  the frame is delivered twice
 *   busoff window   sends in [busoff_from_us, busoff_until_us) fail (CAN_E_DOWN)
 *   node silent     a node's sends vanish (a dead or unpowered drive)
 * No heap: the caller owns the canlb_bus storage.
 */
#ifndef HAL_CAN_LOOPBACK_H
#define HAL_CAN_LOOPBACK_H

#include <stdbool.h>
#include <stdint.h>

#include "hal/can.h"

#define CANLB_MAX_NODES 4
#define CANLB_QUEUE     64
#define CANLB_DELAYED   512
#define CANLB_MAX_IDS   8

typedef struct {
    double drop_prob;
    uint32_t delay_cycles;
    double corrupt_prob;
    double duplicate_prob;
    uint64_t busoff_from_us, busoff_until_us;
} canlb_faults;

typedef struct canlb_bus canlb_bus;

typedef struct {
    can_port port; /* first: a canlb_node is a can_port */
    canlb_bus *bus;
    bool silent;
    uint32_t ids[CANLB_MAX_IDS];
    int n_ids;
    can_frame q[CANLB_QUEUE];
    int head, count;
    can_stats stats;
    uint64_t injected; /* faults applied to frames this node sent */
} canlb_node;

struct canlb_bus {
    canlb_node nodes[CANLB_MAX_NODES];
    int n_nodes;
    canlb_faults faults;
    uint64_t rng;
    uint64_t now_us;
    uint64_t cycle;
    struct {
        can_frame f;
        int dst;
        uint64_t due;
    } delayed[CANLB_DELAYED];
    int n_delayed;
};

void canlb_init(canlb_bus *b, uint64_t seed);

/* Add a node accepting the given standard/extended IDs (n = 0: every ID).
 * Returns NULL when the bus is full. */
canlb_node *canlb_add_node(canlb_bus *b, const uint32_t *accept_ids, int n);

/* Advance one cycle to now_us and deliver the frames that are due. */
void canlb_tick(canlb_bus *b, uint64_t now_us);

#endif
