/* SPDX-License-Identifier: Apache-2.0 */
/* ankle-profile: check, show, tabulate, plot, format and sign torque profiles.
 * Every output is checked: a write, flush or close that fails (a full disk,
 * /dev/full as standard output) ends the command with exit status 1, and a
 * rewritten file is replaced atomically (firmware/host/file_replace.h). */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "firmware/device.h"
#include "firmware/host/version.h"
#include "firmware/profile_bin.h"
#include "firmware/host/file_read.h"
#include "firmware/host/file_replace.h"
#include "firmware/host/profile_yaml.h"
#include "sim_plant/analysis/profile_lint.h"
#include "sim_plant/analysis/refdata.h"
#include "sim_plant/analysis/profile_metrics.h"
#include "sim_plant/analysis/svg.h"

#define DEFAULT_MASS_KG  72.2
#define DEFAULT_STRIDE_S 1.1
#define MAX_PLOT         16

static const char usage[] =
    "usage: ankle-profile [--hw-max NM] COMMAND ...\n"
    "  check [--strict] FILE...      validate, and warn where a valid profile may still hurt\n"
    "                                (the patterns' sum or patterns + PD beyond the limit, a\n"
    "                                value that looks like a unit mistake, patterns that\n"
    "                                overlap); exit 0 only if all are valid (--strict: and\n"
    "                                without a warning)\n"
    "  show FILE                     print the profile as a table with units\n"
    "  table FILE [--step S] [--mass KG]\n"
    "                                CSV: phase,torque_ff_nm,kp_nm_per_rad,kd_nm_s_per_rad,"
    "theta_ref_rad\n"
    "  plot FILE... -o OUT.svg [--mass KG] [--ff] [--per-kg]\n"
    "                                torque vs %% gait cycle with the able-bodied band\n"
    "  fmt FILE [--stdout]           rewrite FILE in canonical form (its checksum must be valid)\n"
    "  sign FILE                     after a hand edit: check FILE, rewrite it in canonical form\n"
    "                                with a fresh checksum line, and say what was signed\n"
    "  pack FILE -o OUT.bin          the binary form for a microcontroller's flash\n"
    "                                (firmware/profile_bin.h: 584 bytes with a CRC-32;\n"
    "                                STM32F405: st-flash write OUT.bin 0x080E0000)\n"
    "--hw-max NM: hardware torque limit to validate against (default %.0f N*m).\n"
    "Exit status: 0 ok, 1 invalid profile or I/O error, 2 usage error.\n";

static float hw_max_nm = DEVICE_HW_TORQUE_MAX_NM;

static int usage_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

static int usage_error(const char *fmt, ...)
{
    fputs("ankle-profile: ", stderr);
    va_list ap;
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputs("\n(run 'ankle-profile --help')\n", stderr);
    return 2;
}

static int parse_num(const char *opt, const char *s, double lo, double hi, double *out)
{
    char *end = NULL;
    errno = 0;
    const double v = s ? strtod(s, &end) : NAN;
    if (!s || errno || end == s || *end || !isfinite(v) || v <= lo || v > hi) {
        fprintf(stderr, "ankle-profile: %s needs a number in (%g, %g], got '%s'\n", opt, lo, hi,
                s ? s : "");
        return -1;
    }
    *out = v;
    return 0;
}

static void print_load_error(const prof_yaml_error *err)
{
    char msg[600];
    prof_yaml_format_error(err, msg, sizeof msg);
    fprintf(stderr, "%s\n", msg);
}

static int load(const char *path, prof_profile *p)
{
    prof_yaml_error err;
    if (prof_yaml_load_file(path, hw_max_nm, p, &err) == 0)
        return 0;
    print_load_error(&err);
    return -1;
}

/* A profile file read whole: its bytes (for the header) and what it holds. */
typedef struct {
    char *buf;
    size_t len;
    prof_profile p;
    prof_yaml_crc crc;
} profile_file;

