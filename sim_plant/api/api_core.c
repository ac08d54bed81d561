/* SPDX-License-Identifier: Apache-2.0 */
/* libankle: version, profiles, the controller (sim_plant/api/ankle_api.h). */
#include "sim_plant/api/ankle_api.h"

#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

#include "sim_plant/api/api_util.h"
#include "control/controller.h"
#include "firmware/device.h"
#include "firmware/host/profile_yaml.h"
#include "firmware/host/version.h"

struct ankle_profile {
    prof_profile prof;
};

struct ankle_controller {
    prof_profile prof;
    ctl_config cfg;
    ctl_state st;
    uint64_t t_prev_us; /* the last time stepped (t_us of ctl_input) */
    bool have_t;
    float torque_prev_nm; /* the previous command, ctl_input.torque_cmd_prev_nm */
    bool enable;
    bool reset; /* requested for the next step only */
};

uint32_t ankle_api_version(void)
{
    return ((uint32_t)ANKLE_API_VERSION_MAJOR << 16) | ANKLE_API_VERSION_MINOR;
}

const char *ankle_build_version(void)
{
    return ankle_version;
}

size_t ankle_api_sizeof(int which)
{
    switch (which) {
    case 0:
        return sizeof(ankle_input);
    case 1:
        return sizeof(ankle_output);
    default:
        return 0;
    }
}

void api_error(char *err, size_t err_len, const char *fmt, ...)
{
    if (!err || err_len == 0)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, err_len, fmt, ap);
    va_end(ap);
}

/* ---- profiles ------------------------------------------------------------------ */
ankle_status ankle_profile_load(const char *path, ankle_profile **out, char *err, size_t err_len)
{
    if (!path || !out) {
        api_error(err, err_len, "ankle_profile_load: path and out must not be NULL");
        return ANKLE_E_ARG;
    }
    ankle_profile *p = malloc(sizeof *p);
    if (!p) {
        api_error(err, err_len, "%s: out of memory", path);
        return ANKLE_E_NOMEM;
    }
    prof_yaml_error ye;
    if (prof_yaml_load_file(path, DEVICE_HW_TORQUE_MAX_NM, &p->prof, &ye) != 0) {
        char msg[sizeof ye.msg + 600];
        prof_yaml_format_error(&ye, msg, sizeof msg);
        api_error(err, err_len, "%s", msg);
        free(p);
        return ANKLE_E_PROFILE;
    }
    *out = p;
    return ANKLE_OK;
}

void ankle_profile_free(ankle_profile *p)
{
    free(p);
}

const char *ankle_profile_name(const ankle_profile *p)
{
    return p ? p->prof.name : NULL;
}

double ankle_profile_torque_max_nm(const ankle_profile *p)
{
    return p ? p->prof.limits.torque_max_nm : NAN;
}

/* ---- the controller --------------------------------------------------------------- */
ankle_status ankle_controller_new(const ankle_profile *p, double rate_hz, ankle_controller **out,
                                  char *err, size_t err_len)
{
    if (!p || !out) {
        api_error(err, err_len, "ankle_controller_new: profile and out must not be NULL");
        return ANKLE_E_ARG;
    }
    if (!(rate_hz >= 500.0 && rate_hz <= 2000.0)) {
        api_error(err, err_len, "ankle_controller_new: rate_hz needs 500..2000 Hz, got %g",
                  rate_hz);
        return ANKLE_E_ARG;
    }
    ankle_controller *c = calloc(1, sizeof *c);
    if (!c) {
        api_error(err, err_len, "ankle_controller_new: out of memory");
        return ANKLE_E_NOMEM;
    }
    c->prof = p->prof;
    device_default_config(&c->cfg, (float)rate_hz);
    ctl_init(&c->st);
    *out = c;
    return ANKLE_OK;
}

void ankle_controller_free(ankle_controller *c)
{
    free(c);
}

ankle_status ankle_controller_enable(ankle_controller *c, int enable)
{
    if (!c)
        return ANKLE_E_ARG;
    c->enable = enable != 0;
    return ANKLE_OK;
}

ankle_status ankle_controller_reset(ankle_controller *c)
{
    if (!c)
        return ANKLE_E_ARG;
    c->reset = true;
    return ANKLE_OK;
}

/* t_s in microseconds; a time that is not finite, negative, beyond the
 * clock, or not after the previous one repeats the previous time, which
 * ctl_step latches as a time fault (time did not advance). */
static bool time_ok(double t_s)
{
    const double us = t_s * 1e6;
    return us >= 0.0 && us < 1.8e19;
}

static uint64_t step_time_us(const ankle_controller *c, double t_s)
{
    if (!time_ok(t_s))
        return c->t_prev_us;
    const uint64_t t_us = (uint64_t)llround(t_s * 1e6);
    return c->have_t && t_us <= c->t_prev_us ? c->t_prev_us : t_us;
}

/* A bad time in the very first step has no previous time to repeat: one
 * disabled cycle at t = 0 first gives it one, so the step that follows
 * latches the time fault as any later bad time does. */
static void start_clock(ankle_controller *c, const ctl_input *first)
{
    ctl_input in = *first;
    in.t_us = 0;
    in.enable = false;
    in.reset = false;
    ctl_output ignored;
    ctl_step(&c->st, &c->cfg, &c->prof, &in, &ignored);
    c->t_prev_us = 0;
    c->have_t = true;
}

/* A reading as the controller's float; beyond float's range it is the
 * infinity of its sign (a fault in ctl_step), never undefined. */
static float reading(double v)
{
    if (v > FLT_MAX)
        return INFINITY;
    if (v < -FLT_MAX)
        return -INFINITY;
    return (float)v;
}

static ankle_state state_of(const ctl_output *o)
{
    if (o->faults)
        return ANKLE_STATE_FAULT;
    return o->cmd.safe ? ANKLE_STATE_DAMPING : ANKLE_STATE_ACTIVE;
}

ankle_status ankle_controller_step(ankle_controller *c, const ankle_input *in, ankle_output *out)
{
    if (!c || !in || !out)
        return ANKLE_E_ARG;
    ctl_input ci = {.angle_rad = reading(in->angle_rad),
                    .velocity_rad_s = reading(in->velocity_rad_s),
                    .temp_c = reading(in->temp_c),
                    .load_n = reading(in->load_n),
                    .torque_meas_nm = reading(in->torque_meas_nm),
                    .torque_cmd_prev_nm = c->torque_prev_nm,
                    .enable = c->enable,
                    .reset = c->reset};
    if (!c->have_t && !time_ok(in->t_s))
        start_clock(c, &ci);
    ci.t_us = step_time_us(c, in->t_s);
    ctl_output co;
    ctl_step(&c->st, &c->cfg, &c->prof, &ci, &co);
    c->t_prev_us = ci.t_us;
    c->have_t = true;
    c->reset = false;
    c->torque_prev_nm = co.cmd.torque_nm;
    *out = (ankle_output){.torque_nm = co.cmd.torque_nm,
                          .torque_ff_nm = co.torque_ff_nm,
                          .torque_pd_nm = co.torque_pd_nm,
                          .torque_request_nm = (double)co.torque_ff_nm + (double)co.torque_pd_nm,
                          .phase = co.phase,
                          .period_s = co.period_s,
                          .faults = co.faults,
                          .state = state_of(&co),
                          .walking = co.walking,
                          .stance = co.stance,
                          .heel_strike = co.heel_strike};
    return ANKLE_OK;
}

const char *ankle_fault_name(uint32_t bit)
{
    return safe_fault_name(bit);
}
