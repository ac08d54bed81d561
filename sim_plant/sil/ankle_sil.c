/* SPDX-License-Identifier: Apache-2.0 */
/* ankle-sil: the firmware in closed loop against the simulated drive and plant. */
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <string.h>

#include "control/safety.h"
#include "firmware/fw.h"
#include "sim_plant/sil/sil.h"
#include "sim_plant/sil/sil_cli.h"
#include "sim_plant/sil/sil_outcome.h"
#include "firmware/host/cli_opt.h"
#include "firmware/host/json_out.h"
#include "firmware/host/output.h"
#include "firmware/host/version.h"

static const char usage[] =
    "usage: ankle-sil [--plant walker|bench] [--walker-params FILE] [--driver mit|cia402]\n"
    "                 [--profile FILE] [--push-off-scale F]\n"
    "                 [--sensor-noise LEVEL] [--init-speed M_S]\n"
    "                 [--strides N | --duration S] [--rate HZ]\n"
    "                 [--seed N] [--fault SPEC]... [--out DIR] [--json]\n"
    "                 [--stride-time S] [--speed-change T=S]... [--stop-at T]\n"
    "                 [--pil IMAGE.elf [--qemu PROGRAM]]\n"
    "Runs the firmware (1 kHz default) over the loopback CAN bus against the MIT drive\n"
    "emulator and a plant, on a lockstep simulated clock.\n"
    "  --plant P           walker (default): the neuromuscular patient "
    "(sim_plant/walker/patient.h);\n"
    "                      bench: prescribed able-bodied leg kinematics\n"
    "  --walker-params F   the walker's reflex parameters (default: the profile's own,\n"
    "                      sim_plant/walker/params/walker_<profile>.yaml, else POW's,\n"
    "                      with a note; found beside the program, not in the working\n"
    "                      directory)\n"
    "  --driver D          mit: AK80-9 MIT-mode emulator (default); cia402: CST drive emulator\n"
    "  --profile FILE      default profiles/pow.yaml beside the program\n"
    "  --push-off-scale F  the push-off patterns' peaks (peak at 40..65 % of the cycle)\n"
    "                      times F in [0.5, 1.5] (a perturbed profile; it must still pass\n"
    "                      the device's checks)\n"
    "  --sensor-noise LEVEL  the walker's sensors (loads, foot positions, muscle force,\n"
    "                      length and velocity, trunk, knees) with Gaussian noise of\n"
    "                      LEVEL x about 1 % of each one's range (0..10; default 0),\n"
    "                      a stream of --seed's\n"
    "  --init-speed M_S    the walker starts at M_S m/s, its whole starting velocity\n"
    "                      scaled (0.5..2; default 1.0)\n"
    "  --strides N         measure N strides after 3 warm-up strides\n"
    "  --duration S        simulated seconds (default 20)\n"
    "  --stride-time S     the bench's stride time (default 1.1 s)\n"
    "  --speed-change T=S  from time T, change the stride time to S over 2 s\n"
    "  --stop-at T         stop walking at mid-stance after time T\n"
    "  --fault SPEC        can-drop=P, can-delay=CYCLES, driver-silent@T, busoff@T+DUR,\n"
    "                      angle-spike@T, angle-nan@T, load-stuck@T, driver-overtemp@T,\n"
    "                      driver-error@T, profile-swap@T=FILE, profile-corrupt@T;\n"
    "                      T in [0, 36000] s and before the end of --duration, DUR in\n"
    "                      [1e-06, 36000] s, P in (0, 1], CYCLES 1..50. Each fault is\n"
    "                      reported with the time it took effect, or as not applied\n"
    "  --out DIR           write log.csv, can.log (candump format), report.svg and\n"
    "                      summary.json (the --json object), with the walker also\n"
    "                      walker.csv and walker.svg (any failed write is an error\n"
    "                      naming the file)\n"
    "  --json              print the results as one JSON object\n"
    "  --pil IMAGE         processor in the loop: the firmware is this STM32F405 image\n"
    "                      (build/stm32f4/ankle-stm32-pil.elf) in QEMU's netduinoplus2\n"
    "                      (-icount shift=0), its CAN over USART1, in lockstep with the\n"
    "                      simulation (sim_plant/sil/sil_pil.h); MIT drive, 1000 Hz\n"
    "  --qemu PROGRAM      default qemu-system-arm\n"
    "Exit status: 0 walked (no fault latched, no fall), 1 a set-up error, a torque that\n"
    "was not finite or an output not written, 2 usage, 3 a fault latched (a fall after it\n"
    "is the fault's), 4 the walker fell with no fault latched. --json names the outcome\n"
    "and why (outcome, outcome_why) and what the controller clipped (clipped).\n";