static int load_whole(const char *path, unsigned flags, profile_file *pf)
{
    prof_yaml_error err;
    snprintf(err.file, sizeof err.file, "%s", path);
    err.line = err.col = 0;
    if (file_read_regular(path, PROF_YAML_MAX_BYTES, &pf->buf, &pf->len, err.msg, sizeof err.msg)) {
        print_load_error(&err);
        return -1;
    }
    if (prof_yaml_load_buffer_ex(path, pf->buf, pf->len, hw_max_nm, flags, &pf->p, &err,
                                 &pf->crc) != 0) {
        print_load_error(&err);
        free(pf->buf);
        pf->buf = NULL;
        return -1;
    }
    return 0;
}

/* Write header + p canonically over path, atomically. 0, or -1 after a message. */
static int replace_profile(const char *path, const char *header, const prof_profile *p)
{
    char err[4400];
    file_replace r;
    if (file_replace_begin(&r, path, err, sizeof err) != 0) {
        fprintf(stderr, "ankle-profile: %s; %s is unchanged\n", err, path);
        return -1;
    }
    if (prof_yaml_write(r.f, header, p) != 0) {
        file_replace_abort(&r);
        fprintf(stderr, "ankle-profile: cannot write a new %s: write error; it is unchanged\n",
                path);
        return -1;
    }
    if (file_replace_commit(&r, err, sizeof err) != 0) {
        fprintf(stderr, "ankle-profile: %s%s\n", err,
                strstr(err, "replaced, but") ? "" : "; the file is unchanged");
        return -1;
    }
    return 0;
}

/* The warnings of a loaded profile, as FILE:LINE:COL: warning: ...; how many. */
static int print_warnings(const char *path, const profile_file *pf)
{
    lint_warning w[LINT_MAX_WARNINGS];
    const int n = profile_lint(&pf->p, pf->buf, pf->len, w, LINT_MAX_WARNINGS);
    for (int k = 0; k < n; k++)
        printf("%s:%d:%d: warning: %s\n", path, w[k].line, w[k].col, w[k].msg);
    return n;
}

static int cmd_check(int argc, char **argv)
{
    bool strict = false;
    int bad = 0, files = 0;
    for (int i = 0; i < argc; i++) /* --strict anywhere holds for every FILE */
        strict = strict || strcmp(argv[i], "--strict") == 0;
    for (int i = 0; i < argc; i++) {
        if (strcmp(argv[i], "--strict") == 0)
            continue;
        if (argv[i][0] == '-')
            return usage_error("check: unknown option %s", argv[i]);
        files++;
        profile_file pf = {0};
        if (load_whole(argv[i], 0, &pf) != 0) {
            bad++;
            continue;
        }
        const int warnings = print_warnings(argv[i], &pf);
        if (warnings == 0)
            printf("%s: ok (%s)\n", argv[i], pf.p.name);
        else
            printf("%s: %s (%s), %d warning%s\n", argv[i], strict ? "refused" : "valid", pf.p.name,
                   warnings, warnings == 1 ? "" : "s");
        bad += strict && warnings > 0;
        free(pf.buf);
    }
    if (files == 0)
        return usage_error("check needs at least one FILE");
    return bad ? 1 : 0;
}

static double mass_of(const prof_profile *p, double override_kg)
{
    if (override_kg > 0)
        return override_kg;
    return p->units == PROF_UNITS_NM_PER_KG ? (double)p->body_mass_kg : DEFAULT_MASS_KG;
}

static void print_gains(const pd_segment *s)
{
    printf("%10.1f %12.3f %12.2f %14.2f\n", (double)s->kp_nm_per_rad, (double)s->kd_nm_s_per_rad,
           (double)s->theta_ref_rad * 180.0 / M_PI, (double)s->omega_ref_rad_s * 180.0 / M_PI);
}

