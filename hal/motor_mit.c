/* SPDX-License-Identifier: Apache-2.0 */
#include "hal/motor_mit.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define KP_MAX 500.0f
#define KD_MAX 5.0f

static const struct {
    const char *name;
    mit_ranges r;
} models[MIT_NUM_MODELS] = {
    [MIT_AK80_9] = {"ak80-9",
                    {-12.5f, 12.5f, -50.0f, 50.0f, 0, KP_MAX, 0, KD_MAX, -18.0f, 18.0f, 0}},
    [MIT_AK70_10] = {"ak70-10",
                     {-12.5f, 12.5f, -50.0f, 50.0f, 0, KP_MAX, 0, KD_MAX, -25.0f, 25.0f, 0}},
    [MIT_AK10_9] = {"ak10-9",
                    {-12.5f, 12.5f, -50.0f, 50.0f, 0, KP_MAX, 0, KD_MAX, -65.0f, 65.0f, 0}},
    [MIT_AK60_6] = {"ak60-6",
                    {-12.5f, 12.5f, -45.0f, 45.0f, 0, KP_MAX, 0, KD_MAX, -15.0f, 15.0f, 0}},
    [MIT_AK80_6] = {"ak80-6",
                    {-12.5f, 12.5f, -76.0f, 76.0f, 0, KP_MAX, 0, KD_MAX, -12.0f, 12.0f, 0}},
    [MIT_AK80_64] = {"ak80-64",
                     {-12.5f, 12.5f, -8.0f, 8.0f, 0, KP_MAX, 0, KD_MAX, -144.0f, 144.0f, 0}},
};

const mit_ranges *mit_model_ranges(mit_model m)
{
    return (unsigned)m < MIT_NUM_MODELS ? &models[m].r : NULL;
}

const char *mit_model_name(mit_model m)
{
    return (unsigned)m < MIT_NUM_MODELS ? models[m].name : "unknown";
}

bool mit_model_from_name(const char *name, mit_model *m)
{
    for (int i = 0; i < MIT_NUM_MODELS; i++)
        if (strcmp(name, models[i].name) == 0) {
            *m = (mit_model)i;
            return true;
        }
    return false;
}

/* Ends within +-MIT_RANGE_MAX: the single-precision codec's spans and
 * products stay finite (3e38 made max - min infinite). */
static bool range_ok(float lo, float hi)
{
    return isfinite(lo) && isfinite(hi) && hi > lo && lo >= -MIT_RANGE_MAX && hi <= MIT_RANGE_MAX;
}

bool mit_ranges_valid(const mit_ranges *r)
{
    return range_ok(r->p_min_rad, r->p_max_rad) && range_ok(r->v_min_rad_s, r->v_max_rad_s) &&
           range_ok(r->kp_min, r->kp_max) && range_ok(r->kd_min, r->kd_max) &&
           range_ok(r->t_min_nm, r->t_max_nm) && isfinite(r->temp_offset_c);
}

bool mit_ranges_override(mit_ranges *r, const char *spec, char *err, size_t n)
{
    mit_ranges t = *r;
    const char *p = spec;
    while (*p) {
        const size_t klen = strcspn(p, "=");
        if (p[klen] != '=') {
            snprintf(err, n, "expected KEY=VALUE in '%s'", spec);
            return false;
        }
        char *end;
        const double v = strtod(p + klen + 1, &end);
        if (end == p + klen + 1 || (*end != ',' && *end != '\0') || !isfinite(v)) {
            snprintf(err, n, "bad number for '%.*s' in '%s'", (int)klen, p, spec);
            return false;
        }
        const float f = (float)v;
        if (klen == 1 && *p == 'p')
            t.p_min_rad = -f, t.p_max_rad = f;
        else if (klen == 1 && *p == 'v')
            t.v_min_rad_s = -f, t.v_max_rad_s = f;
        else if (klen == 1 && *p == 't')
            t.t_min_nm = -f, t.t_max_nm = f;
        else if (klen == 2 && strncmp(p, "kp", 2) == 0)
            t.kp_min = 0, t.kp_max = f;
        else if (klen == 2 && strncmp(p, "kd", 2) == 0)
            t.kd_min = 0, t.kd_max = f;
        else if (klen == 4 && strncmp(p, "temp", 4) == 0)
            t.temp_offset_c = f;
        else {
            snprintf(err, n, "unknown key '%.*s' (p, v, t, kp, kd, temp)", (int)klen, p);
            return false;
        }
        p = *end ? end + 1 : end;
    }
    if (!mit_ranges_valid(&t)) {
        snprintf(err, n, "ranges must be finite, within +-%g, with max > min",
                 (double)MIT_RANGE_MAX);
        return false;
    }
    *r = t;
    return true;
}

