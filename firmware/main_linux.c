/* SPDX-License-Identifier: Apache-2.0 */
/*
 * ankle-fw: the firmware on embedded Linux. A real-time thread runs the
 * fixed-step tick (firmware/fw.c) on absolute CLOCK_MONOTONIC deadlines;
 * after each tick, outside it, the same thread does the background work
 * (frame log flushing, profile reload on SIGHUP, activation). SIGINT or
 * SIGTERM: damping (STANDBY) for 100 ms, the drive's exit command, logs
 * flushed, then the cycle-time histogram.
 */
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <time.h>

#include "firmware/device.h"
#include "firmware/frame_log.h"
#include "firmware/fw.h"
#include "firmware/profile_file.h"
#include "hal/can_socketcan.h"
#include "hal/can_unix.h"
#include "hal/motor_mit.h"

#define HIST_US 20000

static const char usage[] =
    "usage: ankle-fw --can IFACE --driver mit --model ak80-9 --id 1 --profile FILE\n"
    "               [--rate HZ] [--log FILE] [--activate] [--duration S] [--ratio R]\n"
    "               [--direction 1|-1] [--reply-id ID] [--loadcell-id ID] [--loadcell-scale N]\n"
    "  --can IFACE       SocketCAN interface (can0, vcan0), or unix:PATH for a local\n"
    "                    datagram link to ankle-mitemu (development, benchmarks)\n"
    "  --driver mit      MIT-mode drive (CubeMars/T-Motor AK); --model ak80-9, ak70-10,\n"
    "                    ak10-9, ak60-6, ak80-6, ak80-64; --id its CAN ID (1)\n"
    "  --profile FILE    YAML profile or its binary form\n"
    "  --rate HZ         500..2000 (1000)\n"
    "  --log FILE        candump-format log of every frame sent and received\n"
    "  --activate        go ACTIVE after calibration (otherwise stay in STANDBY, damping)\n"
    "  --duration S      stop after S seconds (otherwise run until SIGINT/SIGTERM)\n"
    "  --ratio R         transmission ratio drive to joint (8); --direction 1 or -1\n"
    "  --reply-id ID     arbitration ID of the drive's replies (0)\n"
    "  --loadcell-id ID  CAN ID of the load-cell frame (0x120); --loadcell-scale N per count "
    "(0.01)\n"
    "SIGHUP reloads the profile file (applied at the next heel strike or in STANDBY).\n";

typedef struct {
    const char *can, *driver, *profile, *log, *ranges;
    mit_model model;
    unsigned id, reply_id, loadcell_id;
    double rate_hz, duration_s, ratio, direction, loadcell_scale;
    bool activate;
} fw_options;

static volatile sig_atomic_t stop_flag, reload_flag;

static void on_signal(int sig)
{
    if (sig == SIGHUP)
        reload_flag = 1;
    else
        stop_flag = 1;
}

static uint64_t ts_us(const struct timespec *t)
{
    return (uint64_t)t->tv_sec * 1000000u + (uint64_t)t->tv_nsec / 1000u;
}

static void ts_add_ns(struct timespec *t, long ns)
{
    t->tv_nsec += ns;
    while (t->tv_nsec >= 1000000000L) {
        t->tv_nsec -= 1000000000L;
        t->tv_sec++;
    }
}

typedef struct {
    fw_options opt;
    fw_state fw;
    mit_driver mit;
    frame_log log;
    FILE *log_file;
    char log_iface[16]; /* the interface name written in the frame log */
    can_port *can;
    uint32_t hist[HIST_US + 1];
    uint64_t cycles, misses, overruns, max_us, max_latency_us;
    uint32_t faults_seen;
    fw_mode last_mode;
    bool stopping;
    int rc;
} runtime;

static void tick_and_measure(runtime *rt, const struct timespec *deadline, long period_ns)
{
    struct timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    fw_tick(&rt->fw, ts_us(&now));
    rt->faults_seen |= rt->fw.out.faults;
    struct timespec end;
    clock_gettime(CLOCK_MONOTONIC, &end);
    const uint64_t cycle_us = ts_us(&end) - ts_us(deadline); /* wake latency + work */
    const uint64_t latency_us = ts_us(&now) - ts_us(deadline);
    rt->hist[cycle_us > HIST_US ? HIST_US : cycle_us]++;
    rt->max_us = cycle_us > rt->max_us ? cycle_us : rt->max_us;
    rt->max_latency_us = latency_us > rt->max_latency_us ? latency_us : rt->max_latency_us;
    if ((long)(ts_us(&end) - ts_us(&now)) * 1000 > period_ns)
        rt->overruns++;
    rt->cycles++;
}

