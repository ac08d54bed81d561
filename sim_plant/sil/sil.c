/* SPDX-License-Identifier: Apache-2.0 */
#include "sim_plant/sil/sil.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "firmware/fw.h"
#include "firmware/host/profile_yaml.h"
#include "hal/can_loopback.h"
#include "hal/candump.h"
#include "hal/motor_cia402.h"
#include "hal/motor_mit.h"
#include "sim_plant/bench/bench.h"
#include "sim_plant/drives/cia402_emulator.h"
#include "sim_plant/sil/fault_driver.h"
#include "sim_plant/drives/mit_emulator.h"
#include "sim_plant/analysis/refdata.h"
#include "sim_plant/walker/walker_report.h"
#include "firmware/host/output.h"
#include "sim_plant/analysis/profile_metrics.h"
#include "sim_plant/analysis/svg.h"

#define NBIN              101
#define SUBSTEPS          4
#define WALKER_MAX_STEP_S 0.0005 /* the walker sub-step, at most */
#define MAX_STRIDES       100000
#define SPEED_RAMP_S      2.0
#define SIL_PATH_MAX      600 /* an --out file name */
/* The emulated actuators have no speed limit (no back-EMF), and the walker's
 * start swings the prosthetic foot at up to 38 rad/s (MC; the soft start
 * winds the stand PD up against the held walker); in gait the powered
 * profiles reach 7..9 rad/s. Neither fits an AK80-9 behind 8:1 (+-50 rad/s
 * at the drive, 6.25 at the joint) or the device's 6 rad/s limit, so the SIL
 * emulates a velocity field of +-SIL_DRIVE_V_RAD_S (50 rad/s at the joint)
 * and supervises at SIL_VELOCITY_MAX_RAD_S (README, Safety). */
#define SIL_DRIVE_V_RAD_S      400.0f
#define SIL_VELOCITY_MAX_RAD_S 45.0f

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
    o->walker_params = "sim_plant/walker/params/walker_pow.yaml";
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

/* A number at s within [lo, hi] (NaN and infinities are not); *end after it. */
static bool parse_in(const char *s, double lo, double hi, const char **end, double *v)
{
    char *e;
    errno = 0;
    *v = strtod(s, &e);
    *end = e;
    return e != s && !errno && isfinite(*v) && *v >= lo && *v <= hi;
}

/* can-drop=P, can-delay=CYCLES (p after the name) */
static bool parse_continuous(sil_fault *f, const char *spec, const char *p, char *err, size_t n)
{
    const char *end;
    const bool drop = f->kind == SIL_F_CAN_DROP;
    const bool ok =
        *p == '=' &&
        parse_in(p + 1, drop ? 0 : 1, drop ? 1 : SIL_MAX_DELAY_CYCLES, &end, &f->value) && !*end &&
        (drop ? f->value > 0 : f->value == floor(f->value));
    if (!ok && drop)
        snprintf(err, n, "%s: expected can-drop=P with P in (0, 1]", spec);
    else if (!ok)
        snprintf(err, n, "%s: expected can-delay=CYCLES with CYCLES a whole number in [1, %d]",
                 spec, SIL_MAX_DELAY_CYCLES);
    return ok;
}

/* NAME@T, busoff@T+DUR, profile-swap@T=FILE (p after the name) */
static bool parse_timed(sil_fault *f, const char *spec, const char *p, char *err, size_t n)
{
    const char *end;
    if (*p != '@' || !parse_in(p + 1, 0, SIL_MAX_TIME_S, &end, &f->t_s)) {
        snprintf(err, n, "%s: expected %s@T with T in [0, %g] s", spec, sil_fault_name(f->kind),
                 SIL_MAX_TIME_S);
        return false;
    }
    if (f->kind == SIL_F_BUSOFF) {
        if (*end != '+' || !parse_in(end + 1, SIL_MIN_BUSOFF_S, SIL_MAX_TIME_S, &end, &f->value) ||
            *end) {
            snprintf(err, n, "%s: expected busoff@T+DUR with DUR in [%g, %g] s", spec,
                     SIL_MIN_BUSOFF_S, SIL_MAX_TIME_S);
            return false;
        }
    } else if (f->kind == SIL_F_PROFILE_SWAP) {
        if (*end != '=' || end[1] == '\0' || strlen(end + 1) >= sizeof f->file) {
            snprintf(err, n, "%s: expected profile-swap@T=FILE (FILE at most %zu bytes)", spec,
                     sizeof f->file - 1);
            return false;
        }
        snprintf(f->file, sizeof f->file, "%s", end + 1);
    } else if (*end) {
        snprintf(err, n, "%s: unexpected '%s'", spec, end);
        return false;
    }
    return true;
}

