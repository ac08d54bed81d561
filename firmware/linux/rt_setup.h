/* SPDX-License-Identifier: Apache-2.0 */
/*
 * Real-time set-up of the process, each step optional: ankle-fw runs (with a
 * warning) as a normal user without real-time rights, and with them locks
 * its memory, runs the tick thread at SCHED_FIFO and holds the CPU in its
 * lowest-latency idle state, as cyclictest does.
 */
#ifndef FIRMWARE_LINUX_RT_SETUP_H
#define FIRMWARE_LINUX_RT_SETUP_H

#include <pthread.h>
#include <stdbool.h>
#include <stddef.h>

#define RT_THREAD_STACK_BYTES                                                                      \
    (256 * 1024) /* explicit: the default 8 MiB does not fit a locked                              \
                    budget of an unprivileged user */
#define RT_FIFO_PRIORITY 80

/* Start fn on a thread with an explicit stack size; SCHED_FIFO at
 * RT_FIFO_PRIORITY when realtime is true and permitted, else normal
 * scheduling (*got_fifo says which); on CPU cpu alone when cpu >= 0, else
 * where the calling thread may run. 0 or an errno. */
int rt_thread_start(pthread_t *th, void *(*fn)(void *), void *arg, bool realtime, int cpu,
                    bool *got_fifo);

/* Keep the calling thread, and every thread it starts later without a CPU
 * of its own, off CPU rt_cpu: on the other CPUs it may use (none left: it
 * stays where it is). The tick then has rt_cpu to itself, as cyclictest's
 * measuring thread has with -a. 0, or -1 with the reason in why (rt_cpu is
 * not one this process may use). */
int rt_keep_off_cpu(int rt_cpu, char *why, size_t n);

/* mlockall(MCL_CURRENT | MCL_FUTURE); false with the reason in why. */
bool rt_lock_memory(char *why, size_t n);

/* Undo rt_lock_memory (when a later allocation does not fit the lock limit). */
void rt_unlock_memory(void);

/* Write 0 to /dev/cpu_dma_latency and keep it open (the request lasts while
 * the descriptor is open). The descriptor, or -1 with the reason in why. */
int rt_hold_cpu_dma_latency(char *why, size_t n);

#endif