static int cmd_show(int argc, char **argv)
{
    if (argc != 1)
        return usage_error("show takes one FILE");
    prof_profile p;
    if (load(argv[0], &p))
        return 1;
    const bool per_kg = p.units == PROF_UNITS_NM_PER_KG;
    printf("%s (%s)\n  %s\n", p.name, argv[0], p.description);
    printf("  mode %s, torque units %s", p.mode == PROF_MODE_POWERED ? "powered" : "passive",
           per_kg ? "N*m/kg" : "N*m");
    if (per_kg)
        printf(", body mass %.1f kg", (double)p.body_mass_kg);
    printf("\n  angle and torque are positive in plantarflexion\n\n");
    printf("  pattern  start_%%GC  rise_%%GC  fall_%%GC %12s %10s\n",
           per_kg ? "peak_N*m/kg" : "peak", "peak_N*m");
    for (int i = 0; i < RF_NUM_PATTERNS; i++) {
        const rf_pattern *r = &p.patterns[i];
        printf("  %7d %10.2f %9.2f %9.2f %12.4f %10.2f\n", i + 1, (double)r->start * 100,
               (double)r->rise * 100, (double)r->fall * 100, (double)r->peak,
               (double)(r->peak * prof_torque_scale(&p)));
    }
    printf("\n  walk PD   from_%%GC  kp_N*m/rad  kd_N*m*s/rad  theta_ref_deg  omega_ref_deg/s\n");
    for (int i = 0; i < p.walk.n; i++) {
        printf("  %18.2f", (double)p.walk.seg[i].phase_start * 100);
        print_gains(&p.walk.seg[i]);
    }
    printf("  stand PD %9s", "");
    print_gains(&p.stand);
    printf("\n  limits: peak torque %.1f N*m, rate %.0f N*m/s, angle %.1f..%.1f deg\n",
           (double)p.limits.torque_max_nm, (double)p.limits.torque_rate_nm_per_s,
           (double)p.limits.angle_min_rad * 180.0 / M_PI,
           (double)p.limits.angle_max_rad * 180.0 / M_PI);
    prof_metrics m;
    metrics_compute(&p, DEFAULT_STRIDE_S, mass_of(&p, 0), &m);
    printf("  estimate on the able-bodied ankle trajectory, stride %.1f s:\n"
           "    peak torque %.1f N*m at %.1f %%GC; net work %+.2f J per stride "
           "(positive %.2f, negative %.2f); RMSE vs the able-bodied moment %.2f N*m\n",
           DEFAULT_STRIDE_S, m.peak_torque_nm, m.peak_phase * 100, m.net_work_j, m.positive_work_j,
           m.negative_work_j, m.rmse_vs_reference_nm);
    return 0;
}

static int cmd_table(int argc, char **argv)
{
    const char *file = NULL;
    double step = 0.01, mass = 0;
    for (int i = 0; i < argc; i++) {
        if (strcmp(argv[i], "--step") == 0) {
            if (parse_num("--step", i + 1 < argc ? argv[++i] : NULL, 0, 0.5, &step))
                return 2;
        } else if (strcmp(argv[i], "--mass") == 0) {
            if (parse_num("--mass", i + 1 < argc ? argv[++i] : NULL, 0, PROF_MASS_MAX_KG, &mass))
                return 2;
        } else if (argv[i][0] == '-') {
            return usage_error("table: unknown option %s", argv[i]);
        } else if (!file) {
            file = argv[i];
        } else {
            return usage_error("table takes one FILE, got also %s", argv[i]);
        }
    }
    if (!file)
        return usage_error("table needs a FILE");
    prof_profile p;
    if (load(file, &p))
        return 1;
    if (mass > 0) {
        if (p.units != PROF_UNITS_NM_PER_KG) {
            fprintf(stderr, "ankle-profile: %s is in N*m; --mass applies to N*m/kg profiles\n",
                    file);
            return 2;
        }
        p.body_mass_kg = (float)mass;
    }
    printf("phase,torque_ff_nm,kp_nm_per_rad,kd_nm_s_per_rad,theta_ref_rad\n");
    const long n = lround(floor(1.0 / step + 1e-9));
    for (long i = 0; i <= n; i++) {
        const double ph = (double)i * step;
        const pd_segment *g = pd_lookup(&p.walk, (float)ph);
        printf("%.6f,%.6f,%.6g,%.6g,%.9g\n", ph, (double)prof_ff_torque_nm(&p, (float)ph),
               (double)g->kp_nm_per_rad, (double)g->kd_nm_s_per_rad, (double)g->theta_ref_rad);
    }
    return 0;
}

