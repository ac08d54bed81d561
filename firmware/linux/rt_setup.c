/* SPDX-License-Identifier: Apache-2.0 */
#include "firmware/linux/rt_setup.h"

#include <errno.h>
#include <fcntl.h>
#include <sched.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

static int start_with(pthread_t *th, void *(*fn)(void *), void *arg, bool fifo)
{
    pthread_attr_t attr;
    int e = pthread_attr_init(&attr);
    if (e != 0)
        return e;
    e = pthread_attr_setstacksize(&attr, RT_THREAD_STACK_BYTES);
    if (e == 0 && fifo) {
        const struct sched_param sp = {.sched_priority = RT_FIFO_PRIORITY};
        e = pthread_attr_setinheritsched(&attr, PTHREAD_EXPLICIT_SCHED);
        if (e == 0)
            e = pthread_attr_setschedpolicy(&attr, SCHED_FIFO);
        if (e == 0)
            e = pthread_attr_setschedparam(&attr, &sp);
    }
    if (e == 0)
        e = pthread_create(th, &attr, fn, arg);
    pthread_attr_destroy(&attr);
    return e;
}

int rt_thread_start(pthread_t *th, void *(*fn)(void *), void *arg, bool realtime, bool *got_fifo)
{
    *got_fifo = false;
    if (realtime && start_with(th, fn, arg, true) == 0) {
        *got_fifo = true;
        return 0;
    }
    return start_with(th, fn, arg, false);
}

bool rt_lock_memory(char *why, size_t n)
{
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0)
        return true;
    snprintf(why, n, "mlockall: %s", strerror(errno));
    return false;
}

void rt_unlock_memory(void)
{
    munlockall();
}

int rt_hold_cpu_dma_latency(char *why, size_t n)
{
    const int fd = open("/dev/cpu_dma_latency", O_WRONLY | O_CLOEXEC);
    if (fd < 0) {
        snprintf(why, n, "/dev/cpu_dma_latency: %s", strerror(errno));
        return -1;
    }
    const int32_t zero_us = 0;
    if (write(fd, &zero_us, sizeof zero_us) != (ssize_t)sizeof zero_us) {
        snprintf(why, n, "/dev/cpu_dma_latency: %s", strerror(errno));
        close(fd);
        return -1;
    }
    return fd;
}
