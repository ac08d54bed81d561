/* SPDX-License-Identifier: Apache-2.0 */
/*
 * ankle-mitemu: the MIT drive emulator as a process, in real time, on a CAN
 * interface (vcan0 in the VM) or a unix: link to ankle-fw. The joint is a
 * one-degree-of-freedom test fixture: stiff (a spring and a damper, the
 * default: a foot held in a jig) or free (a foot hanging in the air, what
 * the self-check's direction test needs); --reversed makes the encoder count
 * the other way from the torque (a polarity mismatch: a PD law on it would
 * be positive feedback, what the self-check's direction item catches). A
 * load-cell node sends a walking-like load at a 1.1 s stride every 1 ms, or
 * a constant one (--load N). Exits after --duration seconds, or 2 s after
 * the last frame it received.
 */
#include <errno.h>
#include <math.h>
#include <sched.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "firmware/host/cli_opt.h"
#include "hal/can_socketcan.h"
#include "hal/can_unix.h"
#include "hal/loadcell.h"
#include "sim_plant/drives/mit_emulator.h"

#define MIT_EMU_FIFO_PRIORITY 70
#define LOAD_PERIOD_US        1000u
#define IDLE_EXIT_US          2000000u
#define MAX_STEP_S            0.005f
#define WALK_STRIDE_S         1.1
#define WALK_STANCE_FRACTION  0.62
#define WALK_PEAK_N           700.0

/* The fixture at the drive's output: inertia (plus the rotor's), spring, damper. */
typedef struct {
    double inertia_kgm2, stiffness_nm_per_rad, damping_nm_s_per_rad;
} joint_model;

static const joint_model stiff_joint = {0.05, 2000.0, 20.0};
static const joint_model free_joint = {0.005, 0.0, 0.05};

typedef struct {
    const char *can, *model_name, *joint;
    double id, duration_s, load_n; /* load_n NaN: walking */
    bool realtime, reversed;
} options;

static const char usage[] =
    "usage: ankle-mitemu --can IFACE|unix:PATH [--model ak80-9] [--id 1] [--duration S]\n"
    "                    [--realtime] [--joint stiff|free] [--reversed] [--load N]\n"
    "  --realtime   SCHED_FIFO priority 70 (below ankle-fw's 80), as a drive's own\n"
    "               controller would answer: tests on a busy machine\n"
    "  --joint      stiff: a foot held in a jig (default); free: a foot in the air\n"
    "  --reversed   the encoder counts the other way from the torque (polarity mismatch)\n"
    "  --load N     a constant load-cell reading instead of the walking-like one\n"
    "               (a free joint reads 0 N unless --load is given)\n";

#define OPT(f) CLI_FIELD(options, f)
static const cli_opt table[] = {
    {"--help", .kind = CLI_HELP},
    {"-h", .kind = CLI_HELP},
    {"--can", OPT(can)},
    {"--model", OPT(model_name)},
    {"--joint", OPT(joint)},
    {"--id", OPT(id), .lo = 1, .hi = 0x7FF, .whole = true, .why = "--id must be 1..2047, got"},
    {"--duration", OPT(duration_s), .lo = 0, .hi = 1e7, .why = "--duration needs seconds, got"},
    {"--load", OPT(load_n), .lo = -1e5, .hi = 1e5, .why = "--load needs newtons, got"},
    {"--realtime", OPT(realtime)},
    {"--reversed", OPT(reversed)},
};
#define N_TABLE (sizeof table / sizeof table[0])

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
    return WALK_PEAK_N * sin(M_PI * u / st) + 50.0 * sin(u * 37.0);
}

/* 0: go on; otherwise the exit status. */
static int parse(int argc, char **argv, options *o)
{
    *o = (options){.model_name = "ak80-9", .joint = "stiff", .id = 1, .load_n = NAN};
    int at = 0;
    switch (cli_parse(table, N_TABLE, argc, argv, o, &at)) {
    case CLI_WANTS_HELP:
        fputs(usage, stdout);
        return fflush(stdout) == 0 ? -1 : 1;
    case CLI_REFUSED: {
        const cli_opt *t = cli_find(table, N_TABLE, argv[at]);
        fprintf(stderr, "ankle-mitemu: %s %s\n", t && t->why ? t->why : "unknown option",
                t && t->why && at + 1 < argc ? argv[at + 1] : argv[at]);
        return 2;
    }
    case CLI_PARSED:
        break;
    }
    if (!o->can) {
        fprintf(stderr, "ankle-mitemu: --can is required\n");
        return 2;
    }
    if (strcmp(o->joint, "stiff") != 0 && strcmp(o->joint, "free") != 0) {
        fprintf(stderr, "ankle-mitemu: --joint stiff or free, got '%s'\n", o->joint);
        return 2;
    }
    if (isnan(o->load_n) && strcmp(o->joint, "free") == 0)
        o->load_n = 0.0; /* a foot in the air carries no load */
    return 0;
}

