/* SPDX-License-Identifier: Apache-2.0 */
/*
 * The real-time thread of ankle-fw: absolute CLOCK_MONOTONIC deadlines at
 * the loop rate, one fw_tick per deadline, and between ticks only bounded,
 * non-blocking work: take a staged profile from the mailbox, push mode
 * changes into the event ring, request ACTIVE / STANDBY / STOP. It reads no
 * file, takes no lock, allocates nothing and writes no log line itself.
 *
 * Late cycles (the documented rule): the wake latency of every cycle is
 * measured against its own deadline, before anything is skipped, into the
 * histogram. A wake-up later than one period counts the deadlines that
 * passed as missed and realigns to the latest one; the tick then runs at the
 * real time, so the supervisor sees the real dt and latches SAFE_F_TIME when
 * it exceeds max_dt_s (5 periods by default).
 *
 * Reset (reset_requested): FW_REQ_RESET to a latched FAULT; the firmware
 * accepts it only when no cause is present (then FAULT -> STANDBY is an
 * event), else RT_EV_RESET_REFUSED carries the causes.
 *
 * Stop (stop_requested, --duration, or a bring-up fault): STANDBY (damping)
 * for 100 ms unless already FAULT or IDLE, then FW_REQ_STOP, which sends the
 * drive's exit command in the next tick, and the thread ends.
 */
#ifndef FIRMWARE_LINUX_RT_LOOP_H
#define FIRMWARE_LINUX_RT_LOOP_H

#include <stdatomic.h>
#include <stdbool.h>
#include <stdint.h>

#include "firmware/fw.h"
#include "firmware/profile_mailbox.h"
#include "firmware/linux/rt_clock.h"
#include "firmware/spsc.h"

#define RT_EVENT_RING     64
#define RT_TELEMETRY_RING 4096 /* 4 s of cycles at 1 kHz between two drains */
#define RT_STOP_DAMP_S    0.1

typedef enum { RT_EV_MODE, RT_EV_SWAP, RT_EV_RESET_REFUSED } rt_event_kind;

typedef struct {
    rt_event_kind kind;
    uint64_t t_us;
    fw_mode from, to;
    uint32_t faults, fw_faults;
    uint64_t profile_swaps;
    char profile_name[PROF_NAME_LEN];
    fw_counters n;
} rt_event;

typedef struct {
    rt_latency wake; /* deadline to wake-up, misses (firmware/linux/rt_clock.h) */
    uint32_t cycle_hist[RT_HIST_US + 1]; /* deadline to the end of the tick */
    uint64_t cycles, overruns, events_lost, telemetry_lost;
    uint32_t faults_seen; /* every safe_fault bit latched during the run */
    uint64_t cycle_max_us;
} rt_stats;

typedef struct {
    /* set before the thread starts, read-only after */
    double rate_hz, duration_s;
    bool activate;
    fw_state *fw;
    profile_mailbox *mailbox;
    /* shared */
    spsc_ring events; /* producer: the RT thread */
    rt_event event_storage[RT_EVENT_RING];
    bool telemetry_on;   /* push every cycle's record */
    spsc_ring telemetry; /* producer: the RT thread; a full ring is counted, never waited on */
    fw_record telemetry_storage[RT_TELEMETRY_RING];
    atomic_bool stop_requested;  /* set by the signal handler's thread */
    atomic_bool reset_requested; /* the same: clear a latched FAULT if no cause is present */
    atomic_bool finished;        /* set by the RT thread as its last act */
    /* RT-owned; read after the thread has finished */
    rt_stats stats;
} rt_loop;

void rt_loop_init(rt_loop *l, fw_state *fw, profile_mailbox *mb, double rate_hz, double duration_s,
                  bool activate);

/* pthread entry: arg is the rt_loop. */
void *rt_loop_run(void *arg);

#endif
