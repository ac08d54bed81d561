/* SPDX-License-Identifier: Apache-2.0 */
#include "firmware/linux/frame_log.h"

#include "hal/candump.h"

static void record(frame_log *l, const can_frame *f)
{
    can_frame stamped = *f;
    stamped.t_us = l->now_us();
    if (!spsc_push(&l->ring, &stamped))
        l->lost++;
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

void frame_log_init(frame_log *l, can_port *inner, frame_log_clock now_us)
{
    l->port.ops = &fl_ops;
    l->inner = inner;
    l->now_us = now_us;
    l->lost = 0;
    spsc_init(&l->ring, l->storage, sizeof l->storage[0], FRAME_LOG_RING);
}

long frame_log_drain(frame_log *l, FILE *f, const char *iface, uint64_t offset_us)
{
    long n = 0;
    can_frame fr;
    while (spsc_pop(&l->ring, &fr)) {
        n++;
        if (!f)
            continue;
        fr.t_us += offset_us;
        char line[CANDUMP_LINE_MAX];
        const size_t len = candump_format(&fr, iface, CANDUMP_DIR_NONE, line, sizeof line);
        if (len && fwrite(line, 1, len, f) != len)
            return -1;
    }
    return n;
}
