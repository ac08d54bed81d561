/* SPDX-License-Identifier: Apache-2.0 */
#include "firmware/linux/selfcheck.h"
#include "firmware/linux/rt_setup.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "firmware/host/file_read.h"
#include "firmware/host/file_replace.h"
#include "firmware/linux/drive_setup.h"
#include "hal/can_error.h"
#include "hal/loadcell.h"

#define MAX_FRAMES            8
#define STILL_S               0.2  /* the at-rest sample */
#define REST_VELOCITY_MAX     0.5f /* rad/s */
#define RAMP_S                0.05
#define PUSH_MAX_S            0.4
#define ABORT_DEG             10.0f
#define ABORT_RAD_S           2.0f
#define END_DAMPING_S         0.05
#define DEG                   (180.0 / M_PI)
#define G                     9.81
#define TARE_MAX_BODY_WEIGHTS 0.5 /* an offset beyond this is someone standing on it */

typedef struct {
    const fw_options *o;
    device_config dev;
    fw_drive drive;
    can_port *can;
    char iface[16];
    motor_state joint;
    float load_n;
    int64_t period_ns;
    struct timespec next;
    uint64_t t_us;
    bool fresh_drive, fresh_load;
    uint32_t drive_frames, load_frames, error_frames, foreign_frames, last_foreign_id;
    uint32_t bus_problems, error_classes; /* error frames beyond information; classes seen */
    uint32_t send_failures, send_failures_bringup; /* after / before the drive answered */
    int passed, failed;
    bool direction_ok;   /* the direction test passed: damping is safe */
    bool drive_answered; /* the drive item passed */
} selfcheck;

static uint64_t ts_us(const struct timespec *t)
{
    return (uint64_t)t->tv_sec * 1000000u + (uint64_t)t->tv_nsec / 1000u;
}

/* Sleep to the next deadline of the loop rate. */
static void next_cycle(selfcheck *s)
{
    s->next.tv_nsec += (long)s->period_ns;
    while (s->next.tv_nsec >= 1000000000L) {
        s->next.tv_nsec -= 1000000000L;
        s->next.tv_sec++;
    }
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &s->next, NULL) == EINTR)
        ;
    s->t_us = ts_us(&s->next);
}

static void poll_frames(selfcheck *s)
{
    s->fresh_drive = s->fresh_load = false;
    can_frame f;
    while (can_recv(s->can, &f, 0) == CAN_OK) {
        float load;
        if (f.error) {
            s->error_frames++;
            const uint32_t classes = can_error_classes(&f);
            s->error_classes |= classes;
            s->bus_problems += can_error_mask_action(classes) != CAN_EA_INFO;
        } else if (loadcell_decode(&s->dev.fw.loadcell, &f, &load)) {
            s->load_n = load;
            s->fresh_load = true;
            s->load_frames++;
        } else {
            const motor_rx rx = motor_offer(s->drive.base, &f, &s->joint);
            s->fresh_drive |= rx == MOTOR_RX_STATE;
            s->drive_frames += rx != MOTOR_RX_NOT_MINE;
            if (rx == MOTOR_RX_NOT_MINE) {
                s->foreign_frames++;
                s->last_foreign_id = f.id;
            }
        }
    }
}

static void send_all(selfcheck *s, const can_frame *f, int n)
{
    for (int i = 0; i < n; i++)
        if (can_send(s->can, &f[i]) != CAN_OK)
            *(s->drive_answered ? &s->send_failures : &s->send_failures_bringup) += 1;
}

static void command(selfcheck *s, const motor_command *m)
{
    can_frame f[MAX_FRAMES];
    const int n = motor_send(s->drive.base, m, s->t_us, f, MAX_FRAMES);
    if (n > 0)
        send_all(s, f, n);
}

/* Damping once the direction test passed; before (or after it failed) no feedback gain
 * at all, since with the encoder reversed damping itself is positive feedback. */
static void damp(selfcheck *s)
{
    const float kd = s->direction_ok ? s->dev.fw.ctl.safety.kd_safe_nm_s_per_rad : 0.0f;
    const motor_command m = {.pd = true, .kd_nm_s_per_rad = kd};
    command(s, &m);
}