/* The controller's faults, then the firmware's own (bring-up). */
static json_t *json_faults(uint32_t mask, uint32_t fw_mask)
{
    json_t *a = json_array();
    for (int i = 0; i < SAFE_NUM_FAULTS; i++)
        if ((mask & (1u << i)) && json_array_append_new(a, json_string(safe_fault_name(1u << i))))
            return json_out_merge(a, NULL);
    for (int i = 0; i < FW_NUM_FAULTS; i++)
        if ((fw_mask & (1u << i)) && json_array_append_new(a, json_string(fw_fault_name(1u << i))))
            return json_out_merge(a, NULL);
    return a;
}

/* Per injected fault: when it was asked for, whether and when it took
 * effect, and the time from then to the safe state. */
static json_t *json_fault_times(const sil_options *o, const sil_result *r)
{
    json_t *a = json_array();
    for (int i = 0; i < o->n_faults; i++) {
        const double ms = r->time_to_safe_ms[i], at = r->fault_applied_s[i];
        json_t *e =
            json_pack("{s:s, s:o, s:b, s:o, s:b, s:o}", "fault", sil_fault_name(o->faults[i].kind),
                      "t_s", json_out_sig(o->faults[i].t_s, JSON_OUT_PRECISION), "applied", at >= 0,
                      "t_applied_s", at >= 0 ? json_out_fixed(at, 6) : json_null(), "already_safe",
                      r->already_safe[i], "ms", ms >= 0 ? json_out_fixed(ms, 3) : json_null());
        if (json_array_append_new(a, e) != 0)
            return json_out_merge(a, NULL);
    }
    return a;
}

/* Each leg's RMSE per tracked channel against Bovi 2011. */
static json_t *json_tracking_rmse(const patient_tracking *t)
{
    static const char *const leg_name[2] = {"residual", "intact"};
    json_t *j = json_object();
    for (int leg = 0; j && leg < 2; leg++) {
        json_t *l = json_object();
        for (int i = 0; l && i < PATIENT_TRACKED; i++)
            if (json_object_set_new(l, patient_tracked_name[i],
                                    json_out_fixed(t->channel_rmse[leg][i], i < 3 ? 3 : 4)) != 0)
                l = json_out_merge(l, NULL);
        if (!l || json_object_set_new(j, leg_name[leg], l) != 0)
            return json_out_merge(j, NULL);
    }
    return j;
}

static json_t *json_walker(const sil_options *o, const patient_result *p)
{
    json_t *j =
        json_pack("{s:o, s:o}", "sensor_noise", json_out_sig(o->sensor_noise, 6), "init_speed_m_s",
                  o->init_speed_m_s > 0.0 ? json_out_sig(o->init_speed_m_s, 6)
                                          : json_out_sig(WALKER_INIT_SPEED_M_S, 6));
    j = json_out_merge(j, json_pack("{s:o}", "tracking_rmse", json_tracking_rmse(&p->tracking)));
    return json_out_merge(
        j,
        json_pack(
            "{s:o, s:b, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, "
            "s:o, s:o, s:o, s:o, s:o, s:i, s:i}",
            "walker_params",
            json_out_str(o->walker_set ? "(optimiser candidate)" : o->walker_params), "fell",
            p->fell, "metabolic_model", json_out_str(p->metabolic_model), "t_fell_s",
            p->fell ? json_out_fixed(p->t_fell_s, 3) : json_null(), "walking_speed_m_s",
            json_out_fixed(p->walking_speed_m_s, 4), "metabolic_cost_j_per_kg_m",
            json_out_fixed(p->metabolic_cost_j_per_kg_m, 4), "metabolic_cost_net_j_per_kg_m",
            json_out_fixed(p->metabolic_cost_net_j_per_kg_m, 4),
            "metabolic_cost_uchida2016_j_per_kg_m",
            json_out_fixed(p->metabolic_cost_uchida2016_j_per_kg_m, 4),
            "metabolic_cost_uchida2016_net_j_per_kg_m",
            json_out_fixed(p->metabolic_cost_uchida2016_net_j_per_kg_m, 4),
            "knee_load_peak_bw_intact", json_out_fixed(p->knee_load_peak_bw_intact, 4),
            "knee_load_peak_bw_residual", json_out_fixed(p->knee_load_peak_bw_residual, 4),
            "wbam_range_first_half", json_out_fixed(p->wbam_range_first_half, 5),
            "wbam_range_second_half", json_out_fixed(p->wbam_range_second_half, 5),
            "wbam_range_difference", json_out_fixed(p->wbam_range_difference, 5),
            "kinematics_rmse_deg", json_out_fixed(p->kinematics_rmse_deg, 3), "grf_rmse_bw",
            json_out_fixed(p->grf_rmse_bw, 4), "tracking_error",
            json_out_fixed(p->tracking.sd_normalised_error, 4), "pelvis_tilt_mean_abs_deg",
            json_out_fixed(p->pelvis_tilt_mean_abs_deg, 3), "step_length_asymmetry",
            json_out_fixed(p->step_length_asymmetry, 4), "stride_time_intact_s",
            json_out_fixed(p->stride_time_intact_s, 4), "stride_time_residual_s",
            json_out_fixed(p->stride_time_residual_s, 4), "stride_time_cv",
            json_out_fixed(p->stride_time_cv, 5), "strides_intact", p->strides_intact,
            "strides_residual", p->strides_residual));
}

