/* SPDX-License-Identifier: Apache-2.0 */
/* ns per ctl_step on this machine: median over batches of steps, walking
 * with all 11 patterns active, so every pattern is evaluated each step. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "tests/bench/bench_util.h"

#include "control/controller.h"
#include "tests/control/fixtures.h"

#define BATCH   1000
#define BATCHES 2000

int main(void)
{
    prof_profile prof = fixture_profile();
    for (int i = 0; i < RF_NUM_PATTERNS; i++)
        prof.patterns[i] = (rf_pattern){0.09f * (float)i, 0.2f, 0.2f, 0.1f};
    const ctl_config cfg = fixture_config();
    ctl_state st;
    ctl_init(&st);
    ctl_input in = {.t_us = 1000000u, .temp_c = 30.0f, .enable = true};
    static double per_step_ns[BATCHES];
    double sink = 0.0;
    long walking = 0;
    uint32_t k = 0;
    for (int b = -50; b < BATCHES; b++) { /* 50 warm-up batches */
        const double t0 = bench_now_ns();
        for (int i = 0; i < BATCH; i++, k++) {
            const uint32_t ms = k % 1100u;
            in.load_n = ms < 680u ? 700.0f : 0.0f;
            in.angle_rad = 0.1f * sinf((float)ms * 0.0057f);
            in.velocity_rad_s = 0.5f * cosf((float)ms * 0.0057f);
            ctl_output out;
            ctl_step(&st, &cfg, &prof, &in, &out);
            sink += (double)out.cmd.torque_nm;
            walking += out.walking;
            in.t_us += 1000u;
        }
        if (b >= 0)
            per_step_ns[b] = (bench_now_ns() - t0) / BATCH;
    }
    qsort(per_step_ns, BATCHES, sizeof per_step_ns[0], bench_cmp_double);
    printf("bench_control: ctl_step median %.1f ns, p99 %.1f ns, min %.1f ns "
           "(%d batches of %d steps, %.0f%% walking, faults 0x%x, checksum %.3g)\n",
           per_step_ns[BATCHES / 2], per_step_ns[BATCHES * 99 / 100], per_step_ns[0], BATCHES,
           BATCH, 100.0 * (double)walking / (double)k, st.safe.latched, sink);
    printf("bench_control: command: make bench (build/bench/bench_control, -O2)\n");
    return st.safe.latched == 0 ? 0 : 1;
}
