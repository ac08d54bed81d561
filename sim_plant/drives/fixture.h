/* SPDX-License-Identifier: Apache-2.0 */
/*
 * A drive emulator as a process (ankle-mitemu, ankle-cia402emu): the drive
 * on a CAN interface (vcan0, can1 in the VM) or a unix: link to ankle-fw, in
 * real time, at the output of a one-degree-of-freedom test fixture, with a
 * load-cell node beside it.
 *
 * The fixture is stiff (a spring and a damper: a foot held in a jig, the
 * default) or free (a foot hanging in the air, what the self-check's
 * direction test needs). --reversed makes the drive's encoder count against
 * its torque (a polarity fault: any feedback on it is positive, what the
 * self-check's direction item catches). The load cell sends every 1 ms a
 * walking-like load at a 1.1 s stride, or a constant one (--load N; a free
 * fixture reads 0 N unless --load is given), both with +-1 N of noise.
 *
 * The process exits after --duration seconds, or 2 s after the last frame it
 * received once one came; SIGINT and SIGTERM end it the same way.
 */
#ifndef SIM_PLANT_DRIVES_FIXTURE_H
#define SIM_PLANT_DRIVES_FIXTURE_H

#include <stdbool.h>
#include <stdint.h>

#include "firmware/host/cli_opt.h"
#include "hal/can.h"
#include "hal/can_socketcan.h"

#define FIXTURE_FIFO_PRIORITY  70 /* below ankle-fw's 80, as a drive's own controller */
#define FIXTURE_LOAD_PERIOD_US 1000u
#define FIXTURE_IDLE_EXIT_US   2000000u
#define FIXTURE_MAX_RX_IDS     8

typedef struct {
    const char *can, *joint;
    double duration_s, load_n; /* load_n NaN: walking-like */
    double angle_deg;          /* the joint's angle at the start (a free joint stays there) */
    double arrival_grid_us;    /* > 0: time the host's cycles (below) */
    bool realtime, reversed;
} fixture_options;

/* The rows of the options every emulator takes, for a program whose options
 * structure S holds a fixture_options member m. */
#define FIXTURE_CLI_ROWS(S, m)                                                                     \
    {"--can", CLI_FIELD(S, m.can)}, {"--joint", CLI_FIELD(S, m.joint)},                            \
        {"--duration", CLI_FIELD(S, m.duration_s), .lo = 0, .hi = 1e7,                             \
         .why = "--duration needs seconds, got"},                                                  \
        {"--load", CLI_FIELD(S, m.load_n), .lo = -1e5, .hi = 1e5,                                  \
         .why = "--load needs newtons, got"},                                                      \
        {"--arrival-grid-us", CLI_FIELD(S, m.arrival_grid_us), .lo = 100, .hi = 1e5,               \
         .why = "--arrival-grid-us needs the host's period in us, got"},                           \
        {"--angle", CLI_FIELD(S, m.angle_deg), .lo = -60, .hi = 60,                                \
         .why = "--angle needs degrees in [-60, 60], got"},                                        \
        {"--realtime", CLI_FIELD(S, m.realtime)},                                                  \
    {                                                                                              \
        "--reversed", CLI_FIELD(S, m.reversed)                                                     \
    }

#define FIXTURE_USAGE                                                                              \
    "  --can        a CAN interface (vcan0, can1) or unix:PATH (the other end of\n"                \
    "               ankle-fw --can unix:PATH)\n"                                                   \
    "  --duration   stop after S seconds (otherwise 2 s after the last frame received)\n"          \
    "  --realtime   SCHED_FIFO priority 70 (below ankle-fw's 80) and the program's\n"              \
    "               memory locked, as a drive's own controller would answer:\n"                    \
    "               tests on a busy machine\n"                                                     \
    "  --joint      stiff: a foot held in a jig (default); free: a foot in the air\n"              \
    "  --reversed   the encoder counts against the torque (a polarity fault)\n"                    \
    "  --angle DEG  the joint's angle at the start (default 0)\n"                                  \
    "  --arrival-grid-us P  an external measurement of the host's timing: the\n"                   \
    "               arrival of each frame it answers, against a grid of period P us,\n"            \
    "               printed as quantiles at the end\n"                                             \
    "  --load N     a constant load-cell reading instead of the walking-like one\n"                \
    "               (a free joint reads 0 N unless --load is given)\n"                             \
    "Exit status: 0 ended (--duration, or 2 s after the last frame), 1 a CAN or set-up error,\n"   \
    "2 usage.\n"

void fixture_options_default(fixture_options *o);

/* A program's command line: its name, usage text and option rows. */
typedef struct {
    const char *prog, *usage;
    const cli_opt *table;
    size_t n;
} fixture_cli;

/* argv by cli's rows into opts (its defaults already set; fx is its
 * fixture_options member), then fixture_options_check: 0 to go on, -1 when
 * the usage was printed, otherwise the exit status (the reason on stderr). */
int fixture_parse(const fixture_cli *cli, int argc, char **argv, void *opts, fixture_options *fx);

/* After the parse: --can given, --joint a known name, the free joint's load.
 * 0, or 2 with the reason on stderr under prog's name. */
int fixture_options_check(const char *prog, fixture_options *o);

/* The drive at the fixture's output. */
typedef struct {
    void *drive;
    /* A frame from the bus: the number of answers written to out (at most max). */
    int (*receive)(void *drive, const can_frame *in, uint64_t t_us, can_frame *out, int max);
    /* Time passes (heartbeats, supervision): frames to send; NULL if none. */
    int (*poll)(void *drive, uint64_t t_us, can_frame *out, int max);
    /* The actuator over dt_s with the joint's true state: the joint torque, N*m. */
    float (*step)(void *drive, float angle_rad, float velocity_rad_s, float dt_s, uint64_t t_us);
    double reflected_inertia_kgm2;
    can_socketcan_id rx_ids[FIXTURE_MAX_RX_IDS]; /* what it listens to on SocketCAN */
    int n_rx_ids;
} fixture_drive;

#define FIXTURE_MAX_ARRIVALS 2000000

typedef struct {
    unsigned long frames_in, frames_out, send_failures, load_frames;
    unsigned long arrivals;    /* answered frames timed (--arrival-grid-us) */
    unsigned long page_faults; /* while serving (getrusage: minor and major) */
    unsigned long disk_faults; /* of them, those that read from disk */
    double arrival_p50_us, arrival_p99_us, arrival_p999_us, arrival_max_us;
} fixture_stats;

/* Run until the end (see above). 0, or 1 with the reason on stderr. */
int fixture_run(const char *prog, const fixture_options *o, const fixture_drive *d,
                fixture_stats *st);

#endif
