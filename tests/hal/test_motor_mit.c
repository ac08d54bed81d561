/* SPDX-License-Identifier: Apache-2.0 */
#include <string.h>

#include "hal/motor_mit.h"
#include "tests/test_util.h"

static void test_known_vector_all_zero_ak80_9(void **state)
{
    (void)state;
    const mit_command c = {0};
    uint8_t out[8];
    uint32_t cl = 99;
    assert_true(mit_encode_command(mit_model_ranges(MIT_AK80_9), &c, out, &cl));
    const uint8_t want[8] = {0x7F, 0xFF, 0x7F, 0xF0, 0x00, 0x00, 0x07, 0xFF};
    assert_memory_equal(out, want, 8);
    assert_int_equal(cl, 0);
}

typedef struct {
    const char *name;
    size_t lo, hi; /* offsets of the range in mit_ranges */
    int bits;
} field_desc;

static const field_desc fields[] = {
    {"p", offsetof(mit_ranges, p_min_rad), offsetof(mit_ranges, p_max_rad), 16},
    {"v", offsetof(mit_ranges, v_min_rad_s), offsetof(mit_ranges, v_max_rad_s), 12},
    {"kp", offsetof(mit_ranges, kp_min), offsetof(mit_ranges, kp_max), 12},
    {"kd", offsetof(mit_ranges, kd_min), offsetof(mit_ranges, kd_max), 12},
    {"t", offsetof(mit_ranges, t_min_nm), offsetof(mit_ranges, t_max_nm), 12},
};

static float rget(const mit_ranges *r, size_t off)
{
    float v;
    memcpy(&v, (const char *)r + off, sizeof v);
    return v;
}

static void cmd_set(mit_command *c, int field, float v)
{
    float *f[] = {&c->p_des_rad, &c->v_des_rad_s, &c->kp, &c->kd, &c->t_ff_nm};
    *f[field] = v;
}

static float cmd_get(const mit_command *c, int field)
{
    const float f[] = {c->p_des_rad, c->v_des_rad_s, c->kp, c->kd, c->t_ff_nm};
    return f[field];
}

static void test_exact_min_and_max_every_field_every_model(void **state)
{
    (void)state;
    for (int m = 0; m < MIT_NUM_MODELS; m++) {
        const mit_ranges *r = mit_model_ranges((mit_model)m);
        assert_true(mit_ranges_valid(r));
        for (int k = 0; k < 5; k++) {
            const float lo = rget(r, fields[k].lo), hi = rget(r, fields[k].hi);
            const uint32_t top = (1u << fields[k].bits) - 1u;
            assert_int_equal(mit_float_to_uint(lo, lo, hi, fields[k].bits), 0);
            assert_int_equal(mit_float_to_uint(hi, lo, hi, fields[k].bits), top);
            /* through the packed frame: max and min come back exactly, nothing wraps */
            for (int end = 0; end < 2; end++) {
                mit_command c = {0, 0, r->kp_min, r->kd_min, 0};
                cmd_set(&c, k, end ? hi : lo);
                uint8_t out[8];
                uint32_t cl = 0;
                assert_true(mit_encode_command(r, &c, out, &cl));
                assert_int_equal(cl, 0);
                mit_command back;
                assert_true(mit_decode_command(r, out, 8, &back));
                if (cmd_get(&back, k) != (end ? hi : lo))
                    fail_msg("%s %s %s: decoded %.9g", mit_model_name((mit_model)m), fields[k].name,
                             end ? "max" : "min", (double)cmd_get(&back, k));
                /* the other fields were not disturbed by this one's extreme */
                for (int j = 0; j < 5; j++)
                    if (j != k)
                        assert_near(cmd_get(&back, j), cmd_get(&c, j),
                                    (rget(r, fields[j].hi) - rget(r, fields[j].lo)) /
                                        (double)((1u << fields[j].bits) - 1u));
            }
        }
    }
}

static void test_beyond_range_clamps_not_wraps(void **state)
{
    (void)state;
    const mit_ranges *r = mit_model_ranges(MIT_AK80_9);
    for (int k = 0; k < 5; k++) {
        const float lo = rget(r, fields[k].lo), hi = rget(r, fields[k].hi);
        const float outside[] = {hi + 1e-3f, hi * 10.0f + 10.0f, 1e30f, lo - 1e-3f, -1e30f};
        for (size_t i = 0; i < sizeof outside / sizeof outside[0]; i++) {
            mit_command c = {0};
            cmd_set(&c, k, outside[i]);
            uint8_t out[8];
            uint32_t cl = 0;
            assert_true(mit_encode_command(r, &c, out, &cl));
            assert_int_equal(cl, 1u << k);
            mit_command back;
            mit_decode_command(r, out, 8, &back);
            assert_near(cmd_get(&back, k), outside[i] > hi ? hi : lo, 0.0);
        }
    }
}

