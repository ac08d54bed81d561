/* SPDX-License-Identifier: Apache-2.0 */
/*
 * ankle-cia402emu: the CiA 402 drive emulator (sim_plant/drives/
 * cia402_emulator.h: NMT, the 0x6060 SDO, SYNC-driven PDOs, heartbeats both
 * ways, EMCY) as a process at the output of a test fixture
 * (sim_plant/drives/fixture.h). Its defaults are an EPOS4-class drive, the
 * one firmware/linux/device-epos4.yaml describes.
 */
#include <stdio.h>
#include <string.h>

#include "sim_plant/drives/cia402_emulator.h"
#include "sim_plant/drives/fixture.h"

#define PROG "ankle-cia402emu"

typedef struct {
    fixture_options fx;
    double node, host_node, emcy_after_s;
} options;

static const char usage[] =
    "usage: " PROG " --can IFACE|unix:PATH [--node 1] [--host-node 127] [--duration S]\n"
    "                       [--realtime] [--joint stiff|free] [--reversed] [--load N]\n"
    "                       [--emcy-after S]\n"
    "  --node        its node ID (1..127)\n"
    "  --host-node   the node whose heartbeat it consumes (ankle-fw's, 127)\n"
    "  --emcy-after  raise a generic EMCY (0x1000) and fault S seconds after start\n" FIXTURE_USAGE;

#define OPT(f) CLI_FIELD(options, f)
static const cli_opt table[] = {
    {"--help", .kind = CLI_HELP},
    {"-h", .kind = CLI_HELP},
    {"--node", OPT(node), .lo = 1, .hi = CIA402_NODE_MAX, .whole = true,
     .why = "--node must be 1..127, got"},
    {"--host-node", OPT(host_node), .lo = 1, .hi = CIA402_NODE_MAX, .whole = true,
     .why = "--host-node must be 1..127, got"},
    {"--emcy-after", OPT(emcy_after_s), .lo = 0, .hi = 1e7,
     .why = "--emcy-after needs seconds, got"},
    FIXTURE_CLI_ROWS(options, fx),
};
#define N_TABLE (sizeof table / sizeof table[0])

/* 0: go on; -1: help printed; otherwise the exit status. */
static int parse(int argc, char **argv, options *o)
{
    memset(o, 0, sizeof *o);
    fixture_options_default(&o->fx);
    o->node = 1;
    o->host_node = CIA402_NODE_MAX;
    static const fixture_cli cli = {PROG, usage, table, N_TABLE};
    return fixture_parse(&cli, argc, argv, o, &o->fx);
}

typedef struct {
    cia402_emu_params prm;
    cia402_emu_state st;
    uint64_t t_emcy_us; /* 0: none injected */
    uint64_t t_start_us;
} c4_drive;

static int c4_receive(void *drive, const can_frame *in, uint64_t t_us, can_frame *out, int max)
{
    c4_drive *c = drive;
    return cia402_emu_receive(&c->st, &c->prm, in, t_us, out, max);
}

static int c4_poll(void *drive, uint64_t t_us, can_frame *out, int max)
{
    c4_drive *c = drive;
    if (!c->t_start_us)
        c->t_start_us = t_us;
    if (c->t_emcy_us && t_us - c->t_start_us >= c->t_emcy_us) {
        c->st.forced_emcy = CIA402_EMCY_GENERIC;
        c->t_emcy_us = 0;
    }
    return cia402_emu_poll(&c->st, &c->prm, t_us, out, max);
}

static float c4_step(void *drive, float angle_rad, float velocity_rad_s, float dt_s, uint64_t t_us)
{
    (void)t_us;
    c4_drive *c = drive;
    return cia402_emu_step(&c->st, &c->prm, angle_rad, velocity_rad_s, dt_s);
}

/* What the drive listens to: NMT, SYNC, its RPDO1 and SDO requests, the host's heartbeat. */
static void listen_ids(fixture_drive *d, const cia402_config *cfg)
{
    const uint32_t ids[] = {CIA402_COB_NMT, CIA402_COB_SYNC, CIA402_COB_RPDO1 + cfg->node,
                            CIA402_COB_SDO_RX + cfg->node, CIA402_COB_HEARTBEAT + cfg->host_node};
    d->n_rx_ids = (int)(sizeof ids / sizeof ids[0]);
    for (int i = 0; i < d->n_rx_ids; i++)
        d->rx_ids[i] = (can_socketcan_id){ids[i], false};
}

int main(int argc, char **argv)
{
    options o;
    const int prc = parse(argc, argv, &o);
    if (prc != 0)
        return prc < 0 ? 0 : prc;
    static c4_drive c;
    cia402_emu_default_params(&c.prm, (uint8_t)o.node);
    c.prm.cfg.host_node = (uint8_t)o.host_node;
    c.prm.encoder_sign = o.fx.reversed ? -1.0f : 1.0f;
    c.t_emcy_us = (uint64_t)(o.emcy_after_s * 1e6);
    cia402_emu_init(&c.st, &c.prm);
    fixture_drive d = {.drive = &c,
                       .receive = c4_receive,
                       .poll = c4_poll,
                       .step = c4_step,
                       .reflected_inertia_kgm2 = cia402_emu_reflected_inertia(&c.prm)};
    listen_ids(&d, &c.prm.cfg);
    fixture_stats st;
    if (fixture_run(PROG, &o.fx, &d, &st) != 0)
        return 1;
    printf(PROG ": %lu frames in, %lu out, %u SYNCs, %u EMCYs, %lu failed sends, "
                "%lu page faults while serving (%lu from disk)\n",
           st.frames_in, st.frames_out, c.st.syncs, c.st.emcys, st.send_failures, st.page_faults,
           st.disk_faults);
    return fflush(stdout) == 0 ? 0 : 1;
}
