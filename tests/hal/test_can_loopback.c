/* SPDX-License-Identifier: Apache-2.0 */
#include <string.h>

#include "hal/can_loopback.h"
#include "tests/test_util.h"

static can_frame frame(uint32_t id, uint8_t fill)
{
    can_frame f = {.id = id, .len = 8};
    memset(f.data, fill, 8);
    return f;
}

static int drain(can_port *p)
{
    int n = 0;
    can_frame f;
    while (can_recv(p, &f, 0) == CAN_OK)
        n++;
    return n;
}

static void test_delivery_and_accept_lists(void **state)
{
    (void)state;
    static canlb_bus bus;
    canlb_init(&bus, 1);
    const uint32_t host_ids[] = {0x000};
    canlb_node *host = canlb_add_node(&bus, host_ids, 1);
    canlb_node *drive = canlb_add_node(&bus, NULL, 0);
    canlb_tick(&bus, 1000);
    const can_frame cmd = frame(0x001, 0xAA);
    assert_int_equal(can_send(&host->port, &cmd), CAN_OK);
    can_frame got;
    assert_int_equal(can_recv(&drive->port, &got, 0), CAN_OK);
    assert_memory_equal(got.data, cmd.data, 8);
    assert_int_equal(got.t_us, 1000);
    assert_int_equal(can_recv(&host->port, &got, 0), CAN_E_AGAIN); /* not to itself */
    const can_frame other = frame(0x005, 1), reply = frame(0x000, 2);
    can_send(&drive->port, &other); /* filtered out at the host */
    can_send(&drive->port, &reply);
    assert_int_equal(can_recv(&host->port, &got, 0), CAN_OK);
    assert_int_equal(got.id, 0x000);
    assert_int_equal(can_recv(&host->port, &got, 0), CAN_E_AGAIN);
    can_frame bad = frame(0x800, 0); /* 12 bits in a standard ID */
    assert_int_equal(can_send(&host->port, &bad), CAN_E_ARG);
}

static int count_drops(uint64_t seed, double p, uint8_t *pattern, int n)
{
    static canlb_bus bus;
    canlb_init(&bus, seed);
    bus.faults.drop_prob = p;
    canlb_node *a = canlb_add_node(&bus, NULL, 0);
    canlb_node *b = canlb_add_node(&bus, NULL, 0);
    int dropped = 0;
    for (int i = 0; i < n; i++) {
        const can_frame f = frame(0x10, (uint8_t)i);
        can_send(&a->port, &f);
        const int got = drain(&b->port);
        pattern[i] = (uint8_t)got;
        dropped += got == 0;
    }
    return dropped;
}

static void test_drop_probability_is_seeded(void **state)
{
    (void)state;
    static uint8_t p1[10000], p2[10000], p3[10000];
    const int d1 = count_drops(42, 0.3, p1, 10000);
    const int d2 = count_drops(42, 0.3, p2, 10000);
    const int d3 = count_drops(43, 0.3, p3, 10000);
    assert_int_equal(d1, d2);
    assert_memory_equal(p1, p2, sizeof p1);
    assert_memory_not_equal(p1, p3, sizeof p1);
    assert_true(d1 > 2700 && d1 < 3300);
    assert_true(d3 > 2700 && d3 < 3300);
}

static void test_delay_in_cycles(void **state)
{
    (void)state;
    static canlb_bus bus;
    canlb_init(&bus, 1);
    bus.faults.delay_cycles = 3;
    canlb_node *a = canlb_add_node(&bus, NULL, 0);
    canlb_node *b = canlb_add_node(&bus, NULL, 0);
    canlb_tick(&bus, 0);
    const can_frame f = frame(0x10, 7);
    can_send(&a->port, &f);
    for (int i = 1; i < 3; i++) {
        canlb_tick(&bus, (uint64_t)i * 1000);
        assert_int_equal(drain(&b->port), 0);
    }
    canlb_tick(&bus, 3000);
    can_frame got;
    assert_int_equal(can_recv(&b->port, &got, 0), CAN_OK);
    assert_int_equal(got.t_us, 3000);
}

