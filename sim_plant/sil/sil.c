/* SPDX-License-Identifier: Apache-2.0 */
/* sil_run: the firmware core in lockstep with a drive emulator and a plant,
 * one control cycle at a time (the order is in sil_world.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "firmware/host/progress.h"
#include "firmware/host/profile_yaml.h"
#include "sim_plant/analysis/profile_metrics.h"
#include "sim_plant/analysis/push_off.h"
#include "sim_plant/rng/rng.h"
#include "sim_plant/sil/sil_world.h"

/* The walker's sensor noise: this stream of --seed (rng_stream_seed), not
 * the CAN loopback's own generator, which --seed starts directly. */
#define SIL_STREAM_SENSOR_NOISE 1

#define BENCH_SUBSTEPS    4
#define WALKER_MAX_STEP_S 0.0005 /* the walker sub-step, at most */
#define MAX_STRIDES       100000
#define SPEED_RAMP_S      2.0
/* The emulated actuators have no speed limit (no back-EMF), and the walker's
 * start swings the prosthetic foot at up to 38 rad/s (MC; the soft start
 * winds the stand PD up against the held walker); in gait the powered
 * profiles reach 7..9 rad/s. Neither fits an AK80-9 behind 8:1 (+-50 rad/s
 * at the drive, 6.25 at the joint) or the device's 6 rad/s limit, so the SIL
 * emulates a velocity field of +-SIL_DRIVE_V_RAD_S (50 rad/s at the joint)
 * and supervises at SIL_VELOCITY_MAX_RAD_S (README, Safety). */
#define SIL_DRIVE_V_RAD_S      400.0f
#define SIL_VELOCITY_MAX_RAD_S 45.0f

static double wall_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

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

/* ---- set-up ------------------------------------------------------------------ */

static int fail(char *err, size_t n, const char *msg)
{
    snprintf(err, n, "%s", msg);
    return -1;
}

/* What the PIL image can run: its compiled-in drive and rate, and faults
 * that stay on the simulation's side of the wire. */
static int check_pil_options(const sil_options *o, char *err, size_t n)
{
    if (strcmp(o->driver, "mit") != 0 || o->rate_hz != 1000.0)
        return fail(err, n,
                    "--pil: the image runs the MIT drive at 1000 Hz (--driver mit --rate 1000)");
    for (int i = 0; i < o->n_faults; i++) {
        const sil_fault_kind k = o->faults[i].kind;
        if (k == SIL_F_ANGLE_NAN || k == SIL_F_PROFILE_SWAP || k == SIL_F_PROFILE_CORRUPT) {
            snprintf(err, n,
                     "--pil: fault %s reaches into the firmware's memory or driver, which run in "
                     "the image",
                     sil_fault_name(k));
            return -1;
        }
    }
    return 0;
}

static int check_options(const sil_options *o, char *err, size_t n)
{
    if (!sil_check_faults(o, err, n))
        return -1;
    const bool walker = strcmp(o->plant, "walker") == 0;
    if (!walker && strcmp(o->plant, "bench") != 0) {
        snprintf(err, n, "plant '%s' is not available (bench or walker)", o->plant);
        return -1;
    }
    if (!walker && (o->sensor_noise > 0.0 || o->init_speed_m_s > 0.0))
        return fail(err, n,
                    "--sensor-noise and --init-speed are the walker's: use --plant walker (the "
                    "bench's hip robot follows the able-bodied path)");
    if (walker && (o->n_speeds > 0 || o->stop_at_s >= 0))
        return fail(err, n,
                    "--speed-change and --stop-at drive the bench's hip robot: use --plant "
                    "bench (the walker chooses its own speed)");
    if (!sil_drive_by_name(o->driver)) {
        snprintf(err, n, "driver '%s' is not available (mit or cia402)", o->driver);
        return -1;
    }
    if (!(o->rate_hz >= 500 && o->rate_hz <= 2000))
        return fail(err, n, "--rate must be 500..2000 Hz");
    return o->pil_image ? check_pil_options(o, err, n) : 0;
}

static int load_walker_set(const sil_options *o, walker_params_set *ws, char *err, size_t n)
{
    if (!o->walker_set)
        return walker_params_load(o->walker_params, ws, err, n);
    char why[200];
    if (walker_params_check(o->walker_set, why, sizeof why) != 0) {
        snprintf(err, n, "walker parameters out of range: %s", why);
        return -1;
    }
    *ws = *o->walker_set;
    return 0;
}

