/* SPDX-License-Identifier: Apache-2.0 */
/* The loader-to-tick hand-over: one slot, never overwritten before the tick
 * took it and the loader collected the result; a refused profile leaves the
 * firmware's active and staged profiles as they were. */
#include <string.h>

#include "firmware/fw.h"
#include "firmware/profile_mailbox.h"
#include "hal/can_loopback.h"
#include "hal/motor_mit.h"
#include "tests/control/fixtures.h"
#include "tests/test_util.h"

typedef struct {
    canlb_bus bus;
    canlb_node *node;
    mit_driver mit;
    fw_state fw;
    profile_mailbox mb;
} rig;

static void rig_init(rig *r)
{
    canlb_init(&r->bus, 1);
    r->node = canlb_add_node(&r->bus, NULL, 0);
    const motor_transmission tx = {8.0f, 1.0f, 0.0f};
    mit_driver_init(&r->mit, mit_model_ranges(MIT_AK80_9), 1, 0x000, &tx);
    fw_config cfg;
    fw_default_config(&cfg, 1000.0f);
    const prof_profile p = fixture_profile();
    fw_init(&r->fw, &cfg, &r->mit.base, &r->node->port, &p);
    pmb_init(&r->mb);
}

static void test_offer_take_result_cycle(void **state)
{
    (void)state;
    static rig r;
    rig_init(&r);
    prof_profile next = fixture_profile();
    strcpy(next.name, "next");
    prof_error e;
    assert_false(pmb_take(&r.mb, &r.fw)); /* nothing offered */
    assert_false(pmb_result(&r.mb, &e));
    assert_true(pmb_offer(&r.mb, &next));
    assert_false(pmb_offer(&r.mb, &next)); /* the slot is full */
    assert_false(pmb_result(&r.mb, &e));   /* not taken yet */
    assert_true(pmb_take(&r.mb, &r.fw));
    assert_false(pmb_take(&r.mb, &r.fw));  /* taken once */
    assert_false(pmb_offer(&r.mb, &next)); /* result not collected */
    assert_true(pmb_result(&r.mb, &e));
    assert_int_equal(e, PROF_OK);
    assert_true(r.fw.staged);
    assert_string_equal(r.fw.profiles[!r.fw.active].name, "next");
    assert_string_equal(fw_active_profile(&r.fw)->name, "fixture");
    assert_true(pmb_offer(&r.mb, &next)); /* free again */
}

static void test_refused_profile_changes_nothing(void **state)
{
    (void)state;
    static rig r;
    rig_init(&r);
    prof_profile bad = fixture_profile();
    bad.limits.torque_max_nm = 1e6f; /* above the hardware limit */
    assert_true(pmb_offer(&r.mb, &bad));
    assert_true(pmb_take(&r.mb, &r.fw));
    prof_error e;
    assert_true(pmb_result(&r.mb, &e));
    assert_int_equal(e, PROF_E_LIMITS);
    assert_false(r.fw.staged);
    assert_int_equal(r.fw.n.profile_rejects, 1);
    assert_string_equal(fw_active_profile(&r.fw)->name, "fixture");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_offer_take_result_cycle),
        cmocka_unit_test(test_refused_profile_changes_nothing),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
