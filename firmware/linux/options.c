/* SPDX-License-Identifier: Apache-2.0 */
#include "firmware/linux/options.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "firmware/host/cli_opt.h"
#include "firmware/host/output.h"
#include "firmware/host/version.h"

static const char usage[] =
    "usage: ankle-fw [run] --profile FILE [--config FILE] [--can IFACE] [--activate]\n"
    "                [--duration S] [--log FILE] [--telemetry FILE] [--cpu N] [overrides]\n"
    "       ankle-fw selfcheck [--config FILE] [--can IFACE] [--tare]\n"
    "       ankle-fw zero [--config FILE] [--can IFACE]\n"
    "       ankle-fw monitor [--config FILE] [--can IFACE] [--duration S]\n"
    "       ankle-fw latency [--config FILE] [--rate HZ] [--duration S] [--histogram FILE]\n"
    "                [--cpu N]\n"
    "       ankle-fw config default | check FILE | sign FILE | show FILE\n"
    "  run: the firmware. --config FILE: the device configuration (YAML, signed;\n"
    "       firmware/linux/device.yaml is the default, installed as\n"
    "       /etc/ankle-ctl/device.yaml); without it, the compiled-in default.\n"
    "  --can IFACE       SocketCAN interface (can0), or unix:PATH for a local datagram\n"
    "                    link to ankle-mitemu (development, benchmarks)\n"
    "  --profile FILE    YAML profile (signed) or its binary form\n"
    "  --activate        go ACTIVE after calibration (otherwise STANDBY: damping)\n"
    "  --duration S      stop after S seconds (otherwise at SIGINT/SIGTERM)\n"
    "  --log FILE        candump -L log of every frame sent and received\n"
    "  --telemetry FILE  CSV of every cycle (the columns of ankle-sil --out log.csv)\n"
    "  --cpu N           the tick (latency: the measuring thread) alone on CPU N, every\n"
    "                    other thread of ankle-fw on the other CPUs (isolcpus=N on a board)\n"
    "  overrides of the configuration for this run: --driver mit|cia402, --model NAME,\n"
    "  --id ID, --reply-id ID, --ranges v=22.5,t=18, --ratio R, --direction 1|-1,\n"
    "  --rate HZ (500..2000), --loadcell-id ID, --loadcell-scale N_PER_COUNT\n"
    "  selfcheck: the drive answers, the encoder moves the right way under a small\n"
    "  test torque, the load cell reads near zero unloaded (--tare: take its offset),\n"
    "  temperature and bus counters; one line per item, exit 0 only if all pass.\n"
    "  zero: the present pose becomes the joint's zero (MIT: the drive's zero command;\n"
    "  CiA 402: transmission.zero_deg in --config FILE). monitor: angle, velocity,\n"
    "  load, torque and temperature ten times a second, the joint passive.\n"
    "  latency: the wake-up latency at the loop rate as cyclictest measures it, and\n"
    "  whether the configuration's late-cycle limit covers it.\n"
    "SIGHUP reloads the profile in a background thread (applied at the next heel\n"
    "strike or outside ACTIVE; a file that fails any check is refused and the active\n"
    "profile stays). SIGINT/SIGTERM: damping for 100 ms, the drive's exit command, exit.\n"
    "SIGUSR1: clear a latched FAULT (only when no cause is present; logged).\n"
    "Exit status: 0 clean, 1 set-up error, 2 usage or configuration error, 3 a fault\n"
    "latched during the run, 4 the drive did not come up, 5 a check failed (a self-check\n"
    "item, zero not at 0, a latency beyond the configuration's limits).\n";