uint32_t mit_float_to_uint(float x, float min, float max, int bits)
{
    const uint32_t top = (1u << bits) - 1u;
    const float v = x > min ? (x < max ? x : max) : min; /* NaN to min */
    /* (v - min) / (max - min) is exactly 1 at v == max, so max encodes as
     * top; for u >= 0 the conversion's truncation is the floor. */
    const float u = (v - min) / (max - min) * (float)top;
    return u > 0.0f ? (u < (float)top ? (uint32_t)u : top) : 0u;
}

float mit_uint_to_float(uint32_t u, float min, float max, int bits)
{
    const uint32_t top = (1u << bits) - 1u;
    if (u >= top)
        return max;
    if (u == 0)
        return min; /* the weighted form can land an ulp outside (p = 64.25) */
    /* Weighted ends, not min + span * u / top: that cancels near zero (the
     * middle code of +-12.5 rad came out 1.9e-7 off -12.5 / 65535), these
     * products are exact for ranges of a few significant bits. */
    return (min * (float)(top - u) + max * (float)u) / (float)top;
}

static uint32_t field(float x, float lo, float hi, int bits, uint32_t bit, uint32_t *clamped)
{
    if (x < lo || x > hi)
        *clamped |= bit;
    return mit_float_to_uint(x, lo, hi, bits);
}

bool mit_encode_command(const mit_ranges *r, const mit_command *c, uint8_t out[8],
                        uint32_t *clamped)
{
    if (!isfinite(c->p_des_rad) || !isfinite(c->v_des_rad_s) || !isfinite(c->kp) ||
        !isfinite(c->kd) || !isfinite(c->t_ff_nm))
        return false;
    uint32_t cl = 0;
    const uint32_t p = field(c->p_des_rad, r->p_min_rad, r->p_max_rad, 16, MIT_CLAMP_P, &cl);
    const uint32_t v = field(c->v_des_rad_s, r->v_min_rad_s, r->v_max_rad_s, 12, MIT_CLAMP_V, &cl);
    const uint32_t kp = field(c->kp, r->kp_min, r->kp_max, 12, MIT_CLAMP_KP, &cl);
    const uint32_t kd = field(c->kd, r->kd_min, r->kd_max, 12, MIT_CLAMP_KD, &cl);
    const uint32_t t = field(c->t_ff_nm, r->t_min_nm, r->t_max_nm, 12, MIT_CLAMP_T, &cl);
    out[0] = (uint8_t)(p >> 8);
    out[1] = (uint8_t)p;
    out[2] = (uint8_t)(v >> 4);
    out[3] = (uint8_t)(((v & 0xFu) << 4) | (kp >> 8));
    out[4] = (uint8_t)kp;
    out[5] = (uint8_t)(kd >> 4);
    out[6] = (uint8_t)(((kd & 0xFu) << 4) | (t >> 8));
    out[7] = (uint8_t)t;
    if (clamped)
        *clamped = cl;
    return true;
}

bool mit_is_special(const uint8_t *data, size_t len, mit_special *kind)
{
    if (len != 8)
        return false;
    for (int i = 0; i < 7; i++)
        if (data[i] != 0xFF)
            return false;
    if (data[7] < 0xFC || data[7] > 0xFE)
        return false;
    if (kind)
        *kind = (mit_special)data[7];
    return true;
}

bool mit_decode_command(const mit_ranges *r, const uint8_t *data, size_t len, mit_command *c)
{
    if (len != 8 || mit_is_special(data, len, NULL))
        return false;
    const uint32_t p = ((uint32_t)data[0] << 8) | data[1];
    const uint32_t v = ((uint32_t)data[2] << 4) | (data[3] >> 4);
    const uint32_t kp = ((uint32_t)(data[3] & 0xFu) << 8) | data[4];
    const uint32_t kd = ((uint32_t)data[5] << 4) | (data[6] >> 4);
    const uint32_t t = ((uint32_t)(data[6] & 0xFu) << 8) | data[7];
    c->p_des_rad = mit_uint_to_float(p, r->p_min_rad, r->p_max_rad, 16);
    c->v_des_rad_s = mit_uint_to_float(v, r->v_min_rad_s, r->v_max_rad_s, 12);
    c->kp = mit_uint_to_float(kp, r->kp_min, r->kp_max, 12);
    c->kd = mit_uint_to_float(kd, r->kd_min, r->kd_max, 12);
    c->t_ff_nm = mit_uint_to_float(t, r->t_min_nm, r->t_max_nm, 12);
    return true;
}

