/* SPDX-License-Identifier: Apache-2.0 */
#include "sim_plant/analysis/run_report.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "firmware/host/profile_yaml.h"
#include "sim_plant/analysis/refdata.h"
#include "sim_plant/analysis/profile_metrics.h"
#include "sim_plant/analysis/svg.h"

#define WIDTH_PX       1000
#define HEAD_TOP_PX    44
#define HEAD_LINE_PX   18
#define GAIT_PANEL_PX  300
#define EVENT_PANEL_PX 230
#define TABLE_LINE_PX  18
#define TABLE_ROWS_MAX 32
#define LIMIT_COLOR    "#000000"
#define REF_COLOR      "#888888"
#define REF_LINE_COLOR "#555555"
#define TEXT_COLOR     "#222222"
#define BAND_OPACITY   0.18
#define REF_OPACITY    0.25

/* ---- reading ---------------------------------------------------------------------- */

static double summary_number(const json_t *summary, const char *key)
{
    const json_t *v = summary ? json_object_get(summary, key) : NULL;
    return json_is_number(v) ? json_number_value(v) : NAN;
}

/* What a SIL run injected and when it took effect (summary.json's
 * time_to_safe_ms), as events of the run. */
static void expect_injected(run_events *ev, const json_t *summary)
{
    const json_t *list = summary ? json_object_get(summary, "time_to_safe_ms") : NULL;
    size_t i;
    const json_t *f;
    json_array_foreach(list, i, f)
    {
        const json_t *name = json_object_get(f, "fault"), *t = json_object_get(f, "t_applied_s");
        if (json_is_true(json_object_get(f, "applied")) && json_is_string(name) &&
            json_is_number(t))
            run_events_expect(ev, json_number_value(t), json_string_value(name));
    }
}

#define PROFILE_KEY       ", profile "
#define PROFILE_HW_MAX_NM 1000.0f /* the profile as it is: the device's own limit applied it */

/* The profile the run names, if it reads: summary.json's "profile", else
 * the source's ", profile PATH,". */
static void read_profile_of(report_run *run)
{
    char path[RUN_TEXT_MAX] = "";
    const json_t *p = run->summary ? json_object_get(run->summary, "profile") : NULL;
    const char *at = strstr(run->source, PROFILE_KEY);
    if (json_is_string(p))
        snprintf(path, sizeof path, "%s", json_string_value(p));
    else if (at)
        snprintf(path, sizeof path, "%.*s", (int)strcspn(at + strlen(PROFILE_KEY), ","),
                 at + strlen(PROFILE_KEY));
    prof_yaml_error e;
    run->has_profile =
        path[0] && prof_yaml_load_file(path, PROFILE_HW_MAX_NM, &run->profile, &e) == 0;
}

static int read_rows(report_run *run, run_reader *rd, char *err, size_t n)
{
    run_row row;
    double t0 = NAN;
    int rc;
    while ((rc = run_next(rd, &row, err, n)) == 1) {
        if (isnan(t0))
            t0 = row.v[RUN_T_S];
        run->duration_s = row.v[RUN_T_S] - t0;
        run->rows++;
        strides_add(&run->st, &row);
        run_events_add(&run->ev, &row);
    }
    return rc;
}

int report_read_run(report_run *run, const char *path, json_t *summary, char *err, size_t n)
{
    memset(run, 0, sizeof *run);
    run->summary = summary;
    run_reader rd;
    if (run_open(&rd, path, err, n) != 0)
        return -1;
    snprintf(run->path, sizeof run->path, "%s", path);
    snprintf(run->version, sizeof run->version, "%s", rd.version);
    snprintf(run->source, sizeof run->source, "%s", rd.source);
    run->body_mass_kg = rd.body_mass_kg;
    run->sil = rd.sil;
    int rc = -1;
    if (strides_init(&run->st) != 0 ||
        run_events_init(&run->ev, summary_number(summary, "t_fell_s")) != 0)
        snprintf(err, n, "%s: out of memory", path);
    else {
        expect_injected(&run->ev, summary);
        rc = read_rows(run, &rd, err, n);
        read_profile_of(run);
    }
    run->cut_line = rd.cut_line;
    run_close(&rd);
    return rc < 0 ? -1 : 0;
}