#define PLOT_N 201

/* What the plot shows: the able-bodied band and mean (not with --ff: the
 * patterns alone are not the total moment it measures), one line per
 * profile as the firmware commands it (clamped to the profile's torque
 * limit, its dashed pair), and where the clamp cut the curve the unclamped
 * one thin and dashed; the able-bodied toe-off; --per-kg divides each by its
 * mass. */
typedef struct {
    int nf;
    const prof_profile *profs;
    double x[PLOT_N], lo[PLOT_N], hi[PLOT_N], mean[PLOT_N], y[MAX_PLOT][PLOT_N],
        raw[MAX_PLOT][PLOT_N];
    bool clamped[MAX_PLOT];
    double ymin, ymax, m_kg, toe_off_pct;
    double scale[MAX_PLOT]; /* 1, or per kg: 1 / the profile's own mass */
    bool ff_only, per_kg;
} plot_data;

#define TOE_OFF_SEARCH_FROM 0.4  /* of the cycle */
#define TOE_OFF_VGRF_BW     0.05 /* the reference's vertical force below this: the foot is off */

static double ref_toe_off_pct(void)
{
    for (int k = (int)(TOE_OFF_SEARCH_FROM * 100); k <= 100; k++)
        if (ref_interp(REF_FIELD(vgrf_bw), k / 100.0) < TOE_OFF_VGRF_BW)
            return k;
    return NAN;
}

static void widen(plot_data *d, double v)
{
    d->ymin = fmin(d->ymin, v);
    d->ymax = fmax(d->ymax, v);
}

static void plot_profile(plot_data *d, int i, double mass_override_kg)
{
    prof_profile q = d->profs[i];
    if (mass_override_kg > 0 && q.units == PROF_UNITS_NM_PER_KG)
        q.body_mass_kg = (float)mass_override_kg;
    const double lim = (double)q.limits.torque_max_nm;
    d->scale[i] = d->per_kg ? 1.0 / mass_of(&d->profs[i], mass_override_kg) : 1.0;
    for (int k = 0; k < PLOT_N; k++) {
        const double ph = k / (PLOT_N - 1.0);
        const double tau = d->ff_only ? (double)prof_ff_torque_nm(&q, (float)ph)
                                      : metrics_torque_nm(&q, ph, DEFAULT_STRIDE_S);
        d->raw[i][k] = d->scale[i] * tau;
        d->y[i][k] = d->scale[i] * fmax(-lim, fmin(lim, tau));
        d->clamped[i] |= fabs(tau) > lim;
        widen(d, d->raw[i][k]);
    }
}

static void plot_compute(plot_data *d, double mass_override_kg)
{
    d->m_kg = mass_of(&d->profs[0], mass_override_kg);
    const double ref_scale = d->per_kg ? 1.0 : d->m_kg;
    d->ymin = d->ymax = 0;
    d->toe_off_pct = ref_toe_off_pct();
    for (int k = 0; k < PLOT_N; k++) {
        const double ph = k / (PLOT_N - 1.0);
        d->x[k] = 100.0 * ph;
        d->mean[k] = ref_scale * ref_ankle_moment_nm_kg(ph);
        const double sd = ref_scale * ref_ankle_moment_sd_nm_kg(ph);
        d->lo[k] = d->mean[k] - sd;
        d->hi[k] = d->mean[k] + sd;
        if (!d->ff_only) {
            widen(d, d->lo[k]);
            widen(d, d->hi[k]);
        }
    }
    for (int i = 0; i < d->nf; i++) {
        d->clamped[i] = false;
        plot_profile(d, i, mass_override_kg);
        const double lim = d->scale[i] * (double)d->profs[i].limits.torque_max_nm;
        widen(d, 1.05 * lim);
        widen(d, -1.05 * lim);
    }
    svg_nice_range(&d->ymin, &d->ymax);
}