bool mit_decode_reply(const mit_ranges *r, const uint8_t *data, size_t len, mit_reply *out)
{
    if (len < 6 || len > 8)
        return false;
    const uint32_t p = ((uint32_t)data[1] << 8) | data[2];
    const uint32_t v = ((uint32_t)data[3] << 4) | (data[4] >> 4);
    const uint32_t t = ((uint32_t)(data[4] & 0xFu) << 8) | data[5];
    out->id = data[0];
    out->saturated = (uint8_t)((p == 0 || p == 0xFFFFu ? MIT_SAT_P : 0) |
                               (v == 0 || v == 0xFFFu ? MIT_SAT_V : 0) |
                               (t == 0 || t == 0xFFFu ? MIT_SAT_T : 0));
    out->p_rad = mit_uint_to_float(p, r->p_min_rad, r->p_max_rad, 16);
    out->v_rad_s = mit_uint_to_float(v, r->v_min_rad_s, r->v_max_rad_s, 12);
    out->t_nm = mit_uint_to_float(t, r->t_min_nm, r->t_max_nm, 12);
    out->has_temp = len >= 7;
    out->temp_c = out->has_temp ? (float)data[6] + r->temp_offset_c : 0.0f;
    out->has_error = len >= 8;
    out->error = out->has_error ? data[7] : 0;
    return true;
}

void mit_encode_reply(const mit_ranges *r, const mit_reply *rep, uint8_t out[8])
{
    const uint32_t p = mit_float_to_uint(rep->p_rad, r->p_min_rad, r->p_max_rad, 16);
    const uint32_t v = mit_float_to_uint(rep->v_rad_s, r->v_min_rad_s, r->v_max_rad_s, 12);
    const uint32_t t = mit_float_to_uint(rep->t_nm, r->t_min_nm, r->t_max_nm, 12);
    float temp = floorf(rep->temp_c - r->temp_offset_c + 0.5f);
    temp = temp < 0.0f ? 0.0f : (temp > 255.0f ? 255.0f : temp);
    out[0] = rep->id;
    out[1] = (uint8_t)(p >> 8);
    out[2] = (uint8_t)p;
    out[3] = (uint8_t)(v >> 4);
    out[4] = (uint8_t)(((v & 0xFu) << 4) | (t >> 8));
    out[5] = (uint8_t)t;
    out[6] = isfinite(temp) ? (uint8_t)temp : 255;
    out[7] = rep->error;
}

void mit_special_frame(mit_special kind, uint8_t out[8])
{
    memset(out, 0xFF, 7);
    out[7] = (uint8_t)kind;
}

const char *mit_error_name(uint8_t code)
{
    static const char *const names[] = {
        "none",          "over_temperature", "over_current",           "over_voltage",
        "under_voltage", "encoder",          "phase_current_imbalance"};
    return code < sizeof names / sizeof names[0] ? names[code] : "unknown";
}

/* ---- driver ------------------------------------------------------------------ */

static const uint32_t error_bits[] = {0,
                                      MOTOR_ERR_OVERTEMP,
                                      MOTOR_ERR_OVERCURRENT,
                                      MOTOR_ERR_OVERVOLTAGE,
                                      MOTOR_ERR_UNDERVOLTAGE,
                                      MOTOR_ERR_ENCODER,
                                      MOTOR_ERR_PHASE};

static bool mit_enter_due(const mit_driver *d, uint64_t t_us)
{
    if (!d->entered)
        return true;
    const bool answered = d->base.state.replies != d->replies_at_enter;
    return !answered && t_us - d->t_enter_us >= MIT_ENTER_RETRY_US;
}

static int mit_start(motor_driver *base, uint64_t t_us, can_frame *out, int max, bool *ready)
{
    mit_driver *d = (mit_driver *)base;
    int n = 0;
    if (mit_enter_due(d, t_us) && max >= 1) {
        uint8_t data[8];
        mit_special_frame(MIT_SPECIAL_ENTER, data);
        can_frame_make(&out[n++], d->id, false, data, 8, t_us);
        d->entered = true;
        d->t_enter_us = t_us;
        d->replies_at_enter = d->base.state.replies;
        d->enter_commands++;
    }
    *ready = d->entered && d->base.state.replies != d->replies_at_enter;
    return n;
}

