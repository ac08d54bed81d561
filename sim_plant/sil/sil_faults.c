/* SPDX-License-Identifier: Apache-2.0 */
/* Fault injection during the run: when each --fault takes effect, what it
 * does to the bus, the drive emulators, the load cell or the firmware's
 * memory, and the verdict bookkeeping (already safe when it took effect, or
 * the time from then to the safe state). A fault is set on both drive
 * emulators; only the one in use answers. */
#include <math.h>
#include <string.h>

#include "firmware/host/profile_yaml.h"
#include "sim_plant/sil/sil_world.h"

#define SPIKE_MIT_RAD   8.0f /* added to one MIT reply's position */
#define SPIKE_JOINT_RAD 1.0f /* CiA 402: at the joint, added to one TPDO2 */

static uint64_t fault_at_us(const sil_fault *f)
{
    return (uint64_t)llround(f->t_s * 1e6); /* t_s within [0, SIL_MAX_TIME_S]: exact enough */
}

void sil_faults_start(sil_world *w, sil_result *r)
{
    memset(&w->fs, 0, sizeof w->fs);
    w->fs.spike = -1;
    for (int i = 0; i < SIL_MAX_FAULTS; i++) {
        r->time_to_safe_ms[i] = r->fault_applied_s[i] = -1.0;
        r->already_safe[i] = false;
    }
    for (int i = 0; i < w->o->n_faults; i++) {
        const sil_fault *f = &w->o->faults[i];
        if (f->kind == SIL_F_CAN_DROP)
            w->bus.faults.drop_prob = f->value;
        else if (f->kind == SIL_F_CAN_DELAY)
            w->bus.faults.delay_cycles = (uint32_t)f->value;
    }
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

/* profile-swap is applied when the file is offered, whether it loads or not. */
static void offer_profile(sil_world *w, const char *path)
{
    prof_profile np;
    prof_yaml_error ye;
    if (prof_yaml_load_file(path, w->cfg.ctl.safety.hw_torque_max_nm, &np, &ye) == 0)
        fw_stage_profile(&w->fw, &np);
    else
        w->fw.n.profile_rejects++;
}

/* Apply a timed fault now; false for an angle spike, which is only armed here. */
static bool apply_fault(sil_world *w, const sil_fault *f, uint64_t t_us)
{
    switch (f->kind) {
    case SIL_F_DRIVER_SILENT:
        w->drive->silent = true;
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
        w->fs.stuck = true;
        w->fs.stuck_load = (float)w->pv.load_n;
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
    case SIL_F_PROFILE_SWAP:
        offer_profile(w, f->file);
        return true;
    case SIL_F_PROFILE_CORRUPT:
        /* a flipped exponent bit in the active profile's memory */
        w->fw.profiles[w->fw.active].patterns[3].fall = -1.0f;
        return true;
    default:
        return false;
    }
}

void sil_faults_due(sil_world *w, uint64_t t_us, sil_result *r)
{
    const double t_s = (double)t_us * 1e-6;
    fault_sched *fs = &w->fs;
    for (int i = 0; i < w->o->n_faults; i++) {
        const sil_fault *f = &w->o->faults[i];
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
        if (apply_fault(w, f, t_us))
            r->fault_applied_s[i] = t_s;
        else
            fs->spike = i;
    }
}

/* Before the tick: a fault that took effect while the firmware was not
 * producing profile torque (not ACTIVE, or already damping) gets no verdict. */
void sil_faults_before_tick(sil_world *w, sil_result *r)
{
    const bool was_safe = w->fw.mode != FW_ACTIVE || w->fw.out.cmd.safe;
    for (int i = 0; i < w->o->n_faults; i++)
        if (r->fault_applied_s[i] >= 0 && !w->fs.judged[i]) {
            w->fs.judged[i] = true;
            r->already_safe[i] = was_safe && !sil_fault_continuous(w->o->faults[i].kind);
        }
}

void sil_faults_after_tick(sil_world *w, double t_s, sil_result *r)
{
    const bool safe = w->fw.out.cmd.safe || w->fw.rec.mode == FW_FAULT;
    for (int i = 0; i < w->o->n_faults; i++)
        if (r->fault_applied_s[i] >= 0 && r->time_to_safe_ms[i] < 0 && !r->already_safe[i] &&
            safe && !sil_fault_continuous(w->o->faults[i].kind))
            r->time_to_safe_ms[i] = (t_s - r->fault_applied_s[i]) * 1e3;
}

/* can-drop takes effect with its first dropped frame. */
void sil_faults_after_bus(sil_world *w, double t_s, sil_result *r)
{
    for (int i = 0; i < w->o->n_faults; i++)
        if (w->o->faults[i].kind == SIL_F_CAN_DROP && r->fault_applied_s[i] < 0 &&
            w->host->injected + w->drive->injected + w->adc->injected > 0)
            r->fault_applied_s[i] = t_s;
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

void sil_drive_send(sil_world *w, const can_frame *f, bool spiked, double t_s, sil_result *r)
{
    const int before = spiked ? pending_for(&w->bus, w->host) : 0;
    can_send(&w->drive->port, f);
    if (spiked && pending_for(&w->bus, w->host) > before) {
        r->fault_applied_s[w->fs.spike] = t_s;
        w->fs.spike = -1;
    }
}

void sil_spike_mit_reply(const sil_world *w, can_frame *reply)
{
    mit_reply rp;
    mit_decode_reply(&w->ep.ranges, reply->data, reply->len, &rp);
    rp.p_rad += SPIKE_MIT_RAD;
    mit_encode_reply(&w->ep.ranges, &rp, reply->data);
}

void sil_rearm_c4_spike(sil_world *w)
{
    w->cs.p_spike_rad = w->cp.tx.ratio * SPIKE_JOINT_RAD;
}
