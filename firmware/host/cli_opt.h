/* SPDX-License-Identifier: Apache-2.0 */
/*
 * Table-driven command-line options for the host programs. Each option is one
 * row: its name, the field of the program's options structure its value goes
 * to, and the range a number must lie in. The arguments are taken in order;
 * the first that asks for help or is refused stops the parse, and the program
 * says why in its own words: nothing here prints.
 */
#ifndef FIRMWARE_HOST_CLI_OPT_H
#define FIRMWARE_HOST_CLI_OPT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

typedef enum {
    CLI_HELP,   /* no value: stops the parse with CLI_WANTS_HELP */
    CLI_FLAG,   /* no value: sets a bool */
    CLI_STRING, /* the next argument as it is (const char *) */
    CLI_DOUBLE, /* the next argument, a number in [lo, hi] */
    CLI_INT,    /* the same, truncated to an int */
    CLI_U64,    /* the same, truncated to a uint64_t */
    CLI_PARSE,  /* the next argument, given to parse */
} cli_kind;

typedef struct {
    const char *name; /* as typed, e.g. "--duration" */
    cli_kind kind;
    size_t offset;   /* of the field in the options structure (CLI_FLAG .. CLI_U64) */
    double lo, hi;   /* a number's range; NaN and the infinities are outside any */
    bool whole;      /* a number must also be a whole number */
    const char *why; /* for the program: what a refused value should have been */
    /* CLI_PARSE: store value into the options structure; false refuses it */
    bool (*parse)(void *opts, const char *value);
} cli_opt;

/* The kind and offset of field f of structure S, for a row: the kind follows
 * from the field's type, and a type without a kind does not compile. */
#define CLI_FIELD(S, f)                                                                            \
    .kind = _Generic(((S *)0)->f, bool: CLI_FLAG, const char *: CLI_STRING, double: CLI_DOUBLE,    \
                     int: CLI_INT, uint64_t: CLI_U64),                                             \
    .offset = offsetof(S, f)

typedef enum {
    CLI_PARSED,     /* every argument was taken */
    CLI_WANTS_HELP, /* argv[*at] is a CLI_HELP option */
    CLI_REFUSED,    /* argv[*at] is unknown, or its value is missing or refused */
} cli_status;

/* The row of table (n rows) named arg, or NULL. */
const cli_opt *cli_find(const cli_opt *table, size_t n, const char *arg);

/* The number at the start of s (strtod's syntax), finite and in [lo, hi],
 * followed by the character end ('\0': the number is all of s). false for a
 * NULL s. */
bool cli_number(const char *s, char end, double lo, double hi, double *v);

/* Take argv[1..argc-1] by the rows of table into the structure at opts. A
 * value is the argument after its option, whatever it looks like. Stops at
 * the first help option or refused argument, with its index in *at; the
 * fields already set stay set. */
cli_status cli_parse(const cli_opt *table, size_t n, int argc, char **argv, void *opts, int *at);

/* The grammar every program shares: -h or --help anywhere prints usage on
 * stdout, --version prints "PROGRAM VERSION" (git describe at build time);
 * both exit 0 (1 if stdout cannot be written). Returns that exit status,
 * or -1 when neither was asked for. An argument that is the value of an
 * option (a file named "-h") is taken for the flag: name it ./-h. */
int cli_help_version(int argc, char **argv, const char *program, const char *usage);

#endif
