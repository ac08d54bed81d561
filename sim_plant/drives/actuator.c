/* SPDX-License-Identifier: Apache-2.0 */
#include "sim_plant/drives/actuator.h"

#include <math.h>

#include "sim_plant/rng/rng.h"

void actuator_default_params(actuator_params *p, float t_max_nm)
{
    *p = (actuator_params){.t_max_nm = t_max_nm,
                           .rotor_inertia_kgm2 = 6.0e-4f, /* AK80-9 class, through its 9:1 gear */
                           .friction_nm = 0.15f,
                           .viscous_nm_s_per_rad = 0.02f,
                           .current_tau_s = 0.0005f,
                           .loss_w_per_nm2 = 0.6f,
                           .thermal_r_c_per_w = 1.5f,
                           .thermal_c_j_per_c = 400.0f,
                           .ambient_c = 30.0f,
                           .derate_start_c = 80.0f,
                           .fault_c = 100.0f,
                           /* 0.2 % of the limit: 0.036 N*m on an AK80-9, about 4 LSB of its
                            * 12-bit torque field (current noise of some 40 mA behind its 9:1) */
                           .torque_noise_nm = 0.002f * t_max_nm};
}

void actuator_init(actuator_state *s, const actuator_params *p)
{
    s->tau_nm = 0.0f;
    s->temp_c = p->ambient_c;
    s->rng = 0x2545F4914F6CDD1Dull;
}

float actuator_torque_estimate(actuator_state *s, const actuator_params *p)
{
    return s->tau_nm + p->torque_noise_nm * (float)rng_symmetric(&s->rng);
}

bool actuator_overtemp(const actuator_state *s, const actuator_params *p)
{
    return s->temp_c >= p->fault_c;
}

float actuator_step(actuator_state *s, const actuator_params *p, float tau_ref, float v, float dt)
{
    float lim = p->t_max_nm;
    if (s->temp_c > p->derate_start_c)
        lim *= fmaxf(0.0f, (p->fault_c - s->temp_c) / (p->fault_c - p->derate_start_c));
    tau_ref = fminf(fmaxf(tau_ref, -lim), lim);
    const float a = p->current_tau_s > 0.0f ? fminf(1.0f, dt / p->current_tau_s) : 1.0f;
    s->tau_nm += a * (tau_ref - s->tau_nm);
    const float loss = p->loss_w_per_nm2 * s->tau_nm * s->tau_nm;
    s->temp_c +=
        dt * (loss - (s->temp_c - p->ambient_c) / p->thermal_r_c_per_w) / p->thermal_c_j_per_c;
    const float fr = p->friction_nm * tanhf(v / 0.05f) + p->viscous_nm_s_per_rad * v;
    return s->tau_nm - fr;
}
