/* SPDX-License-Identifier: Apache-2.0 */
#include <string.h>

#include "sim_plant/reflex.h"
#include "tests/test_util.h"

static rx_params params(void)
{
    rx_params p = {.sp = {.stance_load_threshold = 0.2,
                          .swing_load_threshold = 0.05,
                          .late_stance_threshold = -0.1,
                          .liftoff_threshold = -0.3,
                          .landing_threshold = 0.2},
                   .n_muscles = 3,
                   .dt_s = 0.001};
    /* SOL-like positive force feedback in stance, 20 ms delay */
    p.r[p.n++] = (rx_reflex){.kind = RX_MUSCLE,
                             .leg = 0,
                             .states = 0x7,
                             .target = 0,
                             .source = -1,
                             .delay_s = 0.020,
                             .C0 = 0.01,
                             .KF = 1.2};
    /* TA length feedback in all states, and inhibition from SOL force */
    p.r[p.n++] = (rx_reflex){.kind = RX_MUSCLE,
                             .leg = 0,
                             .states = 0x1F,
                             .target = 1,
                             .source = -1,
                             .delay_s = 0.020,
                             .KL = 1.1,
                             .L0 = 0.71};
    p.r[p.n++] = (rx_reflex){.kind = RX_MUSCLE,
                             .leg = 0,
                             .states = 0x1F,
                             .target = 1,
                             .source = 0,
                             .delay_s = 0.020,
                             .KF = -0.3};
    /* a trunk PD on a hip muscle in stance, 5 ms */
    p.r[p.n++] = (rx_reflex){.kind = RX_TRUNK,
                             .leg = 0,
                             .states = 0x3,
                             .target = 2,
                             .delay_s = 0.005,
                             .C0 = 0.05,
                             .KP = 1.9,
                             .P0 = -0.1,
                             .KV = 0.2};
    return p;
}

static void test_state_machine_cycle(void **state)
{
    (void)state;
    const rx_params p = params();
    rx_state s;
    rx_sensors in = {0};
    rx_init(&s, &p, RX_SWING, RX_EARLY_STANCE, &in);
    double u[3];
    /* swing: foot moves forward past the landing threshold */
    in.foot_pos[0] = 0.25;
    rx_step(&s, &p, &in, u);
    assert_int_equal(s.state[0], RX_LANDING);
    in.load_bw[0] = 0.5; /* loaded */
    rx_step(&s, &p, &in, u);
    assert_int_equal(s.state[0], RX_EARLY_STANCE);
    in.foot_pos[0] = -0.15; /* the body moves over the foot */
    rx_step(&s, &p, &in, u);
    assert_int_equal(s.state[0], RX_LATE_STANCE);
    in.load_bw[1] = 0.3; /* the other leg lands */
    rx_step(&s, &p, &in, u);
    assert_int_equal(s.state[0], RX_LIFTOFF);
    in.load_bw[0] = 0.01;
    rx_step(&s, &p, &in, u);
    assert_int_equal(s.state[0], RX_SWING);
    /* late stance also ends when the foot is far behind */
    rx_init(&s, &p, RX_LATE_STANCE, RX_SWING, &in);
    in.load_bw[1] = 0.0;
    in.load_bw[0] = 0.8;
    in.foot_pos[0] = -0.35;
    rx_step(&s, &p, &in, u);
    assert_int_equal(s.state[0], RX_LIFTOFF);
    assert_string_equal(rx_state_name(RX_LANDING), "Landing");
}

static void test_reflexes_use_delayed_sensors_and_states(void **state)
{
    (void)state;
    const rx_params p = params();
    rx_state s;
    rx_sensors in = {0};
    in.length_norm[1] = 0.71;
    rx_init(&s, &p, RX_EARLY_STANCE, RX_SWING, &in);
    double u[3];
    /* a step in SOL force at step 0 reaches its reflex 20 steps (20 ms) later */
    in.force_norm[0] = 0.5;
    in.foot_pos[0] = 0.0; /* stay in early stance */
    for (int k = 0; k < 25; k++) {
        rx_step(&s, &p, &in, u);
        const double sol_f = k >= 20 ? 0.5 : 0.0;
        assert_near(u[0], 0.01 + 1.2 * sol_f, 1e-12);
        assert_near(u[1], fmax(0.0, -0.3 * sol_f), 1e-12); /* inhibition clamps at 0 */
    }
    /* trunk PD: 5 ms delay, stance only; leaning forward (tilt below P0) and
     * falling further forward drives the hip extensor */
    in.tilt_rad = -0.3;
    in.tilt_rate_rad_s = -0.5;
    for (int k = 0; k < 6; k++)
        rx_step(&s, &p, &in, u);
    assert_near(u[2], 0.05 + 1.9 * (-0.1 + 0.3) + 0.2 * 0.5, 1e-12);
    /* in swing the stance-only reflexes are silent */
    in.foot_pos[0] = -0.2;
    rx_step(&s, &p, &in, u); /* late stance */
    in.load_bw[1] = 0.5;
    rx_step(&s, &p, &in, u); /* liftoff */
    in.load_bw[0] = 0.0;
    rx_step(&s, &p, &in, u); /* swing */
    assert_int_equal(s.state[0], RX_SWING);
    assert_near(u[0], 0.0, 0.0);
    assert_near(u[2], 0.0, 0.0);
    /* excitation never exceeds 1 */
    in.force_norm[0] = 5.0;
    rx_init(&s, &p, RX_EARLY_STANCE, RX_SWING, &in);
    rx_step(&s, &p, &in, u);
    assert_near(u[0], 1.0, 0.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_state_machine_cycle),
        cmocka_unit_test(test_reflexes_use_delayed_sensors_and_states),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
