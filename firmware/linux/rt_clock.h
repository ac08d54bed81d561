/* SPDX-License-Identifier: Apache-2.0 */
/*
 * The loop's clock, one implementation for the firmware's tick thread and
 * for `ankle-fw latency`, so that what the latency command measures is what
 * the firmware's own histogram records: absolute deadlines on
 * CLOCK_MONOTONIC (clock_nanosleep TIMER_ABSTIME, resumed after a signal),
 * the wake latency of each cycle taken against its own deadline before
 * anything is skipped, into 1 us bins (the last bin holds every later
 * sample; the maximum is exact). A wake-up later than one period counts the
 * deadlines that passed as missed and realigns to the latest one (the
 * documented late-cycle rule, rt_loop.h).
 */
#ifndef FIRMWARE_LINUX_RT_CLOCK_H
#define FIRMWARE_LINUX_RT_CLOCK_H

#include <stdint.h>
#include <time.h>

#define RT_HIST_US 20000 /* 1 us bins; later samples go to the last bin (max is exact) */

typedef struct {
    uint32_t hist[RT_HIST_US + 1];
    uint64_t samples, max_us, misses;
} rt_latency;

/* Microseconds on CLOCK_MONOTONIC (the clock of the tick and the frame log). */
uint64_t rt_mono_us(void);
int64_t rt_ts_ns(const struct timespec *t);
void rt_ts_add_ns(struct timespec *t, int64_t ns);

/* Sleep to *deadline, record the wake latency in *l, realign *deadline past
 * missed periods. Returns the wake-up time in us. */
uint64_t rt_wake(struct timespec *deadline, int64_t period_ns, rt_latency *l);

/* One sample of us into a histogram and its maximum. */
void rt_hist_add(uint32_t *hist, uint64_t us, uint64_t *max_us);

/* The q-quantile (0..1) of a histogram of n samples, in us. */
uint64_t rt_hist_quantile(const uint32_t *hist, uint64_t n, double q);

#endif
