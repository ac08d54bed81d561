/* SPDX-License-Identifier: Apache-2.0 */
#include "hal/can_loopback.h"

#include <string.h>

static double rng_unit(canlb_bus *b)
{
    b->rng ^= b->rng >> 12;
    b->rng ^= b->rng << 25;
    b->rng ^= b->rng >> 27;
    return (double)((b->rng * 2685821657736338717ull) >> 11) * (1.0 / 9007199254740992.0);
}

static bool accepts(const canlb_node *n, const can_frame *f)
{
    if (n->n_ids == 0)
        return true;
    for (int i = 0; i < n->n_ids; i++)
        if (n->ids[i] == f->id)
            return true;
    return false;
}

static void enqueue(canlb_node *n, const can_frame *f, uint64_t t_us)
{
    if (n->count >= CANLB_QUEUE) {
        n->stats.rx_dropped++;
        return;
    }
    can_frame *slot = &n->q[(n->head + n->count) % CANLB_QUEUE];
    *slot = *f;
    slot->t_us = t_us;
    n->count++;
}

static void deliver(canlb_bus *b, int dst, const can_frame *f)
{
    if (b->faults.delay_cycles == 0) {
        enqueue(&b->nodes[dst], f, b->now_us);
        return;
    }
    if (b->n_delayed >= CANLB_DELAYED) {
        b->nodes[dst].stats.rx_dropped++;
        return;
    }
    b->delayed[b->n_delayed].f = *f;
    b->delayed[b->n_delayed].dst = dst;
    b->delayed[b->n_delayed].due = b->cycle + b->faults.delay_cycles;
    b->n_delayed++;
}

static can_status lb_send(can_port *p, const can_frame *f)
{
    canlb_node *n = (canlb_node *)p;
    canlb_bus *b = n->bus;
    if (!can_frame_valid(f)) {
        n->stats.tx_errors++;
        return CAN_E_ARG;
    }
    if (b->now_us >= b->faults.busoff_from_us && b->now_us < b->faults.busoff_until_us) {
        n->stats.tx_errors++;
        n->stats.bus_off++;
        return CAN_E_DOWN;
    }
    n->stats.tx_frames++;
    if (n->silent)
        return CAN_OK; /* the frame leaves the node but nobody ever sees it */
    for (int d = 0; d < b->n_nodes; d++) {
        if (&b->nodes[d] == n || !accepts(&b->nodes[d], f))
            continue;
        if (b->faults.drop_prob > 0 && rng_unit(b) < b->faults.drop_prob) {
            n->injected++;
            continue;
        }
        can_frame g = *f;
        if (b->faults.corrupt_prob > 0 && !g.remote && g.len > 0 &&
            rng_unit(b) < b->faults.corrupt_prob) {
            const unsigned bit = (unsigned)(rng_unit(b) * 8.0 * g.len);
            g.data[bit / 8] ^= (uint8_t)(1u << (bit % 8));
            n->injected++;
        }
        deliver(b, d, &g);
        if (b->faults.duplicate_prob > 0 && rng_unit(b) < b->faults.duplicate_prob) {
            deliver(b, d, &g);
            n->injected++;
        }
    }
    return CAN_OK;
}

static can_status lb_recv(can_port *p, can_frame *f, int timeout_us)
{
    (void)timeout_us; /* lockstep: nothing arrives while we wait */
    canlb_node *n = (canlb_node *)p;
    if (n->count == 0)
        return CAN_E_AGAIN;
    *f = n->q[n->head];
    n->head = (n->head + 1) % CANLB_QUEUE;
    n->count--;
    n->stats.rx_frames++;
    return CAN_OK;
}

static void lb_stats(const can_port *p, can_stats *out)
{
    *out = ((const canlb_node *)p)->stats;
}

static void lb_close(can_port *p)
{
    canlb_node *n = (canlb_node *)p;
    n->count = 0;
    n->head = 0;
}

static const can_port_ops lb_ops = {lb_send, lb_recv, lb_stats, lb_close};

void canlb_init(canlb_bus *b, uint64_t seed)
{
    memset(b, 0, sizeof *b);
    b->rng = seed ? seed : 0x9E3779B97F4A7C15ull;
}

canlb_node *canlb_add_node(canlb_bus *b, const uint32_t *accept_ids, int n)
{
    if (b->n_nodes >= CANLB_MAX_NODES || n < 0 || n > CANLB_MAX_IDS)
        return NULL;
    canlb_node *node = &b->nodes[b->n_nodes++];
    memset(node, 0, sizeof *node);
    node->port.ops = &lb_ops;
    node->bus = b;
    for (int i = 0; i < n; i++)
        node->ids[i] = accept_ids[i];
    node->n_ids = n;
    return node;
}

void canlb_tick(canlb_bus *b, uint64_t now_us)
{
    b->now_us = now_us;
    b->cycle++;
    int kept = 0;
    for (int i = 0; i < b->n_delayed; i++) {
        if (b->delayed[i].due <= b->cycle)
            enqueue(&b->nodes[b->delayed[i].dst], &b->delayed[i].f, now_us);
        else
            b->delayed[kept++] = b->delayed[i];
    }
    b->n_delayed = kept;
}
