/* SPDX-License-Identifier: Apache-2.0 */
#include "sim_plant/sil.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "firmware/fw.h"
#include "firmware/profile_yaml.h"
#include "hal/can_loopback.h"
#include "hal/candump.h"
#include "hal/motor_cia402.h"
#include "hal/motor_mit.h"
#include "sim_plant/bench.h"
#include "sim_plant/cia402_emulator.h"
#include "sim_plant/fault_driver.h"
#include "sim_plant/motor_emulator.h"
#include "sim_plant/refdata.h"
#include "sim_plant/walker_report.h"
#include "tools/profile_metrics.h"
#include "tools/svg.h"

#define NBIN              101
#define SUBSTEPS          4
#define WALKER_MAX_STEP_S 0.0005 /* the walker sub-step, at most */
#define MAX_STRIDES       100000
#define SPEED_RAMP_S      2.0

static const char *const fault_names[SIL_F_NUM] = {
    "can-drop",     "can-delay",    "driver-silent",   "busoff",
    "angle-spike",  "angle-nan",    "load-stuck",      "driver-overtemp",
    "driver-error", "profile-swap", "profile-corrupt",
};

const char *sil_fault_name(sil_fault_kind k)
{
    return (unsigned)k < SIL_F_NUM ? fault_names[k] : "unknown";
}

void sil_default_options(sil_options *o)
{
    memset(o, 0, sizeof *o);
    o->plant = "bench";
    o->walker_params = "sim_plant/params/walker_pow.yaml";
    o->driver = "mit";
    o->profile_path = "profiles/pow.yaml";
    o->strides = 0;
    o->duration_s = 20.0;
    o->rate_hz = 1000.0;
    o->seed = 1;
    o->stride_s = 1.1;
    o->stop_at_s = -1.0;
    o->warmup_strides = 3;
}

static bool parse_num(const char *s, const char **end, double *v)
{
    char *e;
    errno = 0;
    *v = strtod(s, &e);
    if (e == s || errno || !isfinite(*v))
        return false;
    *end = e;
    return true;
}

bool sil_parse_fault(sil_options *o, const char *spec, char *err, size_t n)
{
    if (o->n_faults >= SIL_MAX_FAULTS) {
        snprintf(err, n, "at most %d --fault options", SIL_MAX_FAULTS);
        return false;
    }
    sil_fault f = {0};
    int k = -1;
    size_t name_len = strcspn(spec, "=@");
    for (int i = 0; i < SIL_F_NUM; i++)
        if (strlen(fault_names[i]) == name_len && strncmp(spec, fault_names[i], name_len) == 0)
            k = i;
    if (k < 0) {
        snprintf(err, n,
                 "unknown fault '%.*s' (can-drop=P, can-delay=CYCLES, driver-silent@T, "
                 "busoff@T+DUR, angle-spike@T, angle-nan@T, load-stuck@T, "
                 "driver-overtemp@T, driver-error@T, profile-swap@T=FILE, "
                 "profile-corrupt@T)",
                 (int)name_len, spec);
        return false;
    }
    f.kind = (sil_fault_kind)k;
    const char *p = spec + name_len, *end;
    if (f.kind == SIL_F_CAN_DROP || f.kind == SIL_F_CAN_DELAY) {
        if (*p != '=' || !parse_num(p + 1, &end, &f.value) || *end || f.value < 0 ||
            (f.kind == SIL_F_CAN_DROP && f.value > 1) ||
            (f.kind == SIL_F_CAN_DELAY && f.value > 50)) {
            snprintf(err, n, "%s: expected %s", spec,
                     f.kind == SIL_F_CAN_DROP ? "can-drop=P with P in [0, 1]"
                                              : "can-delay=CYCLES with 0..50 cycles");
            return false;
        }
    } else {
        if (*p != '@' || !parse_num(p + 1, &end, &f.t_s) || f.t_s < 0) {
            snprintf(err, n, "%s: expected %s@T with T in seconds", spec, fault_names[k]);
            return false;
        }
        if (f.kind == SIL_F_BUSOFF) {
            if (*end != '+' || !parse_num(end + 1, &end, &f.value) || *end || f.value <= 0) {
                snprintf(err, n, "%s: expected busoff@T+DUR (seconds)", spec);
                return false;
            }
        } else if (f.kind == SIL_F_PROFILE_SWAP) {
            if (*end != '=' || end[1] == '\0' || strlen(end + 1) >= sizeof f.file) {
                snprintf(err, n, "%s: expected profile-swap@T=FILE", spec);
                return false;
            }
            snprintf(f.file, sizeof f.file, "%s", end + 1);
        } else if (*end) {
            snprintf(err, n, "%s: unexpected '%s'", spec, end);
            return false;
        }
    }
    o->faults[o->n_faults++] = f;
    return true;
}