static bool continuous(sil_fault_kind k)
{
    return k == SIL_F_CAN_DROP || k == SIL_F_CAN_DELAY;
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
    const char *p = spec + name_len;
    if (continuous(f.kind)) {
        for (int i = 0; i < o->n_faults; i++)
            if (o->faults[i].kind == f.kind) {
                snprintf(err, n, "%s: one %s per run (the bus has one setting)", spec,
                         fault_names[k]);
                return false;
            }
        if (!parse_continuous(&f, spec, p, err, n))
            return false;
    } else if (!parse_timed(&f, spec, p, err, n)) {
        return false;
    }
    o->faults[o->n_faults++] = f;
    return true;
}

/* What sil_parse_fault accepts, for faults built without it. */
static bool fault_in_range(const sil_fault *f)
{
    if ((unsigned)f->kind >= SIL_F_NUM)
        return false;
    if (f->kind == SIL_F_CAN_DROP)
        return f->value > 0 && f->value <= 1;
    if (f->kind == SIL_F_CAN_DELAY)
        return f->value >= 1 && f->value <= SIL_MAX_DELAY_CYCLES && f->value == floor(f->value);
    if (!(f->t_s >= 0 && f->t_s <= SIL_MAX_TIME_S))
        return false;
    return f->kind != SIL_F_BUSOFF || (f->value >= SIL_MIN_BUSOFF_S && f->value <= SIL_MAX_TIME_S);
}

bool sil_check_faults(const sil_options *o, char *err, size_t n)
{
    for (int i = 0; i < o->n_faults; i++) {
        const sil_fault *f = &o->faults[i];
        if (!fault_in_range(f)) {
            snprintf(err, n, "fault %d (%s): an argument out of range", i + 1,
                     sil_fault_name(f->kind));
            return false;
        }
        /* with --strides the run's length is not known: a fault it does not reach is reported */
        if (o->strides == 0 && !continuous(f->kind) && !(f->t_s < o->duration_s)) {
            snprintf(err, n, "%s@%g: beyond the run: T in [0, %g) s (--duration %g)",
                     fault_names[f->kind], f->t_s, o->duration_s, o->duration_s);
            return false;
        }
    }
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
    return output_close(f, path, err, n);
}

/* The files --out DIR writes while the run goes (NULL: not written). */
typedef struct {
    FILE *log, *can, *walker;
    char log_path[SIL_PATH_MAX], can_path[SIL_PATH_MAX], walker_path[SIL_PATH_MAX];
} out_files;

/* Close them all; 0, or -1 with the first failure in err (every file is closed). */
static int close_outputs(out_files *of, char *err, size_t n)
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
static int open_outputs(const sil_options *o, bool walker, out_files *of, char *err, size_t n)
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
        close_outputs(of, ignored, sizeof ignored);
        return -1;
    }
    fprintf(of->log, "t_s,phase,phase_true,state,walking,torque_cmd_nm,torque_delivered_nm,"
                     "angle_rad,velocity_rad_s,load_n,vgrf_n,faults\n");
    if (walker)
        walker_csv_header(of->walker);
    return 0;
}

/* ---- the run ----------------------------------------------------------------- */

