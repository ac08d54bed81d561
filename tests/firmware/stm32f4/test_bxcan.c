/* SPDX-License-Identifier: Apache-2.0 */
/* The bxCAN driver against the register model (bxcan_model.h): the
 * initialisation handshake and its timeout, bit timing, the receive
 * filters, the transmit mailboxes filling up, the FIFO overrun, bus-off and
 * error-passive, each mapped to the HAL's status codes and error classes. */
#include <string.h>

#include "firmware/stm32f4/bxcan.h"
#include "firmware/stm32f4/bxcan_regs.h"
#include "hal/can_error.h"
#include "tests/firmware/stm32f4/bxcan_model.h"
#include "tests/test_util.h"

#define APB1_HZ 42000000u

static bxcan_config drive_and_loadcell(void)
{
    return (bxcan_config){
        .apb1_hz = APB1_HZ, .bitrate = 1000000u, .ids = {0x000, 0x120}, .n_ids = 2};
}

static int set_up(void **state)
{
    (void)state;
    model_reset();
    return 0;
}

static void start(bxcan_port *p)
{
    const bxcan_config c = drive_and_loadcell();
    assert_int_equal(bxcan_init(p, &c), CAN_OK);
}

static can_frame frame(uint32_t id, bool ext, uint8_t len, uint8_t first)
{
    uint8_t d[8];
    for (int i = 0; i < 8; i++)
        d[i] = (uint8_t)(first + i);
    can_frame f;
    can_frame_make(&f, id, ext, d, len, 0);
    return f;
}

static void test_init_handshake(void **state)
{
    (void)state;
    bxcan_port p;
    start(&p);
    assert_int_equal(model.msr & (CAN_MSR_INAK | CAN_MSR_SLAK), 0); /* normal mode */
    assert_int_equal(model.mcr & (CAN_MCR_SLEEP | CAN_MCR_INRQ), 0);
    assert_true(model.mcr & CAN_MCR_ABOM);
    assert_true(model.mcr & CAN_MCR_TXFP);
    assert_true(model.mcr & CAN_MCR_RFLM);
    assert_int_equal(model.btr_written_in_init, 1);
    assert_int_equal(model.refused_writes, 0); /* nothing written out of turn */
    assert_int_equal(model.fmr & CAN_FMR_FINIT, 0);
}

static void test_init_without_acknowledge(void **state)
{
    (void)state;
    model.ack_init = false; /* no clock to the peripheral, or a bus stuck dominant */
    bxcan_port p;
    const bxcan_config c = drive_and_loadcell();
    assert_int_equal(bxcan_init(&p, &c), CAN_E_IO);
    assert_int_equal(model.btr_written_in_init, 0);
    model_reset();
    model.rx_stuck = true; /* initialisation acknowledged, but never left */
    assert_int_equal(bxcan_init(&p, &c), CAN_E_IO);
    assert_true(model.msr & CAN_MSR_INAK);
}

static void test_bit_timing(void **state)
{
    (void)state;
    bxcan_timing t;
    assert_true(bxcan_bit_timing(APB1_HZ, 1000000u, &t));
    assert_int_equal(t.brp, 3); /* 14 MHz quanta, 14 per bit */
    assert_int_equal(t.ts1, 11);
    assert_int_equal(t.ts2, 2);
    assert_int_equal(t.sample_permille, 857);
    assert_int_equal(bxcan_btr(&t), 0x001A0002u);
    bxcan_port p;
    start(&p);
    assert_int_equal(model.btr, 0x001A0002u);
    assert_int_equal(APB1_HZ / (t.brp * (1 + t.ts1 + t.ts2)), 1000000u);

    assert_true(bxcan_bit_timing(APB1_HZ, 500000u, &t));
    assert_int_equal(APB1_HZ / (t.brp * (1 + t.ts1 + t.ts2)), 500000u);
    assert_true(bxcan_bit_timing(16000000u, 1000000u, &t)); /* the HSI: 16 quanta */
    assert_int_equal(t.brp, 1);
    assert_int_equal(t.sample_permille, 875);
    assert_false(bxcan_bit_timing(APB1_HZ, 1100000u, &t)); /* no exact prescaler */
    assert_false(bxcan_bit_timing(APB1_HZ, 0, &t));
    bxcan_config c = drive_and_loadcell();
    c.bitrate = 1100000u;
    assert_int_equal(bxcan_init(&p, &c), CAN_E_ARG);
}

