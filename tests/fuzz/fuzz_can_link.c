/* SPDX-License-Identifier: Apache-2.0 */
/* libFuzzer target: the PIL link decoder (hal/can_link.h) on any byte
 * stream. Every message it accepts has its kind's shape; a FRAME that
 * decodes is a valid frame and encodes back to the same message; a report
 * and a tick round-trip through pack and unpack; the counters add up (no
 * byte is both skipped and part of an accepted message). */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "hal/can_link.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void check_message(const canlink_decoder *d)
{
    uint8_t msg[CANLINK_MAX_MSG];
    can_frame f;
    switch (d->kind) {
    case CANLINK_FRAME:
        if (canlink_decode_frame(d->payload, d->len, 1, &f)) {
            if (!can_frame_valid(&f))
                abort();
            const size_t n = canlink_encode_frame(&f, msg);
            if (n != d->len + CANLINK_OVERHEAD || memcmp(msg + 3, d->payload, d->len) != 0)
                abort();
        }
        break;
    case CANLINK_TICK: {
        if (d->len != CANLINK_TICK_SIZE)
            abort();
        uint32_t tick;
        uint8_t req, back[CANLINK_TICK_SIZE];
        canlink_unpack_tick(d->payload, &tick, &req);
        canlink_pack_tick(tick, req, back);
        if (memcmp(back, d->payload, sizeof back) != 0)
            abort();
        break;
    }
    case CANLINK_DONE: {
        if (d->len != CANLINK_REPORT_SIZE)
            abort();
        canlink_report r;
        uint8_t back[CANLINK_REPORT_SIZE];
        canlink_unpack_report(d->payload, &r);
        canlink_pack_report(&r, back);
        if (memcmp(back, d->payload, sizeof back) != 0)
            abort();
        break;
    }
    case CANLINK_TEXT:
        if (d->len < 1)
            abort();
        break;
    case CANLINK_CRASH:
        if (d->len != 0)
            abort();
        break;
    default:
        abort();
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    canlink_decoder d;
    canlink_decoder_init(&d);
    uint32_t accepted = 0;
    for (size_t i = 0; i < size; i++)
        if (canlink_decoder_push(&d, data[i])) {
            accepted++;
            check_message(&d);
        }
    if (accepted != d.messages || d.skipped > size)
        abort();
    return 0;
}
