/* SPDX-License-Identifier: Apache-2.0 */
/* libankle: the SIL by ankle-sil's option names, and its summary measures
 * by ankle-sil --json's names (sim_plant/api/ankle_api.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim_plant/api/ankle_api.h"
#include "sim_plant/api/api_util.h"
#include "sim_plant/sil/sil.h"
#include "sim_plant/sil/sil_cli.h"
#include "sim_plant/sil/sil_outcome.h"

/* Option values are kept as pointers (sil_cli.h): their copies live here. */
#define API_SIL_MAX_STRINGS 64

struct ankle_sil_options {
    sil_cli_args a;
    char *strings[API_SIL_MAX_STRINGS];
    size_t n_strings;
};

struct ankle_sil_result {
    sil_result r;
    char final_state[sizeof(((sil_result *)0)->final_mode)];
    int n_faults; /* the injected faults of the options, in order */
    sil_fault_kind fault_kind[SIL_MAX_FAULTS];
    double fault_t_s[SIL_MAX_FAULTS];
    char outcome_why[300];
};

ankle_status ankle_sil_options_new(ankle_sil_options **out)
{
    if (!out)
        return ANKLE_E_ARG;
    ankle_sil_options *o = calloc(1, sizeof *o);
    if (!o)
        return ANKLE_E_NOMEM;
    sil_cli_defaults(&o->a);
    *out = o;
    return ANKLE_OK;
}

void ankle_sil_options_free(ankle_sil_options *o)
{
    if (!o)
        return;
    for (size_t i = 0; i < o->n_strings; i++)
        free(o->strings[i]);
    free(o);
}

/* The row of a run option named NAME (without the dashes), or NULL: help
 * and --json are the program's, not the run's. */
static const cli_opt *run_option(const char *name, char *opt, size_t n)
{
    if ((size_t)snprintf(opt, n, "--%s", name) >= n)
        return NULL;
    const cli_opt *t = cli_find(sil_cli_options, sil_cli_n_options, opt);
    if (!t || t->kind == CLI_HELP || strcmp(opt, "--json") == 0)
        return NULL;
    return t;
}

/* "plant, walker-params, ...": every run option's name, from ankle-sil's table. */
static void run_option_names(char *buf, size_t n)
{
    size_t at = 0;
    buf[0] = '\0';
    for (size_t i = 0; i < sil_cli_n_options && at < n; i++) {
        const cli_opt *t = &sil_cli_options[i];
        char opt[64];
        if (strncmp(t->name, "--", 2) != 0 || run_option(t->name + 2, opt, sizeof opt) != t)
            continue;
        const int k = snprintf(buf + at, n - at, "%s%s", at ? ", " : "", t->name + 2);
        at += k > 0 ? (size_t)k : 0;
    }
}

ankle_status ankle_sil_options_set(ankle_sil_options *o, const char *name, const char *value,
                                   char *err, size_t err_len)
{
    if (!o || !name || !value) {
        api_error(err, err_len, "ankle_sil_options_set: options, name and value must not be NULL");
        return ANKLE_E_ARG;
    }
    char opt[64];
    const cli_opt *t = run_option(name, opt, sizeof opt);
    if (!t) {
        char names[512];
        run_option_names(names, sizeof names);
        api_error(err, err_len, "unknown option '%s' (%s)", name, names);
        return ANKLE_E_ARG;
    }
    if (o->n_strings == API_SIL_MAX_STRINGS) {
        api_error(err, err_len, "ankle_sil_options_set: more than %d options set",
                  API_SIL_MAX_STRINGS);
        return ANKLE_E_ARG;
    }
    char *copy = strdup(value);
    if (!copy) {
        api_error(err, err_len, "ankle_sil_options_set: out of memory");
        return ANKLE_E_NOMEM;
    }
    char prog[] = "ankle_sil_options_set";
    char *argv[] = {prog, opt, copy};
    int at = 0;
    if (cli_parse(sil_cli_options, sil_cli_n_options, 3, argv, &o->a, &at) != CLI_PARSED) {
        char msg[700];
        sil_cli_refusal(&o->a, opt, copy, msg, sizeof msg);
        api_error(err, err_len, "%s", msg);
        free(copy);
        return ANKLE_E_ARG;
    }
    if (t->kind == CLI_STRING)
        o->strings[o->n_strings++] = copy; /* the options point to it now */
    else
        free(copy);
    return ANKLE_OK;
}

