/* SPDX-License-Identifier: Apache-2.0 */
#include "hal/can_link.h"

#include <string.h>

#define CRC16_POLY      0x1021u
#define FRAME_HEAD_SIZE 5u /* u32 id and flags, u8 len */

enum { ST_SOF, ST_KIND, ST_LEN, ST_PAYLOAD, ST_CRC_LO, ST_CRC_HI };

uint16_t canlink_crc16(uint16_t crc, const uint8_t *data, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        crc ^= (uint16_t)(data[i] << 8);
        for (int b = 0; b < 8; b++)
            crc = (crc & 0x8000u) ? (uint16_t)((crc << 1) ^ CRC16_POLY) : (uint16_t)(crc << 1);
    }
    return crc;
}

size_t canlink_encode(canlink_kind kind, const uint8_t *payload, size_t n, uint8_t *out)
{
    if (n > CANLINK_MAX_PAYLOAD)
        return 0;
    out[0] = CANLINK_SOF;
    out[1] = (uint8_t)kind;
    out[2] = (uint8_t)n;
    if (n > 0)
        memcpy(out + 3, payload, n);
    const uint16_t crc = canlink_crc16(0xFFFFu, out + 1, n + 2);
    out[3 + n] = (uint8_t)(crc & 0xFFu);
    out[4 + n] = (uint8_t)(crc >> 8);
    return n + CANLINK_OVERHEAD;
}

static void put_u32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
    p[2] = (uint8_t)(v >> 16);
    p[3] = (uint8_t)(v >> 24);
}