/* The bus: the firmware's node, the drive, the load cell's ADC (it listens
 * to nothing: no node sends the highest ID) and a logger that hears all. */
static void wire_bus(sil_world *w)
{
    canlb_init(&w->bus, w->o->seed);
    mit_emu_default_params(&w->ep, MIT_AK80_9, 1);
    w->ep.ranges.v_min_rad_s = -SIL_DRIVE_V_RAD_S;
    w->ep.ranges.v_max_rad_s = SIL_DRIVE_V_RAD_S;
    w->cfg.ctl.safety.velocity_max_rad_s = SIL_VELOCITY_MAX_RAD_S;
    mit_emu_init(&w->es, &w->ep);
    cia402_emu_default_params(&w->cp, 1);
    cia402_emu_init(&w->cs, &w->cp);
    uint32_t host_ids[8], drive_ids[8];
    int n_host, n_drive;
    w->drive_ops->node_ids(w, host_ids, &n_host, drive_ids, &n_drive);
    w->host = canlb_add_node(&w->bus, host_ids, n_host);
    w->drive = canlb_add_node(&w->bus, drive_ids, n_drive);
    const uint32_t nothing[] = {HAL_CAN_SFF_MASK};
    w->adc = canlb_add_node(&w->bus, nothing, 1);
    w->logger = canlb_add_node(&w->bus, NULL, 0);
}

static void set_up_plant(sil_world *w, const walker_params_set *ws)
{
    bench_default_params(&w->bp);
    bench_init(&w->bs, &w->bp, w->o->seed);
    view_bench(&w->bs, &w->pv);
    if (w->walker) {
        patient_params_from(&w->pp, ws, w->dt_s);
        w->pp.sensor_noise = w->o->sensor_noise;
        w->pp.noise_seed = rng_stream_seed(w->o->seed, SIL_STREAM_SENSOR_NOISE);
        if (w->o->init_speed_m_s > 0.0)
            w->pp.init_speed_m_s = w->o->init_speed_m_s;
        w->pp.wk.mb.armature[WALKER_ANKLE_R] = w->inertia_kgm2;
        patient_init(&w->ps, &w->pp);
        view_walker(&w->ps, &w->pp, &w->pv, true);
    }
}

/* The world wired and the firmware initialised; -1 with a message. */
static int set_up(sil_world *w, const walker_params_set *ws, sil_result *r, char *err, size_t n)
{
    const sil_options *o = w->o;
    wire_bus(w);
    fault_driver_init(&w->drv, w->drive_ops->firmware_driver(w));
    if (!fw_config_check(&w->cfg, &w->drv.base, err, n))
        return -1;
    fw_init(&w->fw, &w->cfg, &w->drv.base, &w->host->port, &w->prof);
    w->period_us = (uint64_t)llround(1e6 / o->rate_hz);
    w->dt_s = (double)w->period_us * 1e-6;
    w->inertia_kgm2 = w->drive_ops->reflected_inertia(w);
    set_up_plant(w, ws);
    r->walker = w->walker;
    w->release_s = -1; /* the patient stands still until the soft start is over */
    prof_metrics pm;
    metrics_compute(&w->prof, o->stride_s, w->bp.body_mass_kg, &pm);
    r->profile_peak_nm = pm.peak_torque_nm;
    w->stride_s = o->stride_s;
    sil_faults_start(w, r);
    w->st.stride_peak = -INFINITY;
    if (o->pil_image) {
        w->pil = sil_pil_start(o->pil_image, o->qemu, &w->prof, err, n);
        if (!w->pil)
            return -1;
        r->pil.on = true;
        snprintf(r->pil.text, sizeof r->pil.text, "%s", sil_pil_text(w->pil));
    }
    return 0;
}

/* ---- one cycle --------------------------------------------------------------------- */

/* A speed change ramps the stride time over SPEED_RAMP_S. */
static void follow_speed_changes(sil_world *w, double t_s)
{
    const sil_options *o = w->o;
    double from = o->stride_s;
    for (int i = 0; i < o->n_speeds; i++) {
        if (t_s < o->speed_t_s[i])
            break;
        const double u = fmin(1.0, (t_s - o->speed_t_s[i]) / SPEED_RAMP_S);
        w->stride_s = from + u * (o->speed_stride_s[i] - from);
        from = o->speed_stride_s[i];
    }
}

