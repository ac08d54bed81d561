/* SPDX-License-Identifier: Apache-2.0 */
#include "firmware/linux/loader.h"

#include <errno.h>
#include <stdio.h>
#include <time.h>

#include "firmware/linux/rt_loop.h"
#include "firmware/linux/rt_setup.h"
#include "firmware/host/profile_file.h"

#define RESULT_POLL_NS 1000000L /* 1 ms */

static void wait_request(profile_loader *ld)
{
    while (sem_wait(&ld->requests) != 0 && errno == EINTR)
        ;
}

/* Wait for the tick to take the profile; false if the tick has ended. */
static bool await_result(profile_loader *ld, prof_error *result)
{
    const struct timespec poll = {0, RESULT_POLL_NS};
    while (!pmb_result(ld->mailbox, result)) {
        if (atomic_load(ld->rt_finished))
            return false;
        nanosleep(&poll, NULL);
    }
    return true;
}

static void load_once(profile_loader *ld)
{
    prof_profile p;
    char err[700];
    if (profile_load_any(ld->path, ld->hw_torque_max_nm, &p, err, sizeof err) != 0) {
        fprintf(stderr, "ankle-fw: reload refused, keeping the active profile: %s\n", err);
        return;
    }
    /* the mailbox is empty: this thread collects every result before the next offer */
    if (!pmb_offer(ld->mailbox, &p)) {
        fprintf(stderr, "ankle-fw: reload refused, keeping the active profile: mailbox busy\n");
        return;
    }
    prof_error e;
    if (!await_result(ld, &e))
        return;
    if (e == PROF_OK)
        fprintf(stderr,
                "ankle-fw: profile %s (%s) staged; it applies at the next heel strike or "
                "outside ACTIVE\n",
                ld->path, p.name);
    else
        fprintf(stderr, "ankle-fw: reload refused, keeping the active profile: %s: %s\n", ld->path,
                prof_error_text(e));
}

static void *loader_run(void *arg)
{
    profile_loader *ld = arg;
    for (;;) {
        wait_request(ld);
        atomic_store(&ld->busy_since_us, rt_mono_us());
        atomic_store(&ld->busy, true);
        load_once(ld);
        atomic_store(&ld->busy, false);
    }
    return NULL;
}

int loader_start(profile_loader *ld, const char *path, float hw_torque_max_nm, profile_mailbox *mb,
                 const atomic_bool *rt_finished)
{
    ld->path = path;
    ld->hw_torque_max_nm = hw_torque_max_nm;
    ld->mailbox = mb;
    ld->rt_finished = rt_finished;
    atomic_init(&ld->busy, false);
    atomic_init(&ld->busy_since_us, 0);
    if (sem_init(&ld->requests, 0, 0) != 0)
        return errno;
    bool fifo;
    return rt_thread_start(&ld->thread, loader_run, ld, false, -1, &fifo);
}

void loader_request(profile_loader *ld)
{
    sem_post(&ld->requests);
}

uint64_t loader_busy_us(profile_loader *ld, uint64_t now_us)
{
    if (!atomic_load(&ld->busy))
        return 0;
    const uint64_t since = atomic_load(&ld->busy_since_us);
    return now_us > since ? now_us - since : 0;
}
