/* SPDX-License-Identifier: Apache-2.0 */
/* The lock-free ring: order, full and empty, wrap-around, and a producer and
 * a consumer thread that never lose or reorder a record. */
#include <pthread.h>
#include <sched.h>
#include <stdbool.h>
#include <stdint.h>

#include "firmware/spsc.h"
#include "tests/test_util.h"

static void test_init_refuses_bad_capacity(void **state)
{
    (void)state;
    spsc_ring r;
    uint32_t buf[8];
    assert_false(spsc_init(&r, buf, sizeof buf[0], 0));
    assert_false(spsc_init(&r, buf, sizeof buf[0], 1));
    assert_false(spsc_init(&r, buf, sizeof buf[0], 6));
    assert_false(spsc_init(&r, buf, 0, 8));
    assert_false(spsc_init(&r, NULL, sizeof buf[0], 8));
    assert_true(spsc_init(&r, buf, sizeof buf[0], 8));
}

static void test_fifo_full_and_empty(void **state)
{
    (void)state;
    spsc_ring r;
    uint32_t buf[4], v;
    assert_true(spsc_init(&r, buf, sizeof buf[0], 4));
    assert_false(spsc_pop(&r, &v));
    for (uint32_t i = 0; i < 4; i++)
        assert_true(spsc_push(&r, &i));
    v = 99;
    assert_false(spsc_push(&r, &v)); /* full: refused, nothing overwritten */
    assert_int_equal(spsc_count(&r), 4);
    for (uint32_t i = 0; i < 4; i++) {
        assert_true(spsc_pop(&r, &v));
        assert_int_equal(v, i);
    }
    assert_false(spsc_pop(&r, &v));
}

/* Free-running indices near the 32-bit wrap keep working. */
static void test_index_wrap(void **state)
{
    (void)state;
    spsc_ring r;
    uint32_t buf[4], v;
    assert_true(spsc_init(&r, buf, sizeof buf[0], 4));
    atomic_store(&r.head, UINT32_MAX - 1u);
    atomic_store(&r.tail, UINT32_MAX - 1u);
    for (uint32_t i = 0; i < 100; i++) {
        assert_true(spsc_push(&r, &i));
        assert_int_equal(spsc_count(&r), 1);
        assert_true(spsc_pop(&r, &v));
        assert_int_equal(v, i);
    }
}

#define N_RECORDS 2000000u

typedef struct {
    spsc_ring ring;
    uint64_t full;
} shared;

static void *producer(void *arg)
{
    shared *s = arg;
    for (uint32_t i = 0; i < N_RECORDS;) {
        if (spsc_push(&s->ring, &i)) {
            i++;
        } else {
            s->full++;
            sched_yield(); /* on one core the consumer runs only when the producer gives way */
        }
    }
    return NULL;
}

static void test_two_threads_in_order(void **state)
{
    (void)state;
    static uint32_t buf[64];
    static shared s;
    assert_true(spsc_init(&s.ring, buf, sizeof buf[0], 64));
    pthread_t th;
    assert_int_equal(pthread_create(&th, NULL, producer, &s), 0);
    uint32_t expect = 0, v;
    while (expect < N_RECORDS) {
        if (spsc_pop(&s.ring, &v)) {
            if (v != expect)
                fail_msg("record %u arrived as %u", expect, v);
            expect++;
        } else {
            sched_yield();
        }
    }
    pthread_join(th, NULL);
    assert_false(spsc_pop(&s.ring, &v));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_init_refuses_bad_capacity),
        cmocka_unit_test(test_fifo_full_and_empty),
        cmocka_unit_test(test_index_wrap),
        cmocka_unit_test(test_two_threads_in_order),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
