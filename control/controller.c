/* SPDX-License-Identifier: Apache-2.0 */
#include "controller.h"

#include <math.h>
#include <stddef.h>

void ctl_restart(ctl_state *s)
{
    gait_init(&s->gait);
    safe_init(&s->safe);
    s->steps = 0;
}

void ctl_init(ctl_state *s)
{
    ctl_restart(s);
    guard_init(&s->guard);
}

bool ctl_seal(ctl_state *s, const ctl_config *cfg, const prof_profile *prof)
{
    guard_init(&s->guard);
    return guard_check(&s->guard, prof, cfg->safety.hw_torque_max_nm);
}

/* Limits that reject every angle, for a missing profile. */
static const safe_limits no_limits = {0};

void ctl_step(ctl_state *s, const ctl_config *cfg, const prof_profile *prof, const ctl_input *in,
              ctl_output *out)
{
    const bool prof_ok = guard_check(&s->guard, prof, cfg->safety.hw_torque_max_nm);
    const safe_limits *lim = prof_ok ? &prof->limits : &no_limits;

    const safe_input si = {.t_us = in->t_us,
                           .angle_rad = in->angle_rad,
                           .velocity_rad_s = in->velocity_rad_s,
                           .load_n = in->load_n,
                           .temp_c = in->temp_c,
                           .torque_meas_nm = in->torque_meas_nm,
                           .torque_cmd_prev_nm = in->torque_cmd_prev_nm,
                           .driver_age_cycles = in->driver_age_cycles,
                           .load_age_cycles = in->load_age_cycles,
                           .driver_error = in->driver_error,
                           .angle_saturated = in->angle_saturated,
                           .velocity_saturated = in->velocity_saturated,
                           .torque_saturated = in->torque_saturated,
                           .comms_fault = in->comms_fault,
                           .profile_valid = prof_ok,
                           .config_valid =
                               gait_params_valid(&cfg->gait) && isfinite(cfg->toe_off_ramp_s) &&
                               cfg->toe_off_ramp_s >= 0.0f && isfinite(cfg->ff_load_lever_m) &&
                               cfg->ff_load_lever_m >= 0.0f};
    safe_checked chk;
    safe_check(&s->safe, &cfg->safety, lim, &si, cfg->dt_nominal_s, &chk);

    gait_out g = {0};
    if (si.config_valid)
        gait_step(&s->gait, &cfg->gait, in->t_us, in->load_n, in->load_age_cycles == 0, &g);

    safe_request(&s->safe, &si, &chk, in->enable, in->reset);

    safe_command req = {0};
    float ff = 0.0f, pd = 0.0f, lever_cut = 0.0f;
    if (prof_ok) {
        const pd_segment *seg = g.walking ? pd_lookup(&prof->walk, g.phase) : &prof->stand;
        float gate = 1.0f;
        if (!g.stance)
            gate =
                cfg->toe_off_ramp_s > 0.0f ? 1.0f - g.since_toe_off_s / cfg->toe_off_ramp_s : 0.0f;
        gate = gate < 0.0f ? 0.0f : gate;
        ff = g.walking ? gate * prof_ff_torque_nm(prof, g.phase) : 0.0f;
        if (cfg->ff_load_lever_m > 0.0f && ff > 0.0f) {
            const float load = isfinite(in->load_n) && in->load_n > 0.0f ? in->load_n : 0.0f;
            const float cap_nm = cfg->ff_load_lever_m * load;
            if (ff > cap_nm) {
                lever_cut = ff - cap_nm;
                ff = cap_nm;
            }
        }
        pd = pd_torque_nm(seg, chk.angle_rad, chk.velocity_rad_s);
        req = (safe_command){.torque_nm = ff + pd,
                             .kp_nm_per_rad = seg->kp_nm_per_rad,
                             .kd_nm_s_per_rad = seg->kd_nm_s_per_rad,
                             .theta_ref_rad = seg->theta_ref_rad,
                             .omega_ref_rad_s = seg->omega_ref_rad_s};
    }
    safe_output(&s->safe, &cfg->safety, lim, &chk, &req, &out->cmd);

    out->phase = g.phase;
    out->period_s = g.period_s;
    out->walking = g.walking;
    out->heel_strike = g.heel_strike;
    out->stance = g.stance;
    out->torque_ff_nm = ff;
    out->torque_pd_nm = pd;
    out->clip_lever_nm = lever_cut;
    out->clip_limit_nm = s->safe.clip_limit_nm;
    out->clip_rate_nm = s->safe.clip_rate_nm;
    out->faults = s->safe.latched;
    out->causes = chk.causes;
    s->steps++;
}
