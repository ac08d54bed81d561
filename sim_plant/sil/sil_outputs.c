/* SPDX-License-Identifier: Apache-2.0 */
/* What `ankle-sil --out DIR` writes: log.csv, can.log and walker.csv while
 * the run goes, report.svg (torque, angle and power over the gait cycle
 * against the able-bodied band) and walker.svg at the end. Every write is
 * checked where its file is closed. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "firmware/host/output.h"
#include "firmware/host/telemetry.h"
#include "hal/candump.h"
#include "sim_plant/analysis/refdata.h"
#include "sim_plant/analysis/svg.h"
#include "sim_plant/sil/sil_world.h"

/* ---- statistics per gait-cycle bin --------------------------------------- */

void sil_bin_add(binstat *b, double phase, double v)
{
    int i = (int)lround(phase * (SIL_NBIN - 1));
    i = i < 0 ? 0 : (i >= SIL_NBIN ? SIL_NBIN - 1 : i);
    b->s[i] += v;
    b->ss[i] += v * v;
    b->n[i]++;
}

static void bin_mean_sd(const binstat *b, double *mean, double *lo, double *hi)
{
    for (int i = 0; i < SIL_NBIN; i++) {
        const double m = b->n[i] ? b->s[i] / b->n[i] : NAN;
        const double var = b->n[i] > 1 ? fmax(0.0, b->ss[i] / b->n[i] - m * m) : 0.0;
        mean[i] = m;
        lo[i] = m - sqrt(var);
        hi[i] = m + sqrt(var);
    }
}

static void range_of(const double *a, int n, double *lo, double *hi)
{
    for (int i = 0; i < n; i++)
        if (isfinite(a[i])) {
            *lo = fmin(*lo, a[i]);
            *hi = fmax(*hi, a[i]);
        }
}

static void panel(FILE *f, double top, const char *ylabel, const binstat *b, const double *ref,
                  const double *ref_lo, const double *ref_hi, const binstat *b2, const char *l1,
                  const char *l2)
{
    double x[SIL_NBIN], m[SIL_NBIN], lo[SIL_NBIN], hi[SIL_NBIN], m2[SIL_NBIN], lo2[SIL_NBIN],
        hi2[SIL_NBIN];
    for (int i = 0; i < SIL_NBIN; i++)
        x[i] = i;
    bin_mean_sd(b, m, lo, hi);
    double y0 = 0, y1 = 0;
    range_of(lo, SIL_NBIN, &y0, &y1);
    range_of(hi, SIL_NBIN, &y0, &y1);
    range_of(ref_lo, SIL_NBIN, &y0, &y1);
    range_of(ref_hi, SIL_NBIN, &y0, &y1);
    if (b2) {
        bin_mean_sd(b2, m2, lo2, hi2);
        range_of(m2, SIL_NBIN, &y0, &y1);
    }
    svg_nice_range(&y0, &y1);
    svg_panel p;
    svg_panel_begin(&p, f, 10, top, 880, 330, 0, 100, y0, y1, "gait cycle (%)", ylabel);
    svg_band(&p, x, ref_lo, ref_hi, SIL_NBIN, "#888888", 0.25);
    svg_line(&p, x, ref, SIL_NBIN, "#555555", 1.0, "4 3");
    svg_legend(&p, "able-bodied mean +- 1 SD", "#888888", true);
    svg_band(&p, x, lo, hi, SIL_NBIN, svg_color(0), 0.25);
    svg_line(&p, x, m, SIL_NBIN, svg_color(0), 2.0, NULL);
    svg_legend(&p, l1, svg_color(0), false);
    if (b2) {
        svg_line(&p, x, m2, SIL_NBIN, svg_color(1), 1.5, "6 3");
        svg_legend(&p, l2, svg_color(1), false);
    }
}

/* The path of an output file in --out DIR; false (and a message) if it does not fit. */
static bool out_path(const char *dir, const char *file, char *path, size_t path_n, char *err,
                     size_t n)
{
    const int k = snprintf(path, path_n, "%s/%s", dir, file);
    if (k < 0 || (size_t)k >= path_n) {
        snprintf(err, n, "--out %s: the path is too long", dir);
        return false;
    }
    return true;
}

/* Open DIR/file for writing; NULL with "cannot write PATH: REASON" in err. */
static FILE *open_out(const char *dir, const char *file, char *path, size_t path_n, char *err,
                      size_t n)
{
    if (!out_path(dir, file, path, path_n, err, n))
        return NULL;
    FILE *f = fopen(path, "w");
    if (!f)
        snprintf(err, n, "cannot write %s: %s", path, strerror(errno));
    return f;
}

