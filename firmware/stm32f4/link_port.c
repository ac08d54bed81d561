/* SPDX-License-Identifier: Apache-2.0 */
#include "firmware/stm32f4/link_port.h"

#include <string.h>

#include "firmware/stm32f4/usart.h"

void link_write(canlink_kind kind, const uint8_t *payload, size_t n)
{
    uint8_t msg[CANLINK_MAX_MSG];
    const size_t len = canlink_encode(kind, payload, n, msg);
    usart1_write(msg, len);
}

void link_say(const char *text)
{
    size_t n = strlen(text);
    while (n > 0) {
        const size_t k = n > CANLINK_MAX_PAYLOAD ? CANLINK_MAX_PAYLOAD : n;
        link_write(CANLINK_TEXT, (const uint8_t *)text, k);
        text += k;
        n -= k;
    }
}

static can_status link_send(can_port *base, const can_frame *f)
{
    link_port *p = (link_port *)base;
    uint8_t msg[CANLINK_MAX_MSG];
    const size_t len = canlink_encode_frame(f, msg);
    if (len == 0) {
        p->st.tx_errors++;
        return CAN_E_ARG;
    }
    usart1_write(msg, len);
    p->st.tx_frames++;
    return CAN_OK;
}

static can_status link_recv(can_port *base, can_frame *f, int timeout_us)
{
    (void)timeout_us; /* never waits: the tick reads what the link delivered before it */
    link_port *p = (link_port *)base;
    if (p->count == 0)
        return CAN_E_AGAIN;
    *f = p->rx[p->head];
    p->head = (p->head + 1) % LINK_RX_FRAMES;
    p->count--;
    p->st.rx_frames++;
    return CAN_OK;
}

static void link_stats(const can_port *base, can_stats *out)
{
    *out = ((const link_port *)base)->st;
}

static void link_close(can_port *base)
{
    (void)base;
}

static const can_port_ops link_ops = {link_send, link_recv, link_stats, link_close};

void link_port_init(link_port *p)
{
    memset(p, 0, sizeof *p);
    p->base.ops = &link_ops;
}

bool link_port_deliver(link_port *p, const can_frame *f)
{
    if (p->count == LINK_RX_FRAMES) {
        p->st.rx_dropped++;
        return false;
    }
    p->rx[(p->head + p->count) % LINK_RX_FRAMES] = *f;
    p->count++;
    return true;
}