static void test_corrupt_flips_one_bit_and_duplicate_doubles(void **state)
{
    (void)state;
    static canlb_bus bus;
    canlb_init(&bus, 5);
    bus.faults.corrupt_prob = 1.0;
    canlb_node *a = canlb_add_node(&bus, NULL, 0);
    canlb_node *b = canlb_add_node(&bus, NULL, 0);
    for (int i = 0; i < 100; i++) {
        const can_frame f = frame(0x10, 0x55);
        can_send(&a->port, &f);
        can_frame got;
        assert_int_equal(can_recv(&b->port, &got, 0), CAN_OK);
        int bits = 0;
        for (int k = 0; k < 8; k++)
            bits += __builtin_popcount((unsigned)(got.data[k] ^ 0x55));
        assert_int_equal(bits, 1);
    }
    /* a remote frame has no payload to corrupt: it arrives as sent */
    can_frame rtr = frame(0x10, 0x55);
    rtr.remote = true;
    can_send(&a->port, &rtr);
    can_frame got;
    assert_int_equal(can_recv(&b->port, &got, 0), CAN_OK);
    assert_true(got.remote);
    assert_int_equal(got.len, 8);
    assert_memory_equal(got.data, rtr.data, 8);
    bus.faults.corrupt_prob = 0.0;
    bus.faults.duplicate_prob = 1.0;
    const can_frame f = frame(0x10, 1);
    can_send(&a->port, &f);
    assert_int_equal(drain(&b->port), 2);
}

static void test_busoff_window_and_silent_node(void **state)
{
    (void)state;
    static canlb_bus bus;
    canlb_init(&bus, 9);
    bus.faults.busoff_from_us = 5000;
    bus.faults.busoff_until_us = 8000;
    canlb_node *a = canlb_add_node(&bus, NULL, 0);
    canlb_node *b = canlb_add_node(&bus, NULL, 0);
    const can_frame f = frame(0x10, 1);
    for (uint64_t t = 0; t < 10000; t += 1000) {
        canlb_tick(&bus, t);
        const can_status s = can_send(&a->port, &f);
        assert_int_equal(s, (t >= 5000 && t < 8000) ? CAN_E_DOWN : CAN_OK);
        assert_int_equal(drain(&b->port), (t >= 5000 && t < 8000) ? 0 : 1);
    }
    can_stats st;
    can_get_stats(&a->port, &st);
    assert_int_equal(st.bus_off, 3);
    b->silent = true;
    can_send(&b->port, &f);
    assert_int_equal(drain(&a->port), 0);
}

/* A remote frame is a data frame's request, never an error frame: can_frame_valid
 * refuses the pair, so the bus refuses to send it. */
static void test_remote_error_frame_is_invalid(void **state)
{
    (void)state;
    static canlb_bus bus;
    canlb_init(&bus, 9);
    canlb_node *a = canlb_add_node(&bus, NULL, 0);
    canlb_node *b = canlb_add_node(&bus, NULL, 0);
    can_frame f = {.id = 0x40, .len = 8, .remote = true};
    assert_true(can_frame_valid(&f));
    assert_int_equal(can_send(&a->port, &f), CAN_OK);
    f.error = true;
    assert_false(can_frame_valid(&f));
    assert_int_equal(can_send(&a->port, &f), CAN_E_ARG);
    assert_int_equal(drain(&b->port), 1);
}

static void test_receive_queue_overflow_counts(void **state)
{
    (void)state;
    static canlb_bus bus;
    canlb_init(&bus, 9);
    canlb_node *a = canlb_add_node(&bus, NULL, 0);
    canlb_node *b = canlb_add_node(&bus, NULL, 0);
    const can_frame f = frame(0x10, 1);
    for (int i = 0; i < CANLB_QUEUE + 10; i++)
        can_send(&a->port, &f);
    can_stats st;
    can_get_stats(&b->port, &st);
    assert_int_equal(st.rx_dropped, 10);
    assert_int_equal(drain(&b->port), CANLB_QUEUE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_delivery_and_accept_lists),
        cmocka_unit_test(test_drop_probability_is_seeded),
        cmocka_unit_test(test_delay_in_cycles),
        cmocka_unit_test(test_corrupt_flips_one_bit_and_duplicate_doubles),
        cmocka_unit_test(test_remote_error_frame_is_invalid),
        cmocka_unit_test(test_busoff_window_and_silent_node),
        cmocka_unit_test(test_receive_queue_overflow_counts),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