static uint32_t get_u32(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static void put_f32(uint8_t *p, float v)
{
    uint32_t u;
    memcpy(&u, &v, sizeof u);
    put_u32(p, u);
}

static float get_f32(const uint8_t *p)
{
    const uint32_t u = get_u32(p);
    float v;
    memcpy(&v, &u, sizeof v);
    return v;
}

size_t canlink_encode_frame(const can_frame *f, uint8_t out[CANLINK_MAX_MSG])
{
    if (!can_frame_valid(f))
        return 0;
    uint8_t p[FRAME_HEAD_SIZE + HAL_CAN_MAX_DLEN];
    const uint32_t flags = (f->extended ? CANLINK_ID_EXT : 0) | (f->remote ? CANLINK_ID_RTR : 0) |
                           (f->error ? CANLINK_ID_ERR : 0);
    put_u32(p, f->id | flags);
    p[4] = f->len;
    const size_t data = f->remote ? 0 : f->len;
    memcpy(p + FRAME_HEAD_SIZE, f->data, data);
    return canlink_encode(CANLINK_FRAME, p, FRAME_HEAD_SIZE + data, out);
}

bool canlink_decode_frame(const uint8_t *payload, size_t n, uint64_t t_us, can_frame *f)
{
    if (n < FRAME_HEAD_SIZE)
        return false;
    const uint32_t word = get_u32(payload);
    const uint8_t len = payload[4];
    const bool remote = (word & CANLINK_ID_RTR) != 0;
    if (len > HAL_CAN_MAX_DLEN || n != FRAME_HEAD_SIZE + (remote ? 0u : len))
        return false;
    can_frame g;
    memset(&g, 0, sizeof g);
    g.id = word & HAL_CAN_EFF_MASK;
    g.extended = (word & CANLINK_ID_EXT) != 0;
    g.remote = remote;
    g.error = (word & CANLINK_ID_ERR) != 0;
    g.len = len;
    if (!remote)
        memcpy(g.data, payload + FRAME_HEAD_SIZE, len);
    g.t_us = t_us;
    if (!can_frame_valid(&g))
        return false;
    *f = g;
    return true;
}

void canlink_pack_tick(uint32_t tick, uint8_t request, uint8_t out[CANLINK_TICK_SIZE])
{
    put_u32(out, tick);
    out[4] = request;
}

void canlink_unpack_tick(const uint8_t in[CANLINK_TICK_SIZE], uint32_t *tick, uint8_t *request)
{
    *tick = get_u32(in);
    *request = in[4];
}

void canlink_pack_report(const canlink_report *r, uint8_t out[CANLINK_REPORT_SIZE])
{
    put_u32(out + 0, r->tick);
    put_u32(out + 4, r->tick_counts);
    out[8] = r->mode;
    out[9] = r->flags;
    put_u32(out + 10, r->faults);
    put_u32(out + 14, r->fw_faults);
    put_f32(out + 18, r->torque_cmd_nm);
    put_f32(out + 22, r->phase);
    put_f32(out + 26, r->angle_rad);
    put_f32(out + 30, r->load_n);
    put_u32(out + 34, r->heel_strikes);
    put_u32(out + 38, r->glitches);
    put_u32(out + 42, r->frames_tx);
}

void canlink_unpack_report(const uint8_t in[CANLINK_REPORT_SIZE], canlink_report *r)
{
    r->tick = get_u32(in + 0);
    r->tick_counts = get_u32(in + 4);
    r->mode = in[8];
    r->flags = in[9];
    r->faults = get_u32(in + 10);
    r->fw_faults = get_u32(in + 14);
    r->torque_cmd_nm = get_f32(in + 18);
    r->phase = get_f32(in + 22);
    r->angle_rad = get_f32(in + 26);
    r->load_n = get_f32(in + 30);
    r->heel_strikes = get_u32(in + 34);
    r->glitches = get_u32(in + 38);
    r->frames_tx = get_u32(in + 42);
}

void canlink_decoder_init(canlink_decoder *d)
{
    memset(d, 0, sizeof *d);
    d->state = ST_SOF;
}

/* The payload length each kind must have; false for an unknown kind. */
static bool shape_ok(uint8_t kind, uint8_t len)
{
    switch (kind) {
    case CANLINK_FRAME:
        return len >= FRAME_HEAD_SIZE && len <= FRAME_HEAD_SIZE + HAL_CAN_MAX_DLEN;
    case CANLINK_TICK:
        return len == CANLINK_TICK_SIZE;
    case CANLINK_DONE:
        return len == CANLINK_REPORT_SIZE;
    case CANLINK_TEXT:
        return len >= 1;
    case CANLINK_CRASH:
        return len == 0;
    default:
        return false;
    }
}

static bool finish(canlink_decoder *d, uint8_t crc_hi)
{
    d->state = ST_SOF;
    const uint8_t head[2] = {d->kind, d->len};
    uint16_t crc = canlink_crc16(0xFFFFu, head, 2);
    crc = canlink_crc16(crc, d->payload, d->len);
    if (crc != (uint16_t)(d->crc_lo | crc_hi << 8)) {
        d->bad_crc++;
        return false;
    }
    if (!shape_ok(d->kind, d->len)) {
        d->bad_shape++;
        return false;
    }
    d->messages++;
    return true;
}

bool canlink_decoder_push(canlink_decoder *d, uint8_t byte)
{
    switch (d->state) {
    case ST_SOF:
        if (byte == CANLINK_SOF)
            d->state = ST_KIND;
        else
            d->skipped++;
        return false;
    case ST_KIND:
        d->kind = byte;
        d->state = ST_LEN;
        return false;
    case ST_LEN:
        if (byte > CANLINK_MAX_PAYLOAD) {
            d->bad_shape++;
            d->state = ST_SOF;
            return false;
        }
        d->len = byte;
        d->got = 0;
        d->state = byte > 0 ? ST_PAYLOAD : ST_CRC_LO;
        return false;
    case ST_PAYLOAD:
        d->payload[d->got++] = byte;
        if (d->got == d->len)
            d->state = ST_CRC_LO;
        return false;
    case ST_CRC_LO:
        d->crc_lo = byte;
        d->state = ST_CRC_HI;
        return false;
    default:
        return finish(d, byte);
    }
}
