/* SPDX-License-Identifier: Apache-2.0 */
#include "firmware/linux/rt_loop.h"

#include <errno.h>
#include <math.h>
#include <string.h>
#include <time.h>

#define NS_PER_US            1000L
#define PREFAULT_STACK_BYTES (64 * 1024)

void rt_loop_init(rt_loop *l, fw_state *fw, profile_mailbox *mb, double rate_hz, double duration_s,
                  bool activate)
{
    memset(l, 0, sizeof *l);
    l->rate_hz = rate_hz;
    l->duration_s = duration_s;
    l->activate = activate;
    l->fw = fw;
    l->mailbox = mb;
    spsc_init(&l->events, l->event_storage, sizeof l->event_storage[0], RT_EVENT_RING);
    spsc_init(&l->telemetry, l->telemetry_storage, sizeof l->telemetry_storage[0],
              RT_TELEMETRY_RING);
    atomic_init(&l->stop_requested, false);
    atomic_init(&l->reset_requested, false);
    atomic_init(&l->finished, false);
}

static void push_event(rt_loop *l, rt_event_kind kind, fw_mode from)
{
    const fw_state *fw = l->fw;
    rt_event e = {.kind = kind,
                  .t_us = fw->rec.t_us,
                  .from = from,
                  .to = fw->mode,
                  .faults = kind == RT_EV_RESET_REFUSED ? fw->out.causes : fw->out.faults,
                  .fw_faults = fw->fw_faults,
                  .profile_swaps = fw->n.profile_swaps,
                  .n = fw->n};
    memcpy(e.profile_name, fw_active_profile(fw)->name, sizeof e.profile_name);
    if (!spsc_push(&l->events, &e))
        l->stats.events_lost++;
}

/* Wake at the deadline; measure; apply the late-cycle rule. Returns now. */
static uint64_t wake(rt_loop *l, struct timespec *deadline, int64_t period_ns)
{
    return rt_wake(deadline, period_ns, &l->stats.wake);
}

/* A reset asked for in the previous cycle: refused when the fault is still there. */
static void report_reset(rt_loop *l, bool asked, fw_mode before)
{
    if (asked && before == FW_FAULT && l->fw->mode == FW_FAULT)
        push_event(l, RT_EV_RESET_REFUSED, before);
}

static void tick(rt_loop *l, const struct timespec *deadline, int64_t period_ns, uint64_t now_us)
{
    fw_state *fw = l->fw;
    const fw_mode before = fw->mode;
    const bool reset = atomic_exchange_explicit(&l->reset_requested, false, memory_order_relaxed);
    if (reset)
        fw_request_mode(fw, FW_REQ_RESET);
    const uint64_t swaps = fw->n.profile_swaps;
    fw_tick(fw, now_us);
    const uint64_t end_us = rt_mono_us();
    const uint64_t deadline_us = (uint64_t)(rt_ts_ns(deadline) / NS_PER_US);
    rt_hist_add(l->stats.cycle_hist, end_us > deadline_us ? end_us - deadline_us : 0,
                &l->stats.cycle_max_us);
    if ((int64_t)(end_us - now_us) * NS_PER_US > period_ns)
        l->stats.overruns++;
    l->stats.cycles++;
    l->stats.faults_seen |= fw->out.faults;
    if (fw->mode != before)
        push_event(l, RT_EV_MODE, before);
    report_reset(l, reset, before);
    if (fw->n.profile_swaps != swaps)
        push_event(l, RT_EV_SWAP, fw->mode);
    if (l->telemetry_on && !spsc_push(&l->telemetry, &fw->rec))
        l->stats.telemetry_lost++;
    pmb_take(l->mailbox, fw);
}

static bool stop_due(rt_loop *l, uint64_t now_us, uint64_t start_us)
{
    const double elapsed_s = (double)(now_us - start_us) * 1e-6;
    return atomic_load_explicit(&l->stop_requested, memory_order_relaxed) ||
           (l->duration_s > 0 && elapsed_s >= l->duration_s) || l->fw->fw_faults != 0;
}

static void prefault_stack(void)
{
    volatile unsigned char buf[PREFAULT_STACK_BYTES];
    for (size_t i = 0; i < sizeof buf; i += 4096)
        buf[i] = 0;
}

void *rt_loop_run(void *arg)
{
    rt_loop *l = arg;
    prefault_stack();
    const int64_t period_ns = (int64_t)llround(1e9 / l->rate_hz);
    const uint64_t damp_cycles = (uint64_t)llround(RT_STOP_DAMP_S * l->rate_hz);
    struct timespec deadline;
    clock_gettime(CLOCK_MONOTONIC, &deadline);
    const uint64_t start_us = (uint64_t)(rt_ts_ns(&deadline) / NS_PER_US);
    fw_request_mode(l->fw, FW_REQ_START);
    bool stopping = false;
    uint64_t stop_cycle = 0;
    for (;;) {
        rt_ts_add_ns(&deadline, period_ns);
        const uint64_t now_us = wake(l, &deadline, period_ns);
        tick(l, &deadline, period_ns, now_us);
        const fw_mode m = l->fw->mode;
        if (!stopping && stop_due(l, now_us, start_us)) {
            stopping = true;
            stop_cycle = l->stats.cycles;
            fw_request_mode(l->fw, FW_REQ_STANDBY);
        } else if (!stopping && l->activate && m == FW_STANDBY) {
            fw_request_mode(l->fw, FW_REQ_ACTIVATE);
        }
        const bool damping = m != FW_FAULT && m != FW_IDLE;
        if (stopping && damping && l->stats.cycles - stop_cycle < damp_cycles)
            continue;
        if (stopping) {
            fw_request_mode(l->fw, FW_REQ_STOP); /* the exit command goes out in this tick */
            rt_ts_add_ns(&deadline, period_ns);
            tick(l, &deadline, period_ns, wake(l, &deadline, period_ns));
            break;
        }
    }
    atomic_store_explicit(&l->finished, true, memory_order_release);
    return NULL;
}
