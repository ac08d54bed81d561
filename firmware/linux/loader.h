/* SPDX-License-Identifier: Apache-2.0 */
/*
 * The profile loader thread of ankle-fw: on each request it reads, parses
 * and validates the profile file (profile_load_any: regular files only,
 * size bounded before reading, checksum checked) and offers the result to
 * the tick through the profile mailbox. It may block on a slow or hung file
 * system; nothing else waits for it: the tick keeps running, and a stop
 * ends the process whether or not a load is still in progress.
 *
 * Messages (stderr, one line each): "profile FILE staged (...)",
 * "reload refused, keeping the active profile: REASON".
 */
#ifndef FIRMWARE_LINUX_LOADER_H
#define FIRMWARE_LINUX_LOADER_H

#include <pthread.h>
#include <semaphore.h>
#include <stdatomic.h>
#include <stdbool.h>
#include <stdint.h>

#include "firmware/profile_mailbox.h"

typedef struct {
    const char *path;
    float hw_torque_max_nm;
    profile_mailbox *mailbox;
    const atomic_bool *rt_finished; /* stop waiting for the tick once it has ended */
    sem_t requests;
    atomic_bool busy;
    _Atomic uint64_t busy_since_us;
    pthread_t thread;
} profile_loader;

/* Start the thread (signals should be blocked in the caller). 0 or an errno. */
int loader_start(profile_loader *ld, const char *path, float hw_torque_max_nm, profile_mailbox *mb,
                 const atomic_bool *rt_finished);

/* Ask for a reload. Async-signal-safe (a semaphore post). */
void loader_request(profile_loader *ld);

/* Microseconds the current load has been running, 0 when idle. */
uint64_t loader_busy_us(profile_loader *ld, uint64_t now_us);

#endif