ankle_status ankle_sil_run(const ankle_sil_options *o, ankle_sil_result **out, char *err,
                           size_t err_len)
{
    if (!o || !out) {
        api_error(err, err_len, "ankle_sil_run: options and out must not be NULL");
        return ANKLE_E_ARG;
    }
    char msg[600];
    if (!sil_check_faults(&o->a.so, msg, sizeof msg)) { /* as ankle-sil says it */
        api_error(err, err_len, "--fault %s", msg);
        return ANKLE_E_ARG;
    }
    ankle_sil_result *r = calloc(1, sizeof *r);
    sil_cli_args *a = malloc(sizeof *a);
    if (!r || !a) {
        free(r);
        free(a);
        api_error(err, err_len, "ankle_sil_run: out of memory");
        return ANKLE_E_NOMEM;
    }
    *a = o->a; /* the walker set chosen as ankle-sil chooses it, into a copy */
    sil_cli_choose_walker_params(a);
    const int rc = sil_run(&a->so, &r->r, msg, sizeof msg);
    free(a);
    if (rc != 0) {
        api_error(err, err_len, "%s", msg);
        free(r);
        return ANKLE_E_SIL;
    }
    snprintf(r->final_state, sizeof r->final_state, "%s", r->r.final_mode);
    sil_outcome_why(&r->r, r->outcome_why, sizeof r->outcome_why);
    r->n_faults = o->a.so.n_faults;
    for (int i = 0; i < r->n_faults; i++) {
        r->fault_kind[i] = o->a.so.faults[i].kind;
        r->fault_t_s[i] = o->a.so.faults[i].t_s;
    }
    *out = r;
    return ANKLE_OK;
}

void ankle_sil_result_free(ankle_sil_result *r)
{
    free(r);
}

/* ---- the measures --------------------------------------------------------------------- */
typedef enum { M_INT, M_U32, M_U64, M_DOUBLE, M_BOOL } measure_type;

typedef struct {
    const char *name; /* ankle-sil --json's */
    measure_type type;
    size_t offset; /* in sil_result */
    bool walker;   /* only on the walker plant */
} measure;

#define RUN(n, f, t)                                                                               \
    {                                                                                              \
        n, t, offsetof(sil_result, f), false                                                       \
    }
#define WALKER(n, f, t)                                                                            \
    {                                                                                              \
        n, t, offsetof(sil_result, pt.f), true                                                     \
    }
