/* SPDX-License-Identifier: Apache-2.0 */
#include "sim_plant/drives/fixture.h"

#include <errno.h>
#include <math.h>
#include <sched.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include "hal/can_unix.h"
#include "hal/loadcell.h"
#include "sim_plant/rng/rng.h"

#define MAX_STEP_S           0.005f
#define MAX_ANSWERS          8
#define WALK_STRIDE_S        1.1
#define WALK_STANCE_FRACTION 0.62
#define WALK_PEAK_N          700.0
#define WALK_RIPPLE_N        50.0
#define WALK_RIPPLE_RAD_S    37.0
/* A strain-gauge amplifier's noise, +-1 N of a 2 kN cell: a live load cell
 * never repeats its reading for long (the supervisor's load_stuck check). */
#define LOAD_NOISE_N 1.0

/* The fixture at the drive's output: inertia (plus the rotor's), spring, damper. */
typedef struct {
    const char *name;
    double inertia_kgm2, stiffness_nm_per_rad, damping_nm_s_per_rad;
} joint_model;

static const joint_model joints[] = {
    {"stiff", 0.05, 2000.0, 20.0},
    {"free", 0.005, 0.0, 0.05},
};

static volatile sig_atomic_t stop_requested;

static void on_stop(int sig)
{
    (void)sig;
    stop_requested = 1;
}

static const joint_model *joint_named(const char *name)
{
    for (size_t i = 0; i < sizeof joints / sizeof joints[0]; i++)
        if (strcmp(joints[i].name, name) == 0)
            return &joints[i];
    return NULL;
}

void fixture_options_default(fixture_options *o)
{
    *o = (fixture_options){.joint = "stiff", .load_n = NAN};
}

int fixture_options_check(const char *prog, fixture_options *o)
{
    if (!o->can) {
        fprintf(stderr, "%s: --can is required\n", prog);
        return 2;
    }
    if (!joint_named(o->joint)) {
        fprintf(stderr, "%s: --joint stiff or free, got '%s'\n", prog, o->joint);
        return 2;
    }
    if (isnan(o->load_n) && strcmp(o->joint, "free") == 0)
        o->load_n = 0.0; /* a foot in the air carries no load */
    return 0;
}

int fixture_parse(const fixture_cli *cli, int argc, char **argv, void *opts, fixture_options *fx)
{
    const int asked = cli_help_version(argc, argv, cli->prog, cli->usage);
    if (asked >= 0)
        return asked == 0 ? -1 : asked;
    int at = 0;
    switch (cli_parse(cli->table, cli->n, argc, argv, opts, &at)) {
    case CLI_WANTS_HELP:
        fputs(cli->usage, stdout);
        return fflush(stdout) == 0 ? -1 : 1;
    case CLI_REFUSED: {
        const cli_opt *t = cli_find(cli->table, cli->n, argv[at]);
        fprintf(stderr, "%s: %s %s\n", cli->prog, t && t->why ? t->why : "unknown option",
                t && t->why && at + 1 < argc ? argv[at + 1] : argv[at]);
        return 2;
    }
    case CLI_PARSED:
        break;
    }
    return fixture_options_check(cli->prog, fx);
}

static uint64_t now_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000u + (uint64_t)ts.tv_nsec / 1000u;
}

static double walking_load_n(double t_s)
{
    const double st = WALK_STANCE_FRACTION * WALK_STRIDE_S, u = fmod(t_s, WALK_STRIDE_S);
    if (u >= st)
        return 0.0;
    return WALK_PEAK_N * sin(M_PI * u / st) + WALK_RIPPLE_N * sin(u * WALK_RIPPLE_RAD_S);
}

typedef struct {
    const fixture_options *o;
    const fixture_drive *d;
    const joint_model *joint;
    can_port *port;
    loadcell_config lc;
    double inertia_kgm2, angle_rad, velocity_rad_s;
    uint64_t t0, last, last_rx, next_load;
    uint64_t rng; /* xorshift64*: the load cell's noise */
    fixture_stats *st;
    uint64_t *arrivals; /* --arrival-grid-us: when each answered frame arrived */
} fixture;

static void send_frames(fixture *f, const can_frame *out, int n)
{
    for (int i = 0; i < n; i++) {
        if (can_send(f->port, &out[i]) == CAN_OK)
            f->st->frames_out++;
        else
            f->st->send_failures++;
    }
}