static void background(runtime *rt)
{
    frame_log_flush(&rt->log, rt->log_file, rt->log_iface);
    if (rt->fw.mode != rt->last_mode) {
        fprintf(stderr, "ankle-fw: %s -> %s", fw_mode_name(rt->last_mode),
                fw_mode_name(rt->fw.mode));
        for (int i = 0; i < SAFE_NUM_FAULTS; i++)
            if (rt->fw.out.faults & (1u << i))
                fprintf(stderr, " %s", safe_fault_name(1u << i));
        fputc('\n', stderr);
        rt->last_mode = rt->fw.mode;
    }
    if (reload_flag) {
        reload_flag = 0;
        prof_profile p;
        char err[600];
        if (profile_load_any(rt->opt.profile, rt->fw.cfg.ctl.safety.hw_torque_max_nm, &p, err,
                             sizeof err) == 0 &&
            fw_stage_profile(&rt->fw, &p) == PROF_OK)
            fprintf(stderr, "ankle-fw: profile %s staged\n", rt->opt.profile);
        else
            fprintf(stderr, "ankle-fw: reload refused, keeping the active profile: %s\n", err);
    }
    if (rt->opt.activate && rt->fw.mode == FW_STANDBY && rt->fw.out.faults == 0 && !rt->stopping)
        fw_request_mode(&rt->fw, FW_REQ_ACTIVATE);
}

static void *loop(void *arg)
{
    runtime *rt = arg;
    const long period_ns = (long)llround(1e9 / rt->opt.rate_hz);
    struct timespec next, start;
    clock_gettime(CLOCK_MONOTONIC, &next);
    start = next;
    fw_request_mode(&rt->fw, FW_REQ_START);
    uint64_t stop_cycle = 0;
    for (;;) {
        ts_add_ns(&next, period_ns);
        int e;
        while ((e = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, NULL)) == EINTR)
            ;
        struct timespec now;
        clock_gettime(CLOCK_MONOTONIC, &now);
        if ((int64_t)(ts_us(&now) - ts_us(&next)) * 1000 > period_ns) {
            /* woke more than a period late: count the missed cycles and realign */
            const uint64_t late = (ts_us(&now) - ts_us(&next)) * 1000 / (uint64_t)period_ns;
            rt->misses += late;
            ts_add_ns(&next, (long)late * period_ns);
        }
        tick_and_measure(rt, &next, period_ns);
        background(rt);
        const double elapsed = (double)(ts_us(&now) - ts_us(&start)) * 1e-6;
        if (!rt->stopping &&
            (stop_flag || (rt->opt.duration_s > 0 && elapsed >= rt->opt.duration_s))) {
            rt->stopping = true;
            stop_cycle = rt->cycles;
            fw_request_mode(&rt->fw, FW_REQ_STANDBY);
        }
        if (rt->stopping && rt->fw.mode != FW_FAULT && rt->fw.mode != FW_IDLE &&
            rt->cycles - stop_cycle < (uint64_t)(0.1 * rt->opt.rate_hz))
            continue; /* damping for 100 ms */
        if (rt->stopping) {
            fw_request_mode(&rt->fw, FW_REQ_STOP); /* sends the drive's exit command */
            ts_add_ns(&next, period_ns);
            clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, NULL);
            tick_and_measure(rt, &next, period_ns);
            frame_log_flush(&rt->log, rt->log_file, rt->log_iface);
            break;
        }
    }
    return NULL;
}

static uint64_t percentile(const uint32_t *h, uint64_t total, double q)
{
    const uint64_t want = (uint64_t)ceil(q * (double)total);
    uint64_t acc = 0;
    for (int i = 0; i <= HIST_US; i++) {
        acc += h[i];
        if (acc >= want && want > 0)
            return (uint64_t)i;
    }
    return HIST_US;
}

static bool parse_num(const char *opt, const char *v, double lo, double hi, double *out)
{
    char *end;
    errno = 0;
    const double d = v ? strtod(v, &end) : NAN;
    if (!v || errno || end == v || *end || !(d >= lo && d <= hi)) {
        fprintf(stderr, "ankle-fw: %s needs a number in [%g, %g], got '%s'\n", opt, lo, hi,
                v ? v : "");
        return false;
    }
    *out = d;
    return true;
}

