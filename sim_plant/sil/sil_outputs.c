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
#include "firmware/host/version.h"
#include "sim_plant/analysis/run_report.h"
#include "sim_plant/sil/sil_world.h"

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

static int write_svg_file(const char *path, const report_run *run, const report_options *ro,
                          char *err, size_t n)
{
    FILE *f = fopen(path, "w");
    if (!f) {
        snprintf(err, n, "cannot write %s: %s", path, strerror(errno));
        return -1;
    }
    char close_err[SIL_PATH_MAX + 100];
    const int rc = report_write_svg(f, run, 1, ro, err, n);
    if (output_close(f, path, close_err, sizeof close_err) != 0 && rc == 0) {
        snprintf(err, n, "%s", close_err);
        return -1;
    }
    return rc;
}

/* report.svg: the run drawn by ankle-report's code (sim_plant/analysis/run_report.h)
 * from the log.csv just closed, so the two never disagree. */
static int write_report(const sil_world *w, const sil_result *r, char *err, size_t n)
{
    char log[SIL_PATH_MAX], path[SIL_PATH_MAX];
    if (!out_path(w->o->out_dir, "log.csv", log, sizeof log, err, n) ||
        !out_path(w->o->out_dir, "report.svg", path, sizeof path, err, n))
        return -1;
    json_t *fall = r->walker && r->pt.fell ? json_pack("{s:f}", "t_fell_s", r->pt.t_fell_s) : NULL;
    report_run run;
    int rc = report_read_run(&run, log, fall, err, n);
    if (rc == 0) {
        snprintf(run.label, sizeof run.label, "%s", w->prof.name);
        const report_options ro = {.torque_limit_nm = (double)w->prof.limits.torque_max_nm,
                                   .version = ankle_version};
        rc = write_svg_file(path, &run, &ro, err, n);
    }
    report_free_run(&run);
    return rc;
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

static void walker_csv_header(FILE *f, const walker_model *wk)
{
    fprintf(f, "t_s,x_m,y_m,tilt_deg,hip_r_deg,knee_r_deg,ankle_r_deg,hip_l_deg,"
               "knee_l_deg,ankle_l_deg,grf_x_r_n,grf_y_r_n,grf_x_l_n,grf_y_l_n,"
               "state_r,state_l,knee_load_r_n,knee_load_l_n,wbam_kgm2_s");
    for (int m = 0; m < wk->n_muscles; m++)
        fprintf(f, ",u_%s_%s", wk->muscle[m].name, wk->muscle[m].leg ? "l" : "r");
    fprintf(f, "\n");
}

/* Create --out DIR if needed and open its streaming files; -1 with a
 * message naming the path that failed. */
int sil_open_outputs(const sil_options *o, const walker_model *wk, out_files *of, char *err,
                     size_t n)
{
    const bool walker = wk != NULL;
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
    bench_params bp;
    bench_default_params(&bp);
    const double body_mass_kg = walker ? wk->body_mass_kg : bp.body_mass_kg;
    char source[SIL_PATH_MAX + 96];
    snprintf(source, sizeof source, "ankle-sil, profile %s, plant %s, driver %s, body mass %.1f kg",
             o->profile_path, o->plant, o->driver, body_mass_kg);
    telemetry_header(of->log, source, TELEMETRY_SIL_COLUMNS);
    if (walker)
        walker_csv_header(of->walker, wk);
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

static void log_walker(FILE *f, const patient_state *ps, const patient_params *pp)
{
    const walker_state *ws = &ps->w;
    fprintf(f, "%.4f,%.4f,%.4f", ws->t_s, ws->q[WALKER_X], ws->q[WALKER_Y]);
    for (int j = WALKER_TILT; j < WALKER_DOF; j++)
        fprintf(f, ",%.3f", ws->q[j] * 180.0 / M_PI);
    fprintf(f, ",%.1f,%.1f,%.1f,%.1f,%s,%s,%.1f,%.1f", ws->grf[0][0], ws->grf[0][1], ws->grf[1][0],
            ws->grf[1][1], reflex_gait_state_name(patient_gait_state(ps, 0)),
            reflex_gait_state_name(patient_gait_state(ps, 1)), ws->knee_load_n[0],
            ws->knee_load_n[1]);
    fprintf(f, ",%.4f", patient_wbam(ps, pp));
    for (int m = 0; m < pp->wk.n_muscles; m++)
        fprintf(f, ",%.3f", ps->u[m]);
    fprintf(f, "\n");
}

void sil_log_cycle(sil_world *w, double t_s, double tau_del_nm, bool frozen)
{
    log_can(w);
    if (w->of.walker && !frozen)
        log_walker(w->of.walker, &w->ps, &w->pp);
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
        rc = write_report(w, r, err, n);
    if (rc == 0 && w->o->out_dir && w->walker)
        rc = write_walker_svg(w, r, err, n);
    return rc;
}