void report_free_run(report_run *run)
{
    strides_free(&run->st);
    run_events_free(&run->ev);
    json_decref(run->summary);
    run->summary = NULL;
}

/* ---- the measures ---------------------------------------------------------------------- */

typedef struct {
    char name[96];
    double v[REPORT_RUNS_MAX], sd[REPORT_RUNS_MAX]; /* sd NaN: a single value */
    int decimals;
} table_row;

typedef struct {
    const char *key, *name;
    int decimals;
} summary_field;

static const summary_field summary_fields[] = {
    {"walking_speed_m_s", "walking speed (m/s)", 2},
    {"metabolic_cost_j_per_kg_m", "metabolic cost (J/(kg*m))", 2},
    {"knee_load_peak_bw_intact", "knee load peak, intact leg (BW)", 2},
    {"knee_load_peak_bw_residual", "knee load peak, prosthetic leg (BW)", 2},
    {"torque_tracking_rmse_nm", "torque tracking RMSE (N*m)", 2},
    {"t_fell_s", "fell at (s)", 2},
};
#define N_SUMMARY_FIELDS (sizeof summary_fields / sizeof summary_fields[0])

static bool measure_massy(stride_measure_id m)
{
    return m == STRIDE_PEAK_TORQUE_NM || m == STRIDE_PEAK_POWER_W || m == STRIDE_POSITIVE_WORK_J ||
           m == STRIDE_NEGATIVE_WORK_J;
}

/* Torque, power and work per kilogram with per_kg. */
static double measure_scale(const report_run *r, stride_measure_id m, bool per_kg)
{
    return per_kg && measure_massy(m) ? 1.0 / r->body_mass_kg : 1.0;
}

/* "peak power (W)" or, per kg, "peak power (W/kg)". */
static void measure_name(stride_measure_id m, bool per_kg, char *out, size_t n)
{
    const char *name = strides_measure_name(m), *paren = strrchr(name, ')');
    if (per_kg && measure_massy(m) && paren)
        snprintf(out, n, "%.*s/kg)", (int)(paren - name), name);
    else
        snprintf(out, n, "%s", name);
}

static int table_strides(const report_run *runs, int n, const report_options *o, table_row *t)
{
    int k = 0;
    snprintf(t[k].name, sizeof t[k].name, "strides counted");
    snprintf(t[k + 1].name, sizeof t[k + 1].name,
             "strides rejected (not ACTIVE, fault, gap, length)");
    for (int i = 0; i < n; i++) {
        t[k].v[i] = runs[i].st.strides;
        t[k + 1].v[i] = runs[i].st.rejected;
        t[k].sd[i] = t[k + 1].sd[i] = NAN;
    }
    t[k].decimals = t[k + 1].decimals = 0;
    k += 2;
    for (stride_measure_id m = 0; m < STRIDE_NMEASURES; m++, k++) {
        measure_name(m, o->per_kg, t[k].name, sizeof t[k].name);
        t[k].decimals = m == STRIDE_TIME_S ? 3 : 2;
        for (int i = 0; i < n; i++) {
            strides_measure(&runs[i].st, m, &t[k].v[i], &t[k].sd[i]);
            t[k].v[i] *= measure_scale(&runs[i], m, o->per_kg);
            t[k].sd[i] *= measure_scale(&runs[i], m, o->per_kg);
        }
    }
    return k;
}

static int table_summary(const report_run *runs, int n, table_row *t)
{
    int k = 0;
    for (size_t f = 0; f < N_SUMMARY_FIELDS; f++) {
        bool any = false;
        for (int i = 0; i < n; i++) {
            t[k].v[i] = summary_number(runs[i].summary, summary_fields[f].key);
            t[k].sd[i] = NAN;
            any = any || isfinite(t[k].v[i]);
        }
        if (!any)
            continue;
        snprintf(t[k].name, sizeof t[k].name, "%s", summary_fields[f].name);
        t[k++].decimals = summary_fields[f].decimals;
    }
    snprintf(t[k].name, sizeof t[k].name, "faults latched");
    snprintf(t[k + 1].name, sizeof t[k + 1].name, "duration (s)");
    for (int i = 0; i < n; i++) {
        t[k].v[i] = runs[i].ev.faults_seen;
        t[k + 1].v[i] = runs[i].duration_s;
        t[k].sd[i] = t[k + 1].sd[i] = NAN;
    }
    t[k].decimals = 0;
    t[k + 1].decimals = 1;
    return k + 2;
}