#define OPT(f) CLI_FIELD(fw_options, f)
static const cli_opt options[] = {
    {"--help", .kind = CLI_HELP},
    {"-h", .kind = CLI_HELP},
    {"--version", .kind = CLI_HELP},
    {"--config", OPT(config)},
    {"--can", OPT(can)},
    {"--profile", OPT(profile)},
    {"--log", OPT(log)},
    {"--telemetry", OPT(telemetry)},
    {"--histogram", OPT(histogram)},
    {"--activate", OPT(activate)},
    {"--tare", OPT(tare)},
    {"--driver", OPT(driver)},
    {"--model", OPT(model)},
    {"--ranges", OPT(ranges)},
    {"--duration", OPT(duration_s), .lo = 0.001, .hi = 1e7,
     .why = "--duration needs seconds in [0.001, 1e7], got"},
    {"--rate", OPT(rate_hz), .lo = 500, .hi = 2000, .why = "--rate needs 500..2000 Hz, got"},
    {"--ratio", OPT(ratio), .lo = 0.01, .hi = 1000, .why = "--ratio needs 0.01..1000, got"},
    {"--direction", OPT(direction), .lo = -1, .hi = 1, .whole = true,
     .why = "--direction is 1 or -1, got"},
    {"--loadcell-scale", OPT(loadcell_scale), .lo = -1e6, .hi = 1e6,
     .why = "--loadcell-scale needs N per count in [-1e6, 1e6], not 0, got"},
    {"--id", OPT(id), .lo = 1, .hi = MIT_MOTOR_ID_MAX, .whole = true,
     .why = "--id needs a motor ID (MIT 1..255) or a CiA 402 node (1..127), got"},
    {"--reply-id", OPT(reply_id), .lo = 0, .hi = 0x7FF, .whole = true,
     .why = "--reply-id needs an 11-bit CAN ID, got"},
    {"--loadcell-id", OPT(loadcell_id), .lo = 0, .hi = 0x7FF, .whole = true,
     .why = "--loadcell-id needs an 11-bit CAN ID, got"},
    {"--cpu", OPT(cpu), .lo = 0, .hi = 1023, .whole = true,
     .why = "--cpu needs a CPU number in [0, 1023], got"},
};
#define N_OPTIONS (sizeof options / sizeof options[0])

static const struct {
    const char *name;
    fw_command cmd;
} commands[] = {{"run", FW_CMD_RUN},         {"selfcheck", FW_CMD_SELFCHECK},
                {"zero", FW_CMD_ZERO},       {"monitor", FW_CMD_MONITOR},
                {"latency", FW_CMD_LATENCY}, {"config", FW_CMD_CONFIG}};

static int refuse(int argc, char **argv, int at)
{
    const char *a = argv[at], *v = at + 1 < argc ? argv[at + 1] : NULL;
    const cli_opt *t = cli_find(options, N_OPTIONS, a);
    if (t && t->why)
        fprintf(stderr, "ankle-fw: %s '%s'\n", t->why, v ? v : "");
    else if (t)
        fprintf(stderr, "ankle-fw: %s needs a value (run 'ankle-fw --help')\n", a);
    else
        fprintf(stderr, "ankle-fw: unknown option %s (run 'ankle-fw --help')\n", a);
    return 2;
}

static int help_or_version(const char *arg)
{
    if (strcmp(arg, "--version") == 0)
        printf("ankle-fw %s\n", ankle_version);
    else
        fputs(usage, stdout);
    return output_close_stdout("ankle-fw") == 0 ? -1 : 1;
}

/* The command word, if any: argv[1] without a leading '-'. */
static int parse_command(int argc, char **argv, fw_options *o, int *first)
{
    *first = 1;
    if (argc < 2 || argv[1][0] == '-')
        return 0;
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        if (strcmp(argv[1], commands[i].name) == 0) {
            o->cmd = commands[i].cmd;
            *first = 2;
            return 0;
        }
    fprintf(stderr,
            "ankle-fw: unknown command '%s' (run, selfcheck, zero, monitor, latency, config)\n",
            argv[1]);
    return 2;
}

