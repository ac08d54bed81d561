/* SPDX-License-Identifier: Apache-2.0 */
#include "firmware/linux/rt_clock.h"

#include <errno.h>
#include <math.h>

#define NS_PER_S  1000000000L
#define NS_PER_US 1000L

uint64_t rt_mono_us(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (uint64_t)t.tv_sec * 1000000u + (uint64_t)t.tv_nsec / 1000u;
}

int64_t rt_ts_ns(const struct timespec *t)
{
    return (int64_t)t->tv_sec * NS_PER_S + t->tv_nsec;
}

void rt_ts_add_ns(struct timespec *t, int64_t ns)
{
    const int64_t total = rt_ts_ns(t) + ns;
    t->tv_sec = (time_t)(total / NS_PER_S);
    t->tv_nsec = (long)(total % NS_PER_S);
}

void rt_hist_add(uint32_t *hist, uint64_t us, uint64_t *max_us)
{
    hist[us > RT_HIST_US ? RT_HIST_US : us]++;
    if (us > *max_us)
        *max_us = us;
}

uint64_t rt_wake(struct timespec *deadline, int64_t period_ns, rt_latency *l)
{
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, deadline, NULL) == EINTR)
        ;
    struct timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    const int64_t late_ns = rt_ts_ns(&now) - rt_ts_ns(deadline);
    rt_hist_add(l->hist, late_ns > 0 ? (uint64_t)(late_ns / NS_PER_US) : 0, &l->max_us);
    l->samples++;
    if (late_ns > period_ns) {
        const int64_t missed = late_ns / period_ns;
        l->misses += (uint64_t)missed;
        rt_ts_add_ns(deadline, missed * period_ns);
    }
    return (uint64_t)(rt_ts_ns(&now) / NS_PER_US);
}

uint64_t rt_hist_quantile(const uint32_t *hist, uint64_t n, double q)
{
    const uint64_t want = (uint64_t)ceil(q * (double)n);
    uint64_t acc = 0;
    for (int i = 0; i <= RT_HIST_US; i++) {
        acc += hist[i];
        if (acc >= want && want > 0)
            return (uint64_t)i;
    }
    return RT_HIST_US;
}
