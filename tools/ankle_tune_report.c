/* SPDX-License-Identifier: Apache-2.0 */
/* ankle-tune's report by its sibling programs (tools/ankle_tune_report.h). */
#include "tools/ankle_tune_report.h"

#include <errno.h>
#include <fcntl.h>
#include <spawn.h>
#include <stdio.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "control/profile.h"
#include "firmware/fw.h"
#include "firmware/host/profile_yaml.h"
#include "sim_plant/analysis/push_off.h"
#include "sim_plant/sil/sil_outcome.h"

extern char **environ;

#define PATH_LEN 1024

#define N_RUNS 4 /* runs per pair and perturbation */

/* How a pair is perturbed in the robustness runs: ankle-sil's option and its values. */
typedef struct {
    const char *file, *column, *option, *what;
    const char *unit_before, *unit_after; /* around a value in the summary line */
    double value[N_RUNS];
    const char *(*cannot)(const char *profile, double value); /* why not, or NULL: it runs */
} perturbation;

/* The folder of this program (from /proc/self/exe). */
static int own_dir(char *out, size_t n)
{
    const ssize_t k = readlink("/proc/self/exe", out, n - 1);
    if (k <= 0)
        return -1;
    out[k] = '\0';
    char *slash = strrchr(out, '/');
    if (!slash)
        return -1;
    *slash = '\0';
    return 0;
}

/* Run argv (argv[0] a sibling's name), stdout to out_file when given; its exit status or -1. */
static int run(char **argv, const char *out_file)
{
    char prog[PATH_LEN], dir[PATH_LEN];
    if (own_dir(dir, sizeof dir) != 0 ||
        snprintf(prog, sizeof prog, "%s/%s", dir, argv[0]) >= (int)sizeof prog)
        return -1;
    printf("ankle-tune: %s", argv[0]);
    for (int i = 1; argv[i]; i++)
        printf(" %s", argv[i]);
    printf("%s%s\n", out_file ? " > " : "", out_file ? out_file : "");
    fflush(stdout);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    if (out_file)
        posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, out_file, O_WRONLY | O_CREAT | O_TRUNC,
                                         0666);
    pid_t pid;
    const int e = posix_spawn(&pid, prog, &fa, NULL, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    int st;
    if (e != 0 || waitpid(pid, &st, 0) < 0 || !WIFEXITED(st)) {
        fprintf(stderr, "ankle-tune: %s did not run to its end\n", prog);
        return -1;
    }
    return WEXITSTATUS(st);
}

static int sil_run_of(const char *dir, const char *name, const char *profile, const char *walker,
                      const char *duration)
{
    char out[PATH_LEN], json[PATH_LEN]; /* tune_report checked the length of dir */
    snprintf(out, sizeof out, "%s/%s", dir, name);
    snprintf(json, sizeof json, "%s/%s.json", dir, name);
    char *argv[] = {"ankle-sil", "--plant",       "walker",     "--walker-params", (char *)walker,
                    "--profile", (char *)profile, "--duration", (char *)duration,  "--out",
                    out,         "--json",        NULL};
    const int rc = run(argv, json);
    if (rc == SIL_EXIT_FELL)
        printf("ankle-tune: the %s run fell within %s s (%s)\n", name, duration, json);
    return rc == SIL_EXIT_WALKED || rc == SIL_EXIT_FELL ? 0 : -1;
}

/* The pair run with one perturbation (ankle-sil's option and value): what became of it,
 * or NULL when ankle-sil did not end. */
static const char *perturbed_run(const char *profile, const char *walker, const char *duration,
                                 const char *option, double value)
{
    char f[32];
    snprintf(f, sizeof f, "%g", value);
    char *argv[] = {"ankle-sil",
                    "--plant",
                    "walker",
                    "--walker-params",
                    (char *)walker,
                    "--profile",
                    (char *)profile,
                    "--duration",
                    (char *)duration,
                    (char *)option,
                    f,
                    NULL};
    switch (run(argv, "/dev/null")) {
    case SIL_EXIT_WALKED:
        return "walked";
    case SIL_EXIT_FELL:
        return "fell";
    case SIL_EXIT_FAULT:
        return "fault";
    default:
        return NULL; /* a set-up error, a torque that was not finite, an output not written */
    }
}

/* Why profile cannot be run with its push-off scaled ("no-push-off", "refused":
 * the device would not load it), or NULL when it can (or does not load:
 * ankle-sil then says why). */
static const char *unscalable(const char *profile, double scale)
{
    fw_config cfg;
    fw_default_config(&cfg, 1000.0f);
    const float hw_max_nm = cfg.ctl.safety.hw_torque_max_nm;
    prof_profile p;
    prof_yaml_error ye;
    prof_error e;
    int where;
    if (prof_yaml_load_file(profile, hw_max_nm, &p, &ye) != 0)
        return NULL;
    static const char *const why[] = {
        [PUSH_OFF_SCALED] = NULL, [PUSH_OFF_NONE] = "no-push-off", [PUSH_OFF_REFUSED] = "refused"};
    return why[push_off_scale_checked(&p, scale, hw_max_nm, &e, &where)];
}

