/* SPDX-License-Identifier: Apache-2.0 */
/* ankle-report: runs side by side (sim_plant/analysis/run_report.h). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "firmware/host/cli_opt.h"
#include "firmware/host/output.h"
#include "firmware/host/version.h"
#include "sim_plant/analysis/run_report.h"

static const char usage[] =
    "usage: ankle-report RUN... [-o FILE.svg] [--html FILE.html] [--label NAME]...\n"
    "                    [--per-kg] [--mass KG] [--torque-limit NM]\n"
    "Draws runs side by side: torque, angle and power over the gait cycle (mean +- SD\n"
    "over the strides, the able-bodied band), the time around each fault and fall,\n"
    "and the measures with their differences to the first run.\n"
    "  RUN             a telemetry CSV (ankle-fw --telemetry, a trial on the device), or\n"
    "                  a folder written by ankle-sil --out (its log.csv and summary.json)\n"
    "  -o FILE         the SVG (default report.svg)\n"
    "  --html FILE     also a self-contained HTML page (the SVG inline, the table)\n"
    "  --label NAME    the name of the next run in the legend (default: the profile\n"
    "                  of a SIL run, the file name of a log); once per RUN, in order\n"
    "  --per-kg        torque, power and work per kilogram of body mass\n"
    "  --mass KG       the body mass of a log that names none\n"
    "  --torque-limit NM  draw the torque limit at +-NM\n"
    "  --version       print the version\n"
    "Exit status: 0 drawn, 1 a file could not be written, 2 a refused argument or run.\n";

typedef struct {
    const char *svg, *html;
    bool per_kg, version, help;
    double mass_kg, torque_limit_nm;
    const char *labels[REPORT_RUNS_MAX];
    int nlabels;
    const char *runs[REPORT_RUNS_MAX];
    int nruns;
} args;

static bool take_label(void *opts, const char *value)
{
    args *a = opts;
    if (a->nlabels == REPORT_RUNS_MAX)
        return false;
    a->labels[a->nlabels++] = value;
    return true;
}

#define OPT(f) CLI_FIELD(args, f)
static const cli_opt options[] = {
    {"--help", .kind = CLI_HELP},
    {"-h", .kind = CLI_HELP},
    {"--version", OPT(version)},
    {"-o", OPT(svg)},
    {"--html", OPT(html)},
    {"--label", .kind = CLI_PARSE, .parse = take_label, .why = "at most 8 --label, got"},
    {"--per-kg", OPT(per_kg)},
    {"--mass", OPT(mass_kg), .lo = 20, .hi = 250, .why = "--mass needs kilograms 20..250, got"},
    {"--torque-limit", OPT(torque_limit_nm), .lo = 1, .hi = 1000,
     .why = "--torque-limit needs N*m 1..1000, got"},
};
#define N_OPTIONS (sizeof options / sizeof options[0])

static int bad(const char *what, const char *value)
{
    fprintf(stderr, "ankle-report: %s%s%s\n", what, value ? " " : "", value ? value : "");
    return 2;
}

/* Options to cli_parse, the other arguments are runs. -1 to go on, or an exit status. */
static int parse(int argc, char **argv, args *a)
{
    char *opt_argv[2 * 64 + 1] = {argv[0]};
    int opt_argc = 1;
    for (int i = 1; i < argc; i++) {
        const cli_opt *o = argv[i][0] == '-' ? cli_find(options, N_OPTIONS, argv[i]) : NULL;
        if (argv[i][0] == '-' && !o)
            return bad("unknown option", argv[i]);
        if (!o) {
            if (a->nruns == REPORT_RUNS_MAX)
                return bad("at most 8 runs, got another:", argv[i]);
            a->runs[a->nruns++] = argv[i];
            continue;
        }
        if (opt_argc + 2 >= (int)(sizeof opt_argv / sizeof opt_argv[0]))
            return bad("too many options", NULL);
        opt_argv[opt_argc++] = argv[i];
        if (o->kind != CLI_HELP && o->kind != CLI_FLAG && i + 1 < argc)
            opt_argv[opt_argc++] = argv[++i];
    }
    int at = 0;
    switch (cli_parse(options, N_OPTIONS, opt_argc, opt_argv, a, &at)) {
    case CLI_WANTS_HELP:
        fputs(usage, stdout);
        return output_close_stdout("ankle-report") == 0 ? 0 : 1;
    case CLI_REFUSED: {
        const cli_opt *o = cli_find(options, N_OPTIONS, opt_argv[at]);
        return bad(o && o->why ? o->why : "incomplete option",
                   at + 1 < opt_argc ? opt_argv[at + 1] : opt_argv[at]);
    }
    case CLI_PARSED:
        break;
    }
    if (a->version) {
        printf("ankle-report %s\n", ankle_version);
        return output_close_stdout("ankle-report") == 0 ? 0 : 1;
    }
    if (a->nruns == 0)
        return bad("no run given (ankle-report --help)", NULL);
    if (a->nlabels > a->nruns)
        return bad("more --label than runs", NULL);
    return -1;
}

static bool is_dir(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISDIR(st.st_mode);
}

