/* SPDX-License-Identifier: Apache-2.0 */
/* The walker assembly (not yet walking): mass, initial pose, muscle work
 * consistency, and that an unactuated model falls, is detected and stays finite. */
#include <string.h>

#include "sim_plant/walker.h"
#include "tests/test_util.h"

static void test_mass_is_the_study_model(void **state)
{
    (void)state;
    wk_params p;
    wk_default_params(&p);
    assert_near(p.body_mass_kg, 72.2, 0.01);
}

static void test_initial_pose_has_a_foot_on_the_ground(void **state)
{
    (void)state;
    wk_params p;
    wk_default_params(&p);
    wk_state s;
    wk_init(&s, &p, 0.05);
    mb_kin k;
    mb_kinematics(&p.mb, s.q, s.qd, &k);
    double lowest = 1e9;
    for (int foot = 3; foot <= 6; foot += 3)
        for (int i = 0; i < 2; i++) {
            double x, y, vx, vy;
            mb_point(&p.mb, &k, foot, i ? p.toe_x : p.heel_x, p.sphere_y, &x, &y, &vx, &vy);
            lowest = fmin(lowest, y - p.contact.radius_m);
        }
    assert_true(lowest > -0.03 && lowest < 0.05);
    assert_true(s.q[WK_Y] > 0.75 && s.q[WK_Y] < 0.95);
}

static void test_muscle_forces_do_the_work_of_shortening(void **state)
{
    (void)state;
    /* with only muscles acting, their generalised forces' power equals the
     * rate of musculotendon shortening times force: sum Q qd = -sum F dL/dt */
    wk_params p;
    wk_default_params(&p);
    p.mb.gravity = 0;
    wk_state s;
    wk_init(&s, &p, 0.3);
    s.q[WK_Y] = 5.0; /* far from the ground */
    double u[WK_MUSCLES];
    for (int m = 0; m < WK_MUSCLES; m++)
        u[m] = 0.3;
    double l_before[WK_MUSCLES];
    for (int m = 0; m < WK_MUSCLES; m++) {
        const wk_muscle *w = &p.muscle[m];
        const int o = w->leg ? WK_HIP_L : WK_HIP_R;
        l_before[m] =
            w->l0_m - w->r_hip_m * s.q[o] - w->r_knee_m * s.q[o + 1] - w->r_ankle_m * s.q[o + 2];
    }
    const double dt = 1e-5;
    wk_step(&s, &p, u, 0.0, dt);
    double p_muscles = 0;
    for (int m = 0; m < WK_MUSCLES; m++) {
        const wk_muscle *w = &p.muscle[m];
        const int o = w->leg ? WK_HIP_L : WK_HIP_R;
        const double l_after =
            w->l0_m - w->r_hip_m * s.q[o] - w->r_knee_m * s.q[o + 1] - w->r_ankle_m * s.q[o + 2];
        p_muscles += -s.muscle_force[m] * (l_after - l_before[m]) / dt;
    }
    double p_gen = 0;
    for (int m = 0; m < WK_MUSCLES; m++) {
        const wk_muscle *w = &p.muscle[m];
        const int o = w->leg ? WK_HIP_L : WK_HIP_R;
        p_gen += s.muscle_force[m] *
                 (w->r_hip_m * s.qd[o] + w->r_knee_m * s.qd[o + 1] + w->r_ankle_m * s.qd[o + 2]);
    }
    assert_near(p_muscles, p_gen, 1e-6 * fabs(p_gen) + 1e-6);
    assert_true(fabs(p_gen) > 1.0);
}

static void test_unactuated_model_falls_and_stays_finite(void **state)
{
    (void)state;
    wk_params p;
    wk_default_params(&p);
    wk_state s;
    wk_init(&s, &p, 0.01);
    const double u[WK_MUSCLES] = {0};
    bool touched = false;
    for (int i = 0; i < 6000 && !s.fell; i++) {
        wk_step(&s, &p, u, 0.0, 0.0005);
        touched = touched || s.grf[0][1] > 100 || s.grf[1][1] > 100;
        for (int j = 0; j < WK_DOF; j++)
            assert_true(isfinite(s.q[j]) && isfinite(s.qd[j]));
    }
    assert_true(touched); /* the feet met the ground */
    assert_true(s.fell);
    assert_true(s.t_fell_s > 0.05 && s.t_fell_s < 3.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_mass_is_the_study_model),
        cmocka_unit_test(test_initial_pose_has_a_foot_on_the_ground),
        cmocka_unit_test(test_muscle_forces_do_the_work_of_shortening),
        cmocka_unit_test(test_unactuated_model_falls_and_stays_finite),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