static void test_nonfinite_refused(void **state)
{
    (void)state;
    const mit_ranges *r = mit_model_ranges(MIT_AK10_9);
    const float bad[] = {NAN, INFINITY, -INFINITY};
    for (int k = 0; k < 5; k++)
        for (int i = 0; i < 3; i++) {
            mit_command c = {0};
            cmd_set(&c, k, bad[i]);
            uint8_t out[8] = {1, 2, 3, 4, 5, 6, 7, 8};
            const uint8_t before[8] = {1, 2, 3, 4, 5, 6, 7, 8};
            assert_false(mit_encode_command(r, &c, out, NULL));
            assert_memory_equal(out, before, 8);
        }
}

static void test_round_trip_many_values(void **state)
{
    (void)state;
    test_rng rng = {1234};
    for (int m = 0; m < MIT_NUM_MODELS; m++) {
        const mit_ranges *r = mit_model_ranges((mit_model)m);
        for (int n = 0; n < 20000; n++) {
            mit_command c;
            for (int k = 0; k < 5; k++)
                cmd_set(&c, k,
                        (float)rng_uniform(&rng, rget(r, fields[k].lo), rget(r, fields[k].hi)));
            uint8_t out[8];
            assert_true(mit_encode_command(r, &c, out, NULL));
            mit_command back;
            assert_true(mit_decode_command(r, out, 8, &back));
            for (int k = 0; k < 5; k++) {
                const double lsb = (rget(r, fields[k].hi) - rget(r, fields[k].lo)) /
                                   (double)((1u << fields[k].bits) - 1u);
                /* floor encoding: the decoded value is at most one LSB below */
                const double d = (double)cmd_get(&c, k) - (double)cmd_get(&back, k);
                const double eps = 1e-6 * (double)(rget(r, fields[k].hi) - rget(r, fields[k].lo));
                if (!(d > -eps && d < lsb + eps))
                    fail_msg("%s %s: %.9g -> %.9g", mit_model_name((mit_model)m), fields[k].name,
                             (double)cmd_get(&c, k), (double)cmd_get(&back, k));
            }
        }
    }
}

static void test_reply_lengths_and_fields(void **state)
{
    (void)state;
    const mit_ranges *r = mit_model_ranges(MIT_AK80_9);
    const mit_reply rep = {
        .id = 3, .p_rad = 1.25f, .v_rad_s = -4.0f, .t_nm = 9.0f, .temp_c = 41.0f, .error = 1};
    uint8_t data[8];
    mit_encode_reply(r, &rep, data);
    for (size_t len = 0; len <= 8; len++) {
        mit_reply out;
        const bool ok = mit_decode_reply(r, data, len, &out);
        assert_int_equal(ok, len >= 6);
        if (!ok)
            continue;
        assert_int_equal(out.id, 3);
        assert_near(out.p_rad, 1.25, 25.0 / 65535);
        assert_near(out.v_rad_s, -4.0, 100.0 / 4095);
        assert_near(out.t_nm, 9.0, 36.0 / 4095);
        assert_int_equal(out.has_temp, len >= 7);
        assert_int_equal(out.has_error, len == 8);
        if (len >= 7)
            assert_near(out.temp_c, 41.0, 0.0);
        if (len == 8)
            assert_int_equal(out.error, 1);
    }
    uint8_t long9[9] = {0};
    mit_reply out;
    assert_false(mit_decode_reply(r, long9, 9, &out));
    assert_string_equal(mit_error_name(1), "over_temperature");
    assert_string_equal(mit_error_name(6), "phase_current_imbalance");
    assert_string_equal(mit_error_name(7), "unknown");
}