static int parse_config_command(int argc, char **argv, int first, fw_options *o)
{
    static const char *const actions[] = {"default", "check", "sign", "show"};
    o->config_action = first < argc ? argv[first] : NULL;
    o->config_file = first + 1 < argc ? argv[first + 1] : NULL;
    bool known = false;
    for (size_t i = 0; i < 4 && o->config_action; i++)
        known |= strcmp(o->config_action, actions[i]) == 0;
    const bool wants_file = known && strcmp(o->config_action, "default") != 0;
    if (!known || (wants_file && !o->config_file) || first + 1 + wants_file < argc) {
        fprintf(stderr, "ankle-fw: config default | check FILE | sign FILE | show FILE\n");
        return 2;
    }
    return 0;
}

/* Options that make sense only for some commands. */
#define CMD(c) (1u << (c))

/* An option given to a command that does not use it is an error, not ignored. */
static int check_command_options(const fw_options *o)
{
    const struct {
        const char *name;
        bool given;
        unsigned commands;
    } rows[] = {
        {"--profile", o->profile != NULL, CMD(FW_CMD_RUN)},
        {"--activate", o->activate, CMD(FW_CMD_RUN)},
        {"--log", o->log != NULL, CMD(FW_CMD_RUN)},
        {"--telemetry", o->telemetry != NULL, CMD(FW_CMD_RUN)},
        {"--tare", o->tare, CMD(FW_CMD_SELFCHECK)},
        {"--histogram", o->histogram != NULL, CMD(FW_CMD_LATENCY)},
        {"--cpu", o->cpu >= 0, CMD(FW_CMD_RUN) | CMD(FW_CMD_LATENCY)},
        {"--duration", o->duration_s > 0,
         CMD(FW_CMD_RUN) | CMD(FW_CMD_MONITOR) | CMD(FW_CMD_LATENCY)},
    };
    for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++)
        if (rows[i].given && !(rows[i].commands & CMD(o->cmd))) {
            fprintf(stderr, "ankle-fw: %s does not apply to this command (run 'ankle-fw --help')\n",
                    rows[i].name);
            return 2;
        }
    return 0;
}

static int check_combination(const fw_options *o)
{
    if (check_command_options(o) != 0)
        return 2;
    if (o->cmd == FW_CMD_RUN && !o->profile) {
        fprintf(stderr, "ankle-fw: --profile is required (run 'ankle-fw --help')\n");
        return 2;
    }
    if (o->loadcell_scale == 0) {
        fprintf(stderr, "ankle-fw: --loadcell-scale must not be 0\n");
        return 2;
    }
    if (o->direction == 0) {
        fprintf(stderr, "ankle-fw: --direction is 1 or -1\n");
        return 2;
    }
    return 0;
}

int fw_options_parse(int argc, char **argv, fw_options *o)
{
    *o = (fw_options){.cmd = FW_CMD_RUN, .can = FW_OPT_DEFAULT_CAN, .cpu = -1};
    double *nan_fields[] = {&o->rate_hz, &o->ratio,    &o->direction,  &o->loadcell_scale,
                            &o->id,      &o->reply_id, &o->loadcell_id};
    for (size_t i = 0; i < sizeof nan_fields / sizeof nan_fields[0]; i++)
        *nan_fields[i] = NAN;
    int first;
    if (parse_command(argc, argv, o, &first))
        return 2;
    if (o->cmd == FW_CMD_CONFIG)
        return parse_config_command(argc, argv, first, o);
    int at = 0;
    const cli_status st =
        cli_parse(options, N_OPTIONS, argc - (first - 1), argv + (first - 1), o, &at);
    if (st == CLI_WANTS_HELP)
        return help_or_version(argv[at + first - 1]);
    if (st == CLI_REFUSED)
        return refuse(argc - (first - 1), argv + (first - 1), at);
    return check_combination(o);
}

/* ---- the configuration with the overrides ---------------------------------------- */