/* PIL: the tick's instructions, mean, max (and which tick, and the longest
 * of the others) and the histogram (bins of SIL_PIL_HIST_INSTR
 * instructions, the last one open). */
static json_t *json_pil(const sil_options *o, const sil_pil_result *p)
{
    json_t *hist = json_array();
    for (int b = 0; hist && b < SIL_PIL_HIST_BINS; b++)
        json_array_append_new(hist, json_integer(p->hist[b]));
    const double per = SIL_PIL_INSTR_PER_COUNT;
    return json_pack(
        "{s:{s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:i, s:o, s:o}}", "pil", "image",
        json_out_str(o->pil_image), "ticks", json_out_uint(p->ticks), "tick_instructions_mean",
        json_out_fixed(p->ticks ? p->counts_sum / (double)p->ticks * per : 0, 1),
        "tick_instructions_max", json_out_fixed(p->counts_max * per, 1), "tick_of_max",
        json_out_uint(p->max_tick), "tick_instructions_max_other",
        json_out_fixed(p->counts_max_other * per, 1), "link_errors", json_out_uint(p->link_errors),
        "histogram_bin_instructions", SIL_PIL_HIST_INSTR, "histogram", hist ? hist : json_null(),
        "boot", json_out_str(p->text));
}

/* What the controller took off its requests, by cause: cycles, their share
 * of the run, the most and the mean N*m taken (null with --pil). */
static json_t *json_clipped(const sil_result *r)
{
    if (r->pil.on)
        return json_null();
    json_t *c = json_object();
    for (int k = 0; c && k < SIL_CLIP_KINDS; k++) {
        const sil_clip *s = &r->clip[k];
        json_object_set_new(
            c, sil_clip_name((sil_clip_kind)k),
            json_pack("{s:o, s:o, s:o, s:o}", "cycles", json_out_uint(s->cycles), "fraction",
                      json_out_fixed(r->ticks ? (double)s->cycles / (double)r->ticks : 0, 4),
                      "max_nm", json_out_fixed(s->max_nm, 3), "mean_nm",
                      json_out_fixed(s->cycles ? s->sum_nm / (double)s->cycles : 0, 3)));
    }
    return c;
}

/* The outcome, its sentence and the clipping. */
static json_t *json_outcome(const sil_result *r)
{
    char why[300];
    sil_outcome_why(r, why, sizeof why);
    return json_pack("{s:o, s:o, s:o}", "outcome",
                     json_out_str(sil_outcome_name(sil_outcome_of(r))), "outcome_why",
                     json_out_str(why), "clipped", json_clipped(r));
}