/* PIL: the tick runs in the image; its report fills the mirror w->fw (what
 * the measures and the fault verdicts read). A tick is late when its
 * instructions at CPI 1 would not fit the period at SIL_PIL_CORE_HZ. */
static bool tick_image(sil_world *w, uint64_t k, uint64_t t_us, sil_result *r)
{
    canlink_report rep;
    if (sil_pil_tick(w->pil, &w->host->port, (uint32_t)k, (uint8_t)w->fw.req, t_us, &rep,
                     w->pil_error, sizeof w->pil_error) != 0)
        return false;
    w->fw.req = FW_REQ_NONE;
    fw_state *fw = &w->fw;
    fw->mode = (fw_mode)rep.mode;
    fw->out.cmd.safe = (rep.flags & CANLINK_R_SAFE) != 0;
    fw->out.faults = rep.faults;
    fw->fw_faults = rep.fw_faults;
    fw->ctl.gait.strikes = rep.heel_strikes;
    fw->ctl.safe.glitches = rep.glitches;
    fw->n.frames_tx = rep.frames_tx;
    fw->cycle = k;
    fw->rec = (fw_record){.t_us = t_us,
                          .cycle = k,
                          .mode = fw->mode,
                          .phase = rep.phase,
                          .walking = (rep.flags & CANLINK_R_WALKING) != 0,
                          .heel_strike = (rep.flags & CANLINK_R_HEEL) != 0,
                          .angle_rad = rep.angle_rad,
                          .load_n = rep.load_n,
                          .torque_cmd_nm = rep.torque_cmd_nm,
                          .faults = rep.faults,
                          .fw_faults = rep.fw_faults};
    sil_pil_result *p = &r->pil;
    p->counts_sum += rep.tick_counts;
    if (rep.tick_counts > p->counts_max) {
        p->counts_max_other = p->counts_max;
        p->counts_max = rep.tick_counts;
        p->max_tick = p->ticks;
    } else if (rep.tick_counts > p->counts_max_other) {
        p->counts_max_other = rep.tick_counts;
    }
    p->ticks++;
    const double instr = rep.tick_counts * SIL_PIL_INSTR_PER_COUNT;
    const int bin = (int)(instr / SIL_PIL_HIST_INSTR);
    p->hist[bin < SIL_PIL_HIST_BINS ? bin : SIL_PIL_HIST_BINS - 1]++;
    if (instr > SIL_PIL_CORE_HZ * w->dt_s)
        r->deadline_misses++;
    return true;
}

const char *sil_clip_name(sil_clip_kind k)
{
    static const char *const names[SIL_CLIP_KINDS] = {[SIL_CLIP_LEVER] = "load_lever",
                                                      [SIL_CLIP_RATE] = "rate_limit",
                                                      [SIL_CLIP_LIMIT] = "torque_limit"};
    return (unsigned)k < SIL_CLIP_KINDS ? names[k] : "unknown";
}

/* What the controller took off its request this cycle, by cause. */
static void count_clipping(const ctl_output *out, sil_result *r)
{
    const float taken[SIL_CLIP_KINDS] = {[SIL_CLIP_LEVER] = out->clip_lever_nm,
                                         [SIL_CLIP_RATE] = out->clip_rate_nm,
                                         [SIL_CLIP_LIMIT] = out->clip_limit_nm};
    for (int k = 0; k < SIL_CLIP_KINDS; k++) {
        if (!(taken[k] > 0.0f))
            continue;
        r->clip[k].cycles++;
        r->clip[k].sum_nm += taken[k];
        r->clip[k].max_nm = fmax(r->clip[k].max_nm, (double)taken[k]);
    }
}

/* The firmware tick, timed in wall-clock time (PIL: in the image's instructions). */
static bool tick_firmware(sil_world *w, uint64_t k, uint64_t t_us, sil_result *r)
{
    if (k == 2)
        fw_request_mode(&w->fw, FW_REQ_START);
    if (w->fw.mode == FW_STANDBY && w->st.seen_faults == 0)
        fw_request_mode(&w->fw, FW_REQ_ACTIVATE);
    sil_faults_before_tick(w, r);
    if (w->pil) {
        if (!tick_image(w, k, t_us, r))
            return false;
    } else {
        const double tw = wall_s();
        fw_tick(&w->fw, t_us);
        if (wall_s() - tw > w->dt_s)
            r->deadline_misses++;
        count_clipping(&w->fw.out, r);
    }
    r->ticks++;
    const fw_record *rec = &w->fw.rec;
    w->st.seen_faults |= rec->faults;
    sil_faults_after_tick(w, (double)t_us * 1e-6, r);
    if (!isfinite(rec->torque_cmd_nm))
        r->nonfinite_torque = true;
    r->max_abs_torque_nm = fmax(r->max_abs_torque_nm, fabs((double)rec->torque_cmd_nm));
    return true;
}

