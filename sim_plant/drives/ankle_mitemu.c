/* SPDX-License-Identifier: Apache-2.0 */
/*
 * ankle-mitemu: the MIT-mode drive emulator (sim_plant/drives/mit_emulator.h)
 * as a process at the output of a test fixture (sim_plant/drives/fixture.h).
 */
#include <stdio.h>
#include <string.h>

#include "sim_plant/drives/fixture.h"
#include "sim_plant/drives/mit_emulator.h"

#define PROG "ankle-mitemu"

typedef struct {
    fixture_options fx;
    const char *model_name;
    double id;
} options;

static const char usage[] =
    "usage: " PROG " --can IFACE|unix:PATH [--model ak80-9] [--id 1] [--duration S]\n"
    "                    [--realtime] [--joint stiff|free] [--reversed] [--load N]\n"
    "  --model      the AK model whose ranges it encodes with (ak80-9 ...)\n"
    "  --id         its motor ID (1..255); it answers on the default reply ID 0\n" FIXTURE_USAGE;

#define OPT(f) CLI_FIELD(options, f)
static const cli_opt table[] = {
    {"--help", .kind = CLI_HELP},
    {"-h", .kind = CLI_HELP},
    {"--model", OPT(model_name)},
    {"--id", OPT(id), .lo = 1, .hi = MIT_MOTOR_ID_MAX, .whole = true,
     .why = "--id must be 1..255, got"},
    FIXTURE_CLI_ROWS(options, fx),
};
#define N_TABLE (sizeof table / sizeof table[0])

/* 0: go on; -1: help printed; otherwise the exit status. */
static int parse(int argc, char **argv, options *o)
{
    memset(o, 0, sizeof *o);
    fixture_options_default(&o->fx);
    o->model_name = "ak80-9";
    o->id = 1;
    static const fixture_cli cli = {PROG, usage, table, N_TABLE};
    return fixture_parse(&cli, argc, argv, o, &o->fx);
}

typedef struct {
    mit_emu_params prm;
    mit_emu_state st;
} mit_drive;

static int mit_receive(void *drive, const can_frame *in, uint64_t t_us, can_frame *out, int max)
{
    mit_drive *m = drive;
    return max > 0 && mit_emu_receive(&m->st, &m->prm, in, t_us, out) ? 1 : 0;
}

static float mit_step(void *drive, float angle_rad, float velocity_rad_s, float dt_s, uint64_t t_us)
{
    mit_drive *m = drive;
    return mit_emu_step(&m->st, &m->prm, angle_rad, velocity_rad_s, dt_s, t_us);
}

int main(int argc, char **argv)
{
    options o;
    const int prc = parse(argc, argv, &o);
    if (prc != 0)
        return prc < 0 ? 0 : prc;
    mit_model model;
    if (!mit_model_from_name(o.model_name, &model)) {
        fprintf(stderr, PROG ": unknown model '%s'\n", o.model_name);
        return 2;
    }
    static mit_drive m;
    mit_emu_default_params(&m.prm, model, (uint8_t)o.id);
    m.prm.encoder_sign = o.fx.reversed ? -1.0f : 1.0f;
    mit_emu_init(&m.st, &m.prm);
    const fixture_drive d = {.drive = &m,
                             .receive = mit_receive,
                             .step = mit_step,
                             .reflected_inertia_kgm2 = mit_emu_reflected_inertia(&m.prm),
                             .rx_ids = {{(uint32_t)o.id, false}},
                             .n_rx_ids = 1};
    fixture_stats st;
    if (fixture_run(PROG, &o.fx, &d, &st) != 0)
        return 1;
    printf(PROG ": %lu replies, %u commands, %u watchdog timeouts, %lu failed sends, "
                "%lu page faults while serving (%lu from disk)\n",
           st.frames_out, m.st.commands, m.st.timeouts, st.send_failures, st.page_faults,
           st.disk_faults);
    return fflush(stdout) == 0 ? 0 : 1;
}