static can_port *open_port(const options *o, char *err, size_t n)
{
    if (strncmp(o->can, "unix:", 5) == 0)
        return can_unix_open(o->can + 5, 1, err, n);
    const can_socketcan_id ids[] = {{(uint32_t)o->id, false}};
    return can_socketcan_open(o->can, ids, 1, err, n);
}

static void go_realtime(void)
{
    const struct sched_param sp = {.sched_priority = MIT_EMU_FIFO_PRIORITY};
    if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0)
        fprintf(stderr, "ankle-mitemu: warning: no SCHED_FIFO: %s\n", strerror(errno));
}

typedef struct {
    mit_emu_params prm;
    mit_emu_state st;
    loadcell_config lc;
    joint_model joint;
    double inertia, angle, vel;
    uint64_t t0, last, next_load, last_rx;
    unsigned long replies;
} emulator;

static void emulator_init(emulator *e, const options *o, mit_model model)
{
    memset(e, 0, sizeof *e);
    mit_emu_default_params(&e->prm, model, (uint8_t)o->id);
    mit_emu_init(&e->st, &e->prm);
    loadcell_default(&e->lc);
    e->joint = strcmp(o->joint, "free") == 0 ? free_joint : stiff_joint;
    e->inertia = e->joint.inertia_kgm2 + (double)mit_emu_reflected_inertia(&e->prm);
    e->prm.encoder_sign = o->reversed ? -1.0f : 1.0f;
    e->t0 = e->last = e->next_load = now_us();
}

/* The actuator and the fixture up to tn; the drive answers a frame that came. */
static void step(emulator *e, can_port *p, const can_frame *in, bool got, uint64_t tn)
{
    const float dt = fminf((float)(tn - e->last) * 1e-6f, MAX_STEP_S);
    e->last = tn;
    const float tau = mit_emu_step(&e->st, &e->prm, (float)e->angle, (float)e->vel, dt, tn);
    const joint_model *j = &e->joint;
    e->vel +=
        (double)dt *
        ((double)tau - j->stiffness_nm_per_rad * e->angle - j->damping_nm_s_per_rad * e->vel) /
        e->inertia;
    e->angle += (double)dt * e->vel;
    can_frame reply;
    if (got && mit_emu_receive(&e->st, &e->prm, in, tn, &reply)) {
        e->last_rx = tn;
        if (can_send(p, &reply) == CAN_OK)
            e->replies++;
    }
}

static void send_load(emulator *e, can_port *p, const options *o, uint64_t tn)
{
    if (tn < e->next_load)
        return;
    const double load = isnan(o->load_n) ? walking_load_n((double)(tn - e->t0) * 1e-6) : o->load_n;
    can_frame lf;
    loadcell_encode(&e->lc, (float)load, tn, &lf);
    can_send(p, &lf);
    e->next_load += LOAD_PERIOD_US;
    if (e->next_load < tn)
        e->next_load = tn + LOAD_PERIOD_US;
}

static void run(emulator *e, can_port *p, const options *o)
{
    for (;;) {
        const uint64_t t = now_us();
        if (o->duration_s > 0 && (double)(t - e->t0) * 1e-6 >= o->duration_s)
            break;
        if (e->last_rx && t - e->last_rx > IDLE_EXIT_US)
            break;
        const int wait = e->next_load > t ? (int)(e->next_load - t) : 0;
        can_frame in;
        const bool got = can_recv(p, &in, wait) == CAN_OK;
        const uint64_t tn = now_us();
        step(e, p, &in, got, tn);
        send_load(e, p, o, tn);
    }
}

int main(int argc, char **argv)
{
    options o;
    const int prc = parse(argc, argv, &o);
    if (prc != 0)
        return prc < 0 ? 0 : prc;
    mit_model model;
    if (!mit_model_from_name(o.model_name, &model)) {
        fprintf(stderr, "ankle-mitemu: unknown model '%s'\n", o.model_name);
        return 2;
    }
    if (o.realtime)
        go_realtime();
    char err[300];
    can_port *p = open_port(&o, err, sizeof err);
    if (!p) {
        fprintf(stderr, "ankle-mitemu: %s: %s\n", o.can, err);
        return 1;
    }
    static emulator e;
    emulator_init(&e, &o, model);
    run(&e, p, &o);
    printf("ankle-mitemu: %lu replies, %u commands, %u watchdog timeouts\n", e.replies,
           e.st.commands, e.st.timeouts);
    can_close(p);
    return fflush(stdout) == 0 ? 0 : 1;
}