/* The plant in sub-steps, driven by the emulated actuator; the torque it
 * delivered in the last one. The walker's step does not depend on the
 * controller rate: at most WALKER_MAX_STEP_S. */
static double move_plant(sil_world *w, uint64_t t_us, double t_s, bool frozen)
{
    const sil_options *o = w->o;
    const double dt = w->dt_s;
    const int substeps = w->walker ? (int)ceil(dt / WALKER_MAX_STEP_S - 1e-9) : BENCH_SUBSTEPS;
    double tau_del = 0;
    for (int j = 0; j < substeps; j++) {
        const double h = dt / substeps;
        const uint64_t ts = t_us + (uint64_t)((double)j * h * 1e6);
        tau_del = w->drive_ops->step(w, (float)w->pv.theta, (float)w->pv.omega, (float)h, ts);
        if (!w->walker) {
            bench_step(&w->bs, &w->bp, h, tau_del, w->inertia_kgm2, w->stride_s,
                       o->stop_at_s >= 0 && t_s >= o->stop_at_s);
            view_bench(&w->bs, &w->pv);
        } else if (!frozen) {
            patient_substep(&w->ps, &w->pp, tau_del, h);
            view_walker(&w->ps, &w->pp, &w->pv, j == substeps - 1);
        }
    }
    return tau_del;
}

/* Stick-figure poses at 0, 20, .. 80 % of each stride, for walker.svg. */
static void capture_poses(sil_world *w)
{
    pose_log *pl = &w->poses;
    const plant_view *pv = &w->pv;
    if (pv->strides != pl->stride) {
        if (pl->next == WALKER_REPORT_SNAPSHOTS)
            memcpy(pl->last, pl->cur, sizeof pl->cur);
        pl->stride = pv->strides;
        pl->next = 0;
    }
    if (pv->strides >= 1 && pl->next < WALKER_REPORT_SNAPSHOTS &&
        pv->phase >= (double)pl->next / WALKER_REPORT_SNAPSHOTS) {
        walker_report_capture(&pl->cur[pl->next], &w->ps, &w->pp, pv->phase);
        pl->next++;
    }
}

static void after_walker_step(sil_world *w, bool frozen)
{
    if (!frozen) {
        patient_sample(&w->ps, &w->pp);
        if (w->o->out_dir)
            capture_poses(w);
    }
    if (!w->measuring_walker && w->pv.strides >= (uint32_t)w->o->warmup_strides) {
        patient_measure_from(&w->ps);
        w->measuring_walker = true;
    }
}

static void send_load(sil_world *w, uint64_t t_us)
{
    can_frame lf;
    const float load = w->fs.stuck ? w->fs.stuck_load : (float)w->pv.load_n;
    loadcell_encode(&w->cfg.loadcell, load, t_us, &lf);
    can_send(&w->adc->port, &lf);
}

/* A stride ended: its figures count once the warm-up is over. */
static void close_stride(sil_world *w, double t_s, sil_result *r)
{
    run_stats *st = &w->st;
    if (st->last_strides >= (uint32_t)w->o->warmup_strides && r->strides < MAX_STRIDES) {
        r->strides++;
        st->sum_peak += st->stride_peak;
        st->sum_pos += st->stride_pos;
        st->sum_neg += st->stride_neg;
        st->sum_t += t_s - st->stride_t0;
    }
    st->last_strides = w->pv.strides;
    st->stride_peak = -INFINITY;
    st->stride_pos = st->stride_neg = 0;
    st->stride_t0 = t_s;
}