static int build_table(const report_run *runs, int n, const report_options *o, table_row *t)
{
    const int k = table_strides(runs, n, o, t);
    return k + table_summary(runs, n, t + k);
}

/* "12.34 +- 0.56", "12.34 (+1.20)" against the first run, or "-". */
static void cell(const table_row *t, int i, bool with_diff, char *out, size_t n)
{
    const double v = t->v[i];
    if (!isfinite(v)) {
        snprintf(out, n, "-");
        return;
    }
    /* beyond 1e9 in %g: %f's hundreds of digits would be cut to a wrong number */
    const bool big =
        fabs(v) >= 1e9 || fabs(t->sd[i]) >= 1e9 || (with_diff && i > 0 && fabs(v - t->v[0]) >= 1e9);
    const int d = big ? 4 : t->decimals;
    int k = snprintf(out, n, big ? "%.*g" : "%.*f", d, v);
    if (isfinite(t->sd[i]) && k > 0 && (size_t)k < n)
        k += snprintf(out + k, n - (size_t)k, big ? " +- %.*g" : " +- %.*f", d, t->sd[i]);
    if (with_diff && i > 0 && isfinite(t->v[0]) && k > 0 && (size_t)k < n)
        snprintf(out + k, n - (size_t)k, big ? " (%+.*g)" : " (%+.*f)", d, v - t->v[0]);
}

/* ---- the gait cycle --------------------------------------------------------------- */

typedef enum { PANEL_TORQUE, PANEL_ANGLE, PANEL_POWER } panel_kind;

typedef struct {
    stride_curve curve;
    size_t ref_mean, ref_sd; /* refdata fields */
    const char *label, *label_kg;
    bool massy;
} panel_spec;

static const panel_spec panels[] = {
    [PANEL_TORQUE] = {STRIDE_TORQUE_JOINT, REF_FIELD(ankle_moment_nm_kg),
                      REF_FIELD(ankle_moment_sd), "ankle torque, plantarflexion + (N*m)",
                      "ankle torque, plantarflexion + (N*m/kg)", true},
    [PANEL_ANGLE] = {STRIDE_ANGLE, REF_FIELD(ankle_angle_deg), REF_FIELD(ankle_angle_sd),
                     "ankle angle, plantarflexion + (deg)", "ankle angle, plantarflexion + (deg)",
                     false},
    [PANEL_POWER] = {STRIDE_POWER, REF_FIELD(ankle_power_w_kg), REF_FIELD(ankle_power_sd),
                     "ankle power, generation + (W)", "ankle power, generation + (W/kg)", true},
};

static double ref_value(const panel_spec *ps, int k, bool sd)
{
    const double v = ref_interp(sd ? ps->ref_sd : ps->ref_mean, k / (STRIDES_BINS - 1.0));
    if (ps->curve == STRIDE_ANGLE && !sd)
        return -(v + REF_ANKLE_OFFSET_DEG); /* the data set: dorsiflexion + */
    return v;
}

typedef struct {
    double x[STRIDES_BINS], m[REPORT_RUNS_MAX][STRIDES_BINS], lo[REPORT_RUNS_MAX][STRIDES_BINS],
        hi[REPORT_RUNS_MAX][STRIDES_BINS];
    double ref[STRIDES_BINS], ref_lo[STRIDES_BINS], ref_hi[STRIDES_BINS];
    double y0, y1;
} panel_data;

static void widen(panel_data *d, double v)
{
    if (isfinite(v)) {
        d->y0 = fmin(d->y0, v);
        d->y1 = fmax(d->y1, v);
    }
}

