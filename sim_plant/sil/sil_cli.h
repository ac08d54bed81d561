/* SPDX-License-Identifier: Apache-2.0 */
/*
 * ankle-sil's run options by name: the one table of option names, value
 * checks and refusal messages, used by the program (ankle_sil.c) and by the
 * C API (api/ankle_api.h), so both take and refuse the same values. Nothing
 * here prints. String values are kept as pointers: the caller keeps them
 * alive for as long as the options are used.
 */
#ifndef SIM_PLANT_SIL_SIL_CLI_H
#define SIM_PLANT_SIL_SIL_CLI_H

#include <stdbool.h>
#include <stddef.h>

#include "firmware/host/cli_opt.h"
#include "sim_plant/sil/sil.h"

typedef struct {
    sil_options so;
    const char *walker_params; /* --walker-params; NULL: the profile's own set if there is one */
    bool json;                 /* --json (the program's; not a run option) */
    char derived[512];         /* the profile's own walker set */
    char profile_found[512];   /* the default profile, found beside the program */
    char walker_found[512];    /* the default walker set, found beside the program */
    char note[1200];           /* said out loud by the caller: no walker set of the profile's own */
    char why[640];             /* a CLI_PARSE option's refusal (sil_cli_refusal) */
    bool why_hint;             /* the refusal is about the syntax: point to --help */
} sil_cli_args;

extern const cli_opt sil_cli_options[];
extern const size_t sil_cli_n_options;

/* ankle-sil's defaults: sil_default_options with the walker plant. */
void sil_cli_defaults(sil_cli_args *a);

/* Why the parse refused arg (its value: value, NULL if missing) into msg,
 * without the program name; true when the message should point to --help. */
bool sil_cli_refusal(const sil_cli_args *a, const char *arg, const char *value, char *msg,
                     size_t n);

/* The shipped files found beside the program, not in the working directory
 * (firmware/host/data_path.h): the default profile when no --profile was
 * given; then --walker-params, else sim_plant/walker/params/walker_<profile>.yaml
 * if there is one, else POW's set, with a->note saying so (walker plant
 * only); into a->so. */
void sil_cli_choose_walker_params(sil_cli_args *a);

#endif