typedef struct {
    canlb_bus bus;
    mit_driver mit;
    cia402_driver c4;
    fault_driver drv;
    cia402_emu_params cp;
    cia402_emu_state cs;
    fw_state fw;
    mit_emu_params ep;
    mit_emu_state es;
    bench_params bp;
    bench_state bs;
    patient_params pp;
    patient_state ps;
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
static void view_walker(const patient_state *s, const patient_params *p, plant_view *v, bool load)
{
    double since, T, phase = 0; /* 0 until the walker has a stride to time */
    if (patient_stride_timing(s, 0, &since, &T))
        phase = fmin(0.999, since / T);
    *v = (plant_view){walker_prosthesis_angle_rad(&s->w),
                      walker_prosthesis_velocity_rad_s(&s->w),
                      load ? walker_pylon_load_n(&s->w, &p->wk) : v->load_n,
                      s->w.grf[0][1],
                      phase,
                      (uint32_t)s->strikes[0]};
}

/* ---- fault injection during the run ------------------------------------------- */

#define SPIKE_MIT_RAD   8.0f /* added to one MIT reply's position */
#define SPIKE_JOINT_RAD 1.0f /* CiA 402: at the joint, added to one TPDO2 */

/* The fault schedule's state. */
typedef struct {
    bool due[SIL_MAX_FAULTS]; /* its time came: applied, or (an angle spike) armed */
    int spike;                /* the armed angle spike, -1: none */
    bool stuck;
    float stuck_load;
} fault_sched;

static uint64_t fault_at_us(const sil_fault *f)
{
    return (uint64_t)llround(f->t_s * 1e6); /* t_s within [0, SIL_MAX_TIME_S]: exact enough */
}

/* A bus-off window from t_us; one that overlaps the current window extends it. */
static void busoff_from(canlb_faults *bf, uint64_t t_us, double dur_s)
{
    const long long dur_us = llround(dur_s * 1e6);
    const uint64_t until = t_us + (uint64_t)(dur_us < 1 ? 1 : dur_us);
    if (t_us >= bf->busoff_from_us && t_us < bf->busoff_until_us) {
        bf->busoff_until_us = until > bf->busoff_until_us ? until : bf->busoff_until_us;
    } else {
        bf->busoff_from_us = t_us;
        bf->busoff_until_us = until;
    }
}

/* Apply a timed fault now; false for an angle spike, which is only armed here. */
static bool apply_fault(sil_world *w, const sil_fault *f, canlb_node *drive, fault_sched *fs,
                        const plant_view *pv, uint64_t t_us, float hw_torque_max_nm)
{
    prof_profile np;
    prof_yaml_error ye;
    switch (f->kind) {
    case SIL_F_DRIVER_SILENT:
        drive->silent = true;
        return true;
    case SIL_F_BUSOFF:
        busoff_from(&w->bus.faults, t_us, f->value);
        return true;
    case SIL_F_ANGLE_SPIKE:
        w->cs.p_spike_rad = w->cp.tx.ratio * SPIKE_JOINT_RAD; /* CiA 402: the next TPDO2 */
        return false;                                         /* MIT: the next reply */
    case SIL_F_ANGLE_NAN:
        w->drv.nan_angle = true;
        return true;
    case SIL_F_LOAD_STUCK:
        fs->stuck = true;
        fs->stuck_load = (float)pv->load_n;
        return true;
    case SIL_F_DRIVER_OVERTEMP:
        /* MIT reports 95 deg C (above the 85 deg C limit); the CiA 402
         * drive reaches its own fault temperature and faults */
        w->es.act.temp_c = w->ep.act.fault_c - 5.0f;
        w->cs.act.temp_c = w->cp.act.fault_c;
        return true;
    case SIL_F_DRIVER_ERROR:
        w->es.forced_error = 2;
        w->cs.forced_emcy = CIA402_EMCY_OVERCURRENT;
        return true;
    case SIL_F_PROFILE_SWAP: /* applied: the file is offered, whether it loads or not */
        if (prof_yaml_load_file(f->file, hw_torque_max_nm, &np, &ye) == 0)
            fw_stage_profile(&w->fw, &np);
        else
            w->fw.n.profile_rejects++;
        return true;
    case SIL_F_PROFILE_CORRUPT:
        /* a flipped exponent bit in the active profile's memory */
        w->fw.profiles[w->fw.active].patterns[3].fall = -1.0f;
        return true;
    default:
        return false;
    }
}

/* The faults whose time has come at t_us; applied ones get their time in r. */
static void faults_due(sil_world *w, const sil_options *o, fault_sched *fs, canlb_node *drive,
                       const plant_view *pv, uint64_t t_us, float hw_torque_max_nm, sil_result *r)
{
    const double t_s = (double)t_us * 1e-6;
    for (int i = 0; i < o->n_faults; i++) {
        const sil_fault *f = &o->faults[i];
        if (fs->due[i] || f->kind == SIL_F_CAN_DROP) /* can-drop: at its first dropped frame */
            continue;
        if (f->kind == SIL_F_CAN_DELAY) { /* set before the first tick: every delivery */
            fs->due[i] = true;
            r->fault_applied_s[i] = t_s;
            continue;
        }
        if (t_us < fault_at_us(f) || (f->kind == SIL_F_ANGLE_SPIKE && fs->spike >= 0))
            continue; /* not yet, or another spike is still armed */
        fs->due[i] = true;
        if (apply_fault(w, f, drive, fs, pv, t_us, hw_torque_max_nm))
            r->fault_applied_s[i] = t_s;
        else
            fs->spike = i;
    }
}

/* Frames queued or delayed for node n: this grows when a send reached it. */
static int pending_for(const canlb_bus *b, const canlb_node *n)
{
    const int idx = (int)(n - b->nodes);
    int k = n->count;
    for (int i = 0; i < b->n_delayed; i++)
        k += b->delayed[i].dst == idx;
    return k;
}

/* Send a drive frame; one carrying the armed spike applies it only if it
 * reached the firmware (not lost to bus-off, a silent drive or a drop). */
static void drive_send(sil_world *w, canlb_node *drive, const canlb_node *host, const can_frame *f,
                       bool spiked, fault_sched *fs, double t_s, sil_result *r)
{
    const int before = spiked ? pending_for(&w->bus, host) : 0;
    can_send(&drive->port, f);
    if (spiked && pending_for(&w->bus, host) > before) {
        r->fault_applied_s[fs->spike] = t_s;
        fs->spike = -1;
    }
}

/* CiA 402: the frames of one emulator call; the TPDO2 carries the spike if
 * the call consumed it, and a lost one re-arms it for the next TPDO2. */
static void c4_send_all(sil_world *w, canlb_node *drive, const canlb_node *host,
                        const can_frame *out, int n, bool spike_consumed, fault_sched *fs,
                        double t_s, sil_result *r)
{
    const uint32_t tpdo2 = CIA402_COB_TPDO2 + w->cp.cfg.node;
    for (int j = 0; j < n; j++)
        drive_send(w, drive, host, &out[j], spike_consumed && out[j].id == tpdo2, fs, t_s, r);
    if (spike_consumed && fs->spike >= 0)
        w->cs.p_spike_rad = w->cp.tx.ratio * SPIKE_JOINT_RAD;
}

/* The drive answers what reached it this tick. */
static void drive_answers(sil_world *w, canlb_node *drive, const canlb_node *host, bool c4,
                          uint64_t t_us, fault_sched *fs, sil_result *r)
{
    const double t_s = (double)t_us * 1e-6;
    can_frame in, reply, outf[4];
    while (can_recv(&drive->port, &in, 0) == CAN_OK) {
        if (c4) {
            const bool armed = fs->spike >= 0 && w->cs.p_spike_rad != 0.0f;
            const int k2 = cia402_emu_receive(&w->cs, &w->cp, &in, t_us, outf, 4);
            c4_send_all(w, drive, host, outf, k2, armed && w->cs.p_spike_rad == 0.0f, fs, t_s, r);
        } else if (mit_emu_receive(&w->es, &w->ep, &in, t_us, &reply)) {
            const bool spiked = fs->spike >= 0;
            if (spiked) {
                mit_reply rp;
                mit_decode_reply(&w->ep.ranges, reply.data, reply.len, &rp);
                rp.p_rad += SPIKE_MIT_RAD;
                mit_encode_reply(&w->ep.ranges, &rp, reply.data);
            }
            drive_send(w, drive, host, &reply, spiked, fs, t_s, r);
        }
    }
    if (c4) {
        const int k2 = cia402_emu_poll(&w->cs, &w->cp, t_us, outf, 4);
        c4_send_all(w, drive, host, outf, k2, false, fs, t_s, r);
    }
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
    if (!sil_check_faults(o, err, n))
        return -1;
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
    walker_params_set ws;
    if (walker) {
        if (o->walker_set) {
            char why[200];
            if (walker_params_check(o->walker_set, why, sizeof why) != 0) {
                snprintf(err, n, "walker parameters out of range: %s", why);
                return -1;
            }
            ws = *o->walker_set;
        } else if (walker_params_load(o->walker_params, &ws, err, n) != 0) {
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
    out_files of;
    if (open_outputs(o, walker, &of, err, n) != 0) {
        free(w);
        return -1;
    }
    FILE *const log = of.log, *const canlog = of.can, *const wlog = of.walker;

    /* the bus: host, drive, load cell ADC, and a logger that sees everything */
    canlb_init(&w->bus, o->seed);
    mit_emu_default_params(&w->ep, MIT_AK80_9, 1);
    w->ep.ranges.v_min_rad_s = -SIL_DRIVE_V_RAD_S;
    w->ep.ranges.v_max_rad_s = SIL_DRIVE_V_RAD_S;
    cfg.ctl.safety.velocity_max_rad_s = SIL_VELOCITY_MAX_RAD_S;
    mit_emu_init(&w->es, &w->ep);
    cia402_emu_default_params(&w->cp, 1);
    cia402_emu_init(&w->cs, &w->cp);
    const uint32_t nd = w->cp.cfg.node, hn = w->cp.cfg.host_node;
    const uint32_t mit_host_ids[] = {w->ep.reply_can_id, cfg.loadcell.can_id};
    const uint32_t c4_host_ids[] = {CIA402_COB_TPDO1 + nd,  CIA402_COB_TPDO2 + nd,
                                    CIA402_COB_EMCY + nd,   CIA402_COB_HEARTBEAT + nd,
                                    CIA402_COB_SDO_TX + nd, cfg.loadcell.can_id};
    const uint32_t mit_drive_ids[] = {w->ep.id};
    const uint32_t c4_drive_ids[] = {CIA402_COB_NMT, CIA402_COB_SYNC, CIA402_COB_RPDO1 + nd,
                                     CIA402_COB_SDO_RX + nd, CIA402_COB_HEARTBEAT + hn};
    canlb_node *host =
        c4 ? canlb_add_node(&w->bus, c4_host_ids, 6) : canlb_add_node(&w->bus, mit_host_ids, 2);
    canlb_node *drive =
        c4 ? canlb_add_node(&w->bus, c4_drive_ids, 5) : canlb_add_node(&w->bus, mit_drive_ids, 1);
    const uint32_t nothing[] = {
        HAL_CAN_SFF_MASK}; /* the ADC listens to nothing: no node sends 0x7FF */
    canlb_node *adc = canlb_add_node(&w->bus, nothing, 1);
    canlb_node *logger = canlb_add_node(&w->bus, NULL, 0);

    if (c4) {
        cia402_driver_init(&w->c4, &w->cp.cfg, &w->cp.tx);
        fault_driver_init(&w->drv, &w->c4.base);
    } else {
        mit_driver_init(&w->mit, &w->ep.ranges, 1, w->ep.reply_can_id, &w->ep.tx);
        fault_driver_init(&w->drv, &w->mit.base);
    }
    if (!fw_config_check(&cfg, &w->drv.base, err, n)) {
        if (log)
            fclose(log);
        if (canlog)
            fclose(canlog);
        if (wlog)
            fclose(wlog);
        free(w);
        return -1;
    }
    fw_init(&w->fw, &cfg, &w->drv.base, &host->port, &prof);
    bench_default_params(&w->bp);
    bench_init(&w->bs, &w->bp, o->seed);
    const uint64_t period_us = (uint64_t)llround(1e6 / o->rate_hz);
    const double dt = (double)period_us * 1e-6;
    const double inertia =
        c4 ? cia402_emu_reflected_inertia(&w->cp) : mit_emu_reflected_inertia(&w->ep);
    plant_view pv;
    view_bench(&w->bs, &pv);
    if (walker) {
        patient_params_from(&w->pp, &ws, dt);
        w->pp.wk.mb.armature[WALKER_ANKLE_R] = inertia;
        patient_init(&w->ps, &w->pp);
        view_walker(&w->ps, &w->pp, &pv, true);
        r->walker = true;
    }
    /* the patient stands still until the prosthesis is active and its
     * soft start is over */
    double release_s = -1;
    bool measuring_walker = false;
    walker_report_pose poses_cur[WALKER_REPORT_SNAPSHOTS] = {{0}},
                       poses_last[WALKER_REPORT_SNAPSHOTS] = {{0}};
    int next_pose = 0;
    uint32_t pose_stride = 0;
    prof_metrics pm;
    metrics_compute(&prof, o->stride_s, w->bp.body_mass_kg, &pm);
    r->profile_peak_nm = pm.peak_torque_nm;

    double stride_s = o->stride_s;
    fault_sched fs = {.spike = -1};
    bool judged[SIL_MAX_FAULTS] = {false};
    for (int i = 0; i < SIL_MAX_FAULTS; i++) {
        r->time_to_safe_ms[i] = r->fault_applied_s[i] = -1.0;
        r->already_safe[i] = false;
    }
    for (int i = 0; i < o->n_faults; i++) {
        if (o->faults[i].kind == SIL_F_CAN_DROP)
            w->bus.faults.drop_prob = o->faults[i].value;
        else if (o->faults[i].kind == SIL_F_CAN_DELAY)
            w->bus.faults.delay_cycles = (uint32_t)o->faults[i].value;
    }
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
        faults_due(w, o, &fs, drive, &pv, t_us, cfg.ctl.safety.hw_torque_max_nm, r);

        /* the firmware tick, timed in wall-clock time */
        if (k == 2)
            fw_request_mode(&w->fw, FW_REQ_START);
        if (w->fw.mode == FW_STANDBY && seen_faults == 0)
            fw_request_mode(&w->fw, FW_REQ_ACTIVATE);
        const bool was_safe = w->fw.mode != FW_ACTIVE || w->fw.out.cmd.safe;
        for (int i = 0; i < o->n_faults; i++)
            if (r->fault_applied_s[i] >= 0 && !judged[i]) {
                judged[i] = true;
                r->already_safe[i] = was_safe && !continuous(o->faults[i].kind);
            }
        const double tw = wall_s();
        fw_tick(&w->fw, t_us);
        if (wall_s() - tw > dt)
            r->deadline_misses++;
        const fw_record *rec = &w->fw.rec;
        seen_faults |= rec->faults;
        for (int i = 0; i < o->n_faults; i++)
            if (r->fault_applied_s[i] >= 0 && r->time_to_safe_ms[i] < 0 && !r->already_safe[i] &&
                (w->fw.out.cmd.safe || rec->mode == FW_FAULT) && !continuous(o->faults[i].kind))
                r->time_to_safe_ms[i] = (t_s - r->fault_applied_s[i]) * 1e3;
        if (!isfinite(rec->torque_cmd_nm))
            r->nonfinite_torque = true;
        r->max_abs_torque_nm = fmax(r->max_abs_torque_nm, fabs((double)rec->torque_cmd_nm));

        drive_answers(w, drive, host, c4, t_us, &fs, r);

        /* the plant, in sub-steps, driven by the emulated actuator */
        if (walker && release_s < 0 && w->fw.mode == FW_ACTIVE)
            release_s = t_s + cfg.ctl.safety.soft_start_s;
        const bool frozen = walker && (release_s < 0 || t_s < release_s);
        if (walker && !frozen)
            patient_control(&w->ps, &w->pp);
        double tau_del = 0;
        /* the walker's step is independent of the controller rate: <= 0.5 ms */
        const int substeps = walker ? (int)ceil(dt / WALKER_MAX_STEP_S - 1e-9) : SUBSTEPS;
        for (int j = 0; j < substeps; j++) {
            const double h = dt / substeps;
            const uint64_t ts = t_us + (uint64_t)((double)j * h * 1e6);
            const float th = (float)pv.theta, om = (float)pv.omega;
            tau_del = c4 ? cia402_emu_step(&w->cs, &w->cp, th, om, (float)h)
                         : mit_emu_step(&w->es, &w->ep, th, om, (float)h, ts);
            if (!walker) {
                bench_step(&w->bs, &w->bp, h, tau_del, inertia, stride_s,
                           o->stop_at_s >= 0 && t_s >= o->stop_at_s);
                view_bench(&w->bs, &pv);
            } else if (!frozen) {
                patient_substep(&w->ps, &w->pp, tau_del, h);
                view_walker(&w->ps, &w->pp, &pv, j == substeps - 1);
            }
        }
        if (walker && !frozen) {
            patient_sample(&w->ps, &w->pp);
            if (o->out_dir) { /* stick-figure poses at 0, 20, .. 80 % of each stride */
                if (pv.strides != pose_stride) {
                    if (next_pose == WALKER_REPORT_SNAPSHOTS)
                        memcpy(poses_last, poses_cur, sizeof poses_cur);
                    pose_stride = pv.strides;
                    next_pose = 0;
                }
                if (pv.strides >= 1 && next_pose < WALKER_REPORT_SNAPSHOTS &&
                    pv.phase >= (double)next_pose / WALKER_REPORT_SNAPSHOTS) {
                    walker_report_capture(&poses_cur[next_pose], &w->ps, &w->pp, pv.phase);
                    next_pose++;
                }
            }
        }
        if (walker && !measuring_walker && pv.strides >= (uint32_t)o->warmup_strides) {
            patient_measure_from(&w->ps);
            measuring_walker = true;
        }
        r->max_abs_delivered_nm = fmax(r->max_abs_delivered_nm, fabs(tau_del));

        /* the load cell reports */
        can_frame lf;
        loadcell_encode(&cfg.loadcell, fs.stuck ? fs.stuck_load : (float)pv.load_n, t_us, &lf);
        can_send(&adc->port, &lf);
        for (int i = 0; i < o->n_faults; i++) /* can-drop takes effect with its first drop */
            if (o->faults[i].kind == SIL_F_CAN_DROP && r->fault_applied_s[i] < 0 &&
                host->injected + drive->injected + adc->injected > 0)
                r->fault_applied_s[i] = t_s;

        /* log and statistics */
        can_frame lg;
        while (can_recv(&logger->port, &lg, 0) == CAN_OK)
            if (canlog) {
                char line[CANDUMP_LINE_MAX];
                if (candump_format(&lg, "sim0", line, sizeof line))
                    fputs(line, canlog);
            }
        if (wlog && !frozen) {
            const walker_state *ws2 = &w->ps.w;
            fprintf(wlog, "%.4f,%.4f,%.4f", ws2->t_s, ws2->q[WALKER_X], ws2->q[WALKER_Y]);
            for (int j = WALKER_TILT; j < WALKER_DOF; j++)
                fprintf(wlog, ",%.3f", ws2->q[j] * 180.0 / M_PI);
            fprintf(wlog, ",%.1f,%.1f,%.1f,%.1f,%s,%s,%.1f,%.1f", ws2->grf[0][0], ws2->grf[0][1],
                    ws2->grf[1][0], ws2->grf[1][1],
                    reflex_gait_state_name(patient_gait_state(&w->ps, 0)),
                    reflex_gait_state_name(patient_gait_state(&w->ps, 1)), ws2->knee_load_n[0],
                    ws2->knee_load_n[1]);
            for (int m = 0; m < WALKER_MUSCLES; m++)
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
    r->fw_faults = w->fw.fw_faults;
    r->glitches = w->fw.ctl.safe.glitches;
    r->profile_swaps = w->fw.n.profile_swaps;
    r->profile_rejects = w->fw.n.profile_rejects;
    r->frames_dropped = host->injected + drive->injected + adc->injected;
    snprintf(r->final_mode, sizeof r->final_mode, "%s", fw_mode_name(w->fw.mode));
    if (walker) {
        if (!measuring_walker)
            patient_measure_from(&w->ps); /* nothing measured: report zeros, and the fall */
        patient_finish(&w->ps, &w->pp, &r->pt);
    }

    int rc = close_outputs(&of, err, n);
    if (rc == 0 && o->out_dir)
        rc = write_report(o->out_dir, &w->rb, w->bp.body_mass_kg, prof.name, o->stride_s, err, n);
    if (rc == 0 && o->out_dir && walker) {
        char title[300], path[SIL_PATH_MAX];
        snprintf(title, sizeof title, "ankle-sil, walker: %s, %s, %.2f m/s%s", prof.name,
                 o->walker_set ? "(optimiser candidate)" : o->walker_params,
                 r->pt.walking_speed_m_s, r->pt.fell ? ", FELL" : "");
        rc = out_path(o->out_dir, "walker.svg", path, sizeof path, err, n)
                 ? walker_report_write_svg(path, &w->ps, &w->pp, poses_last,
                                           WALKER_REPORT_SNAPSHOTS, title, err, n)
                 : -1;
    }
    free(w);
    return rc;
}
