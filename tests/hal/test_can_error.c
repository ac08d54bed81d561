/* SPDX-License-Identifier: Apache-2.0 */
/*
 * hal/can_error: each SocketCAN error frame sorts into its classes, the
 * policy table says what the firmware does about each, and a frame of
 * several classes takes the most severe action.
 */
#include "hal/can_error.h"
#include "tests/test_util.h"

#define BIT(c) (1u << (c))

static can_frame error_frame(uint32_t id, uint8_t crtl)
{
    can_frame f = {.id = id, .error = true, .len = 8};
    f.data[CAN_ERRF_CRTL_BYTE] = crtl;
    return f;
}

static void test_classes_of_each_frame(void **state)
{
    (void)state;
    static const struct {
        uint32_t id;
        uint8_t crtl;
        uint32_t want;
    } cases[] = {
        {CAN_ERRF_CRTL, CAN_ERRF_CRTL_RX_OVERFLOW, BIT(CAN_EC_RX_OVERRUN)},
        {CAN_ERRF_CRTL, CAN_ERRF_CRTL_TX_OVERFLOW, BIT(CAN_EC_TX_OVERFLOW)},
        {CAN_ERRF_CRTL, CAN_ERRF_CRTL_RX_WARNING, BIT(CAN_EC_WARNING)},
        {CAN_ERRF_CRTL, CAN_ERRF_CRTL_TX_WARNING, BIT(CAN_EC_WARNING)},
        {CAN_ERRF_CRTL, CAN_ERRF_CRTL_RX_PASSIVE, BIT(CAN_EC_PASSIVE)},
        {CAN_ERRF_CRTL, CAN_ERRF_CRTL_TX_PASSIVE, BIT(CAN_EC_PASSIVE)},
        {CAN_ERRF_CRTL, CAN_ERRF_CRTL_ACTIVE, BIT(CAN_EC_ACTIVE)},
        {CAN_ERRF_CRTL, 0, BIT(CAN_EC_CONTROLLER)}, /* unspecified */
        {CAN_ERRF_CRTL, CAN_ERRF_CRTL_RX_OVERFLOW | CAN_ERRF_CRTL_TX_WARNING,
         BIT(CAN_EC_RX_OVERRUN) | BIT(CAN_EC_WARNING)},
        {CAN_ERRF_TX_TIMEOUT, 0, BIT(CAN_EC_TX_TIMEOUT)},
        {CAN_ERRF_LOSTARB, 0, BIT(CAN_EC_LOST_ARBITRATION)},
        {CAN_ERRF_PROT, 0, BIT(CAN_EC_PROTOCOL)},
        {CAN_ERRF_BUSERROR, 0, BIT(CAN_EC_PROTOCOL)},
        {CAN_ERRF_TRX, 0, BIT(CAN_EC_TRANSCEIVER)},
        {CAN_ERRF_ACK, 0, BIT(CAN_EC_NO_ACK)},
        {CAN_ERRF_BUSOFF, 0, BIT(CAN_EC_BUS_OFF)},
        {CAN_ERRF_RESTARTED, 0, BIT(CAN_EC_RESTARTED)},
        {CAN_ERRF_CNT, 0, 0},               /* counters only: no event */
        {0x400, 0, BIT(CAN_EC_CONTROLLER)}, /* no known bit */
        {0, 0, BIT(CAN_EC_CONTROLLER)},
        {CAN_ERRF_ACK | CAN_ERRF_BUSOFF, 0, BIT(CAN_EC_NO_ACK) | BIT(CAN_EC_BUS_OFF)},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const can_frame f = error_frame(cases[i].id, cases[i].crtl);
        const uint32_t got = can_error_classes(&f);
        if (got != cases[i].want)
            fail_msg("case %zu (id 0x%x, data[1] 0x%x): classes 0x%x, want 0x%x", i,
                     (unsigned)cases[i].id, cases[i].crtl, got, cases[i].want);
    }
    /* a short controller frame has no data[1]: unspecified */
    can_frame shortf = error_frame(CAN_ERRF_CRTL, CAN_ERRF_CRTL_ACTIVE);
    shortf.len = 1;
    assert_int_equal(can_error_classes(&shortf), BIT(CAN_EC_CONTROLLER));
    const can_frame data = {.id = CAN_ERRF_BUSOFF, .len = 8};
    assert_int_equal(can_error_classes(&data), 0);
}

static void test_policy_table(void **state)
{
    (void)state;
    static const can_error_action want[CAN_EC_COUNT] = {
        [CAN_EC_RX_OVERRUN] = CAN_EA_TOLERATE,   [CAN_EC_TX_OVERFLOW] = CAN_EA_TOLERATE,
        [CAN_EC_WARNING] = CAN_EA_TOLERATE,      [CAN_EC_PASSIVE] = CAN_EA_TOLERATE,
        [CAN_EC_ACTIVE] = CAN_EA_INFO,           [CAN_EC_LOST_ARBITRATION] = CAN_EA_INFO,
        [CAN_EC_PROTOCOL] = CAN_EA_TOLERATE,     [CAN_EC_NO_ACK] = CAN_EA_TOLERATE,
        [CAN_EC_TX_TIMEOUT] = CAN_EA_TOLERATE,   [CAN_EC_RESTARTED] = CAN_EA_TOLERATE,
        [CAN_EC_BUS_OFF] = CAN_EA_SAFE_STATE,    [CAN_EC_TRANSCEIVER] = CAN_EA_SAFE_STATE,
        [CAN_EC_CONTROLLER] = CAN_EA_SAFE_STATE,
    };
    for (int c = 0; c < CAN_EC_COUNT; c++) {
        if (can_error_policy((can_error_class)c) != want[c])
            fail_msg("%s: action %d, want %d", can_error_class_name((can_error_class)c),
                     can_error_policy((can_error_class)c), want[c]);
        assert_string_not_equal(can_error_class_name((can_error_class)c), "unknown");
    }
    assert_int_equal(can_error_policy(CAN_EC_COUNT), CAN_EA_SAFE_STATE);
    assert_string_equal(can_error_class_name(CAN_EC_COUNT), "unknown");
    assert_string_equal(can_error_class_name(CAN_EC_RX_OVERRUN), "rx_overrun");
    assert_string_equal(can_error_class_name(CAN_EC_BUS_OFF), "bus_off");
}

static void test_the_most_severe_action_wins(void **state)
{
    (void)state;
    assert_int_equal(can_error_mask_action(0), CAN_EA_INFO);
    assert_int_equal(can_error_mask_action(BIT(CAN_EC_ACTIVE)), CAN_EA_INFO);
    assert_int_equal(can_error_mask_action(BIT(CAN_EC_ACTIVE) | BIT(CAN_EC_WARNING)),
                     CAN_EA_TOLERATE);
    assert_int_equal(can_error_mask_action(BIT(CAN_EC_WARNING) | BIT(CAN_EC_BUS_OFF)),
                     CAN_EA_SAFE_STATE);
    assert_int_equal(can_error_mask_action(BIT(CAN_EC_BUS_OFF)), CAN_EA_SAFE_STATE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_classes_of_each_frame),
        cmocka_unit_test(test_policy_table),
        cmocka_unit_test(test_the_most_severe_action_wins),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