static void test_filters_pass_only_the_configured_ids(void **state)
{
    (void)state;
    bxcan_port p;
    start(&p);
    const can_frame reply = frame(0x000, false, 8, 1), load = frame(0x120, false, 4, 9);
    assert_true(model_deliver(&reply));
    assert_false(model_deliver(&(can_frame){.id = 0x001, .len = 8}));
    assert_false(model_deliver(&(can_frame){.id = 0x121, .len = 4}));
    assert_false(model_deliver(&(can_frame){.id = 0x120, .extended = true, .len = 4}));
    assert_true(model_deliver(&load));
    can_frame f;
    assert_int_equal(can_recv(&p.base, &f, 0), CAN_OK);
    assert_int_equal(f.id, 0x000);
    assert_int_equal(f.len, 8);
    assert_memory_equal(f.data, reply.data, 8);
    assert_int_equal(can_recv(&p.base, &f, 0), CAN_OK);
    assert_int_equal(f.id, 0x120);
    assert_int_equal(f.len, 4);
    assert_memory_equal(f.data, load.data, 4);
    assert_int_equal(can_recv(&p.base, &f, 0), CAN_E_AGAIN);

    /* an odd number of IDs, and extended ones; nothing else passes (not ID 0) */
    model_reset();
    bxcan_config c = {.apb1_hz = APB1_HZ,
                      .bitrate = 1000000u,
                      .ids = {0x120, 0x7FF, 0x1ABCDE},
                      .extended = {false, false, true},
                      .n_ids = 3};
    assert_int_equal(bxcan_init(&p, &c), CAN_OK);
    assert_true(model_deliver(&(can_frame){.id = 0x1ABCDE, .extended = true, .len = 0}));
    assert_false(model_deliver(&(can_frame){.id = 0x1ABCDF, .extended = true, .len = 0}));
    assert_false(model_deliver(&(can_frame){.id = 0x000, .len = 8}));
    assert_false(model_deliver(&(can_frame){.id = 0x000, .extended = true, .len = 8}));
    assert_int_equal(can_recv(&p.base, &f, 0), CAN_OK);
    assert_true(f.extended);
    assert_int_equal(f.id, 0x1ABCDE);
    c.n_ids = BXCAN_MAX_IDS + 1;
    assert_int_equal(bxcan_init(&p, &c), CAN_E_ARG);
}

static void test_tx_mailboxes_full(void **state)
{
    (void)state;
    bxcan_port p;
    start(&p);
    model.stalled = true; /* no acknowledge on the bus: the mailboxes stay pending */
    for (int i = 0; i < 3; i++) {
        const can_frame f = frame(0x001, false, 8, (uint8_t)(16 * i));
        assert_int_equal(can_send(&p.base, &f), CAN_OK);
    }
    const can_frame fourth = frame(0x001, false, 8, 0x70);
    assert_int_equal(can_send(&p.base, &fourth), CAN_E_FULL);
    can_stats st;
    can_get_stats(&p.base, &st);
    assert_int_equal(st.tx_full, 1);
    assert_int_equal(st.tx_frames, 3);
    model_transmit();
    assert_int_equal(model.n_sent, 0);
    model.stalled = false;
    model_transmit();
    assert_int_equal(model.n_sent, 3);
    for (int i = 0; i < 3; i++) {
        assert_int_equal(model.sent[i].id, 0x001);
        assert_int_equal(model.sent[i].len, 8);
        assert_int_equal(model.sent[i].data[0], 16 * i);
        assert_int_equal(model.sent[i].data[7], 16 * i + 7);
    }
    assert_int_equal(can_send(&p.base, &fourth), CAN_OK);
    assert_int_equal(model.refused_writes, 0); /* never wrote into a pending mailbox */
    can_frame bad = fourth;
    bad.id = 0x800;
    assert_int_equal(can_send(&p.base, &bad), CAN_E_ARG);
}