/* ---- statistics per gait-cycle bin --------------------------------------- */

typedef struct {
    double s[NBIN], ss[NBIN];
    int n[NBIN];
} binstat;

static void bin_add(binstat *b, double phase, double v)
{
    int i = (int)lround(phase * (NBIN - 1));
    i = i < 0 ? 0 : (i >= NBIN ? NBIN - 1 : i);
    b->s[i] += v;
    b->ss[i] += v * v;
    b->n[i]++;
}

static void bin_mean_sd(const binstat *b, double *mean, double *lo, double *hi)
{
    for (int i = 0; i < NBIN; i++) {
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
    double x[NBIN], m[NBIN], lo[NBIN], hi[NBIN], m2[NBIN], lo2[NBIN], hi2[NBIN];
    for (int i = 0; i < NBIN; i++)
        x[i] = i;
    bin_mean_sd(b, m, lo, hi);
    double y0 = 0, y1 = 0;
    range_of(lo, NBIN, &y0, &y1);
    range_of(hi, NBIN, &y0, &y1);
    range_of(ref_lo, NBIN, &y0, &y1);
    range_of(ref_hi, NBIN, &y0, &y1);
    if (b2) {
        bin_mean_sd(b2, m2, lo2, hi2);
        range_of(m2, NBIN, &y0, &y1);
    }
    svg_nice_range(&y0, &y1);
    svg_panel p;
    svg_panel_begin(&p, f, 10, top, 880, 330, 0, 100, y0, y1, "gait cycle (%)", ylabel);
    svg_band(&p, x, ref_lo, ref_hi, NBIN, "#888888", 0.25);
    svg_line(&p, x, ref, NBIN, "#555555", 1.0, "4 3");
    svg_legend(&p, "able-bodied mean +- 1 SD", "#888888", true);
    svg_band(&p, x, lo, hi, NBIN, svg_color(0), 0.25);
    svg_line(&p, x, m, NBIN, svg_color(0), 2.0, NULL);
    svg_legend(&p, l1, svg_color(0), false);
    if (b2) {
        svg_line(&p, x, m2, NBIN, svg_color(1), 1.5, "6 3");
        svg_legend(&p, l2, svg_color(1), false);
    }
}

typedef struct {
    binstat tau_cmd, tau_del, angle, power;
} report_bins;

static int write_report(const char *path, const report_bins *rb, double mass, const char *name,
                        double stride_s)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return -1;
    double ref_t[NBIN], ref_tl[NBIN], ref_th[NBIN], ref_a[NBIN], ref_al[NBIN], ref_ah[NBIN];
    double ref_p[NBIN], ref_pl[NBIN], ref_ph[NBIN];
    for (int i = 0; i < NBIN; i++) {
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
    return fclose(f);
}

/* ---- the run ----------------------------------------------------------------- */

typedef struct {
    canlb_bus bus;
    mit_driver mit;
    cia402_driver c4;
    fault_driver drv;
    c4emu_params cp;
    c4emu_state cs;
    fw_state fw;
    mitemu_params ep;
    mitemu_state es;
    bench_params bp;
    bench_state bs;
    pt_params pp;
    pt_state ps;
    report_bins rb;
} sil_world;

/* What the loop reads from either plant. */
typedef struct {
    double theta, omega, load_n, grf_y, phase;
    uint32_t strides;
} plant_view;

static void view_bench(const bench_state *b, plant_view *v)
{
    *v = (plant_view){b->theta, b->omega, b->load_n, b->grf_y, b->phase, b->strides};
}

/* The pylon load needs the kinematics: only when the load cell samples. */
static void view_walker(const pt_state *s, const pt_params *p, plant_view *v, bool load)
{
    double since, T, phase = 0; /* 0 until the walker has a stride to time */
    if (pt_stride_timing(s, 0, &since, &T))
        phase = fmin(0.999, since / T);
    *v = (plant_view){wk_prosthesis_angle_rad(&s->w),
                      wk_prosthesis_velocity_rad_s(&s->w),
                      load ? wk_pylon_load_n(&s->w, &p->wk) : v->load_n,
                      s->w.grf[0][1],
                      phase,
                      (uint32_t)s->strikes[0]};
}

static double wall_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

int sil_run(const sil_options *o, sil_result *r, char *err, size_t n)
{
    memset(r, 0, sizeof *r);
    const bool walker = strcmp(o->plant, "walker") == 0;
    if (!walker && strcmp(o->plant, "bench") != 0) {
        snprintf(err, n, "plant '%s' is not available (bench or walker)", o->plant);
        return -1;
    }
    if (walker && (o->n_speeds > 0 || o->stop_at_s >= 0)) {
        snprintf(err, n,
                 "--speed-change and --stop-at drive the bench's hip robot: use --plant "
                 "bench (the walker chooses its own speed)");
        return -1;
    }
    wp_set ws;
    if (walker) {
        if (o->walker_set) {
            char why[200];
            if (wp_check(o->walker_set, why, sizeof why) != 0) {
                snprintf(err, n, "walker parameters out of range: %s", why);
                return -1;
            }
            ws = *o->walker_set;
        } else if (wp_load(o->walker_params, &ws, err, n) != 0) {
            return -1;
        }
    }
    const bool c4 = strcmp(o->driver, "cia402") == 0;
    if (!c4 && strcmp(o->driver, "mit") != 0) {
        snprintf(err, n, "driver '%s' is not available (mit or cia402)", o->driver);
        return -1;
    }
    if (!(o->rate_hz >= 500 && o->rate_hz <= 2000)) {
        snprintf(err, n, "--rate must be 500..2000 Hz");
        return -1;
    }
    prof_profile prof;
    prof_yaml_error ye;
    fw_config cfg;
    fw_default_config(&cfg, (float)o->rate_hz);
    if (prof_yaml_load_file(o->profile_path, cfg.ctl.safety.hw_torque_max_nm, &prof, &ye) != 0) {
        prof_yaml_format_error(&ye, err, n);
        return -1;
    }
    sil_world *w = calloc(1, sizeof *w);
    if (!w) {
        snprintf(err, n, "out of memory");
        return -1;
    }
    FILE *log = NULL, *canlog = NULL, *wlog = NULL;
    char path[600];
    if (o->out_dir) {
        mkdir(o->out_dir, 0777);
        snprintf(path, sizeof path, "%s/log.csv", o->out_dir);
        log = fopen(path, "w");
        snprintf(path, sizeof path, "%s/can.log", o->out_dir);
        canlog = fopen(path, "w");
        if (!log || !canlog) {
            snprintf(err, n, "cannot write to %s: %s", o->out_dir, strerror(errno));
            if (log)
                fclose(log);
            if (canlog)
                fclose(canlog);
            free(w);
            return -1;
        }
        fprintf(log, "t_s,phase,phase_true,state,walking,torque_cmd_nm,torque_delivered_nm,"
                     "angle_rad,velocity_rad_s,load_n,vgrf_n,faults\n");
        if (walker) {
            snprintf(path, sizeof path, "%s/walker.csv", o->out_dir);
            wlog = fopen(path, "w");
            if (!wlog) {
                snprintf(err, n, "cannot write to %s: %s", path, strerror(errno));
                fclose(log);
                fclose(canlog);
                free(w);
                return -1;
            }
            fprintf(wlog, "t_s,x_m,y_m,tilt_deg,hip_r_deg,knee_r_deg,ankle_r_deg,hip_l_deg,"
                          "knee_l_deg,ankle_l_deg,grf_x_r_n,grf_y_r_n,grf_x_l_n,grf_y_l_n,"
                          "state_r,state_l,knee_load_r_n,knee_load_l_n");
            wk_params wkp;
            wk_default_params(&wkp);
            for (int m = 0; m < WK_MUSCLES; m++)
                fprintf(wlog, ",u_%s_%s", wkp.muscle[m].name, wkp.muscle[m].leg ? "l" : "r");
            fprintf(wlog, "\n");
        }
    }

    /* the bus: host, drive, load cell ADC, and a logger that sees everything */
    canlb_init(&w->bus, o->seed);
    mitemu_default_params(&w->ep, MIT_AK80_9, 1);
    mitemu_init(&w->es, &w->ep);
    c4emu_default_params(&w->cp, 1);
    c4emu_init(&w->cs, &w->cp);
    const uint32_t nd = w->cp.cfg.node, hn = w->cp.cfg.host_node;
    const uint32_t mit_host_ids[] = {0x000, cfg.loadcell.can_id};
    const uint32_t c4_host_ids[] = {0x180 + nd, 0x280 + nd, 0x080 + nd,
                                    0x700 + nd, 0x580 + nd, cfg.loadcell.can_id};
    const uint32_t mit_drive_ids[] = {1};
    const uint32_t c4_drive_ids[] = {0x000, 0x080, 0x200 + nd, 0x600 + nd, 0x700 + hn};
    canlb_node *host =
        c4 ? canlb_add_node(&w->bus, c4_host_ids, 6) : canlb_add_node(&w->bus, mit_host_ids, 2);
    canlb_node *drive =
        c4 ? canlb_add_node(&w->bus, c4_drive_ids, 5) : canlb_add_node(&w->bus, mit_drive_ids, 1);
    const uint32_t nothing[] = {0x7FF}; /* the ADC listens to nothing on this bus */
    canlb_node *adc = canlb_add_node(&w->bus, nothing, 1);
    canlb_node *logger = canlb_add_node(&w->bus, NULL, 0);

    if (c4) {
        cia402_driver_init(&w->c4, &w->cp.cfg, &w->cp.tx);
        fault_driver_init(&w->drv, &w->c4.base);
    } else {
        mit_driver_init(&w->mit, &w->ep.ranges, 1, &w->ep.tx);
        fault_driver_init(&w->drv, &w->mit.base);
    }
    fw_init(&w->fw, &cfg, &w->drv.base, &host->port, &prof);
    bench_default_params(&w->bp);
    bench_init(&w->bs, &w->bp, o->seed);
    const uint64_t period_us = (uint64_t)llround(1e6 / o->rate_hz);
    const double dt = (double)period_us * 1e-6;
    const double inertia = c4 ? c4emu_reflected_inertia(&w->cp) : mitemu_reflected_inertia(&w->ep);
    plant_view pv;
    view_bench(&w->bs, &pv);
    if (walker) {
        pt_params_from(&w->pp, &ws, dt);
        w->pp.wk.mb.armature[WK_ANKLE_R] = inertia;
        pt_init(&w->ps, &w->pp);
        view_walker(&w->ps, &w->pp, &pv, true);
        r->walker = true;
    }
    /* the patient stands still until the prosthesis is active and its
     * soft start is over */
    double release_s = -1;
    bool measuring_walker = false;
    wr_pose poses_cur[WR_SNAPSHOTS] = {{0}}, poses_last[WR_SNAPSHOTS] = {{0}};
    int next_pose = 0;
    uint32_t pose_stride = 0;
    prof_metrics pm;
    metrics_compute(&prof, o->stride_s, w->bp.body_mass_kg, &pm);
    r->profile_peak_nm = pm.peak_torque_nm;

    double stride_s = o->stride_s;
    bool fault_done[SIL_MAX_FAULTS] = {false};
    for (int i = 0; i < SIL_MAX_FAULTS; i++)
        r->time_to_safe_ms[i] = -1.0;
    bool stuck = false;
    float stuck_load = 0;
    bool spike_next = false;
    uint32_t seen_faults = 0;
    double sq_track = 0;
    long n_track = 0, walking_cycles = 0, measured_cycles = 0;
    double stride_peak = -INFINITY, stride_pos = 0, stride_neg = 0, stride_t0 = 0;
    double sum_peak = 0, sum_pos = 0, sum_neg = 0, sum_t = 0;
    uint32_t last_strides = 0;
    const int target = o->strides > 0 ? o->warmup_strides + o->strides : 0;
    const uint64_t max_cycles = (uint64_t)((o->strides > 0 ? 1e5 : o->duration_s) * o->rate_hz);
    const double t0 = wall_s();
    uint64_t k;
    for (k = 1; k <= max_cycles; k++) {
        const uint64_t t_us = k * period_us;
        const double t_s = (double)t_us * 1e-6;
        canlb_tick(&w->bus, t_us);

        /* scheduled events */
        /* a speed change ramps the stride time over SPEED_RAMP_S */
        double from = o->stride_s;
        for (int i = 0; i < o->n_speeds; i++) {
            if (t_s < o->speed_t_s[i])
                break;
            const double u = fmin(1.0, (t_s - o->speed_t_s[i]) / SPEED_RAMP_S);
            stride_s = from + u * (o->speed_stride_s[i] - from);
            from = o->speed_stride_s[i];
        }
        for (int i = 0; i < o->n_faults; i++) {
            const sil_fault *f = &o->faults[i];
            if (f->kind == SIL_F_CAN_DROP)
                w->bus.faults.drop_prob = f->value;
            else if (f->kind == SIL_F_CAN_DELAY)
                w->bus.faults.delay_cycles = (uint32_t)f->value;
            if (fault_done[i] || t_s < f->t_s || f->kind <= SIL_F_CAN_DELAY)
                continue;
            fault_done[i] = true;
            switch (f->kind) {
            case SIL_F_DRIVER_SILENT:
                drive->silent = true;
                break;
            case SIL_F_BUSOFF:
                w->bus.faults.busoff_from_us = t_us;
                w->bus.faults.busoff_until_us = t_us + (uint64_t)(f->value * 1e6);
                break;
            case SIL_F_ANGLE_SPIKE:
                spike_next = true;                         /* MIT: the next reply */
                w->cs.p_spike_rad = w->cp.tx.ratio * 1.0f; /* CiA 402: the next TPDO2 */
                break;
            case SIL_F_ANGLE_NAN:
                w->drv.nan_angle = true;
                break;
            case SIL_F_LOAD_STUCK:
                stuck = true;
                stuck_load = (float)pv.load_n;
                break;
            case SIL_F_DRIVER_OVERTEMP:
                /* MIT reports 95 deg C (above the 85 deg C limit); the CiA 402
                 * drive reaches its own fault temperature and faults */
                w->es.act.temp_c = w->ep.act.fault_c - 5.0f;
                w->cs.act.temp_c = w->cp.act.fault_c;
                break;
            case SIL_F_DRIVER_ERROR:
                w->es.forced_error = 2;
                w->cs.forced_emcy = 0x2310; /* over-current */
                break;
            case SIL_F_PROFILE_SWAP: {
                prof_profile np;
                if (prof_yaml_load_file(f->file, cfg.ctl.safety.hw_torque_max_nm, &np, &ye) == 0)
                    fw_stage_profile(&w->fw, &np);
                else
                    w->fw.n.profile_rejects++;
                break;
            }
            case SIL_F_PROFILE_CORRUPT:
                /* a flipped exponent bit in the active profile's memory */
                w->fw.profiles[w->fw.active].patterns[3].fall = -1.0f;
                break;
            default:
                break;
            }
        }

        /* the firmware tick, timed in wall-clock time */
        if (k == 2)
            fw_request_mode(&w->fw, FW_REQ_START);
        if (w->fw.mode == FW_STANDBY && seen_faults == 0)
            fw_request_mode(&w->fw, FW_REQ_ACTIVATE);
        const double tw = wall_s();
        fw_tick(&w->fw, t_us);
        if (wall_s() - tw > dt)
            r->deadline_misses++;
        const fw_record *rec = &w->fw.rec;
        seen_faults |= rec->faults;
        for (int i = 0; i < o->n_faults; i++)
            if (fault_done[i] && r->time_to_safe_ms[i] < 0 &&
                (w->fw.out.cmd.safe || rec->mode == FW_FAULT) &&
                o->faults[i].kind > SIL_F_CAN_DELAY)
                r->time_to_safe_ms[i] = (t_s - o->faults[i].t_s) * 1e3;
        if (!isfinite(rec->torque_cmd_nm))
            r->nonfinite_torque = true;
        r->max_abs_torque_nm = fmax(r->max_abs_torque_nm, fabs((double)rec->torque_cmd_nm));

        /* the drive answers what reached it */
        can_frame in, reply, outf[4];
        while (can_recv(&drive->port, &in, 0) == CAN_OK) {
            if (c4) {
                const int k2 = c4emu_receive(&w->cs, &w->cp, &in, t_us, outf, 4);
                for (int j = 0; j < k2; j++)
                    can_send(&drive->port, &outf[j]);
            } else if (mitemu_receive(&w->es, &w->ep, &in, t_us, &reply)) {
                if (spike_next) {
                    mit_reply rp;
                    mit_decode_reply(&w->ep.ranges, reply.data, reply.len, &rp);
                    rp.p_rad += 8.0f; /* one joint-angle spike of 1 rad */
                    mit_encode_reply(&w->ep.ranges, &rp, reply.data);
                    spike_next = false;
                }
                can_send(&drive->port, &reply);
            }
        }
        if (c4) {
            const int k2 = c4emu_poll(&w->cs, &w->cp, t_us, outf, 4);
            for (int j = 0; j < k2; j++)
                can_send(&drive->port, &outf[j]);
        }

        /* the plant, in sub-steps, driven by the emulated actuator */
        if (walker && release_s < 0 && w->fw.mode == FW_ACTIVE)
            release_s = t_s + cfg.ctl.safety.soft_start_s;
        const bool frozen = walker && (release_s < 0 || t_s < release_s);
        if (walker && !frozen)
            pt_control(&w->ps, &w->pp);
        double tau_del = 0;
        /* the walker's step is independent of the controller rate: <= 0.5 ms */
        const int substeps = walker ? (int)ceil(dt / WALKER_MAX_STEP_S - 1e-9) : SUBSTEPS;
        for (int j = 0; j < substeps; j++) {
            const double h = dt / substeps;
            const uint64_t ts = t_us + (uint64_t)((double)j * h * 1e6);
            const float th = (float)pv.theta, om = (float)pv.omega;
            tau_del = c4 ? c4emu_step(&w->cs, &w->cp, th, om, (float)h)
                         : mitemu_step(&w->es, &w->ep, th, om, (float)h, ts);
            if (!walker) {
                bench_step(&w->bs, &w->bp, h, tau_del, inertia, stride_s,
                           o->stop_at_s >= 0 && t_s >= o->stop_at_s);
                view_bench(&w->bs, &pv);
            } else if (!frozen) {
                pt_substep(&w->ps, &w->pp, tau_del, h);
                view_walker(&w->ps, &w->pp, &pv, j == substeps - 1);
            }
        }
        if (walker && !frozen) {
            pt_sample(&w->ps, &w->pp);
            if (o->out_dir) { /* stick-figure poses at 0, 20, .. 80 % of each stride */
                if (pv.strides != pose_stride) {
                    if (next_pose == WR_SNAPSHOTS)
                        memcpy(poses_last, poses_cur, sizeof poses_cur);
                    pose_stride = pv.strides;
                    next_pose = 0;
                }
                if (pv.strides >= 1 && next_pose < WR_SNAPSHOTS &&
                    pv.phase >= (double)next_pose / WR_SNAPSHOTS) {
                    wr_capture(&poses_cur[next_pose], &w->ps, &w->pp, pv.phase);
                    next_pose++;
                }
            }
        }
        if (walker && !measuring_walker && pv.strides >= (uint32_t)o->warmup_strides) {
            pt_measure_from(&w->ps);
            measuring_walker = true;
        }
        r->max_abs_delivered_nm = fmax(r->max_abs_delivered_nm, fabs(tau_del));

        /* the load cell reports */
        can_frame lf;
        loadcell_encode(&cfg.loadcell, stuck ? stuck_load : (float)pv.load_n, t_us, &lf);
        can_send(&adc->port, &lf);

        /* log and statistics */
        can_frame lg;
        while (can_recv(&logger->port, &lg, 0) == CAN_OK)
            if (canlog) {
                char line[CANDUMP_LINE_MAX];
                if (candump_format(&lg, "sim0", line, sizeof line))
                    fputs(line, canlog);
            }
        if (wlog && !frozen) {
            const wk_state *ws2 = &w->ps.w;
            fprintf(wlog, "%.4f,%.4f,%.4f", ws2->t_s, ws2->q[WK_X], ws2->q[WK_Y]);
            for (int j = WK_TILT; j < WK_DOF; j++)
                fprintf(wlog, ",%.3f", ws2->q[j] * 180.0 / M_PI);
            fprintf(wlog, ",%.1f,%.1f,%.1f,%.1f,%s,%s,%.1f,%.1f", ws2->grf[0][0], ws2->grf[0][1],
                    ws2->grf[1][0], ws2->grf[1][1], rx_state_name(pt_gait_state(&w->ps, 0)),
                    rx_state_name(pt_gait_state(&w->ps, 1)), ws2->knee_load_n[0],
                    ws2->knee_load_n[1]);
            for (int m = 0; m < WK_MUSCLES; m++)
                fprintf(wlog, ",%.3f", w->ps.u[m]);
            fprintf(wlog, "\n");
        }
        if (log)
            fprintf(log, "%.6f,%.4f,%.4f,%s,%d,%.4f,%.4f,%.6f,%.5f,%.2f,%.2f,0x%x\n", t_s,
                    (double)rec->phase, pv.phase, fw_mode_name(rec->mode), rec->walking,
                    (double)rec->torque_cmd_nm, tau_del, pv.theta, pv.omega, (double)rec->load_n,
                    pv.grf_y, rec->faults);

        const bool measuring = pv.strides >= (uint32_t)o->warmup_strides;
        if (pv.strides != last_strides) {
            if (last_strides >= (uint32_t)o->warmup_strides && r->strides < MAX_STRIDES) {
                r->strides++;
                sum_peak += stride_peak;
                sum_pos += stride_pos;
                sum_neg += stride_neg;
                sum_t += t_s - stride_t0;
            }
            last_strides = pv.strides;
            stride_peak = -INFINITY;
            stride_pos = stride_neg = 0;
            stride_t0 = t_s;
        }
        if (measuring) {
            const double power = tau_del * pv.omega;
            stride_peak = fmax(stride_peak, tau_del);
            if (power > 0)
                stride_pos += power * dt;
            else
                stride_neg += power * dt;
            const double e = (double)rec->torque_cmd_nm - tau_del;
            sq_track += e * e;
            n_track++;
            measured_cycles++;
            walking_cycles += rec->walking;
            bin_add(&w->rb.tau_cmd, pv.phase, (double)rec->torque_cmd_nm);
            bin_add(&w->rb.tau_del, pv.phase, tau_del);
            bin_add(&w->rb.angle, pv.phase, pv.theta * 180.0 / M_PI);
            bin_add(&w->rb.power, pv.phase, power);
        }
        if (target > 0 && (int)pv.strides >= target)
            break;
        if (walker && w->ps.w.fell)
            break;
    }
    r->wall_s = wall_s() - t0;
    r->sim_s = (double)(k > max_cycles ? max_cycles : k) * dt;
    r->realtime_factor = r->wall_s > 0 ? r->sim_s / r->wall_s : 0;
    if (r->strides > 0) {
        r->peak_torque_nm = sum_peak / r->strides;
        r->positive_work_j_per_stride = sum_pos / r->strides;
        r->negative_work_j_per_stride = sum_neg / r->strides;
        r->net_work_j_per_stride = (sum_pos + sum_neg) / r->strides;
        r->stride_time_s = sum_t / r->strides;
    }
    r->torque_tracking_rmse_nm = n_track ? sqrt(sq_track / n_track) : 0;
    r->walking_fraction = measured_cycles ? (double)walking_cycles / measured_cycles : 0;
    r->heel_strikes = w->fw.ctl.gait.strikes;
    r->faults = seen_faults;
    r->glitches = w->fw.ctl.safe.glitches;
    r->profile_swaps = w->fw.n.profile_swaps;
    r->profile_rejects = w->fw.n.profile_rejects;
    r->frames_dropped = host->injected + drive->injected + adc->injected;
    snprintf(r->final_mode, sizeof r->final_mode, "%s", fw_mode_name(w->fw.mode));
    if (walker) {
        if (!measuring_walker)
            pt_measure_from(&w->ps); /* nothing measured: report zeros, and the fall */
        pt_finish(&w->ps, &w->pp, &r->pt);
    }

    int rc = 0;
    if (log && fclose(log) != 0)
        rc = -1;
    if (canlog && fclose(canlog) != 0)
        rc = -1;
    if (wlog && fclose(wlog) != 0)
        rc = -1;
    if (o->out_dir) {
        snprintf(path, sizeof path, "%s/report.svg", o->out_dir);
        if (write_report(path, &w->rb, w->bp.body_mass_kg, prof.name, o->stride_s) != 0)
            rc = -1;
        if (walker) {
            char title[300];
            snprintf(title, sizeof title, "ankle-sil, walker: %s, %s, %.2f m/s%s", prof.name,
                     o->walker_set ? "(optimiser candidate)" : o->walker_params,
                     r->pt.walking_speed_m_s, r->pt.fell ? ", FELL" : "");
            snprintf(path, sizeof path, "%s/walker.svg", o->out_dir);
            if (wr_write_svg(path, &w->ps, &w->pp, poses_last, WR_SNAPSHOTS, title) != 0)
                rc = -1;
        }
    }
    if (rc)
        snprintf(err, n, "writing to %s failed", o->out_dir);
    free(w);
    return rc;
}
