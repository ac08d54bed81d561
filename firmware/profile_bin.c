/* SPDX-License-Identifier: Apache-2.0 */
#include "firmware/profile_bin.h"

#include <string.h>

uint32_t prof_crc32(const uint8_t *data, size_t n)
{
    uint32_t crc = 0xFFFFFFFFu;
    for (size_t i = 0; i < n; i++) {
        crc ^= data[i];
        for (int b = 0; b < 8; b++)
            crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
    }
    return ~crc;
}

static void put_u16(uint8_t *p, uint16_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
}

static void put_u32(uint8_t *p, uint32_t v)
{
    for (int i = 0; i < 4; i++)
        p[i] = (uint8_t)(v >> (8 * i));
}

static uint16_t get_u16(const uint8_t *p)
{
    return (uint16_t)(p[0] | (p[1] << 8));
}

static uint32_t get_u32(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}

/* Floats travel as their IEEE-754 bit patterns. */
static uint8_t *put_f32(uint8_t *p, float v)
{
    uint32_t u;
    memcpy(&u, &v, sizeof u);
    put_u32(p, u);
    return p + 4;
}

static const uint8_t *get_f32(const uint8_t *p, float *v)
{
    const uint32_t u = get_u32(p);
    memcpy(v, &u, sizeof u);
    return p + 4;
}

static uint8_t *put_segment(uint8_t *p, const pd_segment *s)
{
    p = put_f32(p, s->phase_start);
    p = put_f32(p, s->kp_nm_per_rad);
    p = put_f32(p, s->kd_nm_s_per_rad);
    p = put_f32(p, s->theta_ref_rad);
    return put_f32(p, s->omega_ref_rad_s);
}

static const uint8_t *get_segment(const uint8_t *p, pd_segment *s)
{
    p = get_f32(p, &s->phase_start);
    p = get_f32(p, &s->kp_nm_per_rad);
    p = get_f32(p, &s->kd_nm_s_per_rad);
    p = get_f32(p, &s->theta_ref_rad);
    return get_f32(p, &s->omega_ref_rad_s);
}

size_t prof_bin_encode(const prof_profile *p, uint8_t out[PROF_BIN_SIZE])
{
    memset(out, 0, PROF_BIN_SIZE);
    memcpy(out, "ANKP", 4);
    put_u16(out + 4, PROF_BIN_VERSION);
    put_u16(out + 6, PROF_BIN_PAYLOAD);
    /* text fields are NUL-padded; the last byte of each always stays 0 */
    memcpy(out + 8, p->name, strnlen(p->name, PROF_NAME_LEN - 1));
    memcpy(out + 40, p->description, strnlen(p->description, PROF_DESC_LEN - 1));
    out[200] = (uint8_t)p->mode;
    out[201] = (uint8_t)p->units;
    out[202] = p->walk.n;
    uint8_t *w = put_f32(out + 204, p->body_mass_kg);
    for (int i = 0; i < RF_NUM_PATTERNS; i++) {
        w = put_f32(w, p->patterns[i].start);
        w = put_f32(w, p->patterns[i].rise);
        w = put_f32(w, p->patterns[i].fall);
        w = put_f32(w, p->patterns[i].peak);
    }
    for (int i = 0; i < PD_MAX_SEGMENTS; i++) {
        static const pd_segment unused = {0};
        w = put_segment(w, i < p->walk.n ? &p->walk.seg[i] : &unused);
    }
    w = put_segment(w, &p->stand);
    w = put_f32(w, p->limits.torque_max_nm);
    w = put_f32(w, p->limits.torque_rate_nm_per_s);
    w = put_f32(w, p->limits.angle_min_rad);
    w = put_f32(w, p->limits.angle_max_rad);
    put_u32(w, prof_crc32(out, (size_t)(w - out)));
    return PROF_BIN_SIZE;
}

prof_bin_error prof_bin_decode(const uint8_t *buf, size_t len, float hw_torque_max_nm,
                               prof_profile *out)
{
    if (len != PROF_BIN_SIZE)
        return PROF_BIN_E_SIZE;
    if (memcmp(buf, "ANKP", 4) != 0)
        return PROF_BIN_E_MAGIC;
    if (get_u16(buf + 4) != PROF_BIN_VERSION || get_u16(buf + 6) != PROF_BIN_PAYLOAD)
        return PROF_BIN_E_VERSION;
    if (get_u32(buf + PROF_BIN_SIZE - 4) != prof_crc32(buf, PROF_BIN_SIZE - 4))
        return PROF_BIN_E_CRC;
    prof_profile p;
    memset(&p, 0, sizeof p);
    memcpy(p.name, buf + 8, PROF_NAME_LEN - 1);
    memcpy(p.description, buf + 40, PROF_DESC_LEN - 1);
    p.mode = (prof_mode)buf[200];
    p.units = (prof_units)buf[201];
    p.walk.n = buf[202];
    if (p.walk.n > PD_MAX_SEGMENTS)
        return PROF_BIN_E_INVALID;
    const uint8_t *r = get_f32(buf + 204, &p.body_mass_kg);
    for (int i = 0; i < RF_NUM_PATTERNS; i++) {
        r = get_f32(r, &p.patterns[i].start);
        r = get_f32(r, &p.patterns[i].rise);
        r = get_f32(r, &p.patterns[i].fall);
        r = get_f32(r, &p.patterns[i].peak);
    }
    for (int i = 0; i < PD_MAX_SEGMENTS; i++) {
        pd_segment s;
        r = get_segment(r, &s);
        if (i < p.walk.n)
            p.walk.seg[i] = s;
    }
    r = get_segment(r, &p.stand);
    r = get_f32(r, &p.limits.torque_max_nm);
    r = get_f32(r, &p.limits.torque_rate_nm_per_s);
    r = get_f32(r, &p.limits.angle_min_rad);
    get_f32(r, &p.limits.angle_max_rad);
    int where;
    if (prof_validate(&p, hw_torque_max_nm, &where) != PROF_OK)
        return PROF_BIN_E_INVALID;
    *out = p;
    return PROF_BIN_OK;
}

const char *prof_bin_error_text(prof_bin_error e)
{
    static const char *const text[] = {
        [PROF_BIN_OK] = "ok",
        [PROF_BIN_E_SIZE] = "wrong size",
        [PROF_BIN_E_MAGIC] = "not a profile (bad magic)",
        [PROF_BIN_E_VERSION] = "unsupported version",
        [PROF_BIN_E_CRC] = "CRC mismatch (corrupt)",
        [PROF_BIN_E_INVALID] = "profile fails validation",
    };
    return (unsigned)e < sizeof text / sizeof text[0] ? text[e] : "unknown error";
}