/* The end codes of p, v and t are reported as saturated, every other code not. */
static void test_reply_saturation_codes(void **state)
{
    (void)state;
    const mit_ranges *r = mit_model_ranges(MIT_AK80_9);
    static const struct {
        float p, v, t;
        uint8_t want;
    } cases[] = {
        {0.0f, 0.0f, 0.0f, 0},           {12.5f, 0.0f, 0.0f, MIT_SAT_P},
        {-30.0f, 0.0f, 0.0f, MIT_SAT_P}, {0.0f, 50.0f, 0.0f, MIT_SAT_V},
        {0.0f, -80.0f, 0.0f, MIT_SAT_V}, {0.0f, 49.95f, 0.0f, 0}, /* one code below the top */
        {0.0f, 0.0f, 18.0f, MIT_SAT_T},  {0.0f, 0.0f, -18.0f, MIT_SAT_T},
        {0.0f, 0.0f, 17.99f, 0},         {20.0f, 60.0f, -20.0f, MIT_SAT_P | MIT_SAT_V | MIT_SAT_T},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const mit_reply rep = {
            .id = 1, .p_rad = cases[i].p, .v_rad_s = cases[i].v, .t_nm = cases[i].t};
        uint8_t data[8];
        mit_encode_reply(r, &rep, data);
        mit_reply out;
        assert_true(mit_decode_reply(r, data, 6, &out));
        if (out.saturated != cases[i].want)
            fail_msg("p %g v %g t %g: saturated 0x%x, want 0x%x", (double)cases[i].p,
                     (double)cases[i].v, (double)cases[i].t, out.saturated, cases[i].want);
    }
}

static void test_special_frames(void **state)
{
    (void)state;
    uint8_t f[8];
    mit_special k;
    mit_special_frame(MIT_SPECIAL_ENTER, f);
    const uint8_t enter[8] = {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFC};
    assert_memory_equal(f, enter, 8);
    assert_true(mit_is_special(f, 8, &k));
    assert_int_equal(k, MIT_SPECIAL_ENTER);
    mit_special_frame(MIT_SPECIAL_ZERO, f);
    assert_true(mit_is_special(f, 8, &k));
    assert_int_equal(k, MIT_SPECIAL_ZERO);
    mit_command c;
    assert_false(mit_decode_command(mit_model_ranges(MIT_AK80_9), f, 8, &c));
    f[3] = 0xFE;
    assert_false(mit_is_special(f, 8, &k));
}

static void test_models_by_name(void **state)
{
    (void)state;
    mit_model m;
    assert_true(mit_model_from_name("ak80-64", &m));
    assert_int_equal(m, MIT_AK80_64);
    assert_near(mit_model_ranges(m)->t_max_nm, 144.0, 0.0);
    assert_false(mit_model_from_name("ak99-1", &m));
    assert_null(mit_model_ranges(MIT_NUM_MODELS));
}

/* Code 0 and the top code decode as the range's ends exactly, for ranges
 * whose weighted form lands an ulp outside (64.25) and for the largest. */
static void test_ends_decode_exactly_for_any_range(void **state)
{
    (void)state;
    const float ends[] = {64.25f, 12.5f, 0.3f, 777.7f, 123456.7f, MIT_RANGE_MAX};
    for (size_t i = 0; i < sizeof ends / sizeof ends[0]; i++)
        for (int bits = 12; bits <= 16; bits += 4) {
            const uint32_t top = (1u << bits) - 1u;
            assert_true(mit_uint_to_float(0, -ends[i], ends[i], bits) == -ends[i]);
            assert_true(mit_uint_to_float(top, -ends[i], ends[i], bits) == ends[i]);
            assert_true(isfinite(mit_uint_to_float(top / 2, -ends[i], ends[i], bits)));
            assert_int_equal(mit_float_to_uint(0.0f, -ends[i], ends[i], bits), top / 2);
        }
}

static void test_ranges_override_per_firmware_version(void **state)
{
    (void)state;
    mit_ranges r = *mit_model_ranges(MIT_AK80_9);
    char err[200];
    assert_true(mit_ranges_override(&r, "v=22.5,temp=-40", err, sizeof err));
    assert_near(r.v_min_rad_s, -22.5, 0);
    assert_near(r.v_max_rad_s, 22.5, 0);
    assert_near(r.temp_offset_c, -40, 0);
    assert_near(r.t_max_nm, 18, 0); /* untouched */
    /* the override changes the encoding: 22.5 rad/s is now the top code */
    const mit_command c = {.v_des_rad_s = 22.5f};
    uint8_t out[8];
    assert_true(mit_encode_command(&r, &c, out, NULL));
    assert_int_equal(((unsigned)out[2] << 4) | (out[3] >> 4), 4095);
    const mit_ranges before = r;
    const char *bad[] = {"v",         "v=",    "v=abc",  "q=3",   "v=0",
                         "p=1,t=inf", "kp=-5", "t=3e38", "p=1e34"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        if (mit_ranges_override(&r, bad[i], err, sizeof err))
            fail_msg("accepted '%s'", bad[i]);
        assert_memory_equal(&r, &before, sizeof r);
    }
}

