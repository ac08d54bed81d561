/* SPDX-License-Identifier: Apache-2.0 */
#include "firmware/linux/selfcheck.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "firmware/linux/config_cmd.h"
#include "firmware/linux/session.h"
#include "hal/can_error.h"
#include "hal/loadcell.h"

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
    session ss;
    int passed, failed;
    bool direction_ok; /* the direction test passed: damping is safe */
} selfcheck;

/* Damping once the direction test passed; before (or after it failed) no feedback gain
 * at all, since with the encoder reversed damping itself is positive feedback. */
static void damp(selfcheck *s)
{
    const float kd = s->direction_ok ? s->ss.dev.fw.ctl.safety.kd_safe_nm_s_per_rad : 0.0f;
    const motor_command m = {.pd = true, .kd_nm_s_per_rad = kd};
    session_command(&s->ss, &m);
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
    const motor_command no_gain = {.pd = true}; /* the direction is not known yet */
    double ms;
    const bool ok = session_bring_up(&s->ss, &no_gain, &ms);
    char what[400];
    if (ok) {
        fw_drive_describe(&s->ss.dev, what, sizeof what);
        report(s, "drive", true, "%s answered in %.0f ms", what, ms);
    } else {
        session_describe_silence(&s->ss, what, sizeof what);
        report(s, "drive", false, "%s", what);
    }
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
    const int cycles = (int)(STILL_S * s->ss.dev.fw.rate_hz);
    int load_gap = 0, drive_gap = 0;
    for (int k = 0; k < cycles; k++) {
        session_next_cycle(&s->ss);
        damp(s);
        r->cycles++;
        load_gap = s->ss.fresh_load ? 0 : load_gap + 1;
        drive_gap = s->ss.fresh_drive ? 0 : drive_gap + 1;
        r->load_gap_max = load_gap > r->load_gap_max ? load_gap : r->load_gap_max;
        r->drive_gap_max = drive_gap > r->drive_gap_max ? drive_gap : r->drive_gap_max;
        r->drive_fresh += s->ss.fresh_drive;
        r->load_fresh += s->ss.fresh_load;
        if (s->ss.fresh_load)
            r->load_sum += s->ss.load_n;
        r->finite &= isfinite(s->ss.joint.angle_rad) && isfinite(s->ss.joint.velocity_rad_s);
        r->velocity_max = fmax(r->velocity_max, fabs((double)s->ss.joint.velocity_rad_s));
        r->saturated |= s->ss.joint.saturated;
    }
}