/* The results as one JSON object (NULL when out of memory). */
static json_t *run_json(const sil_options *o, const sil_result *r)
{
    json_t *j = json_pack(
        "{s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:i, s:I, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, "
        "s:o, s:b}",
        "version", json_out_str(ankle_version), "plant", json_out_str(o->plant), "driver",
        json_out_str(o->driver), "profile", json_out_str(o->profile_path), "push_off_scale",
        json_out_sig(o->push_off_scale, 6), "rate_hz", json_out_sig(o->rate_hz, 6), "seed",
        json_out_uint(o->seed), "strides", r->strides, "heel_strikes_detected",
        (json_int_t)r->heel_strikes, "stride_time_s", json_out_fixed(r->stride_time_s, 4),
        "peak_torque_nm", json_out_fixed(r->peak_torque_nm, 3), "profile_peak_nm",
        json_out_fixed(r->profile_peak_nm, 3), "net_work_j_per_stride",
        json_out_fixed(r->net_work_j_per_stride, 3), "positive_work_j_per_stride",
        json_out_fixed(r->positive_work_j_per_stride, 3), "negative_work_j_per_stride",
        json_out_fixed(r->negative_work_j_per_stride, 3), "torque_tracking_rmse_nm",
        json_out_fixed(r->torque_tracking_rmse_nm, 4), "max_abs_torque_nm",
        json_out_fixed(r->max_abs_torque_nm, 3), "max_abs_delivered_torque_nm",
        json_out_fixed(r->max_abs_delivered_nm, 3), "nonfinite_torque", r->nonfinite_torque);
    j = json_out_merge(j, json_pack("{s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o}",
                                    "walking_fraction", json_out_fixed(r->walking_fraction, 4),
                                    "deadline_misses", json_out_uint(r->deadline_misses), "faults",
                                    json_faults(r->faults, r->fw_faults), "time_to_safe_ms",
                                    json_fault_times(o, r), "glitches_tolerated",
                                    json_out_uint(r->glitches), "frames_faulted_by_injection",
                                    json_out_uint(r->frames_dropped), "profile_swaps",
                                    json_out_uint(r->profile_swaps), "profile_rejects",
                                    json_out_uint(r->profile_rejects), "final_state",
                                    json_out_str(r->final_mode)));
    j = json_out_merge(j, json_outcome(r));
    if (r->walker)
        j = json_out_merge(j, json_walker(o, &r->pt));
    if (r->pil.on)
        j = json_out_merge(j, json_pil(o, &r->pil));
    return json_out_merge(j, json_pack("{s:o, s:o, s:o}", "sim_s", json_out_fixed(r->sim_s, 3),
                                       "wall_s", json_out_fixed(r->wall_s, 3), "realtime_factor",
                                       json_out_fixed(r->realtime_factor, 1)));
}

static int print_json(const sil_options *o, const sil_result *r)
{
    json_t *j = run_json(o, r);
    const int rc = json_out_write(stdout, j, 0);
    json_decref(j);
    if (rc != 0 && !j)
        fprintf(stderr, "ankle-sil: --json: out of memory\n");
    return rc;
}

/* --out DIR/summary.json: the --json object, for ankle-report. 0, or 1 said. */
static int write_summary(const sil_options *o, const sil_result *r)
{
    char path[PATH_MAX], err[PATH_MAX + 100];
    const int k = snprintf(path, sizeof path, "%s/summary.json", o->out_dir);
    if (k < 0 || (size_t)k >= sizeof path) {
        fprintf(stderr, "ankle-sil: --out %s: the path is too long\n", o->out_dir);
        return 1;
    }
    FILE *f = fopen(path, "w");
    if (!f) {
        fprintf(stderr, "ankle-sil: cannot write %s: %s\n", path, strerror(errno));
        return 1;
    }
    json_t *j = run_json(o, r);
    const int wrc = json_out_write(f, j, JSON_INDENT(1));
    json_decref(j);
    if (output_close(f, path, err, sizeof err) != 0 || wrc != 0) {
        fprintf(stderr, "ankle-sil: %s\n", wrc != 0 ? "summary.json: out of memory" : err);
        return 1;
    }
    return 0;
}