static void test_driver_ignores_and_counts_foreign_ids(void **state)
{
    (void)state;
    mit_driver d;
    const motor_transmission tx = {.ratio = 8.0f, .direction = -1.0f, .zero_rad = 0.5f};
    mit_driver_init(&d, mit_model_ranges(MIT_AK80_9), 1, 0x000, &tx);
    const mit_reply mine = {.id = 1,
                            .p_rad = 0.5f - 8.0f * 0.1f,
                            .v_rad_s = -8.0f * 0.5f,
                            .t_nm = -2.0f,
                            .temp_c = 50,
                            .error = 0};
    const mit_reply other = {.id = 2, .p_rad = 3.0f};
    can_frame f = {.id = 0, .len = 8, .t_us = 777};
    motor_state joint = {0};
    mit_encode_reply(&d.ranges, &other, f.data);
    assert_false(motor_receive(&d.base, &f, &joint));
    assert_int_equal(d.foreign_replies, 1);
    assert_int_equal(joint.replies, 0);
    f.len = 5;
    assert_false(motor_receive(&d.base, &f, &joint));
    assert_int_equal(d.bad_replies, 1);
    f.len = 8;
    mit_encode_reply(&d.ranges, &mine, f.data);
    assert_true(motor_receive(&d.base, &f, &joint));
    /* the transmission is applied: angle = dir * (p - zero) / ratio, torque = dir * ratio * t */
    assert_near(joint.angle_rad, 0.1, 25.0 / 65535 / 8);
    assert_near(joint.velocity_rad_s, 0.5, 100.0 / 4095 / 8);
    assert_near(joint.torque_nm, 16.0, 8 * 36.0 / 4095);
    assert_near(joint.temp_c, 50.0, 0.0);
    assert_int_equal(joint.t_us, 777);
    assert_int_equal(joint.replies, 1);
}

/* Without a kernel filter (unix:, the loopback bus) the driver sees every
 * frame: the drive's payload (byte 0 = its ID) on another arbitration ID is
 * some other node's frame and must not refresh the drive's state. */
static void test_driver_checks_the_reply_arbitration_id(void **state)
{
    (void)state;
    const motor_transmission tx = {.ratio = 8.0f, .direction = 1.0f, .zero_rad = 0.0f};
    const uint32_t reply_ids[] = {0x000, 0x010};
    for (size_t k = 0; k < 2; k++) {
        mit_driver d;
        mit_driver_init(&d, mit_model_ranges(MIT_AK80_9), 1, reply_ids[k], &tx);
        const mit_reply mine = {.id = 1, .p_rad = 0.8f, .v_rad_s = 2.0f, .t_nm = 1.0f};
        can_frame f = {.len = 8, .t_us = 5};
        mit_encode_reply(&d.ranges, &mine, f.data);
        motor_state joint = {0};
        const uint32_t others[] = {0x001, 0x002, 0x7FF, reply_ids[k] ^ 0x010u};
        for (size_t i = 0; i < sizeof others / sizeof others[0]; i++) {
            f.id = others[i];
            if (motor_receive(&d.base, &f, &joint))
                fail_msg("reply ID 0x%03x: accepted the drive's payload on ID 0x%03x",
                         (unsigned)reply_ids[k], (unsigned)others[i]);
        }
        assert_int_equal(joint.replies, 0);
        assert_int_equal(d.base.state.replies, 0);
        assert_int_equal(d.foreign_ids, 4);
        f.extended = true; /* an extended frame with the same number is another frame too */
        f.id = reply_ids[k];
        assert_false(motor_receive(&d.base, &f, &joint));
        f.extended = false;
        f.remote = true; /* a remote frame's bytes are no reply, whatever they hold */
        assert_false(motor_receive(&d.base, &f, &joint));
        assert_int_equal(d.bad_replies, 0);
        assert_int_equal(d.foreign_ids, 4);
        f.remote = false;
        assert_true(motor_receive(&d.base, &f, &joint));
        assert_int_equal(joint.replies, 1);
        assert_near(joint.angle_rad, 0.1, 25.0 / 65535 / 8);
    }
}

/* The driver reports saturation per field, at the joint, afresh each reply,
 * and its encodable range (at the drive output and, through the
 * transmission, at the joint). */
