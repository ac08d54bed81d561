/* SPDX-License-Identifier: Apache-2.0 */
/* The SocketCAN backend's error handling on a kernel without CAN: the open
 * errors, and (through can_socketcan_adopt on a datagram socketpair that
 * stands in for the CAN socket) a full transmit buffer, error frames,
 * bus-off, short reads and timeouts. The real stack is tested in the VM. */
#include <errno.h>
#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#include "hal/can_socketcan.h"
#include "tests/test_util.h"

static void test_open_errors_are_clear(void **state)
{
    (void)state;
    char err[200] = "";
    can_port *p = can_socketcan_open("can0", NULL, 0, err, sizeof err);
    if (p) {
        /* a kernel with CAN and a can0: nothing to check here */
        can_close(p);
        return;
    }
    assert_true(strstr(err, "no CAN support") || strstr(err, "no such CAN interface 'can0'") ||
                strstr(err, "permission denied"));
    assert_null(can_socketcan_open("an-interface-name-that-is-too-long", NULL, 0, err, sizeof err));
    assert_non_null(strstr(err, "invalid interface name"));
}

static void test_full_buffer_is_can_e_full_and_counted(void **state)
{
    (void)state;
    int sv[2];
    assert_int_equal(socketpair(AF_UNIX, SOCK_DGRAM, 0, sv), 0);
    can_port *p = can_socketcan_adopt(sv[0]);
    assert_non_null(p);
    const can_frame f = {.id = 1, .len = 8};
    can_status s = CAN_OK;
    int sent = 0;
    while (sent < 100000 && (s = can_send(p, &f)) == CAN_OK)
        sent++;
    assert_int_equal(s, CAN_E_FULL);
    can_stats st;
    can_get_stats(p, &st);
    assert_int_equal(st.tx_full, 1);
    assert_int_equal(st.tx_frames, (uint64_t)sent);
    const can_frame bad = {.id = 0x800, .len = 8};
    assert_int_equal(can_send(p, &bad), CAN_E_ARG);
    can_close(p);
    close(sv[1]);
}

static void test_error_frames_and_reads(void **state)
{
    (void)state;
    int sv[2];
    assert_int_equal(socketpair(AF_UNIX, SOCK_DGRAM, 0, sv), 0);
    can_port *p = can_socketcan_adopt(sv[0]);
    can_frame got;
    assert_int_equal(can_recv(p, &got, 2000), CAN_E_AGAIN);

    struct can_frame kf = {.can_id = CAN_ERR_FLAG | CAN_ERR_BUSOFF, .can_dlc = 8};
    assert_int_equal(write(sv[1], &kf, sizeof kf), (ssize_t)sizeof kf);
    assert_int_equal(can_recv(p, &got, 1000), CAN_OK);
    assert_true(got.error);
    assert_int_equal(got.id, CAN_ERR_BUSOFF);

    kf = (struct can_frame){.can_id = 0x123u | CAN_EFF_FLAG, .can_dlc = 3, .data = {1, 2, 3}};
    assert_int_equal(write(sv[1], &kf, sizeof kf), (ssize_t)sizeof kf);
    assert_int_equal(can_recv(p, &got, 1000), CAN_OK);
    assert_true(got.extended && !got.error);
    assert_int_equal(got.id, 0x123);
    assert_int_equal(got.len, 3);
    assert_true(got.t_us > 0);

    const char junk[5] = "junk";
    assert_int_equal(write(sv[1], junk, sizeof junk), (ssize_t)sizeof junk);
    assert_int_equal(can_recv(p, &got, 1000), CAN_E_IO);

    kf = (struct can_frame){.can_id = 1, .can_dlc = 9};
    assert_int_equal(write(sv[1], &kf, sizeof kf), (ssize_t)sizeof kf);
    assert_int_equal(can_recv(p, &got, 1000), CAN_E_IO); /* DLC over 8 */

    can_stats st;
    can_get_stats(p, &st);
    assert_int_equal(st.error_frames, 1);
    assert_int_equal(st.bus_off, 1);
    assert_int_equal(st.rx_frames, 2);
    can_close(p);
    close(sv[1]);
}

/* A remote frame goes out with CAN_RTR_FLAG, its DLC and no data, and comes
 * back as can_frame.remote with its DLC and zero data whatever bytes the
 * kernel frame held; an error frame with the RTR bit is an error frame. */
static void test_remote_frames_both_ways(void **state)
{
    (void)state;
    int sv[2];
    assert_int_equal(socketpair(AF_UNIX, SOCK_DGRAM, 0, sv), 0);
    can_port *p = can_socketcan_adopt(sv[0]);
    assert_non_null(p);
    const can_frame rtr = {.id = 0x701, .remote = true, .len = 1, .data = {0xAA}};
    assert_int_equal(can_send(p, &rtr), CAN_OK);
    const can_frame rtr_eff = {.id = 0x1234567, .extended = true, .remote = true, .len = 8};
    assert_int_equal(can_send(p, &rtr_eff), CAN_OK);
    struct can_frame kf;
    assert_int_equal(read(sv[1], &kf, sizeof kf), (ssize_t)sizeof kf);
    assert_int_equal(kf.can_id, 0x701u | CAN_RTR_FLAG);
    assert_int_equal(kf.can_dlc, 1);
    assert_int_equal(kf.data[0], 0);
    assert_int_equal(read(sv[1], &kf, sizeof kf), (ssize_t)sizeof kf);
    assert_int_equal(kf.can_id, 0x1234567u | CAN_EFF_FLAG | CAN_RTR_FLAG);
    assert_int_equal(kf.can_dlc, 8);

    kf = (struct can_frame){.can_id = 0x123u | CAN_RTR_FLAG, .can_dlc = 4, .data = {1, 2, 3, 4}};
    assert_int_equal(write(sv[1], &kf, sizeof kf), (ssize_t)sizeof kf);
    can_frame got;
    assert_int_equal(can_recv(p, &got, 1000), CAN_OK);
    assert_true(got.remote && !got.extended && !got.error);
    assert_int_equal(got.id, 0x123);
    assert_int_equal(got.len, 4);
    const uint8_t zero[HAL_CAN_MAX_DLEN] = {0};
    assert_memory_equal(got.data, zero, sizeof zero);

    kf = (struct can_frame){.can_id = 0x12345u | CAN_EFF_FLAG | CAN_RTR_FLAG, .can_dlc = 0};
    assert_int_equal(write(sv[1], &kf, sizeof kf), (ssize_t)sizeof kf);
    assert_int_equal(can_recv(p, &got, 1000), CAN_OK);
    assert_true(got.remote && got.extended);
    assert_int_equal(got.id, 0x12345);

    kf = (struct can_frame){.can_id = CAN_ERR_FLAG | CAN_RTR_FLAG | CAN_ERR_CRTL, .can_dlc = 8};
    assert_int_equal(write(sv[1], &kf, sizeof kf), (ssize_t)sizeof kf);
    assert_int_equal(can_recv(p, &got, 1000), CAN_OK);
    assert_true(got.error && !got.remote);
    assert_true(can_frame_valid(&got));
    can_close(p);
    close(sv[1]);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_open_errors_are_clear),
        cmocka_unit_test(test_full_buffer_is_can_e_full_and_counted),
        cmocka_unit_test(test_error_frames_and_reads),
        cmocka_unit_test(test_remote_frames_both_ways),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
