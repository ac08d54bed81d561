/* SPDX-License-Identifier: Apache-2.0 */
#include "firmware/linux/options.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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
    "  --ranges SPEC     MIT ranges of another drive firmware, e.g. v=22.5,t=18\n"
    "SIGHUP reloads the profile file in a background thread (applied at the next heel\n"
    "strike or outside ACTIVE; a file that fails any check is refused and the active\n"
    "profile stays). SIGINT/SIGTERM: damping for 100 ms, the drive's exit command, exit.\n"
    "Exit status: 0 clean, 1 set-up error, 2 usage error, 3 a fault latched during the\n"
    "run, 4 the drive did not come up (bring-up timeout).\n";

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

static bool parse_can_id(const char *opt, const char *v, unsigned *out)
{
    char *end;
    errno = 0;
    const unsigned long n = strtoul(v, &end, 0);
    if (errno || *end || end == v || v[0] == '-' || n > HAL_CAN_SFF_MASK) {
        fprintf(stderr, "ankle-fw: %s needs an 11-bit CAN ID, got '%s'\n", opt, v);
        return false;
    }
    *out = (unsigned)n;
    return true;
}

static bool parse_direction(const char *v, double *out)
{
    double d;
    if (!parse_num("--direction", v, -1, 1, &d) || (d != 1 && d != -1)) {
        fprintf(stderr, "ankle-fw: --direction is 1 or -1\n");
        return false;
    }
    *out = d;
    return true;
}

/* One option with its value; false after printing why. */
static bool parse_valued(fw_options *o, const char *a, const char *v)
{
    if (strcmp(a, "--can") == 0)
        return (o->can = v), true;
    if (strcmp(a, "--profile") == 0)
        return (o->profile = v), true;
    if (strcmp(a, "--log") == 0)
        return (o->log = v), true;
    if (strcmp(a, "--ranges") == 0)
        return (o->ranges = v), true;
    if (strcmp(a, "--driver") == 0) {
        if (strcmp(v, "mit") != 0) {
            fprintf(stderr, "ankle-fw: --driver %s is not supported here (mit)\n", v);
            return false;
        }
        return (o->driver = v), true;
    }
    if (strcmp(a, "--model") == 0) {
        if (!mit_model_from_name(v, &o->model)) {
            fprintf(stderr, "ankle-fw: unknown --model '%s'\n", v);
            return false;
        }
        return true;
    }
    if (strcmp(a, "--id") == 0)
        return parse_can_id(a, v, &o->id);
    if (strcmp(a, "--reply-id") == 0)
        return parse_can_id(a, v, &o->reply_id);
    if (strcmp(a, "--loadcell-id") == 0)
        return parse_can_id(a, v, &o->loadcell_id);
    if (strcmp(a, "--rate") == 0)
        return parse_num(a, v, 500, 2000, &o->rate_hz);
    if (strcmp(a, "--duration") == 0)
        return parse_num(a, v, 0.001, 1e7, &o->duration_s);
    if (strcmp(a, "--ratio") == 0)
        return parse_num(a, v, 0.01, 1000, &o->ratio);
    if (strcmp(a, "--direction") == 0)
        return parse_direction(v, &o->direction);
    if (strcmp(a, "--loadcell-scale") == 0) {
        if (!parse_num(a, v, -1e6, 1e6, &o->loadcell_scale) || o->loadcell_scale == 0) {
            fprintf(stderr, "ankle-fw: --loadcell-scale must not be 0\n");
            return false;
        }
        return true;
    }
    fprintf(stderr, "ankle-fw: unknown option %s (run 'ankle-fw --help')\n", a);
    return false;
}

int fw_options_parse(int argc, char **argv, fw_options *o)
{
    *o = (fw_options){.driver = "mit",
                      .model = MIT_AK80_9,
                      .id = 1,
                      .reply_id = MIT_DEFAULT_REPLY_ID,
                      .loadcell_id = FW_OPT_LOADCELL_ID_DEFAULT,
                      .rate_hz = 1000,
                      .ratio = 8,
                      .direction = 1,
                      .loadcell_scale = 0}; /* 0: the device default */
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            fputs(usage, stdout);
            return -1;
        }
        if (strcmp(a, "--activate") == 0) {
            o->activate = true;
            continue;
        }
        if (i + 1 >= argc) {
            fprintf(stderr, "ankle-fw: %s needs a value (run 'ankle-fw --help')\n", a);
            return 2;
        }
        if (!parse_valued(o, a, argv[++i]))
            return 2;
    }
    if (!o->can || !o->profile) {
        fprintf(stderr, "ankle-fw: --can and --profile are required (run 'ankle-fw --help')\n");
        return 2;
    }
    if (o->id == o->reply_id) {
        fprintf(stderr, "ankle-fw: --id and --reply-id must differ (both 0x%X)\n", o->id);
        return 2;
    }
    return 0;
}
