/* SPDX-License-Identifier: Apache-2.0 */
/*
 * A drive session outside the firmware's state machine, for the commands a
 * lab runs on the bench before a person stands on the ankle (selfcheck,
 * zero, monitor): the device configuration's drive and load cell on the CAN
 * interface, a fixed-rate loop at the configuration's rate (absolute
 * deadlines), every received frame sorted and counted, and the drive brought
 * up by its own start steps. The loop body runs on a SCHED_FIFO thread with
 * the memory locked when the process may (session_run_realtime), so a gap
 * it measures is the bus's and not its own.
 */
#ifndef FIRMWARE_LINUX_SESSION_H
#define FIRMWARE_LINUX_SESSION_H

#include <signal.h>
#include <stdatomic.h>
#include <stdbool.h>
#include <stdint.h>
#include <time.h>

#include "firmware/linux/rt_clock.h"
#include "firmware/linux/drive_setup.h"
#include "firmware/linux/options.h"

#define SESSION_MAX_FRAMES 8

typedef struct {
    const fw_options *o;
    device_config dev;
    fw_drive drive;
    can_port *can;
    char iface[16];
    motor_state joint; /* joint side, the last fresh state */
    float load_n;
    int64_t period_ns;
    struct timespec next;
    rt_latency wake;              /* the command's own wake-ups; misses: deadlines it skipped */
    uint64_t t_us;                /* the present cycle's deadline */
    bool fresh_drive, fresh_load; /* in this cycle */
    uint32_t drive_frames, load_frames, error_frames, foreign_frames, last_foreign_id;
    uint32_t bus_problems, error_classes; /* error frames beyond information; classes seen */
    uint32_t send_failures, send_failures_bringup; /* after / before the drive answered */
    bool drive_answered;
    atomic_bool stop; /* SIGINT or SIGTERM arrived: end soon, leaving the drive safe */
} session;

/* The configuration (--config or the default, with the command line's
 * overrides), its check, the driver, the CAN interface. 0, or the exit
 * status with the reason on stderr. */
int session_open(session *s, const fw_options *o);
void session_close(session *s);

/* Sleep to the next deadline; then take every frame waiting. */
void session_next_cycle(session *s);

/* Frames out; a refused send is counted. */
void session_send(session *s, const can_frame *f, int n);
/* A joint-side command through the driver. */
void session_command(session *s, const motor_command *m);

/* The drive's start steps each cycle, then `hold` (NULL: no gain at all)
 * once it is ready, until calibrate_replies fresh replies or the
 * calibration timeout. true when it answered; *answered_ms how long it took. */
bool session_bring_up(session *s, const motor_command *hold, double *answered_ms);

/* "no reply from the drive (...) within T s: heard ..." into buf. */
void session_describe_silence(const session *s, char *buf, size_t n);

/* The drive's own exit command. */
void session_stop_drive(session *s);

/* fn(arg) on a SCHED_FIFO thread with the memory locked (with a warning
 * when it cannot), while this thread waits for one of `stop_signals`
 * (blocked in every thread) and sets s->stop when one comes. */
void session_run_realtime(session *s, const sigset_t *stop_signals, void (*fn)(void *), void *arg);

#endif