/* A SIL folder's summary.json (NULL if it has none); -1 on one that does not read. */
static int read_summary(const char *dir, json_t **summary, char *err, size_t n)
{
    char path[RUN_TEXT_MAX + 16];
    snprintf(path, sizeof path, "%s/summary.json", dir);
    *summary = NULL;
    struct stat st;
    if (stat(path, &st) != 0)
        return 0;
    json_error_t je;
    if (!(*summary = json_load_file(path, 0, &je)) || !json_is_object(*summary)) {
        if (*summary)
            snprintf(err, n, "%s: not a JSON object", path);
        else
            snprintf(err, n, "%s:%d:%d: %s", path, je.line, je.column, je.text);
        json_decref(*summary);
        *summary = NULL;
        return -1;
    }
    return 0;
}

/* The default label: a SIL run's profile file name, else the log's, without folder or suffix. */
static void default_label(report_run *r, const char *arg)
{
    const json_t *p = r->summary ? json_object_get(r->summary, "profile") : NULL;
    const char *name = json_is_string(p) ? json_string_value(p) : arg;
    const char *base = strrchr(name, '/');
    base = base && base[1] ? base + 1 : name;
    snprintf(r->label, sizeof r->label, "%.*s", (int)strcspn(base, "."), base);
}

static int load_run(report_run *r, const char *arg, const char *label, double mass_kg)
{
    char path[RUN_TEXT_MAX], err[2 * RUN_TEXT_MAX];
    json_t *summary = NULL;
    if (is_dir(arg)) {
        if (strlen(arg) + sizeof "/log.csv" > sizeof path)
            return bad("path too long:", arg);
        snprintf(path, sizeof path, "%s/log.csv", arg);
        if (read_summary(arg, &summary, err, sizeof err) != 0)
            return bad(err, NULL);
    } else {
        if (strlen(arg) >= sizeof path)
            return bad("path too long:", arg);
        snprintf(path, sizeof path, "%s", arg);
    }
    if (report_read_run(r, path, summary, err, sizeof err) != 0) {
        report_free_run(r);
        return bad(err, NULL);
    }
    if (r->cut_line)
        fprintf(
            stderr,
            "ankle-report: warning: %s:%lu: the last row is cut short (no end of line), left out\n",
            path, r->cut_line);
    if (label)
        snprintf(r->label, sizeof r->label, "%s", label);
    else
        default_label(r, arg);
    if (!(r->body_mass_kg > 0)) /* --mass: for a log that names none */
        r->body_mass_kg = mass_kg > 0 ? mass_kg : NAN;
    return 0;
}

typedef int (*writer)(FILE *, const report_run *, int, const report_options *, char *, size_t);

/* path names the same file as one of the logs read: writing it would destroy the trial. */
static bool is_a_run(const char *path, const report_run *runs, int n)
{
    struct stat out, in;
    if (stat(path, &out) != 0)
        return false;
    for (int i = 0; i < n; i++)
        if (stat(runs[i].path, &in) == 0 && in.st_dev == out.st_dev && in.st_ino == out.st_ino)
            return true;
    return false;
}

static int write_file(const char *path, writer w, const report_run *runs, int n,
                      const report_options *o)
{
    char err[RUN_TEXT_MAX + 200], close_err[RUN_TEXT_MAX + 200];
    FILE *f = fopen(path, "w");
    if (!f) {
        fprintf(stderr, "ankle-report: cannot write %s: %s\n", path, strerror(errno));
        return 1;
    }
    struct stat st;
    const bool regular = fstat(fileno(f), &st) == 0 && S_ISREG(st.st_mode);
    const int rc = w(f, runs, n, o, err, sizeof err);
    const int crc = output_close(f, path, close_err, sizeof close_err);
    if (rc != 0) {
        if (regular) /* never /dev/null or /dev/stdout (as root, the device's own) */
            remove(path);
        return bad(err, NULL);
    }
    if (crc != 0) {
        fprintf(stderr, "ankle-report: %s\n", close_err);
        return 1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    args a = {.svg = "report.svg", .mass_kg = NAN, .torque_limit_nm = NAN};
    const int parsed = parse(argc, argv, &a);
    if (parsed >= 0)
        return parsed;
    static report_run runs[REPORT_RUNS_MAX];
    int rc = 0, loaded = 0;
    for (; loaded < a.nruns && rc == 0; loaded++)
        rc = load_run(&runs[loaded], a.runs[loaded], loaded < a.nlabels ? a.labels[loaded] : NULL,
                      a.mass_kg);
    if (rc != 0)
        loaded--;
    const report_options o = {
        .per_kg = a.per_kg, .torque_limit_nm = a.torque_limit_nm, .version = ankle_version};
    if (rc == 0 && (is_a_run(a.svg, runs, a.nruns) || (a.html && is_a_run(a.html, runs, a.nruns))))
        rc = bad("refusing to write over a log it reads:",
                 is_a_run(a.svg, runs, a.nruns) ? a.svg : a.html);
    if (rc == 0)
        rc = write_file(a.svg, report_write_svg, runs, a.nruns, &o);
    if (rc == 0 && a.html)
        rc = write_file(a.html, report_write_html, runs, a.nruns, &o);
    for (int i = 0; i < loaded; i++)
        report_free_run(&runs[i]);
    if (rc == 0)
        printf("ankle-report: wrote %s%s%s\n", a.svg, a.html ? " and " : "", a.html ? a.html : "");
    return rc != 0 ? rc : (output_close_stdout("ankle-report") == 0 ? 0 : 1);
}
