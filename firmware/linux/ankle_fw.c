/* SPDX-License-Identifier: Apache-2.0 */
/*
 * ankle-fw: the firmware on embedded Linux. Three threads:
 *   the tick     (rt_loop.c, SCHED_FIFO when permitted): fw_tick on absolute
 *                deadlines, nothing that can block;
 *   the loader   (loader.c): SIGHUP reloads the profile file, beside the tick;
 *   main         signals, mode-change messages, the frame log file, and at
 *                the end the summary.
 * Signals are blocked from the first line of main (a SIGHUP during start-up
 * is a reload request, not the default action that kills the process) and
 * handled only by the main thread, whose handlers only set flags.
 */
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/time.h>
#include <time.h>
#include <unistd.h>

#include "firmware/device.h"
#include "firmware/fw.h"
#include "firmware/linux/calibrate.h"
#include "firmware/linux/config_cmd.h"
#include "firmware/linux/drive_setup.h"
#include "hal/can_error.h"
#include "firmware/linux/frame_log.h"
#include "firmware/linux/latency.h"
#include "firmware/linux/loader.h"
#include "firmware/linux/options.h"
#include "firmware/linux/rt_loop.h"
#include "firmware/linux/rt_setup.h"
#include "firmware/linux/selfcheck.h"
#include "firmware/host/profile_file.h"
#include "firmware/host/telemetry.h"
#include "firmware/host/version.h"
#include "hal/can_socketcan.h"
#include "hal/can_unix.h"
#include "hal/motor_mit.h"

#define SERVICE_PERIOD_NS 10000000L /* 10 ms */
#define SLOW_LOAD_WARN_US 2000000u

enum { EXIT_OK = 0, EXIT_SETUP = 1, EXIT_USAGE = 2, EXIT_FAULT = 3, EXIT_BRINGUP = 4 };

typedef struct {
    fw_options opt;
    device_config dev;
    fw_config cfg;
    can_port *can;
    fw_drive drive;
    frame_log log;
    FILE *log_file;
    bool log_failed;
    FILE *telemetry_file;
    bool telemetry_failed;
    uint64_t telemetry_t0_us;
    char log_iface[16];
    uint64_t wall_offset_us; /* CLOCK_REALTIME - CLOCK_MONOTONIC at start */
    fw_state fw;
    profile_mailbox mailbox;
    rt_loop rt;
    profile_loader loader;
    bool warned_slow_load; /* for the load in progress */
} runtime;

static runtime *the_runtime; /* for the signal handlers only */

static void on_stop_signal(int sig)
{
    (void)sig;
    atomic_store(&the_runtime->rt.stop_requested, true);
}

static void on_reset_signal(int sig)
{
    (void)sig;
    atomic_store(&the_runtime->rt.reset_requested, true);
}

static void on_reload_signal(int sig)
{
    (void)sig;
    loader_request(&the_runtime->loader);
}

static void handled_signals(sigset_t *set)
{
    sigemptyset(set);
    sigaddset(set, SIGINT);
    sigaddset(set, SIGTERM);
    sigaddset(set, SIGHUP);
    sigaddset(set, SIGUSR1);
}

static void stop_signals(sigset_t *set)
{
    sigemptyset(set);
    sigaddset(set, SIGINT);
    sigaddset(set, SIGTERM);
}

static void install_handlers(void)
{
    struct sigaction stop = {.sa_handler = on_stop_signal, .sa_flags = SA_RESTART};
    struct sigaction reload = {.sa_handler = on_reload_signal, .sa_flags = SA_RESTART};
    struct sigaction reset = {.sa_handler = on_reset_signal, .sa_flags = SA_RESTART};
    sigemptyset(&reset.sa_mask);
    sigaction(SIGUSR1, &reset, NULL);
    sigemptyset(&stop.sa_mask);
    sigemptyset(&reload.sa_mask);
    sigaction(SIGINT, &stop, NULL);
    sigaction(SIGTERM, &stop, NULL);
    sigaction(SIGHUP, &reload, NULL);
}

static uint64_t wall_offset_us(void)
{
    struct timeval tv;
    gettimeofday(&tv, NULL);
    return (uint64_t)tv.tv_sec * 1000000u + (uint64_t)tv.tv_usec - rt_mono_us();
}