/* One line per fault. Only a fault that took effect gets a verdict. */
static void print_fault(const sil_fault *f, const sil_result *r, int i)
{
    const char *name = sil_fault_name(f->kind);
    const double at = r->fault_applied_s[i], ms = r->time_to_safe_ms[i];
    if (f->kind == SIL_F_CAN_DROP || f->kind == SIL_F_CAN_DELAY) {
        if (at < 0)
            printf("  %s=%g: not applied (%s)\n", name, f->value,
                   f->kind == SIL_F_CAN_DROP ? "no frame was dropped" : "no tick ran");
        else if (r->faults == 0)
            printf("  %s=%g from %.3f s: no fault latched (tolerated)\n", name, f->value, at);
        else
            printf("  %s=%g from %.3f s: faults latched (above)\n", name, f->value, at);
    } else if (at < 0) {
        printf("  %s at %.3f s: not applied (the run ended at %.3f s)\n", name, f->t_s, r->sim_s);
    } else if (r->already_safe[i]) {
        printf("  %s at %.3f s (applied at %.3f s): the firmware was already in its safe state, "
               "no verdict\n",
               name, f->t_s, at);
    } else if (ms >= 0) {
        printf("  %s at %.3f s (applied at %.3f s): safe after %.1f ms\n", name, f->t_s, at, ms);
    } else {
        printf("  %s at %.3f s (applied at %.3f s): no safe state (tolerated)\n", name, f->t_s, at);
    }
}

/* Percentile q of the PIL histogram, in instructions (a bin's upper edge). */
static double pil_percentile(const sil_pil_result *p, double q)
{
    uint64_t seen = 0;
    for (int b = 0; b < SIL_PIL_HIST_BINS; b++) {
        seen += p->hist[b];
        if ((double)seen >= q * (double)p->ticks)
            return (b + 1) * (double)SIL_PIL_HIST_INSTR;
    }
    return SIL_PIL_HIST_BINS * (double)SIL_PIL_HIST_INSTR;
}

static void print_pil(const sil_options *o, const sil_pil_result *p)
{
    if (!p->on || p->ticks == 0)
        return;
    const double mean = p->counts_sum / (double)p->ticks * SIL_PIL_INSTR_PER_COUNT;
    const double max = p->counts_max * SIL_PIL_INSTR_PER_COUNT;
    printf("  PIL: %s on the emulated STM32F405 (QEMU netduinoplus2, -icount shift=0), %llu ticks "
           "in lockstep, link errors %u\n",
           o->pil_image, (unsigned long long)p->ticks, p->link_errors);
    printf("  PIL tick (fw_tick, SysTick): mean %.0f, p99 <= %.0f, max %.0f instructions; at "
           "168 MHz and CPI 1..2 the max is %.1f..%.1f us of the 1000 us period\n",
           mean, pil_percentile(p, 0.99), max, max / 168.0, 2 * max / 168.0);
}

static void print_clipping(const sil_result *r)
{
    if (r->pil.on || r->ticks == 0)
        return;
    static const char *const what[SIL_CLIP_KINDS] = {[SIL_CLIP_LEVER] = "load lever",
                                                     [SIL_CLIP_RATE] = "rate limit",
                                                     [SIL_CLIP_LIMIT] = "torque limit"};
    printf("  clipped:");
    for (int k = 0; k < SIL_CLIP_KINDS; k++) {
        const sil_clip *s = &r->clip[k];
        printf("%s %s %llu cycles (%.1f %%, max %.1f N*m)", k ? "," : "", what[k],
               (unsigned long long)s->cycles, 100.0 * (double)s->cycles / (double)r->ticks,
               s->max_nm);
    }
    printf("\n");
}

