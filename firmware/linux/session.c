/* SPDX-License-Identifier: Apache-2.0 */
#include "firmware/linux/session.h"

#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <string.h>

#include "firmware/linux/rt_setup.h"
#include "hal/can_error.h"
#include "hal/loadcell.h"

#define NS_PER_S 1000000000L

static uint64_t ts_us(const struct timespec *t)
{
    return (uint64_t)t->tv_sec * 1000000u + (uint64_t)t->tv_nsec / 1000u;
}

int session_open(session *s, const fw_options *o)
{
    memset(s, 0, sizeof *s);
    s->o = o;
    const int rc = fw_options_config(o, &s->dev);
    if (rc != 0)
        return rc;
    fw_drive_init(&s->drive, &s->dev);
    char err[700];
    if (!fw_config_check(&s->dev.fw, s->drive.base, err, sizeof err)) {
        fprintf(stderr, "ankle-fw: %s\n", err);
        return 2;
    }
    if (!(s->can = fw_open_can(&s->dev, o->can, s->iface, err, sizeof err))) {
        fprintf(stderr, "ankle-fw: %s: %s\n", o->can, err);
        return 1;
    }
    s->period_ns = (int64_t)llround(1e9 / (double)s->dev.fw.rate_hz);
    clock_gettime(CLOCK_MONOTONIC, &s->next);
    s->t_us = ts_us(&s->next);
    return 0;
}

void session_close(session *s)
{
    if (s->can)
        can_close(s->can);
    s->can = NULL;
}

static void count_error(session *s, const can_frame *f)
{
    s->error_frames++;
    const uint32_t classes = can_error_classes(f);
    s->error_classes |= classes;
    s->bus_problems += can_error_mask_action(classes) != CAN_EA_INFO;
}

static void take_frame(session *s, const can_frame *f)
{
    float load;
    if (f->error) {
        count_error(s, f);
    } else if (loadcell_decode(&s->dev.fw.loadcell, f, &load)) {
        s->load_n = load;
        s->fresh_load = true;
        s->load_frames++;
    } else {
        const motor_rx rx = motor_offer(s->drive.base, f, &s->joint);
        s->fresh_drive |= rx == MOTOR_RX_STATE;
        s->drive_frames += rx != MOTOR_RX_NOT_MINE;
        if (rx == MOTOR_RX_NOT_MINE) {
            s->foreign_frames++;
            s->last_foreign_id = f->id;
        }
    }
}

void session_next_cycle(session *s)
{
    rt_ts_add_ns(&s->next, s->period_ns);
    /* Late by more than a period (a stall: a file written, a busy machine):
     * on from the latest deadline, not cycles back to back with no frame
     * between them, which would read as a gap in the drive's replies. */
    rt_wake(&s->next, s->period_ns, &s->wake);
    s->t_us = ts_us(&s->next);
    s->fresh_drive = s->fresh_load = false;
    can_frame f;
    while (can_recv(s->can, &f, 0) == CAN_OK)
        take_frame(s, &f);
}

void session_send(session *s, const can_frame *f, int n)
{
    for (int i = 0; i < n; i++)
        if (can_send(s->can, &f[i]) != CAN_OK)
            *(s->drive_answered ? &s->send_failures : &s->send_failures_bringup) += 1;
}

void session_command(session *s, const motor_command *m)
{
    can_frame f[SESSION_MAX_FRAMES];
    const int n = motor_send(s->drive.base, m, s->t_us, f, SESSION_MAX_FRAMES);
    if (n > 0)
        session_send(s, f, n);
}

bool session_bring_up(session *s, const motor_command *hold, double *answered_ms)
{
    static const motor_command no_gain = {.pd = true};
    const uint64_t t0 = s->t_us;
    const uint64_t limit_us = (uint64_t)(s->dev.fw.calibrate_timeout_s * 1e6f);
    uint32_t fresh = 0;
    while (s->t_us - t0 <= limit_us && fresh < s->dev.fw.calibrate_replies) {
        session_next_cycle(s);
        bool ready = false;
        can_frame f[SESSION_MAX_FRAMES];
        session_send(
            s, f, s->drive.base->ops->start(s->drive.base, s->t_us, f, SESSION_MAX_FRAMES, &ready));
        fresh += ready && s->fresh_drive;
        if (ready)
            session_command(s, hold ? hold : &no_gain);
    }
    s->drive_answered = fresh >= s->dev.fw.calibrate_replies;
    *answered_ms = (double)(s->t_us - t0) * 1e-3;
    return s->drive_answered;
}

void session_describe_silence(const session *s, char *buf, size_t n)
{
    char drive[120], others[80] = "nothing else";
    fw_drive_describe(&s->dev, drive, sizeof drive);
    if (s->foreign_frames)
        snprintf(others, sizeof others, "%u others (last ID 0x%X)", s->foreign_frames,
                 s->last_foreign_id);
    snprintf(buf, n,
             "no reply from the drive (%s) within %.1f s: heard %u frames from the load cell, %s, "
             "%u error frames",
             drive, (double)s->dev.fw.calibrate_timeout_s, s->load_frames, others, s->error_frames);
}

void session_stop_drive(session *s)
{
    session_next_cycle(s);
    can_frame f[SESSION_MAX_FRAMES];
    session_send(s, f, s->drive.base->ops->stop(s->drive.base, s->t_us, f, SESSION_MAX_FRAMES));
}

typedef struct {
    void (*fn)(void *);
    void *arg;
    atomic_bool done;
} thread_call;

static void *call(void *p)
{
    thread_call *c = p;
    c->fn(c->arg);
    atomic_store(&c->done, true);
    return NULL;
}

/* Until the worker is done: a stop signal sets s->stop. */
static void wait_for(session *s, const sigset_t *stop_signals, thread_call *c)
{
    const struct timespec poll = {.tv_sec = 0, .tv_nsec = 20000000L};
    while (!atomic_load(&c->done))
        if (sigtimedwait(stop_signals, NULL, &poll) > 0)
            atomic_store(&s->stop, true);
}

void session_run_realtime(session *s, const sigset_t *stop_signals, void (*fn)(void *), void *arg)
{
    char why[160];
    const bool locked = rt_lock_memory(why, sizeof why);
    thread_call c = {fn, arg, false};
    pthread_t th;
    bool fifo = false;
    if (rt_thread_start(&th, call, &c, true, -1, &fifo) != 0) {
        fn(arg);
    } else {
        wait_for(s, stop_signals, &c);
        pthread_join(th, NULL);
    }
    if (!fifo || !locked)
        fprintf(stderr, "ankle-fw: ran without %s: its timing is a normal process's\n",
                !fifo ? "SCHED_FIFO" : "locked memory");
    if (locked)
        rt_unlock_memory();
}