/* The actuator and the fixture up to tn. */
static void step(fixture *f, uint64_t tn)
{
    const float dt = fminf((float)(tn - f->last) * 1e-6f, MAX_STEP_S);
    f->last = tn;
    const double tau =
        f->d->step(f->d->drive, (float)f->angle_rad, (float)f->velocity_rad_s, dt, tn);
    const joint_model *j = f->joint;
    f->velocity_rad_s += (double)dt *
                         (tau - j->stiffness_nm_per_rad * f->angle_rad -
                          j->damping_nm_s_per_rad * f->velocity_rad_s) /
                         f->inertia_kgm2;
    f->angle_rad += (double)dt * f->velocity_rad_s;
}

static double load_noise_n(fixture *f)
{
    return LOAD_NOISE_N * rng_symmetric(&f->rng);
}

static void send_load(fixture *f, uint64_t tn)
{
    if (tn < f->next_load)
        return;
    const double t_s = (double)(tn - f->t0) * 1e-6;
    const double load =
        (isnan(f->o->load_n) ? walking_load_n(t_s) : f->o->load_n) + load_noise_n(f);
    can_frame lf;
    loadcell_encode(&f->lc, (float)load, tn, &lf);
    if (can_send(f->port, &lf) == CAN_OK)
        f->st->load_frames++;
    else
        f->st->send_failures++;
    f->next_load += FIXTURE_LOAD_PERIOD_US;
    if (f->next_load < tn)
        f->next_load = tn + FIXTURE_LOAD_PERIOD_US;
}

static bool finished(const fixture *f, uint64_t t)
{
    if (stop_requested)
        return true;
    if (f->o->duration_s > 0 && (double)(t - f->t0) * 1e-6 >= f->o->duration_s)
        return true;
    return f->last_rx && t - f->last_rx > FIXTURE_IDLE_EXIT_US;
}

static void serve(fixture *f)
{
    for (uint64_t t = now_us(); !finished(f, t); t = now_us()) {
        const int wait_us = f->next_load > t ? (int)(f->next_load - t) : 0;
        can_frame in, out[MAX_ANSWERS];
        const bool got = can_recv(f->port, &in, wait_us) == CAN_OK;
        const uint64_t tn = now_us();
        step(f, tn);
        if (got) {
            f->st->frames_in++;
            f->last_rx = tn;
            const int n = f->d->receive(f->d->drive, &in, tn, out, MAX_ANSWERS);
            if (n > 0 && f->arrivals && f->st->arrivals < FIXTURE_MAX_ARRIVALS)
                f->arrivals[f->st->arrivals++] = tn; /* its own clock: an external measurement */
            send_frames(f, out, n);
        }
        if (f->d->poll)
            send_frames(f, out, f->d->poll(f->d->drive, tn, out, MAX_ANSWERS));
        send_load(f, tn);
    }
}

static int compare_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The grid's origin: the residuals (arrival mod period) form one cluster on
 * the circle; it starts after the largest empty arc. sorted: n residuals. */
static double grid_origin(const double *sorted, unsigned long n, double period_us)
{
    double gap = sorted[0] + period_us - sorted[n - 1], origin = sorted[0];
    for (unsigned long i = 1; i < n; i++)
        if (sorted[i] - sorted[i - 1] > gap) {
            gap = sorted[i] - sorted[i - 1];
            origin = sorted[i];
        }
    return origin;
}

/* Each arrival's lateness after the earliest on the grid (a lateness beyond
 * one period cannot be told from the next slot's and counts from there). */
static void time_arrivals(fixture *f, double period_us)
{
    const unsigned long n = f->st->arrivals;
    double *late = n ? malloc(n * sizeof *late) : NULL;
    if (!late)
        return;
    for (unsigned long i = 0; i < n; i++)
        late[i] = fmod((double)(f->arrivals[i] - f->arrivals[0]), period_us);
    qsort(late, n, sizeof *late, compare_double);
    const double origin = grid_origin(late, n, period_us);
    for (unsigned long i = 0; i < n; i++)
        late[i] = fmod(late[i] - origin + period_us, period_us);
    qsort(late, n, sizeof *late, compare_double);
    fixture_stats *st = f->st;
    st->arrival_p50_us = late[(unsigned long)(0.5 * (double)(n - 1))];
    st->arrival_p99_us = late[(unsigned long)(0.99 * (double)(n - 1))];
    st->arrival_p999_us = late[(unsigned long)(0.999 * (double)(n - 1))];
    st->arrival_max_us = late[n - 1];
    free(late);
}