static void print_summary(const sil_options *o, const sil_result *r)
{
    printf("ankle-sil: %s on the %s plant, %.0f Hz, %.1f s simulated in %.2f s (%.0fx real time)\n",
           o->profile_path, o->plant, o->rate_hz, r->sim_s, r->wall_s, r->realtime_factor);
    printf("  strides measured %d (heel strikes detected %u), stride time %.3f s, walking %.0f%%\n",
           r->strides, r->heel_strikes, r->stride_time_s, 100 * r->walking_fraction);
    printf("  peak ankle torque %.1f N*m (the profile's peak on the able-bodied path %.1f N*m)\n",
           r->peak_torque_nm, r->profile_peak_nm);
    printf("  net work %+.2f J per stride (positive %.2f, negative %.2f)\n",
           r->net_work_j_per_stride, r->positive_work_j_per_stride, r->negative_work_j_per_stride);
    printf("  torque tracking RMSE %.2f N*m, max |commanded| %.1f N*m, deadline misses %llu\n",
           r->torque_tracking_rmse_nm, r->max_abs_torque_nm,
           (unsigned long long)r->deadline_misses);
    printf("  faults: ");
    if (!r->faults && !r->fw_faults)
        printf("none");
    for (int i = 0; i < SAFE_NUM_FAULTS; i++)
        if (r->faults & (1u << i))
            printf("%s ", safe_fault_name(1u << i));
    for (int i = 0; i < FW_NUM_FAULTS; i++)
        if (r->fw_faults & (1u << i))
            printf("%s ", fw_fault_name(1u << i));
    printf("; final state %s\n", r->final_mode);
    print_clipping(r);
    print_pil(o, &r->pil);
    for (int i = 0; i < o->n_faults; i++)
        print_fault(&o->faults[i], r, i);
    if (r->walker) {
        const patient_result *p = &r->pt;
        if (p->fell)
            printf("  the walker FELL at %.2f s\n", p->t_fell_s);
        printf("  walker: %.2f m/s, knee peak intact %.2f BW, residual %.2f BW, pelvis tilt %.1f "
               "deg\n",
               p->walking_speed_m_s, p->knee_load_peak_bw_intact, p->knee_load_peak_bw_residual,
               p->pelvis_tilt_mean_abs_deg);
        printf("  metabolic %.2f J/(kg m) (%s; %.2f without basal), Uchida2016 %.2f (%.2f)\n",
               p->metabolic_cost_j_per_kg_m, p->metabolic_model, p->metabolic_cost_net_j_per_kg_m,
               p->metabolic_cost_uchida2016_j_per_kg_m,
               p->metabolic_cost_uchida2016_net_j_per_kg_m);
        printf("  WBAM range %.4f / %.4f (difference %+.4f), kinematics RMSE %.1f deg, GRF RMSE "
               "%.3f BW, tracking error %.2f SD^2, step asymmetry %+.3f\n",
               p->wbam_range_first_half, p->wbam_range_second_half, p->wbam_range_difference,
               p->kinematics_rmse_deg, p->grf_rmse_bw, p->tracking.sd_normalised_error,
               p->step_length_asymmetry);
    }
    if (o->out_dir) {
        const char *d = o->out_dir;
        printf("  wrote %s/log.csv, %s/can.log, %s/report.svg, %s/summary.json", d, d, d, d);
        if (r->walker)
            printf(", %s/walker.svg, %s/walker.csv", d, d);
        printf("\n");
    }
}

/* Why argv[at] was refused; exit status 2. */
static int refuse(const sil_cli_args *a, int argc, char **argv, int at)
{
    char msg[700];
    const bool hint =
        sil_cli_refusal(a, argv[at], at + 1 < argc ? argv[at + 1] : NULL, msg, sizeof msg);
    fprintf(stderr, "ankle-sil: %s\n%s", msg, hint ? "(run 'ankle-sil --help')\n" : "");
    return 2;
}

/* The arguments into a: -1 to go on, else the exit status (help, a refused argument). */
static int parse_options(int argc, char **argv, sil_cli_args *a)
{
    const int asked = cli_help_version(argc, argv, "ankle-sil", usage);
    if (asked >= 0)
        return asked;
    int at = 0;
    switch (cli_parse(sil_cli_options, sil_cli_n_options, argc, argv, a, &at)) {
    case CLI_WANTS_HELP:
        fputs(usage, stdout);
        return output_close_stdout("ankle-sil") == 0 ? 0 : 1;
    case CLI_REFUSED:
        return refuse(a, argc, argv, at);
    case CLI_PARSED:
        break;
    }
    char err[600];
    if (!sil_check_faults(&a->so, err, sizeof err)) {
        fprintf(stderr, "ankle-sil: --fault %s\n", err);
        return 2;
    }
    return -1;
}

int main(int argc, char **argv)
{
    sil_cli_args a;
    sil_cli_defaults(&a);
    const int parsed = parse_options(argc, argv, &a);
    if (parsed >= 0)
        return parsed;
    sil_cli_choose_walker_params(&a);
    a.so.progress = true; /* only on a terminal */
    if (a.note[0])
        fprintf(stderr, "ankle-sil: note: %s\n", a.note);
    sil_result r;
    char err[600];
    if (sil_run(&a.so, &r, err, sizeof err) != 0) {
        fprintf(stderr, "ankle-sil: %s\n", err);
        return 1;
    }
    const int summary_rc = a.so.out_dir ? write_summary(&a.so, &r) : 0;
    if (a.json)
        print_json(&a.so, &r);
    else
        print_summary(&a.so, &r);
    const int out_rc = output_close_stdout("ankle-sil");
    if (r.nonfinite_torque || out_rc != 0 || summary_rc != 0)
        return 1;
    return sil_outcome_exit(sil_outcome_of(&r));
}
