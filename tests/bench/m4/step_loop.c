/* SPDX-License-Identifier: Apache-2.0 */
/* STEPS controller steps, walking with all 11 patterns active, built for
 * Cortex-M4F; bench_m4.sh counts the instructions of two lengths. */
#include "control/controller.h"
#include "tests/control/fixtures.h"

int main(void)
{
    prof_profile prof = fixture_profile();
    for (int i = 0; i < RF_NUM_PATTERNS; i++)
        prof.patterns[i] = (rf_pattern){0.09f * (float)i, 0.2f, 0.2f, 0.1f};
    const ctl_config cfg = fixture_config();
    static ctl_state st;
    ctl_init(&st);
    ctl_input in = {.t_us = 1000000u, .temp_c = 30.0f, .enable = true};
    ctl_output out;
    float sink = 0;
    int walking = 0;
    for (unsigned k = 0; k < STEPS; k++) {
        const unsigned ms = k % 1100u;
        in.load_n = ms < 680u ? 700.0f : 0.0f;
        in.angle_rad = 0.01f * (float)(ms % 7);
        in.velocity_rad_s = 0.1f;
        ctl_step(&st, &cfg, &prof, &in, &out);
        sink += out.cmd.torque_nm;
        walking += out.walking;
        in.t_us += 1000u;
    }
    return (walking + (int)sink) & 0x7f;
}