static void fill_panel(panel_data *d, const panel_spec *ps, const report_run *runs, int n,
                       const report_options *o)
{
    const double ref_scale = ps->massy && !o->per_kg ? runs[0].body_mass_kg : 1.0;
    d->y0 = d->y1 = 0;
    for (int k = 0; k < STRIDES_BINS; k++) {
        d->x[k] = k;
        d->ref[k] = ref_scale * ref_value(ps, k, false);
        d->ref_lo[k] = d->ref[k] - ref_scale * ref_value(ps, k, true);
        d->ref_hi[k] = d->ref[k] + ref_scale * ref_value(ps, k, true);
        widen(d, d->ref_lo[k]);
        widen(d, d->ref_hi[k]);
    }
    for (int i = 0; i < n; i++) {
        double sd[STRIDES_BINS];
        const double s = ps->massy && o->per_kg ? 1.0 / runs[i].body_mass_kg : 1.0;
        strides_curve(&runs[i].st, ps->curve, d->m[i], sd);
        for (int k = 0; k < STRIDES_BINS; k++) {
            d->m[i][k] *= s;
            d->lo[i][k] = d->m[i][k] - s * sd[k];
            d->hi[i][k] = d->m[i][k] + s * sd[k];
            widen(d, d->lo[i][k]);
            widen(d, d->hi[i][k]);
        }
    }
}

static void draw_limits(svg_panel *p, const report_run *runs, const report_options *o)
{
    if (!isfinite(o->torque_limit_nm))
        return;
    const double lim = o->torque_limit_nm / (o->per_kg ? runs[0].body_mass_kg : 1.0);
    svg_hline(p, lim, LIMIT_COLOR, "8 4");
    svg_hline(p, -lim, LIMIT_COLOR, "8 4");
    char label[64];
    snprintf(label, sizeof label, "torque limit +-%.0f N*m", o->torque_limit_nm);
    svg_legend(p, label, LIMIT_COLOR, false);
}

static void draw_gait_panel(FILE *f, double top, panel_kind kind, const report_run *runs, int n,
                            const report_options *o)
{
    const panel_spec *ps = &panels[kind];
    panel_data d;
    fill_panel(&d, ps, runs, n, o);
    if (kind == PANEL_TORQUE && isfinite(o->torque_limit_nm)) {
        const double lim = o->torque_limit_nm / (o->per_kg ? runs[0].body_mass_kg : 1.0);
        widen(&d, 1.05 * lim);
        widen(&d, -1.05 * lim);
    }
    svg_nice_range(&d.y0, &d.y1);
    svg_panel p;
    svg_panel_begin(&p, f, 10, top, WIDTH_PX - 20, GAIT_PANEL_PX, 0, 100, d.y0, d.y1,
                    "gait cycle, heel strike to heel strike (%)",
                    o->per_kg ? ps->label_kg : ps->label);
    svg_band(&p, d.x, d.ref_lo, d.ref_hi, STRIDES_BINS, REF_COLOR, REF_OPACITY);
    svg_line(&p, d.x, d.ref, STRIDES_BINS, REF_LINE_COLOR, 1.0, "4 3");
    svg_legend(&p, "able-bodied mean +- 1 SD", REF_COLOR, true);
    for (int i = 0; i < n; i++) {
        char label[RUN_TEXT_MAX + 32];
        snprintf(label, sizeof label, "%s (n = %d)", runs[i].label, runs[i].st.strides);
        svg_band(&p, d.x, d.lo[i], d.hi[i], STRIDES_BINS, svg_color(i), BAND_OPACITY);
        svg_line(&p, d.x, d.m[i], STRIDES_BINS, svg_color(i), 2.0, NULL);
        svg_legend(&p, label, svg_color(i), false);
        double toe, toe_sd;
        strides_measure(&runs[i].st, STRIDE_TOE_OFF_PCT, &toe, &toe_sd);
        svg_vline(&p, toe, svg_color(i), "3 3");
    }
    svg_legend(&p, "- - toe-off (mean)", TEXT_COLOR, false);
    if (kind == PANEL_TORQUE)
        draw_limits(&p, runs, o);
}