static void plot_curves(svg_panel *panel, const plot_data *d)
{
    for (int i = 0; i < d->nf; i++) {
        char label[PROF_NAME_LEN + 64];
        svg_line(panel, d->x, d->y[i], PLOT_N, svg_color(i), 2.0, NULL);
        svg_legend(panel, d->profs[i].name, svg_color(i), false);
        if (d->clamped[i]) {
            svg_line(panel, d->x, d->raw[i], PLOT_N, svg_color(i), 0.8, "2 2");
            snprintf(label, sizeof label, "%s before the clamp", d->profs[i].name);
            svg_legend(panel, label, svg_color(i), false);
        }
        const double lim = d->scale[i] * (double)d->profs[i].limits.torque_max_nm;
        svg_hline(panel, lim, svg_color(i), "8 4");
        svg_hline(panel, -lim, svg_color(i), "8 4");
        snprintf(label, sizeof label, "%s limit +-%.0f N*m", d->profs[i].name,
                 (double)d->profs[i].limits.torque_max_nm);
        svg_legend(panel, label, svg_color(i), false);
    }
}

static void plot_write(FILE *f, const plot_data *d)
{
    char title[160];
    snprintf(title, sizeof title, "Ankle torque over the gait cycle (%s, %.1f kg)",
             d->ff_only ? "rise-fall patterns only" : "patterns + PD on the able-bodied trajectory",
             d->m_kg);
    svg_begin(f, 900, 520, title);
    svg_panel panel;
    svg_panel_begin(&panel, f, 10, 35, 880, 480, 0, 100, d->ymin, d->ymax, "gait cycle (%)",
                    d->per_kg ? "ankle torque, plantarflexion + (N*m/kg)"
                              : "ankle torque, plantarflexion + (N*m)");
    if (!d->ff_only) {
        svg_band(&panel, d->x, d->lo, d->hi, PLOT_N, "#888888", 0.3);
        svg_line(&panel, d->x, d->mean, PLOT_N, "#555555", 1.0, "4 3");
        svg_legend(&panel, "able-bodied mean +- 1 SD", "#888888", true);
    }
    svg_vline(&panel, d->toe_off_pct, "#555555", "3 3");
    svg_legend(&panel, "- - able-bodied toe-off", "#555555", false);
    plot_curves(&panel, d);
    svg_end(f);
}

/* A device or a pipe (-o /dev/stdout) is written in place, every write checked. */
static int plot_in_place(const char *out, const plot_data *d)
{
    FILE *f = fopen(out, "w");
    if (!f) {
        fprintf(stderr, "ankle-profile: cannot open %s: %s\n", out, strerror(errno));
        return 1;
    }
    plot_write(f, d);
    const bool bad = ferror(f) != 0;
    if (fclose(f) != 0 || bad) {
        fprintf(stderr, "ankle-profile: %s: write error\n", out);
        return 1;
    }
    return 0;
}

/* A regular file (or a new one) is replaced atomically. */
static int plot_replace(const char *out, const plot_data *d)
{
    char err[4400];
    file_replace r;
    if (file_replace_begin(&r, out, err, sizeof err) != 0) {
        fprintf(stderr, "ankle-profile: %s\n", err);
        return 1;
    }
    plot_write(r.f, d);
    if (file_replace_commit(&r, err, sizeof err) != 0) {
        fprintf(stderr, "ankle-profile: %s\n", err);
        return 1;
    }
    return 0;
}

