/* SPDX-License-Identifier: Apache-2.0 */
#define _GNU_SOURCE /* CPU sets, pthread_setaffinity_np */
#include "firmware/linux/rt_setup.h"

#include <errno.h>
#include <fcntl.h>
#include <sched.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

static int start_with(pthread_t *th, void *(*fn)(void *), void *arg, bool fifo, int cpu)
{
    pthread_attr_t attr;
    int e = pthread_attr_init(&attr);
    if (e != 0)
        return e;
    e = pthread_attr_setstacksize(&attr, RT_THREAD_STACK_BYTES);
    if (e == 0 && cpu >= 0) {
        cpu_set_t one;
        CPU_ZERO(&one);
        CPU_SET(cpu, &one);
        e = pthread_attr_setaffinity_np(&attr, sizeof one, &one);
    }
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

int rt_thread_start(pthread_t *th, void *(*fn)(void *), void *arg, bool realtime, int cpu,
                    bool *got_fifo)
{
    *got_fifo = false;
    if (realtime && start_with(th, fn, arg, true, cpu) == 0) {
        *got_fifo = true;
        return 0;
    }
    return start_with(th, fn, arg, false, cpu);
}

int rt_keep_off_cpu(int rt_cpu, char *why, size_t n)
{
    cpu_set_t allowed;
    if (sched_getaffinity(0, sizeof allowed, &allowed) != 0) {
        snprintf(why, n, "sched_getaffinity: %s", strerror(errno));
        return -1;
    }
    if (rt_cpu < 0 || rt_cpu >= CPU_SETSIZE || !CPU_ISSET(rt_cpu, &allowed)) {
        snprintf(why, n, "--cpu %d: not a CPU this process may use (it may use %d)", rt_cpu,
                 CPU_COUNT(&allowed));
        return -1;
    }
    CPU_CLR(rt_cpu, &allowed);
    if (CPU_COUNT(&allowed) > 0 &&
        pthread_setaffinity_np(pthread_self(), sizeof allowed, &allowed) != 0) {
        snprintf(why, n, "pthread_setaffinity_np: %s", strerror(errno));
        return -1;
    }
    return 0;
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