/* The profiles, as the firmware commands them on the able-bodied path. */
static void draw_profile_panel(FILE *f, double top, const report_run *runs, int n,
                               const report_options *o)
{
    panel_data d;
    fill_panel(&d, &panels[PANEL_TORQUE], runs, 0, o);
    for (int i = 0; i < n; i++) {
        if (!runs[i].has_profile)
            continue;
        const prof_profile *q = &runs[i].profile;
        const double lim = q->limits.torque_max_nm,
                     s = o->per_kg ? 1.0 / runs[i].body_mass_kg : 1.0;
        for (int k = 0; k < STRIDES_BINS; k++) {
            const double tau = metrics_torque_nm(q, k / (STRIDES_BINS - 1.0), REF_STRIDE_S);
            d.m[i][k] = s * fmax(-lim, fmin(lim, tau));
            widen(&d, d.m[i][k]);
        }
    }
    svg_nice_range(&d.y0, &d.y1);
    svg_panel p;
    svg_panel_begin(&p, f, 10, top, WIDTH_PX - 20, GAIT_PANEL_PX, 0, 100, d.y0, d.y1,
                    "gait cycle (%), the able-bodied path",
                    o->per_kg ? "the profile's torque, plantarflexion + (N*m/kg)"
                              : "the profile's torque, plantarflexion + (N*m)");
    svg_band(&p, d.x, d.ref_lo, d.ref_hi, STRIDES_BINS, REF_COLOR, REF_OPACITY);
    svg_legend(&p, "able-bodied moment +- 1 SD", REF_COLOR, true);
    for (int i = 0; i < n; i++) {
        if (!runs[i].has_profile)
            continue;
        char label[RUN_TEXT_MAX + PROF_NAME_LEN + 8];
        snprintf(label, sizeof label, "%s: '%s'", runs[i].label, runs[i].profile.name);
        svg_line(&p, d.x, d.m[i], STRIDES_BINS, svg_color(i), 2.0, "6 2");
        svg_legend(&p, label, svg_color(i), false);
    }
}

static bool any_profile(const report_run *runs, int n)
{
    for (int i = 0; i < n; i++)
        if (runs[i].has_profile)
            return true;
    return false;
}

/* ---- around each event -------------------------------------------------------------- */

/* Milliseconds from the event to the first row in FAULT; NaN if none. */
static double ms_to_fault_state(const run_event *ev)
{
    for (int i = 0; i < ev->nrows; i++)
        if (ev->rows[i].t_s >= ev->t_s && ev->rows[i].state == FW_FAULT)
            return 1e3 * (ev->rows[i].t_s - ev->t_s);
    return NAN;
}

static void draw_event(FILE *f, double top, const report_run *run, int color, const run_event *ev)
{
    double *x = malloc(3 * EVENTS_ROWS_MAX * sizeof *x);
    if (!x)
        return;
    double *cmd = x + EVENTS_ROWS_MAX, *joint = cmd + EVENTS_ROWS_MAX, y0 = 0, y1 = 0;
    for (int i = 0; i < ev->nrows; i++) {
        x[i] = ev->rows[i].t_s - ev->t_s;
        cmd[i] = ev->rows[i].torque_cmd_nm;
        joint[i] = ev->rows[i].torque_joint_nm;
        for (int c = 0; c < 2; c++) { /* an infinite value would make the scale NaN */
            const double v = c ? joint[i] : cmd[i];
            if (isfinite(v)) {
                y0 = fmin(y0, v);
                y1 = fmax(y1, v);
            }
        }
    }
    svg_nice_range(&y0, &y1);
    char title[2 * RUN_TEXT_MAX + 96];
    const double ms = ms_to_fault_state(ev);
    int k = snprintf(title, sizeof title, "%s: %s%s at %.3f s", run->label,
                     ev->kind == EVENT_FALL ? ""
                                            : (ev->kind == EVENT_INJECTED ? "injected " : "fault "),
                     ev->what, ev->t_s);
    if (isfinite(ms) && k > 0 && (size_t)k < sizeof title)
        snprintf(title + k, sizeof title - (size_t)k, ", state FAULT after %.0f ms", ms);
    svg_text(f, WIDTH_PX / 2.0, top + 14, "middle", TEXT_COLOR, title);
    svg_panel p;
    svg_panel_begin(&p, f, 10, top + 18, WIDTH_PX - 20, EVENT_PANEL_PX - 18, -EVENTS_PRE_S,
                    EVENTS_POST_S, y0, y1, "time from the event (s)", "torque (N*m)");
    svg_line(&p, x, cmd, ev->nrows, svg_color(color), 2.0, NULL);
    svg_legend(&p, "commanded", svg_color(color), false);
    svg_line(&p, x, joint, ev->nrows, svg_color(color), 1.2, "5 3");
    svg_legend(&p, run->sil ? "delivered" : "drive's estimate", svg_color(color), false);
    svg_vline(&p, 0, LIMIT_COLOR, "2 2");
    free(x);
}