static int write_report(const char *dir, const report_bins *rb, double mass, const char *name,
                        double stride_s, char *err, size_t n)
{
    char path[SIL_PATH_MAX];
    FILE *f = open_out(dir, "report.svg", path, sizeof path, err, n);
    if (!f)
        return -1;
    double ref_t[SIL_NBIN], ref_tl[SIL_NBIN], ref_th[SIL_NBIN], ref_a[SIL_NBIN], ref_al[SIL_NBIN],
        ref_ah[SIL_NBIN];
    double ref_p[SIL_NBIN], ref_pl[SIL_NBIN], ref_ph[SIL_NBIN];
    for (int i = 0; i < SIL_NBIN; i++) {
        const ref_sample *r = &ref_bovi2011_natural[i];
        ref_t[i] = mass * (double)r->ankle_moment_nm_kg;
        ref_tl[i] = ref_t[i] - mass * (double)r->ankle_moment_sd;
        ref_th[i] = ref_t[i] + mass * (double)r->ankle_moment_sd;
        ref_a[i] = -((double)r->ankle_angle_deg + REF_ANKLE_OFFSET_DEG);
        ref_al[i] = ref_a[i] - (double)r->ankle_angle_sd;
        ref_ah[i] = ref_a[i] + (double)r->ankle_angle_sd;
        ref_p[i] = mass * (double)r->ankle_power_w_kg;
        ref_pl[i] = ref_p[i] - mass * (double)r->ankle_power_sd;
        ref_ph[i] = ref_p[i] + mass * (double)r->ankle_power_sd;
    }
    char title[200];
    snprintf(title, sizeof title,
             "ankle-sil, bench plant: %s, stride %.2f s (mean +- SD over strides)", name, stride_s);
    svg_begin(f, 900, 1060, title);
    panel(f, 35, "ankle torque, plantarflexion + (N*m)", &rb->tau_del, ref_t, ref_tl, ref_th,
          &rb->tau_cmd, "delivered", "commanded");
    panel(f, 375, "ankle angle, plantarflexion + (deg)", &rb->angle, ref_a, ref_al, ref_ah, NULL,
          "prosthesis", NULL);
    panel(f, 715, "ankle power (W)", &rb->power, ref_p, ref_pl, ref_ph, NULL, "prosthesis", NULL);
    svg_end(f);
    return output_close(f, path, err, n);
}

/* Close them all; 0, or -1 with the first failure in err (every file is closed). */
int sil_close_outputs(out_files *of, char *err, size_t n)
{
    char e[3][SIL_PATH_MAX + 100];
    const int rc[3] = {output_close(of->log, of->log_path, e[0], sizeof e[0]),
                       output_close(of->can, of->can_path, e[1], sizeof e[1]),
                       output_close(of->walker, of->walker_path, e[2], sizeof e[2])};
    of->log = of->can = of->walker = NULL;
    for (int i = 0; i < 3; i++)
        if (rc[i] != 0) {
            snprintf(err, n, "%s", e[i]);
            return -1;
        }
    return 0;
}

static void walker_csv_header(FILE *f)
{
    fprintf(f, "t_s,x_m,y_m,tilt_deg,hip_r_deg,knee_r_deg,ankle_r_deg,hip_l_deg,"
               "knee_l_deg,ankle_l_deg,grf_x_r_n,grf_y_r_n,grf_x_l_n,grf_y_l_n,"
               "state_r,state_l,knee_load_r_n,knee_load_l_n");
    walker_model wkp;
    walker_default_model(&wkp);
    for (int m = 0; m < WALKER_MUSCLES; m++)
        fprintf(f, ",u_%s_%s", wkp.muscle[m].name, wkp.muscle[m].leg ? "l" : "r");
    fprintf(f, "\n");
}

/* Create --out DIR if needed and open its streaming files; -1 with a
 * message naming the path that failed. */