static void print_faults(FILE *f, uint32_t faults, uint32_t fw_faults)
{
    for (int i = 0; i < SAFE_NUM_FAULTS; i++)
        if (faults & (1u << i))
            fprintf(f, " %s", safe_fault_name(1u << i));
    for (int i = 0; i < FW_NUM_FAULTS; i++)
        if (fw_faults & (1u << i))
            fprintf(f, " %s", fw_fault_name(1u << i));
}

static void report_event(const rt_event *e)
{
    if (e->kind == RT_EV_RESET_REFUSED) {
        fprintf(stderr, "ankle-fw: reset (SIGUSR1) refused: a cause is still present:");
        print_faults(stderr, e->faults, e->fw_faults);
        fputc('\n', stderr);
        return;
    }
    if (e->kind == RT_EV_SWAP) {
        fprintf(stderr, "ankle-fw: profile '%s' now active (swap %llu)\n", e->profile_name,
                (unsigned long long)e->profile_swaps);
        return;
    }
    if (e->from == FW_FAULT && e->to == FW_STANDBY)
        fprintf(stderr, "ankle-fw: reset (SIGUSR1) accepted: no cause present\n");
    fprintf(stderr, "ankle-fw: %s -> %s", fw_mode_name(e->from), fw_mode_name(e->to));
    if (e->to == FW_FAULT)
        print_faults(stderr, e->faults, e->fw_faults);
    fputc('\n', stderr);
}

static void drain_log(runtime *rt)
{
    FILE *f = rt->log_failed ? NULL : rt->log_file;
    if (frame_log_drain(&rt->log, f, rt->log_iface, rt->wall_offset_us) < 0 ||
        (f && fflush(f) != 0)) {
        fprintf(stderr,
                "ankle-fw: frame log %s: write failed (%s); logging stopped, control "
                "continues\n",
                rt->opt.log, strerror(errno));
        rt->log_failed = true;
    }
}

/* Every cycle's record into --telemetry FILE; a failing file stops only the telemetry. */
static void drain_telemetry(runtime *rt)
{
    fw_record r;
    while (spsc_pop(&rt->rt.telemetry, &r)) {
        if (!rt->telemetry_file || rt->telemetry_failed)
            continue;
        if (rt->telemetry_t0_us == 0)
            rt->telemetry_t0_us = r.t_us;
        telemetry_row(rt->telemetry_file, &r, rt->telemetry_t0_us);
        fputc('\n', rt->telemetry_file);
    }
    if (rt->telemetry_file && !rt->telemetry_failed &&
        (fflush(rt->telemetry_file) != 0 || ferror(rt->telemetry_file))) {
        fprintf(stderr,
                "ankle-fw: telemetry %s: write failed (%s); telemetry stopped, control "
                "continues\n",
                rt->opt.telemetry, strerror(errno));
        rt->telemetry_failed = true;
    }
}

static void service_once(runtime *rt)
{
    drain_telemetry(rt);
    rt_event e;
    while (spsc_pop(&rt->rt.events, &e))
        report_event(&e);
    drain_log(rt);
    const uint64_t busy_us = loader_busy_us(&rt->loader, rt_mono_us());
    if (busy_us > SLOW_LOAD_WARN_US && !rt->warned_slow_load) {
        fprintf(stderr,
                "ankle-fw: warning: the profile load has been running for %.1f s (a slow "
                "or hung file system?); the active profile stays\n",
                (double)busy_us * 1e-6);
        rt->warned_slow_load = true;
    } else if (busy_us == 0) {
        rt->warned_slow_load = false;
    }
}

static void service_until_done(runtime *rt)
{
    const struct timespec period = {0, SERVICE_PERIOD_NS};
    while (!atomic_load_explicit(&rt->rt.finished, memory_order_acquire)) {
        nanosleep(&period, NULL);
        service_once(rt);
    }
}

static int open_can(runtime *rt, char *err, size_t n)
{
    rt->can = fw_open_can(&rt->dev, rt->opt.can, rt->log_iface, err, n);
    return rt->can ? 0 : -1;
}