static int count_events(const report_run *runs, int n)
{
    int k = 0;
    for (int i = 0; i < n; i++)
        k += runs[i].ev.kept;
    return k;
}

/* ---- the page ---------------------------------------------------------------------- */

static void draw_head(FILE *f, const report_run *runs, int n)
{
    for (int i = 0; i < n; i++) {
        char line[4 * RUN_TEXT_MAX];
        snprintf(line, sizeof line,
                 "%s: %s (ankle-ctl %s), %.1f s, %lu rows, %d strides (%d rejected)", runs[i].label,
                 runs[i].source, runs[i].version, runs[i].duration_s, runs[i].rows,
                 runs[i].st.strides, runs[i].st.rejected);
        svg_text(f, 20, HEAD_TOP_PX + HEAD_LINE_PX * i, "start", svg_color(i), line);
    }
}

/* With more than TABLE_ONE_LINE_RUNS runs a cell's difference to the first
 * run goes on a second line: a column is too narrow for both. */
#define TABLE_ONE_LINE_RUNS 3

static int table_lines_per_row(int n)
{
    return n > TABLE_ONE_LINE_RUNS ? 2 : 1;
}

static void draw_table(FILE *f, double top, const table_row *t, int rows, int n)
{
    const double name_w = 300, col_w = (WIDTH_PX - 40 - name_w) / n;
    const int lines = table_lines_per_row(n);
    for (int r = 0; r < rows; r++) {
        const double y = top + TABLE_LINE_PX * (lines * r + 1);
        svg_text(f, 20, y, "start", TEXT_COLOR, t[r].name);
        for (int i = 0; i < n; i++) {
            char c[96];
            cell(&t[r], i, lines == 1, c, sizeof c);
            svg_text(f, 20 + name_w + col_w * i, y, "start", svg_color(i), c);
            if (lines == 2 && i > 0 && isfinite(t[r].v[i]) && isfinite(t[r].v[0])) {
                const double d = t[r].v[i] - t[r].v[0];
                if (fabs(d) >= 1e9)
                    snprintf(c, sizeof c, "(%+.4g)", d);
                else
                    snprintf(c, sizeof c, "(%+.*f)", t[r].decimals, d);
                svg_text(f, 20 + name_w + col_w * i, y + TABLE_LINE_PX, "start", svg_color(i), c);
            }
        }
    }
}

static int check_mass(const report_run *runs, int n, const report_options *o, char *err,
                      size_t errn)
{
    for (int i = 0; i < n; i++)
        if ((o->per_kg || i == 0) && !(runs[i].body_mass_kg > 0)) {
            snprintf(err, errn,
                     "%s: the log names no body mass (', body mass M kg' in its first line): give "
                     "--mass KG",
                     runs[i].path);
            return -1;
        }
    return 0;
}

static void title_of(const report_run *runs, int n, char *out, size_t len)
{
    int k = snprintf(out, len, "ankle-report: ");
    for (int i = 0; i < n && k > 0 && (size_t)k < len; i++)
        k += snprintf(out + k, len - (size_t)k, "%s%s", i ? " vs " : "", runs[i].label);
}