static can_port *open_port(const fixture_options *o, const fixture_drive *d, char *err, size_t n)
{
    if (strncmp(o->can, "unix:", 5) == 0)
        return can_unix_open(o->can + 5, 1, err, n);
    return can_socketcan_open(o->can, d->rx_ids, (size_t)d->n_rx_ids, err, n);
}

/* Code and data mapped and resident before the first frame: a page touched
 * for the first time while serving is a fault, and one that waits for the
 * disk or for memory to be reclaimed holds the drive's reply back
 * (milliseconds in a VM whose clock runs on while it waits). Later
 * allocations are not locked, so a small lock limit cannot make them fail. */
static void go_realtime(const char *prog)
{
    const struct sched_param sp = {.sched_priority = FIXTURE_FIFO_PRIORITY};
    if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0)
        fprintf(stderr, "%s: warning: no SCHED_FIFO: %s\n", prog, strerror(errno));
    if (mlockall(MCL_CURRENT) != 0)
        fprintf(stderr,
                "%s: warning: memory not locked: %s (the limit: ulimit -l, or a unit's "
                "LimitMEMLOCK=)\n",
                prog, strerror(errno));
}

/* The page faults so far: all of them, and those that read from disk. */
static void page_faults(long *all, long *disk)
{
    struct rusage ru;
    if (getrusage(RUSAGE_SELF, &ru) != 0)
        memset(&ru, 0, sizeof ru);
    *all = ru.ru_minflt + ru.ru_majflt;
    *disk = ru.ru_majflt;
}

/* Every page of p written once now, so that none is first met while serving
 * (volatile: a store the compiler may not drop as unread). */
static void touch_pages(void *p, size_t bytes)
{
    volatile unsigned char *b = p;
    const long page = sysconf(_SC_PAGESIZE);
    for (size_t i = 0; i<bytes; i += page> 0 ? (size_t)page : 4096)
        b[i] = 0;
}

static void catch_stop_signals(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_stop;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
}

int fixture_run(const char *prog, const fixture_options *o, const fixture_drive *d,
                fixture_stats *st)
{
    memset(st, 0, sizeof *st);
    if (o->realtime)
        go_realtime(prog);
    catch_stop_signals();
    char err[300];
    static fixture f;
    memset(&f, 0, sizeof f);
    f.port = open_port(o, d, err, sizeof err);
    if (!f.port) {
        fprintf(stderr, "%s: %s: %s\n", prog, o->can, err);
        return 1;
    }
    f.o = o;
    f.d = d;
    f.st = st;
    f.joint = joint_named(o->joint);
    f.inertia_kgm2 = f.joint->inertia_kgm2 + d->reflected_inertia_kgm2;
    loadcell_default(&f.lc);
    f.angle_rad = o->angle_deg * M_PI / 180.0;
    f.t0 = f.last = f.next_load = now_us();
    f.rng = rng_seed(0);
    if (o->arrival_grid_us > 0)
        f.arrivals = malloc(FIXTURE_MAX_ARRIVALS * sizeof *f.arrivals);
    touch_pages(f.arrivals, f.arrivals ? FIXTURE_MAX_ARRIVALS * sizeof *f.arrivals : 0);
    long all0, disk0, all1, disk1;
    page_faults(&all0, &disk0);
    serve(&f);
    page_faults(&all1, &disk1);
    st->page_faults = (unsigned long)(all1 - all0);
    st->disk_faults = (unsigned long)(disk1 - disk0);
    can_close(f.port);
    if (f.arrivals) {
        time_arrivals(&f, o->arrival_grid_us);
        printf("%s: %lu answered frames on a %.0f us grid, later than the earliest by p50 %.0f "
               "us, p99 %.0f us, p99.9 %.0f us, max %.0f us\n",
               prog, st->arrivals, o->arrival_grid_us, st->arrival_p50_us, st->arrival_p99_us,
               st->arrival_p999_us, st->arrival_max_us);
        free(f.arrivals);
    }
    return 0;
}