static int open_telemetry(runtime *rt)
{
    const fw_options *o = &rt->opt;
    if (!(rt->telemetry_file = fopen(o->telemetry, "w"))) {
        fprintf(stderr, "ankle-fw: --telemetry %s: %s\n", o->telemetry, strerror(errno));
        return -1;
    }
    char source[1200], drive[120];
    fw_drive_describe(&rt->dev, drive, sizeof drive);
    snprintf(source, sizeof source,
             "ankle-fw, configuration '%s' (%s), profile %s, %s, body mass %.1f kg", rt->dev.name,
             o->config ? o->config : "compiled-in default", o->profile, drive,
             (double)rt->dev.body_mass_kg);
    telemetry_header(rt->telemetry_file, source, "");
    return 0;
}

/* The configuration, the drive and their check, before any I/O. */
static int set_up_drive(runtime *rt, char *err, size_t n)
{
    const int rc = fw_options_config(&rt->opt, &rt->dev);
    if (rc != 0)
        return rc;
    rt->cfg = rt->dev.fw;
    fw_drive_init(&rt->drive, &rt->dev);
    if (!fw_config_check(&rt->cfg, rt->drive.base, err, n)) {
        fprintf(stderr, "ankle-fw: %s\n", err);
        return EXIT_USAGE;
    }
    return EXIT_OK;
}