static const measure measures[] = {
    RUN("strides", strides, M_INT),
    RUN("heel_strikes_detected", heel_strikes, M_U32),
    RUN("stride_time_s", stride_time_s, M_DOUBLE),
    RUN("peak_torque_nm", peak_torque_nm, M_DOUBLE),
    RUN("profile_peak_nm", profile_peak_nm, M_DOUBLE),
    RUN("net_work_j_per_stride", net_work_j_per_stride, M_DOUBLE),
    RUN("positive_work_j_per_stride", positive_work_j_per_stride, M_DOUBLE),
    RUN("negative_work_j_per_stride", negative_work_j_per_stride, M_DOUBLE),
    RUN("torque_tracking_rmse_nm", torque_tracking_rmse_nm, M_DOUBLE),
    RUN("max_abs_torque_nm", max_abs_torque_nm, M_DOUBLE),
    RUN("max_abs_delivered_torque_nm", max_abs_delivered_nm, M_DOUBLE),
    RUN("nonfinite_torque", nonfinite_torque, M_BOOL),
    RUN("walking_fraction", walking_fraction, M_DOUBLE),
    RUN("deadline_misses", deadline_misses, M_U64),
    RUN("glitches_tolerated", glitches, M_U64),
    RUN("frames_faulted_by_injection", frames_dropped, M_U64),
    RUN("profile_swaps", profile_swaps, M_U64),
    RUN("profile_rejects", profile_rejects, M_U64),
    RUN("sim_s", sim_s, M_DOUBLE),
    RUN("wall_s", wall_s, M_DOUBLE),
    RUN("realtime_factor", realtime_factor, M_DOUBLE),
    WALKER("fell", fell, M_BOOL),
    WALKER("t_fell_s", t_fell_s, M_DOUBLE),
    WALKER("walking_speed_m_s", walking_speed_m_s, M_DOUBLE),
    WALKER("metabolic_cost_j_per_kg_m", metabolic_cost_j_per_kg_m, M_DOUBLE),
    WALKER("metabolic_cost_net_j_per_kg_m", metabolic_cost_net_j_per_kg_m, M_DOUBLE),
    WALKER("metabolic_cost_uchida2016_j_per_kg_m", metabolic_cost_uchida2016_j_per_kg_m, M_DOUBLE),
    WALKER("metabolic_cost_uchida2016_net_j_per_kg_m", metabolic_cost_uchida2016_net_j_per_kg_m,
           M_DOUBLE),
    WALKER("knee_load_peak_bw_intact", knee_load_peak_bw_intact, M_DOUBLE),
    WALKER("knee_load_peak_bw_residual", knee_load_peak_bw_residual, M_DOUBLE),
    WALKER("wbam_range_first_half", wbam_range_first_half, M_DOUBLE),
    WALKER("wbam_range_second_half", wbam_range_second_half, M_DOUBLE),
    WALKER("wbam_range_difference", wbam_range_difference, M_DOUBLE),
    WALKER("kinematics_rmse_deg", kinematics_rmse_deg, M_DOUBLE),
    WALKER("grf_rmse_bw", grf_rmse_bw, M_DOUBLE),
    WALKER("tracking_error", tracking.sd_normalised_error, M_DOUBLE),
    WALKER("pelvis_tilt_mean_abs_deg", pelvis_tilt_mean_abs_deg, M_DOUBLE),
    WALKER("step_length_asymmetry", step_length_asymmetry, M_DOUBLE),
    WALKER("stride_time_intact_s", stride_time_intact_s, M_DOUBLE),
    WALKER("stride_time_residual_s", stride_time_residual_s, M_DOUBLE),
    WALKER("stride_time_cv", stride_time_cv, M_DOUBLE),
    WALKER("strides_intact", strides_intact, M_INT),
    WALKER("strides_residual", strides_residual, M_INT),
#define TRACKED(leg, leg_name, i, name)                                                            \
    WALKER("tracking_rmse_" leg_name "_" name, tracking.channel_rmse[leg][i], M_DOUBLE)
    TRACKED(0, "residual", 0, "hip_deg"),
    TRACKED(0, "residual", 1, "knee_deg"),
    TRACKED(0, "residual", 2, "ankle_deg"),
    TRACKED(0, "residual", 3, "vgrf_bw"),
    TRACKED(0, "residual", 4, "apgrf_bw"),
    TRACKED(1, "intact", 0, "hip_deg"),
    TRACKED(1, "intact", 1, "knee_deg"),
    TRACKED(1, "intact", 2, "ankle_deg"),
    TRACKED(1, "intact", 3, "vgrf_bw"),
    TRACKED(1, "intact", 4, "apgrf_bw"),
#undef TRACKED
};
#define N_MEASURES (sizeof measures / sizeof measures[0])