static void test_driver_saturation_and_range(void **state)
{
    (void)state;
    mit_driver d;
    const motor_transmission tx = {.ratio = 8.0f, .direction = -1.0f, .zero_rad = 0.5f};
    mit_driver_init(&d, mit_model_ranges(MIT_AK80_9), 1, 0x000, &tx);
    assert_near(d.base.range.angle_rad, 12.5, 0.0);
    assert_near(d.base.range.velocity_rad_s, 50.0, 0.0);
    assert_near(d.base.range.torque_nm, 18.0, 0.0);
    motor_range joint;
    motor_joint_range(&d.base, &joint);
    assert_near(joint.velocity_rad_s, 6.25, 1e-6);
    assert_near(joint.torque_nm, 144.0, 1e-4);
    assert_near(joint.angle_rad, (12.5 - 0.5) / 8.0, 1e-6);
    can_frame f = {.id = 0x000, .len = 8, .t_us = 1};
    motor_state st;
    const mit_reply fast = {.id = 1, .v_rad_s = 51.0f, .t_nm = -18.0f};
    mit_encode_reply(&d.ranges, &fast, f.data);
    assert_true(motor_receive(&d.base, &f, &st));
    assert_int_equal(st.saturated, MOTOR_SAT_VELOCITY | MOTOR_SAT_TORQUE);
    assert_near(st.velocity_rad_s, -6.25, 1e-5); /* the decoded value says only "at least" */
    const mit_reply ok = {.id = 1, .p_rad = 0.5f, .v_rad_s = 10.0f, .t_nm = 2.0f};
    mit_encode_reply(&d.ranges, &ok, f.data);
    assert_true(motor_receive(&d.base, &f, &st));
    assert_int_equal(st.saturated, 0);
    /* a range that does not contain 0 carries no magnitude at all */
    mit_ranges odd = *mit_model_ranges(MIT_AK80_9);
    odd.v_min_rad_s = 1.0f;
    mit_driver_init(&d, &odd, 1, 0x000, &tx);
    assert_near(d.base.range.velocity_rad_s, 0.0, 0.0);
}

static void test_driver_command_transmission_and_refusal(void **state)
{
    (void)state;
    mit_driver d;
    const motor_transmission tx = {.ratio = 8.0f, .direction = 1.0f, .zero_rad = 0.0f};
    mit_driver_init(&d, mit_model_ranges(MIT_AK80_9), 7, 0x000, &tx);
    can_frame f;
    const motor_command joint = {.torque_nm = 80.0f,
                                 .pd = true,
                                 .position_rad = 0.2f,
                                 .kp_nm_per_rad = 640.0f,
                                 .kd_nm_s_per_rad = 64.0f};
    assert_int_equal(motor_send(&d.base, &joint, 5, &f, 1), 1);
    assert_int_equal(f.id, 7);
    mit_command c;
    assert_true(mit_decode_command(&d.ranges, f.data, 8, &c));
    assert_near(c.t_ff_nm, 10.0, 36.0 / 4095);   /* 80 / 8 */
    assert_near(c.p_des_rad, 1.6, 25.0 / 65535); /* 0.2 * 8 */
    assert_near(c.kp, 10.0, 500.0 / 4095);       /* 640 / 64 */
    assert_near(c.kd, 1.0, 5.0 / 4095);
    const motor_command too_much = {.torque_nm = 1000.0f};
    assert_int_equal(motor_send(&d.base, &too_much, 5, &f, 1), 1);
    assert_int_equal(d.clamped_commands, 1);
    const motor_command nan = {.torque_nm = NAN};
    assert_int_equal(motor_send(&d.base, &nan, 5, &f, 1), -1);
    assert_int_equal(d.refused_commands, 1);
    bool ready = true;
    assert_int_equal(d.base.ops->start(&d.base, 0, &f, 1, &ready), 1);
    assert_true(!ready && f.data[7] == 0xFC);
    assert_int_equal(d.base.ops->stop(&d.base, 0, &f, 1), 1);
    assert_int_equal(f.data[7], 0xFD);
}

/* A joint command reaches the drive through the transmission, either
 * direction: torque / ratio and gains / ratio^2, position and velocity times
 * ratio, all with the direction's sign, the position about the zero. */