static int parse(int argc, char **argv, fw_options *o)
{
    *o = (fw_options){.driver = "mit",
                      .model = MIT_AK80_9,
                      .id = 1,
                      .reply_id = 0,
                      .loadcell_id = 0xFFFF, /* 0xFFFF: the device default (hal/loadcell.h) */
                      .rate_hz = 1000,
                      .ratio = 8,
                      .direction = 1,
                      .loadcell_scale = 0}; /* 0: the device default */
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        double d;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            fputs(usage, stdout);
            exit(0);
        } else if (strcmp(a, "--activate") == 0) {
            o->activate = true;
            continue;
        } else if (!v) {
            fprintf(stderr, "ankle-fw: %s needs a value (run 'ankle-fw --help')\n", a);
            return 2;
        }
        i++;
        if (strcmp(a, "--can") == 0) {
            o->can = v;
        } else if (strcmp(a, "--driver") == 0) {
            if (strcmp(v, "mit") != 0) {
                fprintf(stderr, "ankle-fw: --driver %s is not supported here (mit)\n", v);
                return 2;
            }
            o->driver = v;
        } else if (strcmp(a, "--model") == 0) {
            if (!mit_model_from_name(v, &o->model)) {
                fprintf(stderr, "ankle-fw: unknown --model '%s'\n", v);
                return 2;
            }
        } else if (strcmp(a, "--profile") == 0) {
            o->profile = v;
        } else if (strcmp(a, "--log") == 0) {
            o->log = v;
        } else if (strcmp(a, "--ranges") == 0) {
            o->ranges = v;
        } else if (strcmp(a, "--id") == 0 || strcmp(a, "--reply-id") == 0 ||
                   strcmp(a, "--loadcell-id") == 0) {
            char *end;
            const unsigned long n = strtoul(v, &end, 0);
            if (*end || end == v || n > 0x7FF) {
                fprintf(stderr, "ankle-fw: %s needs an 11-bit CAN ID, got '%s'\n", a, v);
                return 2;
            }
            *(a[2] == 'i' ? &o->id : a[2] == 'r' ? &o->reply_id : &o->loadcell_id) = (unsigned)n;
        } else if (strcmp(a, "--rate") == 0) {
            if (!parse_num(a, v, 500, 2000, &o->rate_hz))
                return 2;
        } else if (strcmp(a, "--duration") == 0) {
            if (!parse_num(a, v, 0.001, 1e7, &o->duration_s))
                return 2;
        } else if (strcmp(a, "--ratio") == 0) {
            if (!parse_num(a, v, 0.01, 1000, &o->ratio))
                return 2;
        } else if (strcmp(a, "--direction") == 0) {
            if (!parse_num(a, v, -1, 1, &d) || (d != 1 && d != -1)) {
                fprintf(stderr, "ankle-fw: --direction is 1 or -1\n");
                return 2;
            }
            o->direction = d;
        } else if (strcmp(a, "--loadcell-scale") == 0) {
            if (!parse_num(a, v, -1e6, 1e6, &o->loadcell_scale) || o->loadcell_scale == 0)
                return 2;
        } else {
            fprintf(stderr, "ankle-fw: unknown option %s (run 'ankle-fw --help')\n", a);
            return 2;
        }
    }
    if (!o->can || !o->profile) {
        fprintf(stderr, "ankle-fw: --can and --profile are required (run 'ankle-fw --help')\n");
        return 2;
    }
    return 0;
}

static bool realtime_setup(pthread_attr_t *attr)
{
    if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
        fprintf(stderr,
                "ankle-fw: warning: mlockall failed (%s); page faults may delay "
                "cycles\n",
                strerror(errno));
    pthread_attr_init(attr);
    pthread_attr_setstacksize(attr, 1 << 20);
    struct sched_param sp = {.sched_priority = 80};
    return pthread_attr_setinheritsched(attr, PTHREAD_EXPLICIT_SCHED) == 0 &&
           pthread_attr_setschedpolicy(attr, SCHED_FIFO) == 0 &&
           pthread_attr_setschedparam(attr, &sp) == 0;
}