/* The robustness runs: the push-off scales of sim_plant/README.md's (for the shipped
 * sets), and starts within 3 % of the model's 1.0 m/s, where a pair that walks only
 * from its own start falls. */
static const perturbation perturbations[] = {
    {.file = "robustness.csv",
     .column = "push_off_scale",
     .option = "--push-off-scale",
     .what = "with the push-off scaled",
     .unit_before = "x",
     .unit_after = "",
     .value = {0.8, 0.9, 1.1, 1.2},
     .cannot = unscalable},
    {.file = "starts.csv",
     .column = "init_speed_m_s",
     .option = "--init-speed",
     .what = "from other starts",
     .unit_before = "",
     .unit_after = " m/s",
     .value = {0.97, 0.99, 1.01, 1.03},
     .cannot = NULL},
};

/* DIR/<file>: the base and the tuned pair under one perturbation, and a line each. */
static int robustness(const char *dir, const perturbation *pt, const char *const profile[2],
                      const char *const walker[2], const char *duration)
{
    static const char *const pair[2] = {"base", "tuned"};
    char path[PATH_LEN], line[2][200];
    snprintf(path, sizeof path, "%s/%s", dir, pt->file);
    FILE *f = fopen(path, "w");
    if (!f) {
        fprintf(stderr, "ankle-tune: %s: %s\n", path, strerror(errno));
        return -1;
    }
    fprintf(f, "pair,%s,outcome\n", pt->column);
    int bad = 0;
    for (int p = 0; p < 2; p++) {
        size_t at = 0;
        line[p][0] = '\0';
        for (int k = 0; k < N_RUNS; k++) {
            const double v = pt->value[k];
            const char *o = pt->cannot ? pt->cannot(profile[p], v) : NULL;
            if (!o)
                o = perturbed_run(profile[p], walker[p], duration, pt->option, v);
            bad |= !o;
            fprintf(f, "%s,%g,%s\n", pair[p], v, o ? o : "error");
            at += (size_t)snprintf(line[p] + at, sizeof line[p] - at, " %s%g%s %s", pt->unit_before,
                                   v, pt->unit_after, o ? o : "error");
            if (at >= sizeof line[p]) /* (cut short: the line is only the log's) */
                at = sizeof line[p] - 1;
        }
    }
    if (ferror(f) | (fclose(f) != 0)) {
        fprintf(stderr, "ankle-tune: %s: not written whole\n", path);
        bad = 1;
    }
    for (int p = 0; p < 2; p++)
        printf("ankle-tune: robustness over %s s %s, %s:%s\n", duration, pt->what, pair[p],
               line[p]);
    return bad ? -1 : 0;
}

int tune_report(const char *dir, const char *base_profile, const char *base_walker, double check_s)
{
    char tuned[PATH_LEN], walker[PATH_LEN], torque[PATH_LEN], svg[PATH_LEN], html[PATH_LEN];
    char before[PATH_LEN], after[PATH_LEN], duration[32];
    if (strlen(dir) > PATH_LEN - 32) { /* room for the longest file name below */
        fprintf(stderr, "ankle-tune: %s: path too long for the report\n", dir);
        return -1;
    }
    snprintf(tuned, sizeof tuned, "%s/profile.yaml", dir);
    snprintf(walker, sizeof walker, "%s/walker.yaml", dir);
    snprintf(torque, sizeof torque, "%s/torque.svg", dir);
    snprintf(svg, sizeof svg, "%s/report.svg", dir);
    snprintf(html, sizeof html, "%s/report.html", dir);
    snprintf(before, sizeof before, "%s/before", dir);
    snprintf(after, sizeof after, "%s/after", dir);
    snprintf(duration, sizeof duration, "%g", check_s);
    char *check[] = {"ankle-profile", "check", tuned, NULL};
    char *plot[] = {"ankle-profile", "plot", (char *)base_profile, tuned, "-o", torque, NULL};
    char *report[] = {"ankle-report", before, after, "--label", "base", "--label",
                      "tuned",        "-o",   svg,   "--html",  html,   NULL};
    int bad = run(check, NULL) != 0;
    bad |= run(plot, NULL) != 0;
    bad |= sil_run_of(dir, "before", base_profile, base_walker, duration) != 0;
    bad |= sil_run_of(dir, "after", tuned, walker, duration) != 0;
    bad |= run(report, NULL) != 0;
    const char *const profiles[2] = {base_profile, tuned}, *const walkers[2] = {base_walker,
                                                                                walker};
    for (size_t k = 0; k < sizeof perturbations / sizeof perturbations[0]; k++)
        bad |= robustness(dir, &perturbations[k], profiles, walkers, duration) != 0;
    return bad ? -1 : 0;
}
