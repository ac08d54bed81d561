/* SPDX-License-Identifier: Apache-2.0 */
#include "hal/can_link.h"

#include <string.h>

#define CRC16_POLY      0x1021u
#define FRAME_HEAD_SIZE 5u /* u32 id and flags, u8 len */

enum { ST_SOF, ST_KIND, ST_LEN, ST_PAYLOAD, ST_CRC_LO, ST_CRC_HI };

/* CRC-16/CCITT-FALSE a byte at a time: crc16_table[i] is the bitwise
 * algorithm applied to the byte i << 8 (tests/hal/test_can_link.c checks the
 * table against the bitwise form). 512 bytes of flash instead of about 40
 * instructions per byte on the microcontroller. */
static const uint16_t crc16_table[256] = {
    0x0000, 0x1021, 0x2042, 0x3063, 0x4084, 0x50A5, 0x60C6, 0x70E7, 0x8108, 0x9129, 0xA14A, 0xB16B,
    0xC18C, 0xD1AD, 0xE1CE, 0xF1EF, 0x1231, 0x0210, 0x3273, 0x2252, 0x52B5, 0x4294, 0x72F7, 0x62D6,
    0x9339, 0x8318, 0xB37B, 0xA35A, 0xD3BD, 0xC39C, 0xF3FF, 0xE3DE, 0x2462, 0x3443, 0x0420, 0x1401,
    0x64E6, 0x74C7, 0x44A4, 0x5485, 0xA56A, 0xB54B, 0x8528, 0x9509, 0xE5EE, 0xF5CF, 0xC5AC, 0xD58D,
    0x3653, 0x2672, 0x1611, 0x0630, 0x76D7, 0x66F6, 0x5695, 0x46B4, 0xB75B, 0xA77A, 0x9719, 0x8738,
    0xF7DF, 0xE7FE, 0xD79D, 0xC7BC, 0x48C4, 0x58E5, 0x6886, 0x78A7, 0x0840, 0x1861, 0x2802, 0x3823,
    0xC9CC, 0xD9ED, 0xE98E, 0xF9AF, 0x8948, 0x9969, 0xA90A, 0xB92B, 0x5AF5, 0x4AD4, 0x7AB7, 0x6A96,
    0x1A71, 0x0A50, 0x3A33, 0x2A12, 0xDBFD, 0xCBDC, 0xFBBF, 0xEB9E, 0x9B79, 0x8B58, 0xBB3B, 0xAB1A,
    0x6CA6, 0x7C87, 0x4CE4, 0x5CC5, 0x2C22, 0x3C03, 0x0C60, 0x1C41, 0xEDAE, 0xFD8F, 0xCDEC, 0xDDCD,
    0xAD2A, 0xBD0B, 0x8D68, 0x9D49, 0x7E97, 0x6EB6, 0x5ED5, 0x4EF4, 0x3E13, 0x2E32, 0x1E51, 0x0E70,
    0xFF9F, 0xEFBE, 0xDFDD, 0xCFFC, 0xBF1B, 0xAF3A, 0x9F59, 0x8F78, 0x9188, 0x81A9, 0xB1CA, 0xA1EB,
    0xD10C, 0xC12D, 0xF14E, 0xE16F, 0x1080, 0x00A1, 0x30C2, 0x20E3, 0x5004, 0x4025, 0x7046, 0x6067,
    0x83B9, 0x9398, 0xA3FB, 0xB3DA, 0xC33D, 0xD31C, 0xE37F, 0xF35E, 0x02B1, 0x1290, 0x22F3, 0x32D2,
    0x4235, 0x5214, 0x6277, 0x7256, 0xB5EA, 0xA5CB, 0x95A8, 0x8589, 0xF56E, 0xE54F, 0xD52C, 0xC50D,
    0x34E2, 0x24C3, 0x14A0, 0x0481, 0x7466, 0x6447, 0x5424, 0x4405, 0xA7DB, 0xB7FA, 0x8799, 0x97B8,
    0xE75F, 0xF77E, 0xC71D, 0xD73C, 0x26D3, 0x36F2, 0x0691, 0x16B0, 0x6657, 0x7676, 0x4615, 0x5634,
    0xD94C, 0xC96D, 0xF90E, 0xE92F, 0x99C8, 0x89E9, 0xB98A, 0xA9AB, 0x5844, 0x4865, 0x7806, 0x6827,
    0x18C0, 0x08E1, 0x3882, 0x28A3, 0xCB7D, 0xDB5C, 0xEB3F, 0xFB1E, 0x8BF9, 0x9BD8, 0xABBB, 0xBB9A,
    0x4A75, 0x5A54, 0x6A37, 0x7A16, 0x0AF1, 0x1AD0, 0x2AB3, 0x3A92, 0xFD2E, 0xED0F, 0xDD6C, 0xCD4D,
    0xBDAA, 0xAD8B, 0x9DE8, 0x8DC9, 0x7C26, 0x6C07, 0x5C64, 0x4C45, 0x3CA2, 0x2C83, 0x1CE0, 0x0CC1,
    0xEF1F, 0xFF3E, 0xCF5D, 0xDF7C, 0xAF9B, 0xBFBA, 0x8FD9, 0x9FF8, 0x6E17, 0x7E36, 0x4E55, 0x5E74,
    0x2E93, 0x3EB2, 0x0ED1, 0x1EF0,
};

uint16_t canlink_crc16_bitwise(uint16_t crc, const uint8_t *data, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        crc ^= (uint16_t)(data[i] << 8);
        for (int b = 0; b < 8; b++)
            crc = (crc & 0x8000u) ? (uint16_t)((crc << 1) ^ CRC16_POLY) : (uint16_t)(crc << 1);
    }
    return crc;
}

uint16_t canlink_crc16(uint16_t crc, const uint8_t *data, size_t n)
{
    for (size_t i = 0; i < n; i++)
        crc = (uint16_t)(crc << 8) ^ crc16_table[((crc >> 8) ^ data[i]) & 0xFFu];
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