static void test_rx_overrun_is_an_error_frame(void **state)
{
    (void)state;
    bxcan_port p;
    start(&p);
    for (int i = 0; i < 4; i++) {
        const can_frame f = frame(0x000, false, 8, (uint8_t)i);
        assert_true(model_deliver(&f));
    }
    assert_true(model.rf0r & CAN_RFR_FOVR);
    can_frame f;
    assert_int_equal(can_recv(&p.base, &f, 0), CAN_OK);
    assert_true(f.error);
    assert_int_equal(can_error_classes(&f), 1u << CAN_EC_RX_OVERRUN);
    assert_int_equal(can_error_mask_action(can_error_classes(&f)), CAN_EA_TOLERATE);
    assert_false(model.rf0r & CAN_RFR_FOVR); /* cleared by the driver */
    for (int i = 0; i < 3; i++) {            /* the three oldest kept (RFLM) */
        assert_int_equal(can_recv(&p.base, &f, 0), CAN_OK);
        assert_false(f.error);
        assert_int_equal(f.data[0], i);
    }
    assert_int_equal(can_recv(&p.base, &f, 0), CAN_E_AGAIN);
    assert_int_equal(p.overruns, 1);
}

static void test_bus_off(void **state)
{
    (void)state;
    bxcan_port p;
    start(&p);
    model.esr = CAN_ESR_BOFF | (255u << 16);
    can_frame f;
    assert_int_equal(can_recv(&p.base, &f, 0), CAN_OK);
    assert_true(f.error);
    assert_true(can_error_classes(&f) & (1u << CAN_EC_BUS_OFF));
    assert_int_equal(can_error_mask_action(can_error_classes(&f)), CAN_EA_SAFE_STATE);
    assert_int_equal(can_recv(&p.base, &f, 0), CAN_E_AGAIN); /* reported once */
    const can_frame cmd = frame(0x001, false, 8, 0);
    assert_int_equal(can_send(&p.base, &cmd), CAN_E_DOWN);
    model.esr = 0; /* ABOM: back on the bus */
    assert_int_equal(can_send(&p.base, &cmd), CAN_OK);
    assert_int_equal(can_recv(&p.base, &f, 0), CAN_E_AGAIN);
    model.esr = CAN_ESR_BOFF; /* again: reported again */
    assert_int_equal(can_recv(&p.base, &f, 0), CAN_OK);
    assert_true(can_error_classes(&f) & (1u << CAN_EC_BUS_OFF));
    can_stats st;
    can_get_stats(&p.base, &st);
    assert_int_equal(st.bus_off, 2);
}

static void test_error_passive_and_warning(void **state)
{
    (void)state;
    bxcan_port p;
    start(&p);
    model.esr = CAN_ESR_EWGF;
    can_frame f;
    assert_int_equal(can_recv(&p.base, &f, 0), CAN_OK);
    assert_int_equal(can_error_classes(&f), 1u << CAN_EC_WARNING);
    model.esr = CAN_ESR_EWGF | CAN_ESR_EPVF;
    assert_int_equal(can_recv(&p.base, &f, 0), CAN_OK);
    assert_int_equal(can_error_classes(&f), 1u << CAN_EC_PASSIVE);
    assert_int_equal(can_recv(&p.base, &f, 0), CAN_E_AGAIN);
}

static void test_raw_send_for_the_fault_path(void **state)
{
    (void)state;
    bxcan_port p;
    start(&p);
    model.stalled = true;
    const can_frame two[2] = {frame(0x001, false, 8, 0), frame(0x001, false, 8, 8)};
    assert_int_equal(bxcan_send_raw(two, 2), 2);
    assert_int_equal(bxcan_send_raw(two, 2), 1); /* one mailbox left */
    model.stalled = false;
    model_transmit();
    assert_int_equal(model.n_sent, 3);
    assert_int_equal(model.sent[1].data[0], 8);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_init_handshake, set_up),
        cmocka_unit_test_setup(test_init_without_acknowledge, set_up),
        cmocka_unit_test_setup(test_bit_timing, set_up),
        cmocka_unit_test_setup(test_filters_pass_only_the_configured_ids, set_up),
        cmocka_unit_test_setup(test_tx_mailboxes_full, set_up),
        cmocka_unit_test_setup(test_rx_overrun_is_an_error_frame, set_up),
        cmocka_unit_test_setup(test_bus_off, set_up),
        cmocka_unit_test_setup(test_error_passive_and_warning, set_up),
        cmocka_unit_test_setup(test_raw_send_for_the_fault_path, set_up),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