int main(int argc, char **argv)
{
    static runtime rt;
    if (parse(argc, argv, &rt.opt))
        return 2;
    const fw_options *o = &rt.opt;
    fw_config cfg;
    fw_default_config(&cfg, (float)o->rate_hz);
    if (o->loadcell_id != 0xFFFF)
        cfg.loadcell.can_id = o->loadcell_id;
    if (o->loadcell_scale != 0)
        cfg.loadcell.scale_n_per_count = (float)o->loadcell_scale;

    prof_profile prof;
    char err[600];
    if (profile_load_any(o->profile, cfg.ctl.safety.hw_torque_max_nm, &prof, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return 1;
    }
    if (strncmp(o->can, "unix:", 5) == 0) {
        rt.can = can_unix_open(o->can + 5, 0, err, sizeof err);
    } else {
        const can_socketcan_id ids[] = {{o->reply_id, false}, {cfg.loadcell.can_id, false}};
        rt.can = can_socketcan_open(o->can, ids, 2, err, sizeof err);
    }
    if (!rt.can) {
        fprintf(stderr, "ankle-fw: %s: %s\n", o->can, err);
        return 1;
    }
    if (o->log && !(rt.log_file = fopen(o->log, "w"))) {
        fprintf(stderr, "ankle-fw: --log %s: %s\n", o->log, strerror(errno));
        can_close(rt.can);
        return 1;
    }
    frame_log_init(&rt.log, rt.can);
    snprintf(rt.log_iface, sizeof rt.log_iface, "%s",
             strncmp(o->can, "unix:", 5) == 0 ? "unix0" : o->can);
    const motor_transmission tx = {(float)o->ratio, (float)o->direction, 0.0f};
    mit_ranges ranges = *mit_model_ranges(o->model);
    if (o->ranges && !mit_ranges_override(&ranges, o->ranges, err, sizeof err)) {
        fprintf(stderr, "ankle-fw: --ranges %s: %s\n", o->ranges, err);
        can_close(rt.can);
        return 2;
    }
    mit_driver_init(&rt.mit, &ranges, (uint8_t)o->id, o->reply_id, &tx);
    if (!fw_config_check(&cfg, &rt.mit.base, err, sizeof err)) {
        fprintf(stderr, "ankle-fw: %s\n", err);
        can_close(rt.can);
        return 2;
    }
    fw_init(&rt.fw, &cfg, &rt.mit.base, &rt.log.port, &prof);

    struct sigaction sa = {.sa_handler = on_signal};
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    sigaction(SIGHUP, &sa, NULL);

    pthread_attr_t attr;
    const bool rt_ok = realtime_setup(&attr);
    pthread_t th;
    int e = rt_ok ? pthread_create(&th, &attr, loop, &rt) : EPERM;
    if (e != 0) {
        fprintf(stderr,
                "ankle-fw: warning: no SCHED_FIFO (%s); running with normal "
                "scheduling, timing is not guaranteed\n",
                strerror(e));
        pthread_attr_destroy(&attr);
        pthread_attr_init(&attr);
        e = pthread_create(&th, &attr, loop, &rt);
    }
    if (e != 0) {
        fprintf(stderr, "ankle-fw: cannot start the control thread: %s\n", strerror(e));
        return 1;
    }
    pthread_join(th, NULL);
    pthread_attr_destroy(&attr);

    const uint64_t n = rt.cycles;
    printf(
        "ankle-fw: %llu cycles at %.0f Hz, final state %s, faults seen 0x%x, deadline misses %llu, "
        "overruns %llu, profile swaps %llu\n",
        (unsigned long long)n, o->rate_hz, fw_mode_name(rt.fw.mode), rt.faults_seen,
        (unsigned long long)rt.misses, (unsigned long long)rt.overruns,
        (unsigned long long)rt.fw.n.profile_swaps);
    printf("ankle-fw: cycle time (deadline to command sent) p50 %llu us, p99 %llu us, "
           "p99.9 %llu us, max %llu us; wake latency max %llu us\n",
           (unsigned long long)percentile(rt.hist, n, 0.5),
           (unsigned long long)percentile(rt.hist, n, 0.99),
           (unsigned long long)percentile(rt.hist, n, 0.999), (unsigned long long)rt.max_us,
           (unsigned long long)rt.max_latency_us);
    printf("ankle-fw: frames tx %llu rx %llu, tx full %llu, log lost %llu\n",
           (unsigned long long)rt.fw.n.frames_tx, (unsigned long long)rt.fw.n.frames_rx,
           (unsigned long long)rt.fw.n.tx_full, (unsigned long long)rt.log.lost);
    if (rt.log_file)
        fclose(rt.log_file);
    can_close(rt.can);
    return rt.faults_seen ? 3 : 0;
}
