/* SPDX-License-Identifier: Apache-2.0 */
/* The PIL serial link codec: the CRC's check value, frames and reports
 * round trip byte for byte, the decoder refuses a flipped bit, a wrong
 * length and an unknown kind, and finds the next message after noise. */
#include <string.h>

#include "hal/can_link.h"
#include "tests/test_util.h"

/* Feed bytes; the number of messages completed, the last one left in d. */
static int feed(canlink_decoder *d, const uint8_t *b, size_t n)
{
    int done = 0;
    for (size_t i = 0; i < n; i++)
        done += canlink_decoder_push(d, b[i]);
    return done;
}

static void test_crc_check_value(void **state)
{
    (void)state;
    const uint8_t s[] = "123456789";
    assert_int_equal(canlink_crc16(0xFFFFu, s, 9), 0x29B1);
    assert_int_equal(canlink_crc16_bitwise(0xFFFFu, s, 9), 0x29B1);
    /* the table against the definition: every byte value, from several starting values */
    test_rng r = {42};
    for (int k = 0; k < 64; k++) {
        uint8_t d[37];
        for (size_t i = 0; i < sizeof d; i++)
            d[i] = (uint8_t)rng_next(&r);
        const uint16_t start = (uint16_t)rng_next(&r);
        assert_int_equal(canlink_crc16(start, d, sizeof d),
                         canlink_crc16_bitwise(start, d, sizeof d));
    }
    for (int b = 0; b < 256; b++) {
        const uint8_t one = (uint8_t)b;
        assert_int_equal(canlink_crc16(0, &one, 1), canlink_crc16_bitwise(0, &one, 1));
    }
}

static void test_frame_round_trip(void **state)
{
    (void)state;
    const uint8_t data[8] = {1, 2, 3, 4, 5, 6, 7, 0xA5};
    can_frame f, g;
    can_frame_make(&f, 0x7FF, false, data, 8, 0);
    uint8_t msg[CANLINK_MAX_MSG];
    const size_t n = canlink_encode_frame(&f, msg);
    assert_int_equal(n, 5 + 8 + CANLINK_OVERHEAD);
    assert_int_equal(msg[0], CANLINK_SOF);
    canlink_decoder d;
    canlink_decoder_init(&d);
    assert_int_equal(feed(&d, msg, n), 1);
    assert_int_equal(d.kind, CANLINK_FRAME);
    assert_true(canlink_decode_frame(d.payload, d.len, 77, &g));
    assert_int_equal(g.id, 0x7FF);
    assert_false(g.extended);
    assert_int_equal(g.len, 8);
    assert_memory_equal(g.data, data, 8);
    assert_int_equal(g.t_us, 77);

    can_frame_make(&f, 0x1ABCDEF0, true, data, 3, 0);
    assert_int_equal(feed(&d, msg, canlink_encode_frame(&f, msg)), 1);
    assert_true(canlink_decode_frame(d.payload, d.len, 0, &g));
    assert_true(g.extended);
    assert_int_equal(g.id, 0x1ABCDEF0);
    assert_int_equal(g.len, 3);

    f.remote = true; /* a remote frame carries its DLC and no data */
    assert_int_equal(canlink_encode_frame(&f, msg), 5 + CANLINK_OVERHEAD);
    assert_int_equal(feed(&d, msg, 5 + CANLINK_OVERHEAD), 1);
    assert_true(canlink_decode_frame(d.payload, d.len, 0, &g));
    assert_true(g.remote);
    assert_int_equal(g.len, 3);
}

static void test_invalid_frames_refused(void **state)
{
    (void)state;
    can_frame f;
    can_frame_make(&f, 0x800, false, NULL, 0, 0); /* beyond 11 bits */
    uint8_t msg[CANLINK_MAX_MSG];
    assert_int_equal(canlink_encode_frame(&f, msg), 0);
    /* a standard frame's payload with an ID beyond 11 bits */
    const uint8_t bad_id[5] = {0x00, 0x08, 0x00, 0x00, 0};
    can_frame g;
    assert_false(canlink_decode_frame(bad_id, 5, 0, &g));
    /* a DLC that does not match the bytes carried, a DLC beyond 8 */
    const uint8_t short_data[6] = {0x20, 0x01, 0, 0, 2, 0xAA};
    assert_false(canlink_decode_frame(short_data, 6, 0, &g));
    const uint8_t dlc9[5] = {0x20, 0x01, 0, 0, 9};
    assert_false(canlink_decode_frame(dlc9, 5, 0, &g));
    assert_false(canlink_decode_frame(dlc9, 4, 0, &g));
}