/* Everything before the threads start; an exit status on failure, else 0. */
static int set_up(runtime *rt)
{
    const fw_options *o = &rt->opt;
    char err[700];
    int rc = set_up_drive(rt, err, sizeof err);
    if (rc != EXIT_OK)
        return rc;
    prof_profile prof;
    if (profile_load_any(o->profile, rt->cfg.ctl.safety.hw_torque_max_nm, &prof, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return EXIT_SETUP;
    }
    if (open_can(rt, err, sizeof err)) {
        fprintf(stderr, "ankle-fw: %s: %s\n", o->can, err);
        return EXIT_SETUP;
    }
    if (o->log && !(rt->log_file = fopen(o->log, "w"))) {
        fprintf(stderr, "ankle-fw: --log %s: %s\n", o->log, strerror(errno));
        can_close(rt->can);
        return EXIT_SETUP;
    }
    if (o->telemetry && open_telemetry(rt) != 0) {
        if (rt->log_file)
            fclose(rt->log_file);
        can_close(rt->can);
        return EXIT_SETUP;
    }
    rt->wall_offset_us = wall_offset_us();
    char drive[120];
    fw_drive_describe(&rt->dev, drive, sizeof drive);
    fprintf(stderr, "ankle-fw %s: configuration '%s', profile %s ('%s'), %s on %s, %.0f Hz\n",
            ankle_version, rt->dev.name, o->profile, prof.name, drive, o->can,
            (double)rt->cfg.rate_hz);
    frame_log_init(&rt->log, rt->can, rt_mono_us);
    fw_init(&rt->fw, &rt->cfg, rt->drive.base, &rt->log.port, &prof);
    pmb_init(&rt->mailbox);
    rt_loop_init(&rt->rt, &rt->fw, &rt->mailbox, rt->cfg.rate_hz, o->duration_s, o->activate);
    rt->rt.telemetry_on = rt->telemetry_file != NULL;
    return EXIT_OK;
}

/* Memory lock, CPU latency hold and the tick thread; 0 or an errno. */
static int start_tick(runtime *rt, pthread_t *th, int *dma_fd)
{
    char why[200];
    const bool locked = rt_lock_memory(why, sizeof why);
    if (!locked)
        fprintf(stderr, "ankle-fw: warning: %s; page faults may delay cycles\n", why);
    *dma_fd = rt_hold_cpu_dma_latency(why, sizeof why);
    if (*dma_fd < 0)
        fprintf(stderr, "ankle-fw: note: %s (CPU idle states not held)\n", why);
    bool fifo = false;
    int e = rt_thread_start(th, rt_loop_run, &rt->rt, true, rt->opt.cpu, &fifo);
    if (e != 0 && locked) {
        rt_unlock_memory(); /* the lock limit did not fit the thread: run unlocked */
        fprintf(stderr, "ankle-fw: warning: memory unlocked again (%s)\n", strerror(e));
        e = rt_thread_start(th, rt_loop_run, &rt->rt, true, rt->opt.cpu, &fifo);
    }
    if (e == 0 && !fifo)
        fprintf(stderr, "ankle-fw: warning: no SCHED_FIFO (no real-time rights); running with "
                        "normal scheduling, timing is not guaranteed\n");
    return e;
}

static void print_bringup_failure(const runtime *rt)
{
    const fw_counters *n = &rt->fw.n;
    char drive[120];
    fw_drive_describe(&rt->dev, drive, sizeof drive);
    fprintf(stderr,
            "ankle-fw: bring-up failed: no reply from the drive (%s) within %.1f s; heard %llu "
            "frames: %llu from the drive, %llu from the load cell (ID 0x%03X), %llu error frames, "
            "%llu others",
            drive, (double)rt->cfg.calibrate_timeout_s, (unsigned long long)n->frames_rx,
            (unsigned long long)n->driver_frames, (unsigned long long)n->loadcell_frames,
            (unsigned)rt->cfg.loadcell.can_id, (unsigned long long)n->error_frames,
            (unsigned long long)n->foreign_frames);
    if (n->foreign_frames)
        fprintf(stderr, " (last ID 0x%X)", n->last_foreign_id);
    char counters[400];
    fw_drive_counters(&rt->drive, &rt->dev, counters, sizeof counters);
    fprintf(stderr, "; the driver: %s\n", counters);
}

/* Error frames by class (hal/can_error.h) and what the socket counted. */
static void print_bus_counters(const runtime *rt)
{
    const fw_counters *n = &rt->fw.n;
    printf("ankle-fw: error frames %llu:", (unsigned long long)n->error_frames);
    for (int c = 0; c < CAN_EC_COUNT; c++)
        printf(" %s %llu%s", can_error_class_name((can_error_class)c),
               (unsigned long long)n->error_classes[c], c + 1 < CAN_EC_COUNT ? "," : "");
    can_stats st;
    can_get_stats(rt->can, &st);
    printf("; over the budget (%u per s) %llu times; socket: bus-off %llu, dropped %llu, tx "
           "queue full %llu, tx errors %llu\n",
           (unsigned)rt->cfg.bus_errors_per_s, (unsigned long long)n->bus_budget_faults,
           (unsigned long long)st.bus_off, (unsigned long long)st.rx_dropped,
           (unsigned long long)st.tx_full, (unsigned long long)st.tx_errors);
}

static void print_summary(const runtime *rt)
{
    const rt_stats *s = &rt->rt.stats;
    const fw_counters *n = &rt->fw.n;
    printf("ankle-fw: %llu cycles at %.0f Hz, final state %s, active profile '%s', profile swaps "
           "%llu, refused %llu\n",
           (unsigned long long)s->cycles, (double)rt->cfg.rate_hz, fw_mode_name(rt->fw.mode),
           fw_active_profile(&rt->fw)->name, (unsigned long long)n->profile_swaps,
           (unsigned long long)n->profile_rejects);
    printf("ankle-fw: faults seen:");
    print_faults(stdout, s->faults_seen, rt->fw.fw_faults);
    printf("%s\n", s->faults_seen || rt->fw.fw_faults ? "" : " none");
    printf("ankle-fw: wake latency p50 %llu us, p99 %llu us, p99.9 %llu us, max %llu us\n",
           (unsigned long long)rt_hist_quantile(s->wake.hist, s->cycles, 0.5),
           (unsigned long long)rt_hist_quantile(s->wake.hist, s->cycles, 0.99),
           (unsigned long long)rt_hist_quantile(s->wake.hist, s->cycles, 0.999),
           (unsigned long long)s->wake.max_us);
    printf("ankle-fw: cycle time (deadline to command sent) p50 %llu us, p99 %llu us, p99.9 %llu "
           "us, max %llu us; deadline misses %llu, overruns %llu\n",
           (unsigned long long)rt_hist_quantile(s->cycle_hist, s->cycles, 0.5),
           (unsigned long long)rt_hist_quantile(s->cycle_hist, s->cycles, 0.99),
           (unsigned long long)rt_hist_quantile(s->cycle_hist, s->cycles, 0.999),
           (unsigned long long)s->cycle_max_us, (unsigned long long)s->wake.misses,
           (unsigned long long)s->overruns);
    printf("ankle-fw: frames tx %llu rx %llu (drive %llu, load cell %llu, error %llu, foreign "
           "%llu), tx full %llu, tx failed %llu, log lost %llu, events lost %llu, telemetry lost "
           "%llu\n",
           (unsigned long long)n->frames_tx, (unsigned long long)n->frames_rx,
           (unsigned long long)n->driver_frames, (unsigned long long)n->loadcell_frames,
           (unsigned long long)n->error_frames, (unsigned long long)n->foreign_frames,
           (unsigned long long)n->tx_full, (unsigned long long)n->tx_failed,
           (unsigned long long)rt->log.lost, (unsigned long long)s->events_lost,
           (unsigned long long)s->telemetry_lost);
    char counters[400];
    fw_drive_counters(&rt->drive, &rt->dev, counters, sizeof counters);
    printf("ankle-fw: the driver: %s\n", counters);
    print_bus_counters(rt);
}

static int exit_status(const runtime *rt)
{
    if (rt->fw.fw_faults & FW_FAULT_BRINGUP)
        return EXIT_BRINGUP;
    return rt->rt.stats.faults_seen ? EXIT_FAULT : EXIT_OK;
}

static int finish(runtime *rt, int dma_fd)
{
    if (rt->fw.fw_faults & FW_FAULT_BRINGUP)
        print_bringup_failure(rt);
    print_summary(rt);
    int rc = exit_status(rt);
    if (rt->log_file && fclose(rt->log_file) != 0 && rc == EXIT_OK)
        rc = EXIT_SETUP;
    if (rt->telemetry_file && fclose(rt->telemetry_file) != 0 && rc == EXIT_OK)
        rc = EXIT_SETUP;
    if (fflush(stdout) != 0 && rc == EXIT_OK)
        rc = EXIT_SETUP;
    can_close(rt->can);
    if (dma_fd >= 0)
        close(dma_fd);
    return rc;
}

/* The firmware: set up, the threads, the service loop, the summary. */
static int run(runtime *rt, const sigset_t *sigs)
{
    const int src = set_up(rt);
    if (src != EXIT_OK)
        return src;
    install_handlers();
    char why[160];
    if (rt->opt.cpu >= 0 && rt_keep_off_cpu(rt->opt.cpu, why, sizeof why) != 0) {
        fprintf(stderr, "ankle-fw: %s\n", why);
        return EXIT_USAGE;
    }
    int e = loader_start(&rt->loader, rt->opt.profile, rt->cfg.ctl.safety.hw_torque_max_nm,
                         &rt->mailbox, &rt->rt.finished);
    pthread_t tick_thread;
    int dma_fd = -1;
    if (e == 0)
        e = start_tick(rt, &tick_thread, &dma_fd);
    if (e != 0) {
        fprintf(stderr, "ankle-fw: cannot start a thread: %s\n", strerror(e));
        return EXIT_SETUP;
    }
    pthread_sigmask(SIG_UNBLOCK, sigs, NULL); /* only this thread takes signals */
    service_until_done(rt);
    pthread_join(tick_thread, NULL);
    service_once(rt);
    return finish(rt, dma_fd);
}

int main(int argc, char **argv)
{
    sigset_t sigs;
    handled_signals(&sigs);
    pthread_sigmask(SIG_BLOCK, &sigs, NULL); /* before anything: no default action on SIGHUP */
    sigset_t stops;
    stop_signals(&stops);
    static runtime rt;
    the_runtime = &rt;
    const int prc = fw_options_parse(argc, argv, &rt.opt);
    if (prc != 0)
        return prc < 0 ? EXIT_OK : prc;
    switch (rt.opt.cmd) {
    case FW_CMD_CONFIG:
        return fw_config_command(&rt.opt);
    case FW_CMD_SELFCHECK:
        return fw_selfcheck_command(&rt.opt, &stops);
    case FW_CMD_ZERO:
        return fw_zero_command(&rt.opt, &stops);
    case FW_CMD_MONITOR:
        return fw_monitor_command(&rt.opt, &stops);
    case FW_CMD_LATENCY:
        return fw_latency_command(&rt.opt, &stops);
    case FW_CMD_RUN:
        break;
    }
    return run(&rt, &sigs);
}