static void report(selfcheck *s, const char *item, bool ok, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

static void report(selfcheck *s, const char *item, bool ok, const char *fmt, ...)
{
    printf("selfcheck: %-12s %s  ", item, ok ? "PASS" : "FAIL");
    va_list ap;
    va_start(ap, fmt);
    vprintf(fmt, ap);
    va_end(ap);
    putchar('\n');
    fflush(stdout);
    if (ok)
        s->passed++;
    else
        s->failed++;
}

/* ---- the items ---------------------------------------------------------------------- */

static bool check_drive(selfcheck *s)
{
    const uint64_t t0 = s->t_us;
    const uint64_t limit_us = (uint64_t)(s->dev.fw.calibrate_timeout_s * 1e6f);
    uint32_t fresh = 0;
    while (s->t_us - t0 <= limit_us && fresh < s->dev.fw.calibrate_replies) {
        next_cycle(s);
        poll_frames(s);
        bool ready = false;
        can_frame f[MAX_FRAMES];
        send_all(s, f, s->drive.base->ops->start(s->drive.base, s->t_us, f, MAX_FRAMES, &ready));
        if (ready && s->fresh_drive)
            fresh++;
        if (ready)
            damp(s);
    }
    char drive[120];
    fw_drive_describe(&s->dev, drive, sizeof drive);
    const bool ok = fresh >= s->dev.fw.calibrate_replies;
    s->drive_answered = ok;
    if (ok)
        report(s, "drive", true, "%s answered in %.0f ms", drive, (double)(s->t_us - t0) * 1e-3);
    else if (s->foreign_frames)
        report(s, "drive", false,
               "no reply from the drive (%s) within %.1f s: heard %u frames from the load cell, "
               "%u others (last ID 0x%X), %u error frames",
               drive, (double)s->dev.fw.calibrate_timeout_s, s->load_frames, s->foreign_frames,
               s->last_foreign_id, s->error_frames);
    else
        report(s, "drive", false,
               "no reply from the drive (%s) within %.1f s: heard %u frames from the load cell, "
               "nothing else, %u error frames",
               drive, (double)s->dev.fw.calibrate_timeout_s, s->load_frames, s->error_frames);
    return ok;
}

typedef struct {
    double load_sum, velocity_max;
    int cycles, load_fresh, drive_fresh;
    int load_gap_max, drive_gap_max; /* longest run of cycles without a fresh sample */
    uint32_t saturated;
    bool finite;
} rest_sample;

static void sample_at_rest(selfcheck *s, rest_sample *r)
{
    memset(r, 0, sizeof *r);
    r->finite = true;
    const int cycles = (int)(STILL_S * s->dev.fw.rate_hz);
    int load_gap = 0, drive_gap = 0;
    for (int k = 0; k < cycles; k++) {
        next_cycle(s);
        poll_frames(s);
        damp(s);
        r->cycles++;
        load_gap = s->fresh_load ? 0 : load_gap + 1;
        drive_gap = s->fresh_drive ? 0 : drive_gap + 1;
        r->load_gap_max = load_gap > r->load_gap_max ? load_gap : r->load_gap_max;
        r->drive_gap_max = drive_gap > r->drive_gap_max ? drive_gap : r->drive_gap_max;
        r->drive_fresh += s->fresh_drive;
        r->load_fresh += s->fresh_load;
        if (s->fresh_load)
            r->load_sum += s->load_n;
        r->finite &= isfinite(s->joint.angle_rad) && isfinite(s->joint.velocity_rad_s);
        r->velocity_max = fmax(r->velocity_max, fabs((double)s->joint.velocity_rad_s));
        r->saturated |= s->joint.saturated;
    }
}

static void check_encoder(selfcheck *s, const rest_sample *r)
{
    const int gap_limit = s->dev.fw.ctl.safety.max_driver_age_cycles;
    const bool steady = r->drive_gap_max <= gap_limit;
    const bool ok = r->finite && r->saturated == 0 && r->velocity_max < REST_VELOCITY_MAX && steady;
    report(s, "encoder", ok, "angle %.2f deg, |velocity| up to %.3f rad/s (limit %.1f)%s%s%s",
           (double)s->joint.angle_rad * DEG, r->velocity_max, (double)REST_VELOCITY_MAX,
           r->saturated ? ", a field at its end code" : "", r->finite ? "" : ", not finite",
           steady ? "" : ", replies missing for longer than the freshness limit");
}

static double mean_load(const rest_sample *r)
{
    return r->load_fresh ? r->load_sum / r->load_fresh : NAN;
}

static void check_load(selfcheck *s, const rest_sample *r)
{
    const double load = mean_load(r);
    const int gap_limit = s->dev.fw.ctl.safety.max_load_age_cycles;
    const bool arriving = r->load_fresh > 0 && r->load_gap_max <= gap_limit;
    const bool ok = arriving && fabs(load) < SELFCHECK_UNLOADED_MAX_N;
    report(s, "load cell", ok,
           "%.1f N unloaded (limit %.0f N), %d frames in %d cycles, longest gap %d cycles "
           "(limit %d)%s",
           load, (double)SELFCHECK_UNLOADED_MAX_N, r->load_fresh, r->cycles, r->load_gap_max,
           gap_limit,
           arriving ? (ok ? "" : ": loaded, or an offset to tare (--tare)")
                    : ": frames missing for longer than the freshness limit");
}

static void check_temperature(selfcheck *s)
{
    if (s->dev.drive == DEVICE_DRIVE_CIA402) {
        const cia402_driver *k = &s->drive.c4;
        report(s, "temperature", k->emcy_count == 0,
               "not in a CiA 402 drive's PDOs: its own limit raises EMCY 0x%04X; %u EMCY heard "
               "(last 0x%04X)",
               CIA402_EMCY_OVERTEMP, k->emcy_count, (unsigned)k->last_emcy.code);
        return;
    }
    const float t = s->joint.temp_c, max = s->dev.fw.ctl.safety.temp_max_c;
    report(s, "temperature", isfinite(t) && t < max, "%.0f C (limit %.0f C)", (double)t,
           (double)max);
}

/* The test torque, ramped, until the joint moved or the time is up. */
static float push(selfcheck *s)
{
    const float theta0 = s->joint.angle_rad;
    const int cycles = (int)(PUSH_MAX_S * s->dev.fw.rate_hz);
    float moved_deg = 0.0f;
    for (int k = 0; k < cycles; k++) {
        next_cycle(s);
        poll_frames(s);
        moved_deg = (float)((s->joint.angle_rad - theta0) * DEG);
        if (fabsf(moved_deg) >= SELFCHECK_MOVED_DEG || fabsf(moved_deg) > ABORT_DEG ||
            fabsf(s->joint.velocity_rad_s) > ABORT_RAD_S)
            break;
        const float ramp = fminf(1.0f, (float)(k + 1) / (float)(RAMP_S * s->dev.fw.rate_hz));
        const motor_command m = {.torque_nm = ramp * SELFCHECK_TEST_TORQUE_NM};
        command(s, &m);
    }
    damp(s);
    return moved_deg;
}

static void check_direction(selfcheck *s)
{
    const float moved = push(s);
    s->direction_ok = moved >= SELFCHECK_MOVED_DEG;
    if (s->direction_ok)
        report(s, "direction", true, "%+.2f deg under %+.1f N*m (plantarflexion +)", (double)moved,
               (double)SELFCHECK_TEST_TORQUE_NM);
    else if (moved <= -SELFCHECK_MOVED_DEG)
        report(s, "direction", false,
               "%+.2f deg under %+.1f N*m: the encoder counts against the torque, which "
               "makes any feedback positive (motor phases or encoder polarity in the drive's "
               "set-up; transmission.direction flips both and cannot fix it)",
               (double)moved, (double)SELFCHECK_TEST_TORQUE_NM);
    else
        report(s, "direction", false,
               "%+.2f deg under %+.1f N*m in %.1f s: the joint did not move (is the foot on the "
               "ground? run it with the foot free)",
               (double)moved, (double)SELFCHECK_TEST_TORQUE_NM, PUSH_MAX_S);
}

static void check_bus(selfcheck *s)
{
    can_stats st;
    can_get_stats(s->can, &st);
    const bool ok = s->bus_problems == 0 && s->send_failures == 0 && st.bus_off == 0;
    char classes[200] = "";
    size_t at = 0;
    for (int c = 0; c < CAN_EC_COUNT && at < sizeof classes; c++)
        if (s->error_classes & (1u << c))
            at += (size_t)snprintf(classes + at, sizeof classes - at, "%s%s", at ? " " : " (",
                                   can_error_class_name((can_error_class)c));
    if (at && at < sizeof classes - 1)
        snprintf(classes + at, sizeof classes - at, ")");
    report(s, "bus", ok,
           "%u error frames%s, %u beyond information, %u failed sends (and %u before the drive "
           "answered), %llu bus-off, %llu dropped",
           s->error_frames, classes, s->bus_problems, s->send_failures, s->send_failures_bringup,
           (unsigned long long)st.bus_off, (unsigned long long)st.rx_dropped);
}

static void finish_drive(selfcheck *s)
{
    const int cycles = (int)(END_DAMPING_S * s->dev.fw.rate_hz);
    for (int k = 0; k < cycles; k++) {
        next_cycle(s);
        poll_frames(s);
        damp(s);
    }
    next_cycle(s);
    can_frame f[MAX_FRAMES];
    send_all(s, f, s->drive.base->ops->stop(s->drive.base, s->t_us, f, MAX_FRAMES));
}

/* ---- tare ------------------------------------------------------------------------- */

/* The load cell's offset so that the mean of the sample reads 0, into the file. */
static int tare(selfcheck *s, const rest_sample *r)
{
    const char *path = s->o->config;
    if (!path) {
        fprintf(stderr, "ankle-fw: --tare writes the offset into --config FILE: give one\n");
        return -1;
    }
    loadcell_config *lc = &s->dev.fw.loadcell;
    const double load = mean_load(r), limit = TARE_MAX_BODY_WEIGHTS * s->dev.body_mass_kg * G;
    if (!(fabs(load) <= limit)) {
        fprintf(stderr,
                "ankle-fw: --tare refused: %.1f N is more than %.1f body weights (%.0f N): is "
                "the foot loaded? tare it in the air\n",
                load, TARE_MAX_BODY_WEIGHTS, limit);
        return -1;
    }
    const double counts = load / (double)lc->scale_n_per_count;
    lc->offset_counts += (int32_t)lround(counts);
    char *buf, err[4400];
    size_t len;
    if (file_read_regular(path, DEVICE_CONFIG_MAX_BYTES, &buf, &len, err, sizeof err))
        return -1;
    char *header = sy_leading_comments(buf, len);
    free(buf);
    file_replace fr;
    int rc = header ? file_replace_begin(&fr, path, err, sizeof err) : -1;
    if (rc == 0 && device_config_write(fr.f, header, &s->dev) != 0) {
        file_replace_abort(&fr);
        rc = -1;
    } else if (rc == 0) {
        rc = file_replace_commit(&fr, err, sizeof err);
    }
    free(header);
    if (rc == 0)
        printf("selfcheck: tare: loadcell.offset_counts %d written to %s (re-signed)\n",
               (int)lc->offset_counts, path);
    return rc;
}

/* ---- the command --------------------------------------------------------------------- */

static int set_up(selfcheck *s, const fw_options *o)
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

static void run_items(selfcheck *s)
{
    if (check_drive(s)) {
        rest_sample r;
        sample_at_rest(s, &r);
        check_encoder(s, &r);
        if (s->o->tare && tare(s, &r) == 0)
            sample_at_rest(s, &r);
        check_load(s, &r);
        check_temperature(s);
        check_direction(s);
        finish_drive(s);
    }
    check_bus(s);
}

static void *selfcheck_thread(void *arg)
{
    run_items(arg);
    return NULL;
}

/* The items on a SCHED_FIFO thread with the memory locked, as the firmware
 * runs (a gap in the frames it measures must be the bus's, not its own). */
static void run_realtime(selfcheck *s)
{
    char why[160];
    const bool locked = rt_lock_memory(why, sizeof why);
    pthread_t th;
    bool fifo = false;
    if (rt_thread_start(&th, selfcheck_thread, s, true, &fifo) != 0) {
        run_items(s);
    } else {
        pthread_join(th, NULL);
    }
    if (!fifo || !locked)
        fprintf(stderr, "ankle-fw: selfcheck ran without %s: its timing is a normal process's\n",
                !fifo ? "SCHED_FIFO" : "locked memory");
    if (locked)
        rt_unlock_memory();
}

int fw_selfcheck_command(const fw_options *o)
{
    static selfcheck s;
    const int rc = set_up(&s, o);
    if (rc != 0)
        return rc;
    run_realtime(&s);
    can_close(s.can);
    printf("selfcheck: %s (%d of %d passed)\n", s.failed ? "FAIL" : "PASS", s.passed,
           s.passed + s.failed);
    return s.failed ? SELFCHECK_EXIT_FAILED : (fflush(stdout) == 0 ? 0 : 1);
}