static void test_report_and_tick_round_trip(void **state)
{
    (void)state;
    const canlink_report r = {.tick = 123456,
                              .tick_counts = 0xDEADBEEF,
                              .mode = 4,
                              .flags = CANLINK_R_WALKING | CANLINK_R_SAFE,
                              .faults = 0x1234,
                              .fw_faults = 1,
                              .torque_cmd_nm = -85.25f,
                              .phase = 0.625f,
                              .angle_rad = 0.1f,
                              .load_n = 700.5f,
                              .heel_strikes = 26,
                              .glitches = 3,
                              .frames_tx = 29999};
    uint8_t p[CANLINK_REPORT_SIZE], msg[CANLINK_MAX_MSG];
    canlink_pack_report(&r, p);
    canlink_decoder d;
    canlink_decoder_init(&d);
    assert_int_equal(feed(&d, msg, canlink_encode(CANLINK_DONE, p, sizeof p, msg)), 1);
    assert_int_equal(d.len, CANLINK_REPORT_SIZE);
    canlink_report q;
    canlink_unpack_report(d.payload, &q);
    assert_memory_equal(&q.tick, &r.tick, sizeof r.tick);
    assert_int_equal(q.tick_counts, r.tick_counts);
    assert_int_equal(q.mode, r.mode);
    assert_int_equal(q.flags, r.flags);
    assert_int_equal(q.faults, r.faults);
    assert_int_equal(q.fw_faults, r.fw_faults);
    assert_true(q.torque_cmd_nm == r.torque_cmd_nm && q.phase == r.phase);
    assert_true(q.angle_rad == r.angle_rad && q.load_n == r.load_n);
    assert_int_equal(q.heel_strikes, 26);
    assert_int_equal(q.glitches, 3);
    assert_int_equal(q.frames_tx, 29999);

    uint8_t t[CANLINK_TICK_SIZE];
    canlink_pack_tick(0x01020304, 2, t);
    assert_int_equal(feed(&d, msg, canlink_encode(CANLINK_TICK, t, sizeof t, msg)), 1);
    uint32_t tick;
    uint8_t req;
    canlink_unpack_tick(d.payload, &tick, &req);
    assert_int_equal(tick, 0x01020304);
    assert_int_equal(req, 2);
}

static void test_every_flipped_bit_refused(void **state)
{
    (void)state;
    uint8_t t[CANLINK_TICK_SIZE], msg[CANLINK_MAX_MSG];
    canlink_pack_tick(42, 1, t);
    const size_t n = canlink_encode(CANLINK_TICK, t, sizeof t, msg);
    for (size_t i = 1; i < n; i++) /* byte 0 is the SOF: a flip there is noise, skipped */
        for (int b = 0; b < 8; b++) {
            uint8_t m[CANLINK_MAX_MSG];
            memcpy(m, msg, n);
            m[i] ^= (uint8_t)(1u << b);
            canlink_decoder d;
            canlink_decoder_init(&d);
            const int got = feed(&d, m, n);
            if (got != 0)
                fail_msg("byte %zu bit %d flipped was accepted", i, b);
            assert_int_equal(d.messages, 0);
        }
}

static void test_shapes_refused_and_resync(void **state)
{
    (void)state;
    uint8_t msg[CANLINK_MAX_MSG];
    canlink_decoder d;
    canlink_decoder_init(&d);
    const uint8_t four[4] = {1, 2, 3, 4};
    /* a TICK of 4 bytes, a kind 9, a CRASH with a payload: CRC right, shape wrong */
    assert_int_equal(feed(&d, msg, canlink_encode(CANLINK_TICK, four, 4, msg)), 0);
    assert_int_equal(feed(&d, msg, canlink_encode((canlink_kind)9, four, 4, msg)), 0);
    assert_int_equal(feed(&d, msg, canlink_encode(CANLINK_CRASH, four, 1, msg)), 0);
    assert_int_equal(d.bad_shape, 3);
    assert_int_equal(canlink_encode(CANLINK_TEXT, four, CANLINK_MAX_PAYLOAD + 1, msg), 0);
    /* noise, a length beyond the maximum, then a good message */
    const uint8_t noise[] = {0x00, 0x13, CANLINK_SOF, CANLINK_TEXT, CANLINK_MAX_PAYLOAD + 1};
    assert_int_equal(feed(&d, noise, sizeof noise), 0);
    assert_int_equal(d.skipped, 2);
    assert_int_equal(d.bad_shape, 4);
    const size_t n = canlink_encode(CANLINK_CRASH, NULL, 0, msg);
    assert_int_equal(n, CANLINK_OVERHEAD);
    assert_int_equal(feed(&d, msg, n), 1);
    assert_int_equal(d.kind, CANLINK_CRASH);
    assert_int_equal(d.messages, 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_crc_check_value),
        cmocka_unit_test(test_frame_round_trip),
        cmocka_unit_test(test_invalid_frames_refused),
        cmocka_unit_test(test_report_and_tick_round_trip),
        cmocka_unit_test(test_every_flipped_bit_refused),
        cmocka_unit_test(test_shapes_refused_and_resync),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