/* with_table false: the page has the table in HTML. */
static int write_svg(FILE *f, const report_run *runs, int n, const report_options *o,
                     bool with_table, char *err, size_t errn)
{
    if (check_mass(runs, n, o, err, errn) != 0)
        return -1;
    table_row t[TABLE_ROWS_MAX];
    const int rows = with_table ? build_table(runs, n, o, t) : -2;
    const double gait_top = HEAD_TOP_PX + HEAD_LINE_PX * n;
    const int gait_panels = any_profile(runs, n) ? 4 : 3;
    const double events_top = gait_top + gait_panels * GAIT_PANEL_PX;
    const double table_top = events_top + EVENT_PANEL_PX * count_events(runs, n) + 10;
    const int height = (int)(table_top + TABLE_LINE_PX * (table_lines_per_row(n) * rows + 2));
    char title[REPORT_RUNS_MAX * RUN_TEXT_MAX];
    title_of(runs, n, title, sizeof title);
    svg_begin(f, WIDTH_PX, height, title);
    draw_head(f, runs, n);
    for (panel_kind k = PANEL_TORQUE; k <= PANEL_POWER; k++)
        draw_gait_panel(f, gait_top + GAIT_PANEL_PX * k, k, runs, n, o);
    if (gait_panels == 4)
        draw_profile_panel(f, gait_top + 3 * GAIT_PANEL_PX, runs, n, o);
    double top = events_top;
    for (int i = 0; i < n; i++)
        for (int e = 0; e < runs[i].ev.kept; e++, top += EVENT_PANEL_PX)
            draw_event(f, top, &runs[i], i, &runs[i].ev.ev[e]);
    if (with_table)
        draw_table(f, table_top, t, rows, n);
    svg_end(f);
    return 0;
}

int report_write_svg(FILE *f, const report_run *runs, int n, const report_options *o, char *err,
                     size_t errn)
{
    return write_svg(f, runs, n, o, true, err, errn);
}

static void html_table(FILE *f, const report_run *runs, int n, const report_options *o)
{
    table_row t[TABLE_ROWS_MAX];
    const int rows = build_table(runs, n, o, t);
    fputs("<table>\n<tr><th>measure</th>", f);
    for (int i = 0; i < n; i++) {
        fprintf(f, "<th style=\"color:%s\">", svg_color(i));
        svg_escaped(f, runs[i].label);
        fputs(i ? " (difference to the first)</th>" : "</th>", f);
    }
    fputs("</tr>\n", f);
    for (int r = 0; r < rows; r++) {
        fputs("<tr><td>", f);
        svg_escaped(f, t[r].name);
        fputs("</td>", f);
        for (int i = 0; i < n; i++) {
            char c[96];
            cell(&t[r], i, true, c, sizeof c);
            fprintf(f, "<td>%s</td>", c);
        }
        fputs("</tr>\n", f);
    }
    fputs("</table>\n", f);
}

/* The SVG without its XML declaration, for inline use. */
static int inline_svg(FILE *f, const report_run *runs, int n, const report_options *o, char *err,
                      size_t errn)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&buf, &len);
    if (!m) {
        snprintf(err, errn, "out of memory");
        return -1;
    }
    const int rc = write_svg(m, runs, n, o, false, err, errn);
    fclose(m);
    const char *svg = buf ? strstr(buf, "<svg") : NULL;
    if (rc == 0 && svg)
        fputs(svg, f);
    free(buf);
    return rc == 0 && svg ? 0 : -1;
}

int report_write_html(FILE *f, const report_run *runs, int n, const report_options *o, char *err,
                      size_t errn)
{
    char title[REPORT_RUNS_MAX * RUN_TEXT_MAX];
    title_of(runs, n, title, sizeof title);
    fputs("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>", f);
    svg_escaped(f, title);
    fputs("</title>\n<style>body{font-family:sans-serif;margin:1em 2em}"
          "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:2px 8px;"
          "text-align:left}td+td{font-variant-numeric:tabular-nums}</style>\n</head>\n<body>\n<h1>",
          f);
    svg_escaped(f, title);
    fputs("</h1>\n<ul>\n", f);
    for (int i = 0; i < n; i++) {
        fprintf(f, "<li style=\"color:%s\">", svg_color(i));
        svg_escaped(f, runs[i].label);
        fputs(": ", f);
        svg_escaped(f, runs[i].source);
        fputs(" (", f);
        svg_escaped(f, runs[i].path);
        fputs(", ankle-ctl ", f);
        svg_escaped(f, runs[i].version);
        fputs(")</li>\n", f);
    }
    fputs("</ul>\n<p>Plantarflexion positive; power positive when the ankle gives energy; mean "
          "+- 1 SD over the counted strides (ACTIVE, no fault, heel strike to heel strike).</p>\n",
          f);
    html_table(f, runs, n, o);
    const int rc = inline_svg(f, runs, n, o, err, errn);
    fputs("<p>ankle-report ", f);
    svg_escaped(f, o->version ? o->version : "");
    fputs("</p>\n</body>\n</html>\n", f);
    return rc;
}
