/* SPDX-License-Identifier: Apache-2.0 */
/* The load-cell frame codec: byte order, sign, width, offset, the frames it
 * must refuse, saturation, and the configuration check. */
#include <math.h>
#include <string.h>

#include "hal/loadcell.h"
#include "tests/test_util.h"

static can_frame frame(uint32_t id, const uint8_t *data, uint8_t len)
{
    can_frame f;
    can_frame_make(&f, id, false, data, len, 5);
    return f;
}

static void test_default_little_endian_int32(void **state)
{
    (void)state;
    loadcell_config c;
    loadcell_default(&c);
    assert_true(loadcell_config_valid(&c));
    const uint8_t d[4] = {0x10, 0x27, 0x00, 0x00}; /* 10000 counts */
    const can_frame f = frame(0x120, d, 4);
    float load = 0;
    assert_true(loadcell_decode(&c, &f, &load));
    assert_near(load, 100.0, 1e-4);
}

static void test_sign_and_width(void **state)
{
    (void)state;
    loadcell_config c;
    loadcell_default(&c);
    const uint8_t neg32[4] = {0xF0, 0xD8, 0xFF, 0xFF}; /* -10000 */
    can_frame f = frame(0x120, neg32, 4);
    float load = 0;
    assert_true(loadcell_decode(&c, &f, &load));
    assert_near(load, -100.0, 1e-4);
    c.width = 2;
    const uint8_t neg16[2] = {0x18, 0xFC}; /* -1000 */
    f = frame(0x120, neg16, 2);
    assert_true(loadcell_decode(&c, &f, &load));
    assert_near(load, -10.0, 1e-5);
    const uint8_t max16[2] = {0xFF, 0x7F};
    f = frame(0x120, max16, 2);
    assert_true(loadcell_decode(&c, &f, &load));
    assert_near(load, 327.67, 1e-3);
}

static void test_big_endian_offset_and_zero(void **state)
{
    (void)state;
    loadcell_config c;
    loadcell_default(&c);
    c.big_endian = true;
    c.byte_offset = 2;
    c.offset_counts = 500;
    c.scale_n_per_count = 0.5f;
    const uint8_t d[6] = {0xAA, 0xBB, 0x00, 0x00, 0x03, 0xE8}; /* 1000 at bytes 2..5 */
    const can_frame f = frame(0x120, d, 6);
    float load = 0;
    assert_true(loadcell_decode(&c, &f, &load));
    assert_near(load, 0.5 * (1000 - 500), 1e-4);
}

static void test_refused_frames(void **state)
{
    (void)state;
    loadcell_config c;
    loadcell_default(&c);
    const uint8_t d[8] = {1, 2, 3, 4, 5, 6, 7, 8};
    float load = 42.0f;
    can_frame f = frame(0x120, d, 3); /* one byte short */
    assert_false(loadcell_decode(&c, &f, &load));
    f = frame(0x121, d, 4); /* another ID */
    assert_false(loadcell_decode(&c, &f, &load));
    f = frame(0x120, d, 4);
    f.extended = true; /* same number, extended */
    assert_false(loadcell_decode(&c, &f, &load));
    f = frame(0x120, d, 4);
    f.error = true;
    assert_false(loadcell_decode(&c, &f, &load));
    f = frame(0x120, d, 4);
    f.remote = true; /* a request for the value, its data is not one */
    assert_false(loadcell_decode(&c, &f, &load));
    c.byte_offset = 5; /* the value would end past byte 8 */
    f = frame(0x120, d, 8);
    assert_false(loadcell_decode(&c, &f, &load));
    assert_near(load, 42.0, 0.0); /* untouched by every refusal */
}