static int mit_command_frames(motor_driver *base, const motor_command *cmd, uint64_t t_us,
                              can_frame *out, int max)
{
    mit_driver *d = (mit_driver *)base;
    if (max < 1)
        return 0;
    const mit_command c = {
        .p_des_rad = cmd->pd ? cmd->position_rad : 0.0f,
        .v_des_rad_s = cmd->pd ? cmd->velocity_rad_s : 0.0f,
        .kp = cmd->pd ? cmd->kp_nm_per_rad : 0.0f,
        .kd = cmd->pd ? cmd->kd_nm_s_per_rad : 0.0f,
        .t_ff_nm = cmd->torque_nm,
    };
    uint8_t data[8];
    uint32_t clamped = 0;
    if (!mit_encode_command(&d->ranges, &c, data, &clamped)) {
        d->refused_commands++;
        return -1;
    }
    if (clamped)
        d->clamped_commands++;
    can_frame_make(&out[0], d->id, false, data, 8, t_us);
    return 1;
}

static int mit_stop(motor_driver *base, uint64_t t_us, can_frame *out, int max)
{
    mit_driver *d = (mit_driver *)base;
    if (max < 1)
        return 0;
    uint8_t data[8];
    mit_special_frame(MIT_SPECIAL_EXIT, data);
    can_frame_make(&out[0], d->id, false, data, 8, t_us);
    d->entered = false;
    return 1;
}

static motor_rx mit_receive(motor_driver *base, const can_frame *f)
{
    mit_driver *d = (mit_driver *)base;
    if (f->error || f->extended || f->remote)
        return MOTOR_RX_NOT_MINE;
    if (f->id != d->reply_id) {
        d->foreign_ids++;
        return MOTOR_RX_NOT_MINE;
    }
    mit_reply rep;
    if (!mit_decode_reply(&d->ranges, f->data, f->len, &rep)) {
        d->bad_replies++;
        return MOTOR_RX_TAKEN;
    }
    if (rep.id != d->id) {
        d->foreign_replies++;
        return MOTOR_RX_NOT_MINE;
    }
    motor_state *st = &d->base.state;
    st->angle_rad = rep.p_rad;
    st->velocity_rad_s = rep.v_rad_s;
    st->torque_nm = rep.t_nm;
    if (rep.has_temp)
        st->temp_c = rep.temp_c;
    if (rep.has_error)
        st->error = rep.error < sizeof error_bits / sizeof error_bits[0] ? error_bits[rep.error]
                                                                         : MOTOR_ERR_OTHER;
    st->saturated = (rep.saturated & MIT_SAT_P ? MOTOR_SAT_ANGLE : 0u) |
                    (rep.saturated & MIT_SAT_V ? MOTOR_SAT_VELOCITY : 0u) |
                    (rep.saturated & MIT_SAT_T ? MOTOR_SAT_TORQUE : 0u);
    st->t_us = f->t_us;
    st->replies++;
    return MOTOR_RX_STATE;
}

/* Magnitudes inside [lo, hi] on both sides of 0; 0 if 0 itself is not inside. */
static float symmetric_range(float lo, float hi)
{
    return lo < 0.0f && hi > 0.0f ? fminf(-lo, hi) : 0.0f;
}

static const motor_driver_ops mit_ops = {
    .start = mit_start,
    .command = mit_command_frames,
    .stop = mit_stop,
    .receive = mit_receive,
};

void mit_driver_zero_frame(const mit_driver *d, uint64_t t_us, can_frame *out)
{
    uint8_t data[8];
    mit_special_frame(MIT_SPECIAL_ZERO, data);
    can_frame_make(out, d->id, false, data, 8, t_us);
}

void mit_driver_init(mit_driver *d, const mit_ranges *r, uint8_t id, uint32_t reply_id,
                     const motor_transmission *tx)
{
    memset(d, 0, sizeof *d);
    d->base.ops = &mit_ops;
    d->base.tx = *tx;
    d->ranges = *r;
    d->id = id;
    d->reply_id = reply_id;
    d->base.range = (motor_range){.angle_rad = symmetric_range(r->p_min_rad, r->p_max_rad),
                                  .velocity_rad_s = symmetric_range(r->v_min_rad_s, r->v_max_rad_s),
                                  .torque_nm = symmetric_range(r->t_min_nm, r->t_max_nm)};
}