static int cmd_plot(int argc, char **argv)
{
    const char *files[MAX_PLOT], *out = NULL;
    static plot_data d;
    static prof_profile profs[MAX_PLOT];
    double mass = 0;
    d.nf = 0;
    d.ff_only = d.per_kg = false;
    for (int i = 0; i < argc; i++) {
        if (strcmp(argv[i], "-o") == 0) {
            if (i + 1 >= argc)
                return usage_error("plot: -o needs a file");
            out = argv[++i];
        } else if (strcmp(argv[i], "--mass") == 0) {
            if (parse_num("--mass", i + 1 < argc ? argv[++i] : NULL, 0, PROF_MASS_MAX_KG, &mass))
                return 2;
        } else if (strcmp(argv[i], "--ff") == 0) {
            d.ff_only = true;
        } else if (strcmp(argv[i], "--per-kg") == 0) {
            d.per_kg = true;
        } else if (argv[i][0] == '-') {
            return usage_error("plot: unknown option %s", argv[i]);
        } else if (d.nf < MAX_PLOT) {
            files[d.nf++] = argv[i];
        } else {
            return usage_error("plot: at most 16 files");
        }
    }
    if (d.nf == 0 || !out)
        return usage_error("plot needs FILE... and -o OUT.svg");
    for (int i = 0; i < d.nf; i++)
        if (load(files[i], &profs[i]))
            return 1;
    d.profs = profs;
    plot_compute(&d, mass);
    struct stat st;
    if (stat(out, &st) == 0 && !S_ISREG(st.st_mode))
        return plot_in_place(out, &d);
    return plot_replace(out, &d);
}

static int cmd_fmt(int argc, char **argv)
{
    const char *file = NULL;
    bool to_stdout = false;
    for (int i = 0; i < argc; i++) {
        if (strcmp(argv[i], "--stdout") == 0)
            to_stdout = true;
        else if (!file && argv[i][0] != '-')
            file = argv[i];
        else
            return usage_error("fmt: unexpected argument %s", argv[i]);
    }
    if (!file)
        return usage_error("fmt needs a FILE");
    profile_file pf;
    if (load_whole(file, 0, &pf))
        return 1;
    char *header = sy_leading_comments(pf.buf, pf.len);
    free(pf.buf);
    int rc;
    if (!header) {
        fprintf(stderr, "ankle-profile: out of memory\n");
        rc = 1;
    } else if (to_stdout) {
        rc = prof_yaml_write(stdout, header, &pf.p) ? 1 : 0; /* flush checked in main */
    } else {
        rc = replace_profile(file, header, &pf.p) ? 1 : 0;
    }
    free(header);
    return rc;
}

static const char *crc_was(prof_yaml_crc c)
{
    switch (c) {
    case PROF_YAML_CRC_VALID:
        return "was valid";
    case PROF_YAML_CRC_MISSING:
        return "was missing";
    case PROF_YAML_CRC_MALFORMED:
        return "was malformed";
    case PROF_YAML_CRC_MISMATCH:
        return "was wrong (the content changed after it was signed)";
    }
    return "was unknown";
}

/* The only command that accepts a missing or stale checksum: the file is
 * validated in full, rewritten canonically with a fresh trailer, and what
 * was signed is printed so that the user can check it is what they meant. */
static int cmd_sign(int argc, char **argv)
{
    if (argc != 1 || argv[0][0] == '-')
        return usage_error("sign takes one FILE");
    const char *file = argv[0];
    profile_file pf;
    if (load_whole(file, PROF_YAML_ACCEPT_UNSIGNED, &pf))
        return 1;
    char *header = sy_leading_comments(pf.buf, pf.len);
    free(pf.buf);
    if (!header) {
        fprintf(stderr, "ankle-profile: out of memory\n");
        return 1;
    }
    const int rc = replace_profile(file, header, &pf.p);
    free(header);
    if (rc != 0)
        return 1;
    const prof_profile *p = &pf.p;
    printf("%s: signed \"%s\", mode %s, peak torque limit %g N*m, angle limits %g..%g deg; the "
           "checksum %s\n",
           file, p->name, p->mode == PROF_MODE_POWERED ? "powered" : "passive",
           (double)p->limits.torque_max_nm,
           round((double)p->limits.angle_min_rad * 1800.0 / M_PI) / 10.0,
           round((double)p->limits.angle_max_rad * 1800.0 / M_PI) / 10.0, crc_was(pf.crc));
    return 0;
}

