/* SPDX-License-Identifier: Apache-2.0 */
/*
 * `ankle-fw latency`: the board's wake-up latency at the loop rate, measured
 * as cyclictest measures it (`cyclictest -m -p 80 -i PERIOD`: memory locked,
 * SCHED_FIFO 80, /dev/cpu_dma_latency held at 0, an absolute
 * clock_nanosleep on CLOCK_MONOTONIC, latency = wake-up - deadline) and with
 * the firmware's own clock code (firmware/linux/rt_clock.h), for --duration
 * seconds (10 by default; SIGINT or SIGTERM ends it early). It prints
 * min, mean, p50, p99, p99.9, p99.99 and max, the deadlines missed, and
 * whether the configuration's limits cover what it saw:
 *
 *   late cycle   a tick whose dt exceeds max_dt_periods periods latches
 *                SAFE_F_TIME, so a wake latency above (max_dt_periods - 1)
 *                periods is a fault: the maximum must stay below it;
 *   freshness    a cycle woken late can read its drive's reply one cycle
 *                later, so max_driver_age_cycles must be >= 1 once the
 *                latency reaches the drive's reply time (a period is the
 *                bound used here), and the load cell's age the same.
 *
 * --histogram FILE writes "us count" lines, cyclictest -h's form.
 * Exit status 0 when the limits cover the maximum, 5 when not, 1 when it
 * could not measure (no SCHED_FIFO: it says so and measures anyway).
 */
#ifndef FIRMWARE_LINUX_LATENCY_H
#define FIRMWARE_LINUX_LATENCY_H

#include <signal.h>

#include "firmware/linux/options.h"

#define LATENCY_DEFAULT_S 10.0

int fw_latency_command(const fw_options *o, const sigset_t *stop_signals);

#endif
