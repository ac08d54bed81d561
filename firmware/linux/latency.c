/* SPDX-License-Identifier: Apache-2.0 */
#include "firmware/linux/latency.h"

#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "firmware/host/output.h"
#include "firmware/linux/rt_clock.h"
#include "firmware/linux/rt_setup.h"
#include "firmware/host/device_config.h"

#define SELFCHECK_FAILED 5

typedef struct {
    double rate_hz, duration_s;
    rt_latency lat;
    uint64_t min_us;
    atomic_bool stop, done;
    bool fifo;
} measurement;

static void *measure(void *arg)
{
    measurement *m = arg;
    const int64_t period_ns = (int64_t)llround(1e9 / m->rate_hz);
    const uint64_t cycles = (uint64_t)llround(m->duration_s * m->rate_hz);
    struct timespec deadline;
    clock_gettime(CLOCK_MONOTONIC, &deadline);
    for (uint64_t k = 0; k < cycles && !atomic_load(&m->stop); k++) {
        rt_ts_add_ns(&deadline, period_ns);
        rt_wake(&deadline, period_ns, &m->lat);
    }
    atomic_store(&m->done, true);
    return NULL;
}

/* The mean and minimum from the histogram (its bins are exact below the last). */
static void summarise(measurement *m, double *mean_us)
{
    double sum = 0.0;
    m->min_us = 0;
    bool seen = false;
    for (int i = 0; i <= RT_HIST_US; i++) {
        sum += (double)i * m->lat.hist[i];
        if (!seen && m->lat.hist[i]) {
            m->min_us = (uint64_t)i;
            seen = true;
        }
    }
    *mean_us = m->lat.samples ? sum / (double)m->lat.samples : NAN;
}

static int write_histogram(const char *path, const measurement *m)
{
    FILE *f = fopen(path, "w");
    char err[300];
    if (!f) {
        fprintf(stderr, "ankle-fw: cannot write %s\n", path);
        return 1;
    }
    fprintf(f, "# ankle-fw latency at %.0f Hz: wake-up latency (us) and cycles\n", m->rate_hz);
    for (int i = 0; i <= RT_HIST_US; i++)
        if (m->lat.hist[i])
            fprintf(f, "%d %u\n", i, m->lat.hist[i]);
    if (output_close(f, path, err, sizeof err) != 0) {
        fprintf(stderr, "ankle-fw: %s\n", err);
        return 1;
    }
    return 0;
}

/* Which limits of the configuration cover the measured maximum. */
static int verdict(const measurement *m, const device_config *c)
{
    const double period_us = 1e6 / m->rate_hz;
    const double dt_periods = (double)c->fw.ctl.safety.max_dt_s * m->rate_hz;
    const double late_limit_us = (dt_periods - 1.0) * period_us;
    const bool late_ok = (double)m->lat.max_us < late_limit_us;
    printf("ankle-fw latency: late cycle: max_dt_periods %.0f tolerates a wake latency below %.0f "
           "us: %s (max %llu us)\n",
           dt_periods, late_limit_us, late_ok ? "covered" : "NOT covered",
           (unsigned long long)m->lat.max_us);
    const unsigned drv = c->fw.ctl.safety.max_driver_age_cycles;
    const unsigned load = c->fw.ctl.safety.max_load_age_cycles;
    const bool reaches_period = (double)m->lat.max_us >= period_us;
    const bool fresh_ok = !reaches_period || (drv >= 1 && load >= 1);
    printf("ankle-fw latency: freshness: max_driver_age_cycles %u, max_load_age_cycles %u: %s\n",
           drv, load,
           fresh_ok ? "covered"
                    : "NOT covered (a cycle this late reads its reply a cycle later: "
                      "both must be >= 1)");
    if (!late_ok) {
        const double need = ceil((double)m->lat.max_us / period_us) + 2.0;
        printf("ankle-fw latency: suggestion: max_dt_periods %.0f, or a PREEMPT_RT kernel, "
               "isolated CPUs (isolcpus, irqaffinity) and the drive's IRQ away from this CPU\n",
               need);
    }
    return late_ok && fresh_ok ? 0 : SELFCHECK_FAILED;
}

static void report(measurement *m, bool locked, int dma_fd)
{
    double mean;
    summarise(m, &mean);
    const rt_latency *l = &m->lat;
    printf("ankle-fw latency: %llu cycles at %.0f Hz (%s, memory %s, cpu_dma_latency %s)\n",
           (unsigned long long)l->samples, m->rate_hz,
           m->fifo ? "SCHED_FIFO 80" : "normal scheduling", locked ? "locked" : "not locked",
           dma_fd >= 0 ? "held at 0" : "not held");
    printf("ankle-fw latency: min %llu us, mean %.1f us, p50 %llu us, p99 %llu us, p99.9 %llu us, "
           "p99.99 %llu us, max %llu us; %llu deadlines missed\n",
           (unsigned long long)m->min_us, mean,
           (unsigned long long)rt_hist_quantile(l->hist, l->samples, 0.5),
           (unsigned long long)rt_hist_quantile(l->hist, l->samples, 0.99),
           (unsigned long long)rt_hist_quantile(l->hist, l->samples, 0.999),
           (unsigned long long)rt_hist_quantile(l->hist, l->samples, 0.9999),
           (unsigned long long)l->max_us, (unsigned long long)l->misses);
}

static void wait_or_stop(measurement *m, const sigset_t *stop_signals)
{
    const struct timespec poll = {.tv_sec = 0, .tv_nsec = 20000000L};
    while (!atomic_load(&m->done))
        if (sigtimedwait(stop_signals, NULL, &poll) > 0)
            atomic_store(&m->stop, true);
}

int fw_latency_command(const fw_options *o, const sigset_t *stop_signals)
{
    device_config c;
    const int rc = fw_options_config(o, &c);
    if (rc != 0)
        return rc;
    static measurement m;
    memset(&m, 0, sizeof m);
    m.rate_hz = c.fw.rate_hz;
    m.duration_s = o->duration_s > 0 ? o->duration_s : LATENCY_DEFAULT_S;
    char why[160];
    if (o->cpu >= 0 && rt_keep_off_cpu(o->cpu, why, sizeof why) != 0) {
        fprintf(stderr, "ankle-fw: %s\n", why);
        return 2;
    }
    const bool locked = rt_lock_memory(why, sizeof why);
    const int dma_fd = rt_hold_cpu_dma_latency(why, sizeof why);
    pthread_t th;
    if (rt_thread_start(&th, measure, &m, true, o->cpu, &m.fifo) != 0) {
        fprintf(stderr, "ankle-fw: cannot start the measuring thread\n");
        return 1;
    }
    wait_or_stop(&m, stop_signals);
    pthread_join(th, NULL);
    if (dma_fd >= 0)
        close(dma_fd);
    if (locked)
        rt_unlock_memory();
    if (!m.fifo)
        fprintf(stderr, "ankle-fw: no SCHED_FIFO: this is a normal process's latency\n");
    report(&m, locked, dma_fd);
    const int status = verdict(&m, &c);
    if (o->histogram && write_histogram(o->histogram, &m) != 0)
        return 1;
    if (output_close_stdout("ankle-fw") != 0)
        return 1;
    return m.fifo ? status : 1;
}