static double measure_value(const sil_result *r, const measure *m)
{
    const char *at = (const char *)r + m->offset;
    if (m->offset == offsetof(sil_result, pt.t_fell_s) && !r->pt.fell)
        return NAN; /* ankle-sil --json: null */
    switch (m->type) {
    case M_INT:
        return *(const int *)(const void *)at;
    case M_U32:
        return *(const uint32_t *)(const void *)at;
    case M_U64:
        return (double)*(const uint64_t *)(const void *)at;
    case M_BOOL:
        return *(const bool *)(const void *)at ? 1.0 : 0.0;
    case M_DOUBLE:
        break;
    }
    return *(const double *)(const void *)at;
}

ankle_status ankle_sil_result_get(const ankle_sil_result *r, const char *name, double *value,
                                  char *err, size_t err_len)
{
    if (!r || !name || !value) {
        api_error(err, err_len, "ankle_sil_result_get: result, name and value must not be NULL");
        return ANKLE_E_ARG;
    }
    for (size_t i = 0; i < N_MEASURES; i++)
        if (strcmp(measures[i].name, name) == 0 && (!measures[i].walker || r->r.walker)) {
            *value = measure_value(&r->r, &measures[i]);
            return ANKLE_OK;
        }
    api_error(err, err_len, "'%s' is not a measure of this run%s", name,
              r->r.walker ? "" : " (the bench plant has no walker measures)");
    return ANKLE_E_ARG;
}

const char *ankle_sil_result_measure(const ankle_sil_result *r, size_t i)
{
    if (!r)
        return NULL;
    for (size_t k = 0; k < N_MEASURES; k++)
        if (!measures[k].walker || r->r.walker) {
            if (i == 0)
                return measures[k].name;
            i--;
        }
    return NULL;
}

ankle_status ankle_sil_result_fault(const ankle_sil_result *r, size_t i, const char **name,
                                    double *t_s, double *t_applied_s, int *already_safe,
                                    double *time_to_safe_ms)
{
    if (!r || i >= (size_t)r->n_faults || !name || !t_s || !t_applied_s || !already_safe ||
        !time_to_safe_ms)
        return ANKLE_E_ARG;
    *name = sil_fault_name(r->fault_kind[i]);
    *t_s = r->fault_t_s[i];
    *t_applied_s = r->r.fault_applied_s[i];
    *already_safe = r->r.already_safe[i];
    *time_to_safe_ms = r->r.time_to_safe_ms[i];
    return ANKLE_OK;
}

uint32_t ankle_sil_result_faults(const ankle_sil_result *r)
{
    return r ? r->r.faults : 0;
}

const char *ankle_sil_result_final_state(const ankle_sil_result *r)
{
    return r ? r->final_state : NULL;
}

const char *ankle_sil_result_outcome(const ankle_sil_result *r, int *exit_status, const char **why)
{
    if (!r)
        return NULL;
    const sil_outcome o = sil_outcome_of(&r->r);
    if (exit_status)
        *exit_status = sil_outcome_exit(o);
    if (why)
        *why = r->outcome_why;
    return sil_outcome_name(o);
}

ankle_status ankle_sil_result_clipped(const ankle_sil_result *r, size_t i, const char **name,
                                      double *cycles, double *fraction, double *max_nm,
                                      double *mean_nm)
{
    if (!r || !name || !cycles || !fraction || !max_nm || !mean_nm || i >= SIL_CLIP_KINDS ||
        r->r.pil.on)
        return ANKLE_E_ARG;
    const sil_clip *c = &r->r.clip[i];
    *name = sil_clip_name((sil_clip_kind)i);
    *cycles = (double)c->cycles;
    *fraction = r->r.ticks ? (double)c->cycles / (double)r->r.ticks : 0.0;
    *max_nm = c->max_nm;
    *mean_nm = c->cycles ? c->sum_nm / (double)c->cycles : 0.0;
    return ANKLE_OK;
}
