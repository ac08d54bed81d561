/* SPDX-License-Identifier: Apache-2.0 */
/* ankle-fw's frame log: the frames sent and received through the port, in
 * the order they passed, drained as `candump -L` lines byte for byte (wall
 * clock stamps, seconds zero-padded to 10 digits, no direction suffix). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firmware/linux/frame_log.h"
#include "hal/can_loopback.h"
#include "tests/test_util.h"

static uint64_t fake_now_us;

static uint64_t fake_clock(void)
{
    return fake_now_us;
}

static void test_drain_writes_candump_L_lines(void **state)
{
    (void)state;
    static canlb_bus bus;
    static frame_log log;
    canlb_init(&bus, 1);
    canlb_node *host = canlb_add_node(&bus, NULL, 0);
    canlb_node *drive = canlb_add_node(&bus, NULL, 0);
    frame_log_init(&log, &host->port, fake_clock);

    const can_frame cmd = {.id = 0x001, .len = 8, .data = {0x7F, 0xFF, 0x7F, 0xF0, 0, 0, 7, 0xFF}};
    fake_now_us = 1000;
    assert_int_equal(can_send(&log.port, &cmd), CAN_OK);
    const can_frame reply = {.id = 0x000, .len = 6, .data = {1, 2, 3, 4, 5, 6}};
    const can_frame rtr = {.id = 0x120, .remote = true, .len = 4};
    assert_int_equal(can_send(&drive->port, &reply), CAN_OK);
    assert_int_equal(can_send(&drive->port, &rtr), CAN_OK);
    can_frame got;
    fake_now_us = 1250;
    assert_int_equal(can_recv(&log.port, &got, 0), CAN_OK);
    fake_now_us = 2000001;
    assert_int_equal(can_recv(&log.port, &got, 0), CAN_OK);

    char *text = NULL;
    size_t n = 0;
    FILE *f = open_memstream(&text, &n);
    assert_non_null(f);
    const uint64_t offset_us = 1700000000000000ull; /* monotonic to wall clock */
    assert_int_equal(frame_log_drain(&log, f, "can0", offset_us), 3);
    fclose(f);
    assert_string_equal(text, "(1700000000.001000) can0 001#7FFF7FF0000007FF\n"
                              "(1700000000.001250) can0 000#010203040506\n"
                              "(1700000002.000001) can0 120#R4\n");
    free(text);

    /* without the offset (as ankle-sil's simulated time): the same padding */
    fake_now_us = 5;
    assert_int_equal(can_send(&log.port, &cmd), CAN_OK);
    f = open_memstream(&text, &n);
    assert_int_equal(frame_log_drain(&log, f, "vcan0", 0), 1);
    fclose(f);
    assert_string_equal(text, "(0000000000.000005) vcan0 001#7FFF7FF0000007FF\n");
    free(text);
    assert_int_equal(frame_log_drain(&log, NULL, "can0", 0), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_drain_writes_candump_L_lines),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
