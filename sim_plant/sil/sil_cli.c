/* SPDX-License-Identifier: Apache-2.0 */
#include "sim_plant/sil/sil_cli.h"

#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "firmware/host/data_path.h"

void sil_cli_defaults(sil_cli_args *a)
{
    memset(a, 0, sizeof *a);
    sil_default_options(&a->so);
    a->so.plant = "walker";
}

/* T=STRIDE_S: from time T, change the stride time. Says why it refuses. */
static bool parse_speed_change(void *v, const char *value)
{
    sil_cli_args *a = v;
    sil_options *o = &a->so;
    const char *eq = strchr(value, '=');
    double t, s;
    a->why_hint = true;
    if (!eq || o->n_speeds >= SIL_MAX_SPEEDS) {
        snprintf(a->why, sizeof a->why, "--speed-change needs T=STRIDE_S, got '%s'", value);
        return false;
    }
    if (!cli_number(value, '=', 0, 36000, &t) || !cli_number(eq + 1, '\0', 0.6, 2.5, &s)) {
        snprintf(a->why, sizeof a->why,
                 "--speed-change needs T=STRIDE_S (stride 0.6..2.5 s), got '%s'", value);
        return false;
    }
    o->speed_t_s[o->n_speeds] = t;
    o->speed_stride_s[o->n_speeds++] = s;
    return true;
}

/* One --fault SPEC. Says why it refuses. */
static bool parse_fault(void *v, const char *value)
{
    sil_cli_args *a = v;
    char err[600];
    if (sil_parse_fault(&a->so, value, err, sizeof err))
        return true;
    snprintf(a->why, sizeof a->why, "--fault %s", err);
    a->why_hint = false;
    return false;
}

/* .why: the words for a refused or missing value. */
#define OPT(f) CLI_FIELD(sil_cli_args, f)
const cli_opt sil_cli_options[] = {
    {"--help", .kind = CLI_HELP},
    {"-h", .kind = CLI_HELP},
    {"--json", OPT(json)},
    {"--plant", OPT(so.plant)},
    {"--walker-params", OPT(walker_params)},
    {"--driver", OPT(so.driver)},
    {"--profile", OPT(so.profile_path)},
    {"--out", OPT(so.out_dir)},
    {"--push-off-scale", OPT(so.push_off_scale), .lo = 0.5, .hi = 1.5,
     .why = "--push-off-scale needs a factor in [0.5, 1.5], got"},
    {"--sensor-noise", OPT(so.sensor_noise), .lo = 0, .hi = 10,
     .why = "--sensor-noise needs a level in [0, 10], got"},
    {"--init-speed", OPT(so.init_speed_m_s), .lo = 0.5, .hi = 2.0,
     .why = "--init-speed needs m/s in [0.5, 2], got"},
    {"--strides", OPT(so.strides), .lo = 1, .hi = 10000, .whole = true,
     .why = "--strides needs a whole number 1..10000, got"},
    {"--duration", OPT(so.duration_s), .lo = 0.01, .hi = 36000,
     .why = "--duration needs seconds in [0.01, 36000], got"},
    {"--rate", OPT(so.rate_hz), .lo = 500, .hi = 2000, .why = "--rate needs 500..2000 Hz, got"},
    {"--seed", OPT(so.seed), .lo = 0, .hi = 1e15, .whole = true,
     .why = "--seed needs a whole number, got"},
    {"--stride-time", OPT(so.stride_s), .lo = 0.6, .hi = 2.5,
     .why = "--stride-time needs 0.6..2.5 s, got"},
    {"--stop-at", OPT(so.stop_at_s), .lo = 0, .hi = 36000, .why = "--stop-at needs seconds, got"},
    {"--speed-change", .kind = CLI_PARSE, .parse = parse_speed_change},
    {"--fault", .kind = CLI_PARSE, .parse = parse_fault},
    {"--pil", OPT(so.pil_image)},
    {"--qemu", OPT(so.qemu)},
};
const size_t sil_cli_n_options = sizeof sil_cli_options / sizeof sil_cli_options[0];

bool sil_cli_refusal(const sil_cli_args *a, const char *arg, const char *value, char *msg, size_t n)
{
    const cli_opt *t = cli_find(sil_cli_options, sil_cli_n_options, arg);
    if (t && t->why) {
        snprintf(msg, n, "%s '%s'", t->why, value ? value : "");
        return true;
    }
    if (t && t->kind == CLI_PARSE && value) {
        snprintf(msg, n, "%s", a->why); /* the parser has said why */
        return a->why_hint;
    }
    snprintf(msg, n, "unknown option or a missing value '%s'", arg ? arg : "");
    return true;
}

void sil_cli_choose_walker_params(sil_cli_args *a)
{
    a->note[0] = '\0';
    if (a->so.profile_path == sil_default_profile) {
        data_path(sil_default_profile, a->profile_found, sizeof a->profile_found);
        a->so.profile_path = a->profile_found;
    }
    if (a->walker_params) {
        a->so.walker_params = a->walker_params;
        return;
    }
    const char *base = strrchr(a->so.profile_path, '/');
    base = base ? base + 1 : a->so.profile_path;
    char rel[300];
    snprintf(rel, sizeof rel, "sim_plant/walker/params/walker_%.*s.yaml", (int)strcspn(base, "."),
             base);
    if (data_path(rel, a->derived, sizeof a->derived) == 0 || access(a->derived, R_OK) == 0) {
        a->so.walker_params = a->derived;
        return;
    }
    data_path(sil_default_walker, a->walker_found, sizeof a->walker_found);
    a->so.walker_params = a->walker_found;
    if (a->so.plant && strcmp(a->so.plant, "walker") == 0)
        snprintf(a->note, sizeof a->note,
                 "no walker set for profile %s (no %s beside the program): the patient walks "
                 "with POW's reflexes (%s); find its own with ankle-walkopt",
                 a->so.profile_path, rel, a->walker_found);
}
