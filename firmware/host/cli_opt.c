/* SPDX-License-Identifier: Apache-2.0 */
#include "firmware/host/cli_opt.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firmware/host/output.h"
#include "firmware/host/version.h"

const cli_opt *cli_find(const cli_opt *table, size_t n, const char *arg)
{
    for (size_t i = 0; i < n; i++)
        if (strcmp(table[i].name, arg) == 0)
            return &table[i];
    return NULL;
}

bool cli_number(const char *s, char end, double lo, double hi, double *v)
{
    char *e;
    if (!s)
        return false;
    errno = 0;
    *v = strtod(s, &e);
    return e != s && *e == end && !errno && isfinite(*v) && *v >= lo && *v <= hi;
}

/* A number for row t into field; false if it is refused. */
static bool take_number(const cli_opt *t, void *field, const char *value)
{
    double d;
    if (!cli_number(value, '\0', t->lo, t->hi, &d) || (t->whole && d != floor(d)))
        return false;
    if (t->kind == CLI_INT) {
        const int i = (int)d;
        memcpy(field, &i, sizeof i);
    } else if (t->kind == CLI_U64) {
        const uint64_t u = (uint64_t)d;
        memcpy(field, &u, sizeof u);
    } else {
        memcpy(field, &d, sizeof d);
    }
    return true;
}

/* The value of row t into opts: how many arguments it took (0 or 1), or -1. */
static int take(const cli_opt *t, void *opts, const char *value)
{
    char *field = (char *)opts + t->offset;
    if (t->kind == CLI_FLAG) {
        const bool set = true;
        memcpy(field, &set, sizeof set);
        return 0;
    }
    if (!value)
        return -1;
    if (t->kind == CLI_STRING) {
        memcpy(field, &value, sizeof value);
        return 1;
    }
    if (t->kind == CLI_PARSE)
        return t->parse(opts, value) ? 1 : -1;
    return take_number(t, field, value) ? 1 : -1;
}

cli_status cli_parse(const cli_opt *table, size_t n, int argc, char **argv, void *opts, int *at)
{
    for (int i = 1; i < argc; i++) {
        const cli_opt *t = cli_find(table, n, argv[i]);
        *at = i;
        if (t && t->kind == CLI_HELP)
            return CLI_WANTS_HELP;
        const int used = t ? take(t, opts, i + 1 < argc ? argv[i + 1] : NULL) : -1;
        if (used < 0)
            return CLI_REFUSED;
        i += used;
    }
    return CLI_PARSED;
}

int cli_help_version(int argc, char **argv, const char *program, const char *usage)
{
    for (int i = 1; i < argc; i++) {
        const bool help = strcmp(argv[i], "-h") == 0 || strcmp(argv[i], "--help") == 0;
        if (!help && strcmp(argv[i], "--version") != 0)
            continue;
        if (help)
            fputs(usage, stdout);
        else
            printf("%s %s\n", program, ankle_version);
        return output_close_stdout(program) == 0 ? 0 : 1;
    }
    return -1;
}