static void test_encode_round_trip_and_saturation(void **state)
{
    (void)state;
    loadcell_config c;
    loadcell_default(&c);
    const float values[] = {0.0f, 1.0f, -1.0f, 735.5f, -2000.25f, 1e5f};
    for (size_t i = 0; i < sizeof values / sizeof values[0]; i++) {
        can_frame f;
        loadcell_encode(&c, values[i], 9, &f);
        assert_int_equal(f.id, 0x120);
        assert_int_equal(f.len, 4);
        assert_int_equal(f.t_us, 9);
        float back = 0;
        assert_true(loadcell_decode(&c, &f, &back));
        assert_near(back, values[i], 0.006);
    }
    c.width = 2;
    can_frame f;
    loadcell_encode(&c, 1e9f, 0, &f); /* saturates, never wraps */
    float back = 0;
    assert_true(loadcell_decode(&c, &f, &back));
    assert_near(back, 327.67, 1e-3);
    loadcell_encode(&c, -1e9f, 0, &f);
    assert_true(loadcell_decode(&c, &f, &back));
    assert_near(back, -327.68, 1e-3);
    loadcell_encode(&c, NAN, 0, &f); /* non-finite encodes as 0 */
    assert_true(loadcell_decode(&c, &f, &back));
    assert_near(back, 0.0, 0.0);
}

/* What the plant (or an ADC node) encodes, the firmware decodes, for every
 * layout a configuration can describe: byte order, width, position in the
 * frame, zero offset, scale, extended IDs. */
static void test_round_trip_every_layout(void **state)
{
    (void)state;
    static const loadcell_config cfgs[] = {
        {LOADCELL_DEFAULT_ID, false, 0, 4, false, 0.01f, 0},
        {0x121, false, 2, 4, true, 0.5f, 500},
        {0x7FF, false, 6, 2, true, 0.05f, -300},
        {0x1ABCDE, true, 4, 4, false, 0.02f, 123456},
        {0x010, false, 1, 2, false, 0.1f, 2000},
    };
    const float values[] = {0.0f, 12.5f, -40.0f, 700.25f, -1200.0f};
    for (size_t k = 0; k < sizeof cfgs / sizeof cfgs[0]; k++) {
        const loadcell_config *c = &cfgs[k];
        assert_true(loadcell_config_valid(c));
        for (size_t i = 0; i < sizeof values / sizeof values[0]; i++) {
            can_frame f;
            loadcell_encode(c, values[i], 3, &f);
            assert_int_equal(f.id, c->can_id);
            assert_int_equal(f.extended, c->extended);
            assert_int_equal(f.len, c->byte_offset + c->width);
            float back = NAN;
            if (!loadcell_decode(c, &f, &back))
                fail_msg("layout %zu: own frame refused", k);
            if (!(fabsf(back - values[i]) <= 0.5f * c->scale_n_per_count + 1e-3f))
                fail_msg("layout %zu: %g N came back as %g N", k, (double)values[i], (double)back);
        }
    }
}

static void test_config_valid(void **state)
{
    (void)state;
    loadcell_config c;
    loadcell_default(&c);
    assert_true(loadcell_config_valid(&c));
    loadcell_config b = c;
    b.width = 3;
    assert_false(loadcell_config_valid(&b));
    b = c;
    b.byte_offset = 5;
    assert_false(loadcell_config_valid(&b));
    b.byte_offset = 4;
    assert_true(loadcell_config_valid(&b));
    b = c;
    b.scale_n_per_count = 0.0f;
    assert_false(loadcell_config_valid(&b));
    b.scale_n_per_count = INFINITY;
    assert_false(loadcell_config_valid(&b));
    b = c;
    b.can_id = 0x800;
    assert_false(loadcell_config_valid(&b));
    b.extended = true;
    assert_true(loadcell_config_valid(&b));
    b.can_id = 0x20000000;
    assert_false(loadcell_config_valid(&b));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_default_little_endian_int32),
        cmocka_unit_test(test_sign_and_width),
        cmocka_unit_test(test_big_endian_offset_and_zero),
        cmocka_unit_test(test_refused_frames),
        cmocka_unit_test(test_encode_round_trip_and_saturation),
        cmocka_unit_test(test_round_trip_every_layout),
        cmocka_unit_test(test_config_valid),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