static void check_encoder(selfcheck *s, const rest_sample *r)
{
    const int gap_limit = s->ss.dev.fw.ctl.safety.max_driver_age_cycles;
    const bool steady = r->drive_gap_max <= gap_limit;
    const bool ok = r->finite && r->saturated == 0 && r->velocity_max < REST_VELOCITY_MAX && steady;
    report(s, "encoder", ok, "angle %.2f deg, |velocity| up to %.3f rad/s (limit %.1f)%s%s%s",
           (double)s->ss.joint.angle_rad * DEG, r->velocity_max, (double)REST_VELOCITY_MAX,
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
    const int gap_limit = s->ss.dev.fw.ctl.safety.max_load_age_cycles;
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
    if (s->ss.dev.drive == DEVICE_DRIVE_CIA402) {
        const cia402_driver *k = &s->ss.drive.c4;
        report(s, "temperature", k->emcy_count == 0,
               "not in a CiA 402 drive's PDOs: its own limit raises EMCY 0x%04X; %u EMCY heard "
               "(last 0x%04X)",
               CIA402_EMCY_OVERTEMP, k->emcy_count, (unsigned)k->last_emcy.code);
        return;
    }
    const float t = s->ss.joint.temp_c, max = s->ss.dev.fw.ctl.safety.temp_max_c;
    report(s, "temperature", isfinite(t) && t < max, "%.0f C (limit %.0f C)", (double)t,
           (double)max);
}

/* The test torque, ramped, until the joint moved or the time is up. */
static float push(selfcheck *s)
{
    const float theta0 = s->ss.joint.angle_rad;
    const int cycles = (int)(PUSH_MAX_S * s->ss.dev.fw.rate_hz);
    float moved_deg = 0.0f;
    for (int k = 0; k < cycles; k++) {
        session_next_cycle(&s->ss);
        moved_deg = (float)((s->ss.joint.angle_rad - theta0) * DEG);
        if (fabsf(moved_deg) >= SELFCHECK_MOVED_DEG || fabsf(moved_deg) > ABORT_DEG ||
            fabsf(s->ss.joint.velocity_rad_s) > ABORT_RAD_S)
            break;
        const float ramp = fminf(1.0f, (float)(k + 1) / (float)(RAMP_S * s->ss.dev.fw.rate_hz));
        const motor_command m = {.torque_nm = ramp * SELFCHECK_TEST_TORQUE_NM};
        session_command(&s->ss, &m);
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
    can_get_stats(s->ss.can, &st);
    const bool ok = s->ss.bus_problems == 0 && s->ss.send_failures == 0 && st.bus_off == 0;
    char classes[200] = "";
    size_t at = 0;
    for (int c = 0; c < CAN_EC_COUNT && at < sizeof classes; c++)
        if (s->ss.error_classes & (1u << c))
            at += (size_t)snprintf(classes + at, sizeof classes - at, "%s%s", at ? " " : " (",
                                   can_error_class_name((can_error_class)c));
    if (at && at < sizeof classes - 1)
        snprintf(classes + at, sizeof classes - at, ")");
    report(s, "bus", ok,
           "%u error frames%s, %u beyond information, %u failed sends (and %u before the drive "
           "answered), %llu bus-off, %llu dropped",
           s->ss.error_frames, classes, s->ss.bus_problems, s->ss.send_failures,
           s->ss.send_failures_bringup, (unsigned long long)st.bus_off,
           (unsigned long long)st.rx_dropped);
}

static void finish_drive(selfcheck *s)
{
    const int cycles = (int)(END_DAMPING_S * s->ss.dev.fw.rate_hz);
    for (int k = 0; k < cycles; k++) {
        session_next_cycle(&s->ss);
        damp(s);
    }
    session_stop_drive(&s->ss);
}

/* ---- tare ------------------------------------------------------------------------- */

/* The load cell's offset so that the mean of the sample reads 0, into the file. */
static int tare(selfcheck *s, const rest_sample *r)
{
    const char *path = s->ss.o->config;
    if (!path) {
        fprintf(stderr, "ankle-fw: --tare writes the offset into --config FILE: give one\n");
        return -1;
    }
    loadcell_config *lc = &s->ss.dev.fw.loadcell;
    const double load = mean_load(r), limit = TARE_MAX_BODY_WEIGHTS * s->ss.dev.body_mass_kg * G;
    if (!(fabs(load) <= limit)) {
        fprintf(stderr,
                "ankle-fw: --tare refused: %.1f N is more than %.1f body weights (%.0f N): is "
                "the foot loaded? tare it in the air\n",
                load, TARE_MAX_BODY_WEIGHTS, limit);
        return -1;
    }
    const double counts = load / (double)lc->scale_n_per_count;
    device_config file;
    if (fw_config_load_for_rewrite(path, &file) != 0)
        return -1;
    file.fw.loadcell.offset_counts = lc->offset_counts + (int32_t)lround(counts);
    if (fw_config_rewrite(path, &file) != 0)
        return -1;
    lc->offset_counts = file.fw.loadcell.offset_counts;
    printf("selfcheck: tare: loadcell.offset_counts %d written to %s (re-signed)\n",
           (int)lc->offset_counts, path);
    return 0;
}

/* ---- the command --------------------------------------------------------------------- */

static bool interrupted(selfcheck *s)
{
    if (!atomic_load(&s->ss.stop))
        return false;
    report(s, "interrupted", false, "by a signal: the remaining items did not run");
    return true;
}

/* The items after the drive answered; a signal ends them (the drive is left safe). */
static void run_drive_items(selfcheck *s)
{
    rest_sample r;
    sample_at_rest(s, &r);
    check_encoder(s, &r);
    if (interrupted(s))
        return;
    if (s->ss.o->tare && tare(s, &r) == 0)
        sample_at_rest(s, &r);
    check_load(s, &r);
    check_temperature(s);
    if (!interrupted(s))
        check_direction(s);
}

static void run_items(void *arg)
{
    selfcheck *s = arg;
    if (check_drive(s)) {
        run_drive_items(s);
        finish_drive(s);
    }
    check_bus(s);
}

int fw_selfcheck_command(const fw_options *o, const sigset_t *stop_signals)
{
    static selfcheck s;
    memset(&s, 0, sizeof s);
    const int rc = session_open(&s.ss, o);
    if (rc != 0)
        return rc;
    session_run_realtime(&s.ss, stop_signals, run_items, &s);
    session_close(&s.ss);
    printf("selfcheck: %s (%d of %d passed)\n", s.failed ? "FAIL" : "PASS", s.passed,
           s.passed + s.failed);
    return s.failed ? SELFCHECK_EXIT_FAILED : (fflush(stdout) == 0 ? 0 : 1);
}