static void measure_cycle(sil_world *w, double t_s, double tau_del, sil_result *r)
{
    run_stats *st = &w->st;
    const plant_view *pv = &w->pv;
    const fw_record *rec = &w->fw.rec;
    const bool measuring = pv->strides >= (uint32_t)w->o->warmup_strides;
    if (pv->strides != st->last_strides)
        close_stride(w, t_s, r);
    if (!measuring)
        return;
    const double power = tau_del * pv->omega;
    st->stride_peak = fmax(st->stride_peak, tau_del);
    if (power > 0)
        st->stride_pos += power * w->dt_s;
    else
        st->stride_neg += power * w->dt_s;
    const double e = (double)rec->torque_cmd_nm - tau_del;
    st->sq_track += e * e;
    st->n_track++;
    st->measured_cycles++;
    st->walking_cycles += rec->walking;
}

/* One control cycle; false when the run is over (the strides asked for, or a fall). */
static bool run_cycle(sil_world *w, uint64_t k, sil_result *r)
{
    const uint64_t t_us = k * w->period_us;
    const double t_s = (double)t_us * 1e-6;
    canlb_tick(&w->bus, t_us);
    follow_speed_changes(w, t_s);
    sil_faults_due(w, t_us, r);
    if (!tick_firmware(w, k, t_us, r))
        return false;
    w->drive_ops->answer(w, t_us, r);
    if (w->walker && w->release_s < 0 && w->fw.mode == FW_ACTIVE)
        w->release_s = t_s + w->cfg.ctl.safety.soft_start_s;
    const bool frozen = w->walker && (w->release_s < 0 || t_s < w->release_s);
    if (w->walker && !frozen)
        patient_control(&w->ps, &w->pp);
    const double tau_del = move_plant(w, t_us, t_s, frozen);
    if (w->walker)
        after_walker_step(w, frozen);
    r->max_abs_delivered_nm = fmax(r->max_abs_delivered_nm, fabs(tau_del));
    send_load(w, t_us);
    sil_faults_after_bus(w, t_s, r);
    sil_log_cycle(w, t_s, tau_del, frozen);
    measure_cycle(w, t_s, tau_del, r);
    const int target = w->o->strides > 0 ? w->o->warmup_strides + w->o->strides : 0;
    return !(target > 0 && (int)w->pv.strides >= target) && !(w->walker && w->ps.w.fell);
}

/* ---- the end ------------------------------------------------------------------------ */

static void finish(sil_world *w, uint64_t cycles, sil_result *r)
{
    const run_stats *st = &w->st;
    r->sim_s = (double)cycles * w->dt_s;
    r->realtime_factor = r->wall_s > 0 ? r->sim_s / r->wall_s : 0;
    if (r->strides > 0) {
        r->peak_torque_nm = st->sum_peak / r->strides;
        r->positive_work_j_per_stride = st->sum_pos / r->strides;
        r->negative_work_j_per_stride = st->sum_neg / r->strides;
        r->net_work_j_per_stride = (st->sum_pos + st->sum_neg) / r->strides;
        r->stride_time_s = st->sum_t / r->strides;
    }
    r->torque_tracking_rmse_nm = st->n_track ? sqrt(st->sq_track / st->n_track) : 0;
    r->walking_fraction =
        st->measured_cycles ? (double)st->walking_cycles / st->measured_cycles : 0;
    r->heel_strikes = w->fw.ctl.gait.strikes;
    r->faults = st->seen_faults;
    r->fw_faults = w->fw.fw_faults;
    r->glitches = w->fw.ctl.safe.glitches;
    r->profile_swaps = w->fw.n.profile_swaps;
    r->profile_rejects = w->fw.n.profile_rejects;
    r->frames_dropped = w->host->injected + w->drive->injected + w->adc->injected;
    snprintf(r->final_mode, sizeof r->final_mode, "%s", fw_mode_name(w->fw.mode));
    if (w->walker) {
        if (!w->measuring_walker)
            patient_measure_from(&w->ps); /* nothing measured: report zeros, and the fall */
        patient_finish(&w->ps, &w->pp, &r->pt);
    }
}

/* The push-off scaled as o asks; 0, or -1 with a message when the device
 * would refuse the result. */