int sil_open_outputs(const sil_options *o, bool walker, out_files *of, char *err, size_t n)
{
    memset(of, 0, sizeof *of);
    if (!o->out_dir)
        return 0;
    if (mkdir(o->out_dir, 0777) != 0 && errno != EEXIST) {
        snprintf(err, n, "cannot create %s: %s", o->out_dir, strerror(errno));
        return -1;
    }
    if (!(of->log = open_out(o->out_dir, "log.csv", of->log_path, SIL_PATH_MAX, err, n)) ||
        !(of->can = open_out(o->out_dir, "can.log", of->can_path, SIL_PATH_MAX, err, n)) ||
        (walker && !(of->walker = open_out(o->out_dir, "walker.csv", of->walker_path, SIL_PATH_MAX,
                                           err, n)))) {
        char ignored[SIL_PATH_MAX + 100];
        sil_close_outputs(of, ignored, sizeof ignored);
        return -1;
    }
    walker_model wkp;
    walker_default_model(&wkp);
    bench_params bp;
    bench_default_params(&bp);
    const double body_mass_kg = walker ? wkp.body_mass_kg : bp.body_mass_kg;
    char source[SIL_PATH_MAX + 96];
    snprintf(source, sizeof source, "ankle-sil, profile %s, plant %s, driver %s, body mass %.1f kg",
             o->profile_path, o->plant, o->driver, body_mass_kg);
    telemetry_header(of->log, source, TELEMETRY_SIL_COLUMNS);
    if (walker)
        walker_csv_header(of->walker);
    return 0;
}

/* ---- per cycle ----------------------------------------------------------------- */

/* Every frame the logger node heard this cycle, as candump lines. */
static void log_can(sil_world *w)
{
    can_frame lg;
    while (can_recv(&w->logger->port, &lg, 0) == CAN_OK)
        if (w->of.can) {
            char line[CANDUMP_LINE_MAX];
            if (candump_format(&lg, "sim0", CANDUMP_DIR_NONE, line, sizeof line))
                fputs(line, w->of.can);
        }
}

static void log_walker(FILE *f, const patient_state *ps)
{
    const walker_state *ws = &ps->w;
    fprintf(f, "%.4f,%.4f,%.4f", ws->t_s, ws->q[WALKER_X], ws->q[WALKER_Y]);
    for (int j = WALKER_TILT; j < WALKER_DOF; j++)
        fprintf(f, ",%.3f", ws->q[j] * 180.0 / M_PI);
    fprintf(f, ",%.1f,%.1f,%.1f,%.1f,%s,%s,%.1f,%.1f", ws->grf[0][0], ws->grf[0][1], ws->grf[1][0],
            ws->grf[1][1], reflex_gait_state_name(patient_gait_state(ps, 0)),
            reflex_gait_state_name(patient_gait_state(ps, 1)), ws->knee_load_n[0],
            ws->knee_load_n[1]);
    for (int m = 0; m < WALKER_MUSCLES; m++)
        fprintf(f, ",%.3f", ps->u[m]);
    fprintf(f, "\n");
}

void sil_log_cycle(sil_world *w, double t_s, double tau_del_nm, bool frozen)
{
    log_can(w);
    if (w->of.walker && !frozen)
        log_walker(w->of.walker, &w->ps);
    if (!w->of.log)
        return;
    (void)t_s;
    telemetry_row(w->of.log, &w->fw.rec, w->period_us);
    fprintf(w->of.log, ",%.2f,%.4f,%.2f\n", w->pv.phase * 100.0, tau_del_nm, w->pv.grf_y);
}

/* ---- at the end ------------------------------------------------------------------- */

static int write_walker_svg(sil_world *w, const sil_result *r, char *err, size_t n)
{
    const sil_options *o = w->o;
    char title[300], path[SIL_PATH_MAX];
    snprintf(title, sizeof title, "ankle-sil, walker: %s, %s, %.2f m/s%s", w->prof.name,
             o->walker_set ? "(optimiser candidate)" : o->walker_params, r->pt.walking_speed_m_s,
             r->pt.fell ? ", FELL" : "");
    if (!out_path(o->out_dir, "walker.svg", path, sizeof path, err, n))
        return -1;
    return walker_report_write_svg(path, &w->ps, &w->pp, w->poses.last, WALKER_REPORT_SNAPSHOTS,
                                   title, err, n);
}

int sil_write_reports(sil_world *w, const sil_result *r, char *err, size_t n)
{
    int rc = sil_close_outputs(&w->of, err, n);
    if (rc == 0 && w->o->out_dir)
        rc = write_report(w->o->out_dir, &w->rb, w->bp.body_mass_kg, w->prof.name, w->o->stride_s,
                          err, n);
    if (rc == 0 && w->o->out_dir && w->walker)
        rc = write_walker_svg(w, r, err, n);
    return rc;
}