/* The binary form of a valid, signed profile, written atomically; it is
 * decoded back and compared before it is written. */
static int cmd_pack(int argc, char **argv)
{
    const char *file = NULL, *out = NULL;
    for (int i = 0; i < argc; i++) {
        if (strcmp(argv[i], "-o") == 0 && i + 1 < argc)
            out = argv[++i];
        else if (!file && argv[i][0] != '-')
            file = argv[i];
        else
            return usage_error("pack: unexpected argument %s", argv[i]);
    }
    if (!file || !out)
        return usage_error("pack needs FILE and -o OUT.bin");
    prof_profile p, back;
    if (load(file, &p) != 0)
        return 1;
    uint8_t bin[PROF_BIN_SIZE];
    const size_t n = prof_bin_encode(&p, bin);
    const prof_bin_error e = prof_bin_decode(bin, n, hw_max_nm, &back);
    if (e != PROF_BIN_OK) {
        fprintf(stderr, "ankle-profile: %s: the binary form does not decode: %s\n", file,
                prof_bin_error_text(e));
        return 1;
    }
    char err[4400];
    file_replace r;
    if (file_replace_begin(&r, out, err, sizeof err) != 0) {
        fprintf(stderr, "ankle-profile: %s\n", err);
        return 1;
    }
    if (fwrite(bin, 1, n, r.f) != n) {
        file_replace_abort(&r);
        fprintf(stderr, "ankle-profile: cannot write %s\n", out);
        return 1;
    }
    if (file_replace_commit(&r, err, sizeof err) != 0) {
        fprintf(stderr, "ankle-profile: %s\n", err);
        return 1;
    }
    printf("%s: packed \"%s\" into %s (%zu bytes, crc32 %08x)\n", file, p.name, out, n,
           (unsigned)prof_crc32(bin, n - 4));
    return 0;
}

/* Standard output is checked once at the end: a buffered write to a full
 * device only fails when it is flushed. */
static int finish_stdout(int rc)
{
    if (fflush(stdout) != 0 || ferror(stdout)) {
        fprintf(stderr, "ankle-profile: error writing standard output: %s\n", strerror(errno));
        return rc ? rc : 1;
    }
    return rc;
}

int main(int argc, char **argv)
{
    int i = 1;
    while (i < argc && argv[i][0] == '-') {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            printf(usage, (double)DEVICE_HW_TORQUE_MAX_NM);
            return finish_stdout(0);
        }
        if (strcmp(argv[i], "--version") == 0) {
            printf("ankle-profile %s\n", ankle_version);
            return finish_stdout(0);
        }
        if (strcmp(argv[i], "--hw-max") == 0) {
            double v;
            if (parse_num("--hw-max", i + 1 < argc ? argv[i + 1] : NULL, 0, 1000, &v))
                return 2;
            hw_max_nm = (float)v;
            i += 2;
            continue;
        }
        return usage_error("unknown option %s", argv[i]);
    }
    if (i >= argc)
        return usage_error("missing COMMAND");
    static const struct {
        const char *name;
        int (*fn)(int, char **);
    } cmds[] = {{"check", cmd_check}, {"show", cmd_show}, {"table", cmd_table}, {"plot", cmd_plot},
                {"fmt", cmd_fmt},     {"sign", cmd_sign}, {"pack", cmd_pack}};
    for (size_t c = 0; c < sizeof cmds / sizeof cmds[0]; c++)
        if (strcmp(argv[i], cmds[c].name) == 0)
            return finish_stdout(cmds[c].fn(argc - i - 1, argv + i + 1));
    return usage_error("unknown command %s", argv[i]);
}