static int scale_push_off(const sil_options *o, float hw_max_nm, prof_profile *p, char *err,
                          size_t n)
{
    if (o->push_off_scale == 1.0)
        return 0;
    if (!(o->push_off_scale > 0.0)) {
        snprintf(err, n, "push-off scale %g: it must be above 0", o->push_off_scale);
        return -1;
    }
    prof_error e = PROF_OK;
    int where = 0;
    switch (push_off_scale_checked(p, o->push_off_scale, hw_max_nm, &e, &where)) {
    case PUSH_OFF_NONE:
        snprintf(err, n,
                 "push-off scale %g: the profile has no push-off pattern (peak at %.0f..%.0f %%)",
                 o->push_off_scale, 100 * PUSH_OFF_FROM, 100 * PUSH_OFF_TO);
        return -1;
    case PUSH_OFF_REFUSED:
        snprintf(err, n, "the profile with its push-off scaled by %g: %s (at %d)",
                 o->push_off_scale, prof_error_text(e), where);
        return -1;
    case PUSH_OFF_SCALED:
        break;
    }
    return 0;
}

/* o's profile (in memory, or its file) into *p; 0, or -1 with a message. */
static int load_profile(const sil_options *o, float hw_max_nm, prof_profile *p, char *err, size_t n)
{
    if (o->profile) {
        int where;
        const prof_error e = prof_validate(o->profile, hw_max_nm, &where);
        if (e != PROF_OK) {
            snprintf(err, n, "the profile given in memory: %s (at %d)", prof_error_text(e), where);
            return -1;
        }
        *p = *o->profile;
        return scale_push_off(o, hw_max_nm, p, err, n);
    }
    prof_yaml_error ye;
    if (prof_yaml_load_file(o->profile_path, hw_max_nm, p, &ye) != 0) {
        prof_yaml_format_error(&ye, err, n);
        return -1;
    }
    return scale_push_off(o, hw_max_nm, p, err, n);
}

/* The world for o with its profile loaded and its files open; NULL with a message. */
static sil_world *world_new(const sil_options *o, const walker_params_set *ws, char *err, size_t n)
{
    sil_world *w = calloc(1, sizeof *w);
    if (!w) {
        fail(err, n, "out of memory");
        return NULL;
    }
    w->o = o;
    w->walker = strcmp(o->plant, "walker") == 0;
    w->drive_ops = sil_drive_by_name(o->driver);
    fw_default_config(&w->cfg, (float)o->rate_hz);
    if (load_profile(o, w->cfg.ctl.safety.hw_torque_max_nm, &w->prof, err, n) != 0) {
        free(w);
        return NULL;
    }
    walker_model wk;
    if (w->walker)
        walker_model_init(&wk, ws->muscle_set);
    if (sil_open_outputs(o, w->walker ? &wk : NULL, &w->of, err, n) != 0) {
        free(w);
        return NULL;
    }
    return w;
}

int sil_run(const sil_options *o, sil_result *r, char *err, size_t n)
{
    memset(r, 0, sizeof *r);
    walker_params_set ws;
    if (check_options(o, err, n) != 0 ||
        (strcmp(o->plant, "walker") == 0 && load_walker_set(o, &ws, err, n) != 0))
        return -1;
    sil_world *w = world_new(o, &ws, err, n);
    if (!w)
        return -1;
    if (set_up(w, &ws, r, err, n) != 0) {
        sil_pil_stop(w->pil);
        char ignored[SIL_PATH_MAX + 100];
        sil_close_outputs(&w->of, ignored, sizeof ignored);
        free(w);
        return -1;
    }
    const uint64_t max_cycles = (uint64_t)((o->strides > 0 ? 1e5 : o->duration_s) * o->rate_hz);
    const double t0 = wall_s();
    uint64_t k = 1;
    progress pg;
    progress_begin(&pg, "ankle-sil", "s simulated", o->strides > 0 ? 0.0 : o->duration_s,
                   o->progress);
    while (k <= max_cycles && run_cycle(w, k, r)) {
        if (k % (uint64_t)o->rate_hz == 0)
            progress_update(&pg, (double)k / o->rate_hz);
        k++;
    }
    progress_end(&pg);
    r->wall_s = wall_s() - t0;
    if (w->pil) {
        r->pil.link_errors = sil_pil_link_errors(w->pil);
        sil_pil_stop(w->pil);
    }
    if (w->pil_error[0]) {
        snprintf(err, n, "%s", w->pil_error);
        char ignored[SIL_PATH_MAX + 100];
        sil_close_outputs(&w->of, ignored, sizeof ignored);
        free(w);
        return -1;
    }
    finish(w, k > max_cycles ? max_cycles : k, r);
    const int rc = sil_write_reports(w, r, err, n);
    free(w);
    return rc;
}