static void note(const char *what, const char *from)
{
    if (from)
        fprintf(stderr, "ankle-fw: note: %s from the command line overrides %s\n", what, from);
}

static int apply_drive(const fw_options *o, device_config *c)
{
    if (o->driver) {
        if (strcmp(o->driver, "mit") == 0)
            c->drive = DEVICE_DRIVE_MIT;
        else if (strcmp(o->driver, "cia402") == 0)
            c->drive = DEVICE_DRIVE_CIA402;
        else {
            fprintf(stderr, "ankle-fw: --driver mit or cia402, got '%s'\n", o->driver);
            return 2;
        }
    }
    if (o->model) {
        if (!mit_model_from_name(o->model, &c->mit_model)) {
            fprintf(stderr, "ankle-fw: unknown --model '%s'\n", o->model);
            return 2;
        }
        c->mit_ranges = *mit_model_ranges(c->mit_model);
    }
    char err[200];
    if (o->ranges && !mit_ranges_override(&c->mit_ranges, o->ranges, err, sizeof err)) {
        fprintf(stderr, "ankle-fw: --ranges %s: %s\n", o->ranges, err);
        return 2;
    }
    if (!isnan(o->id))
        c->drive_id = (uint32_t)o->id;
    if (!isnan(o->reply_id))
        c->reply_id = (uint32_t)o->reply_id;
    c->cia402.node = (uint8_t)c->drive_id;
    if (c->drive == DEVICE_DRIVE_CIA402 && c->drive_id > CIA402_NODE_MAX) {
        fprintf(stderr, "ankle-fw: a CiA 402 node ID is 1..127, got %u\n", (unsigned)c->drive_id);
        return 2;
    }
    if (c->drive == DEVICE_DRIVE_MIT && c->drive_id == c->reply_id) {
        fprintf(stderr, "ankle-fw: --id and --reply-id must differ (both 0x%X)\n",
                (unsigned)c->drive_id);
        return 2;
    }
    return 0;
}

/* The rate changes what the firmware counts in cycles: keep the times. */
static void apply_rate(device_config *c, float rate_hz)
{
    fw_config *f = &c->fw;
    const float dt_periods = f->ctl.safety.max_dt_s * f->rate_hz;
    const float stuck_s = (float)f->ctl.safety.load_stuck_cycles / f->rate_hz;
    f->rate_hz = rate_hz;
    f->ctl.dt_nominal_s = 1.0f / rate_hz;
    f->ctl.safety.max_dt_s = dt_periods / rate_hz;
    f->ctl.safety.load_stuck_cycles = (uint16_t)(stuck_s * rate_hz);
}

int fw_options_config(const fw_options *o, device_config *c)
{
    device_config_default(c);
    if (o->config) {
        sy_error err;
        if (device_config_load_file(o->config, c, &err) != 0) {
            char msg[700];
            sy_format_error(&err, msg, sizeof msg);
            fprintf(stderr, "%s\n", msg);
            return 1;
        }
    }
    const int rc = apply_drive(o, c);
    if (rc)
        return rc;
    if (!isnan(o->rate_hz))
        apply_rate(c, (float)o->rate_hz);
    if (!isnan(o->ratio))
        c->tx.ratio = (float)o->ratio;
    if (!isnan(o->direction))
        c->tx.direction = (float)o->direction;
    if (!isnan(o->loadcell_id))
        c->fw.loadcell.can_id = (uint32_t)o->loadcell_id;
    if (!isnan(o->loadcell_scale))
        c->fw.loadcell.scale_n_per_count = (float)o->loadcell_scale;
    const bool any = o->driver || o->model || o->ranges || !isnan(o->id) || !isnan(o->reply_id) ||
                     !isnan(o->rate_hz) || !isnan(o->ratio) || !isnan(o->direction) ||
                     !isnan(o->loadcell_id) || !isnan(o->loadcell_scale);
    if (any)
        note("a value", o->config);
    return 0;
}
