/* SPDX-License-Identifier: Apache-2.0 */
#include "firmware/linux/calibrate.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "firmware/linux/config_cmd.h"
#include "firmware/linux/selfcheck.h"
#include "firmware/linux/session.h"

#define DEG            (180.0 / M_PI)
#define SETTLE_S       0.1 /* replies read after the zero command */
#define EXIT_CALIBRATE SELFCHECK_EXIT_FAILED

typedef struct {
    session ss;
    int status;
} job;

static const motor_command no_gain = {.pd = true};

/* Passive for `seconds`: the mean joint angle (rad) and the driver-side one. */
static void hold_still(job *j, double seconds, double *joint_rad, double *drive_rad)
{
    session *s = &j->ss;
    const int cycles = (int)(seconds * s->dev.fw.rate_hz);
    double sum = 0.0, sum_drive = 0.0;
    int n = 0;
    for (int k = 0; k < cycles && !atomic_load(&s->stop); k++) {
        session_next_cycle(s);
        session_command(s, &no_gain);
        if (s->fresh_drive) {
            sum += (double)s->joint.angle_rad;
            sum_drive += (double)s->drive.base->state.angle_rad;
            n++;
        }
    }
    *joint_rad = n ? sum / n : NAN;
    *drive_rad = n ? sum_drive / n : NAN;
}

static bool bring_up(job *j)
{
    double ms;
    if (session_bring_up(&j->ss, &no_gain, &ms))
        return true;
    char why[400];
    session_describe_silence(&j->ss, why, sizeof why);
    fprintf(stderr, "ankle-fw: %s\n", why);
    j->status = 4;
    return false;
}

/* MIT: the drive's zero command; the file's zero_deg to 0 if it was not. */
static int zero_mit(job *j)
{
    session *s = &j->ss;
    session_next_cycle(s);
    can_frame f;
    mit_driver_zero_frame(&s->drive.mit, s->t_us, &f);
    session_send(s, &f, 1);
    s->drive.base->tx.zero_rad = 0.0f; /* the drive reads 0 here from now on */
    const char *path = s->o->config;
    device_config file;
    if (!path || s->dev.tx.zero_rad == 0.0f)
        return 0;
    if (fw_config_load_for_rewrite(path, &file) != 0)
        return 1;
    file.tx.zero_rad = 0.0f;
    if (fw_config_rewrite(path, &file) != 0)
        return 1;
    printf("zero: transmission.zero_deg 0 written to %s (re-signed)\n", path);
    return 0;
}

/* CiA 402: the present reading into the file's zero_deg. */
static int zero_cia402(job *j, double drive_rad)
{
    session *s = &j->ss;
    const char *path = s->o->config;
    if (!path) {
        fprintf(stderr, "ankle-fw: zero on a CiA 402 drive writes transmission.zero_deg into "
                        "--config FILE: give one\n");
        return 2;
    }
    device_config file;
    if (fw_config_load_for_rewrite(path, &file) != 0)
        return 1;
    file.tx.zero_rad = (float)drive_rad;
    if (fw_config_rewrite(path, &file) != 0)
        return 1;
    s->drive.base->tx.zero_rad = (float)drive_rad;
    printf("zero: transmission.zero_deg %.3f written to %s (re-signed)\n", drive_rad * DEG, path);
    return 0;
}

static void zero(void *arg)
{
    job *j = arg;
    if (!bring_up(j))
        return;
    double before, drive_before, after, drive_after;
    hold_still(j, SETTLE_S, &before, &drive_before);
    printf("zero: before: joint angle %+.2f deg (the drive reads %+.4f rad)\n", before * DEG,
           drive_before);
    j->status = j->ss.dev.drive == DEVICE_DRIVE_MIT ? zero_mit(j) : zero_cia402(j, drive_before);
    if (j->status == 0) {
        hold_still(j, SETTLE_S, &after, &drive_after);
        const bool ok = fabs(after * DEG) <= CALIBRATE_ZERO_TOLERANCE_DEG;
        printf("zero: after: joint angle %+.2f deg (the drive reads %+.4f rad): %s\n", after * DEG,
               drive_after, ok ? "PASS" : "FAIL, not at 0");
        j->status = ok ? 0 : EXIT_CALIBRATE;
    }
    session_stop_drive(&j->ss);
}

static void monitor(void *arg)
{
    job *j = arg;
    if (!bring_up(j))
        return;
    session *s = &j->ss;
    const double seconds = s->o->duration_s > 0 ? s->o->duration_s : CALIBRATE_MONITOR_DEFAULT_S;
    const int every = (int)(s->dev.fw.rate_hz / CALIBRATE_MONITOR_HZ);
    const int cycles = (int)(seconds * s->dev.fw.rate_hz);
    printf("monitor: t_s angle_deg velocity_deg_s load_n torque_nm temp_c\n");
    for (int k = 0; k < cycles && !atomic_load(&s->stop); k++) {
        session_next_cycle(s);
        session_command(s, &no_gain);
        if (k % every == 0)
            printf("monitor: %.1f %+.2f %+.1f %.1f %+.2f %.0f\n", (double)k / s->dev.fw.rate_hz,
                   s->joint.angle_rad * DEG, s->joint.velocity_rad_s * DEG, (double)s->load_n,
                   (double)s->joint.torque_nm, (double)s->joint.temp_c);
    }
    fflush(stdout);
    session_stop_drive(s);
}

static int run(const fw_options *o, const sigset_t *stop_signals, void (*fn)(void *))
{
    static job j;
    memset(&j, 0, sizeof j);
    const int rc = session_open(&j.ss, o);
    if (rc != 0)
        return rc;
    session_run_realtime(&j.ss, stop_signals, fn, &j);
    session_close(&j.ss);
    return j.status != 0 ? j.status : (fflush(stdout) == 0 ? 0 : 1);
}

int fw_zero_command(const fw_options *o, const sigset_t *stop_signals)
{
    return run(o, stop_signals, zero);
}

int fw_monitor_command(const fw_options *o, const sigset_t *stop_signals)
{
    return run(o, stop_signals, monitor);
}