static void test_command_through_the_transmission_both_directions(void **state)
{
    (void)state;
    static const motor_transmission txs[] = {{8.0f, 1.0f, 0.0f}, {8.0f, -1.0f, 0.5f}};
    const motor_command joint = {.torque_nm = 80.0f,
                                 .pd = true,
                                 .position_rad = 0.2f,
                                 .velocity_rad_s = 0.3f,
                                 .kp_nm_per_rad = 640.0f,
                                 .kd_nm_s_per_rad = 64.0f};
    for (size_t i = 0; i < sizeof txs / sizeof txs[0]; i++) {
        const float r = txs[i].ratio, s = txs[i].direction;
        mit_driver d;
        mit_driver_init(&d, mit_model_ranges(MIT_AK80_9), 7, 0x000, &txs[i]);
        can_frame f;
        assert_int_equal(motor_send(&d.base, &joint, 5, &f, 1), 1);
        mit_command c;
        assert_true(mit_decode_command(&d.ranges, f.data, 8, &c));
        assert_near(c.t_ff_nm, s * 80.0f / r, 36.0 / 4095);
        assert_near(c.p_des_rad, txs[i].zero_rad + s * r * 0.2f, 25.0 / 65535);
        assert_near(c.v_des_rad_s, s * r * 0.3f, 100.0 / 4095);
        assert_near(c.kp, 640.0f / (r * r), 500.0 / 4095);
        assert_near(c.kd, 64.0f / (r * r), 5.0 / 4095);
    }
}

static bool start_at(mit_driver *d, uint64_t t_us, can_frame *f, bool *ready)
{
    f->data[7] = 0;
    return d->base.ops->start(&d->base, t_us, f, 1, ready) == 1 && f->data[7] == 0xFC;
}

/* The enter command repeats every MIT_ENTER_RETRY_US until the drive answers,
 * then stops; ready only after a reply that followed an enter command. */
static void test_driver_enter_retried_until_reply(void **state)
{
    (void)state;
    mit_driver d;
    const motor_transmission tx = {.ratio = 1.0f, .direction = 1.0f, .zero_rad = 0.0f};
    mit_driver_init(&d, mit_model_ranges(MIT_AK80_9), 3, 0x000, &tx);
    can_frame f;
    bool ready = true;
    const uint64_t t0 = 1000;
    assert_true(start_at(&d, t0, &f, &ready));
    assert_false(ready);
    assert_false(start_at(&d, t0 + MIT_ENTER_RETRY_US - 1, &f, &ready));
    assert_false(ready);
    assert_true(start_at(&d, t0 + MIT_ENTER_RETRY_US, &f, &ready));
    assert_false(start_at(&d, t0 + MIT_ENTER_RETRY_US + 1, &f, &ready));
    assert_int_equal(d.enter_commands, 2);

    can_frame reply = {.id = 0, .len = 8};
    const mit_reply rep = {.id = 3};
    mit_encode_reply(&d.ranges, &rep, reply.data);
    motor_state joint;
    assert_true(motor_receive(&d.base, &reply, &joint));
    for (uint64_t k = 2; k < 10; k++) {
        assert_false(start_at(&d, t0 + k * MIT_ENTER_RETRY_US, &f, &ready));
        assert_true(ready);
    }
    assert_int_equal(d.enter_commands, 2);
    /* after stop, bring-up starts over */
    assert_int_equal(d.base.ops->stop(&d.base, t0, &f, 1), 1);
    assert_true(start_at(&d, t0 + 20 * MIT_ENTER_RETRY_US, &f, &ready));
    assert_false(ready);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_known_vector_all_zero_ak80_9),
        cmocka_unit_test(test_exact_min_and_max_every_field_every_model),
        cmocka_unit_test(test_ends_decode_exactly_for_any_range),
        cmocka_unit_test(test_beyond_range_clamps_not_wraps),
        cmocka_unit_test(test_nonfinite_refused),
        cmocka_unit_test(test_round_trip_many_values),
        cmocka_unit_test(test_reply_lengths_and_fields),
        cmocka_unit_test(test_reply_saturation_codes),
        cmocka_unit_test(test_special_frames),
        cmocka_unit_test(test_models_by_name),
        cmocka_unit_test(test_ranges_override_per_firmware_version),
        cmocka_unit_test(test_driver_ignores_and_counts_foreign_ids),
        cmocka_unit_test(test_driver_checks_the_reply_arbitration_id),
        cmocka_unit_test(test_driver_saturation_and_range),
        cmocka_unit_test(test_driver_command_transmission_and_refusal),
        cmocka_unit_test(test_command_through_the_transmission_both_directions),
        cmocka_unit_test(test_driver_enter_retried_until_reply),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
