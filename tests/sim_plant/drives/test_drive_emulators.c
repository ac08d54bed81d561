/* SPDX-License-Identifier: Apache-2.0 */
/* The drive emulators answer data frames only: a remote frame on the same
 * ID with the same bytes (a remote frame's bytes mean nothing) changes
 * nothing and gets no answer, where its data twin does. */
#include <string.h>

#include "sim_plant/drives/cia402_emulator.h"
#include "sim_plant/drives/mit_emulator.h"
#include "tests/test_util.h"

static void test_mit_emulator_ignores_remote_frames(void **state)
{
    (void)state;
    mit_emu_params p;
    mit_emu_default_params(&p, MIT_AK80_9, 1);
    mit_emu_state s;
    mit_emu_init(&s, &p);
    can_frame enter = {.id = 1, .len = 8, .remote = true, .t_us = 1};
    mit_special_frame(MIT_SPECIAL_ENTER, enter.data);
    const mit_command c = {.p_des_rad = 1.0f, .kp = 10.0f};
    can_frame cmd = {.id = 1, .len = 8, .remote = true, .t_us = 2};
    assert_true(mit_encode_command(&p.ranges, &c, cmd.data, NULL));
    can_frame reply;
    assert_false(mit_emu_receive(&s, &p, &enter, 1, &reply));
    assert_false(mit_emu_receive(&s, &p, &cmd, 2, &reply));
    assert_false(s.enabled);
    assert_false(s.have_cmd);
    assert_int_equal(s.specials + s.commands, 0);
    enter.remote = cmd.remote = false;
    assert_true(mit_emu_receive(&s, &p, &enter, 3, &reply));
    assert_true(mit_emu_receive(&s, &p, &cmd, 4, &reply));
    assert_true(s.enabled && s.have_cmd);
    assert_int_equal(s.commands, 1);
}

static void test_cia402_emulator_ignores_remote_frames(void **state)
{
    (void)state;
    cia402_emu_params p;
    cia402_emu_default_params(&p, 1);
    cia402_emu_state s;
    cia402_emu_init(&s, &p);
    can_frame out[4];
    can_frame start = {
        .id = CIA402_COB_NMT, .len = 2, .data = {CIA402_NMT_START, 1}, .remote = true};
    can_frame sdo = {.id = CIA402_COB_SDO_RX + 1,
                     .len = 8,
                     .data = {CIA402_SDO_DOWNLOAD_1B, 0x60, 0x60, 0, 10},
                     .remote = true};
    can_frame sync = {.id = CIA402_COB_SYNC, .len = 0, .remote = true};
    assert_int_equal(cia402_emu_receive(&s, &p, &start, 1, out, 4), 0);
    assert_false(s.operational);
    assert_int_equal(cia402_emu_receive(&s, &p, &sdo, 2, out, 4), 0);
    start.remote = false;
    assert_int_equal(cia402_emu_receive(&s, &p, &start, 3, out, 4), 0);
    assert_true(s.operational);
    assert_int_equal(cia402_emu_receive(&s, &p, &sync, 4, out, 4), 0);
    assert_int_equal(s.syncs, 0);
    sdo.remote = sync.remote = false;
    assert_int_equal(cia402_emu_receive(&s, &p, &sdo, 5, out, 4), 1);
    assert_int_equal(cia402_emu_receive(&s, &p, &sync, 6, out, 4), 2);
    assert_int_equal(s.syncs, 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_mit_emulator_ignores_remote_frames),
        cmocka_unit_test(test_cia402_emulator_ignores_remote_frames),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
