/* SPDX-License-Identifier: Apache-2.0 */
#include "firmware/frame_log.h"

#include "hal/candump.h"

static void record(frame_log *l, const can_frame *f)
{
    if (l->count == FRAME_LOG_RING) {
        l->lost++;
        return;
    }
    l->ring[(l->head + l->count) % FRAME_LOG_RING] = *f;
    l->count++;
}

static can_status fl_send(can_port *p, const can_frame *f)
{
    frame_log *l = (frame_log *)p;
    const can_status s = can_send(l->inner, f);
    if (s == CAN_OK)
        record(l, f);
    return s;
}

static can_status fl_recv(can_port *p, can_frame *f, int timeout_us)
{
    frame_log *l = (frame_log *)p;
    const can_status s = can_recv(l->inner, f, timeout_us);
    if (s == CAN_OK)
        record(l, f);
    return s;
}

static void fl_stats(const can_port *p, can_stats *out)
{
    can_get_stats(((const frame_log *)p)->inner, out);
}

static void fl_close(can_port *p)
{
    can_close(((frame_log *)p)->inner);
}

static const can_port_ops fl_ops = {fl_send, fl_recv, fl_stats, fl_close};

void frame_log_init(frame_log *l, can_port *inner)
{
    l->port.ops = &fl_ops;
    l->inner = inner;
    l->head = 0;
    l->count = 0;
    l->lost = 0;
}

size_t frame_log_flush(frame_log *l, FILE *f, const char *iface)
{
    size_t n = 0;
    while (l->count > 0) {
        char line[CANDUMP_LINE_MAX];
        const size_t len = candump_format(&l->ring[l->head], iface, line, sizeof line);
        if (f && len)
            fwrite(line, 1, len, f);
        l->head = (l->head + 1) % FRAME_LOG_RING;
        l->count--;
        n++;
    }
    return n;
}
