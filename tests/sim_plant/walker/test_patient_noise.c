/* SPDX-License-Identifier: Apache-2.0 */
/* The patient's perturbations (issue 13, item 5): sensor noise of the stated
 * size, repeatable for a seed and different between seeds; exact sensors
 * when it is off; the starting speed. */
#include <math.h>
#include <string.h>

#include "sim_plant/walker/patient.h"
#include "tests/test_util.h"

#define DT_CTL_S 0.001

static void params(patient_params *p, double noise, uint64_t seed)
{
    walker_params_set w;
    char err[300];
    if (walker_params_load("sim_plant/walker/params/walker_pow.yaml", &w, err, sizeof err) != 0)
        fail_msg("%s", err);
    patient_params_from(p, &w, DT_CTL_S);
    p->sensor_noise = noise;
    p->noise_seed = seed;
}

/* The SD of reading - exact over n readings of one frozen state. */
static void reading_sd(double noise, double *load_sd, double *tilt_sd, double *force_sd)
{
    static patient_params p, exact;
    static patient_state s, e;
    params(&p, noise, 3);
    params(&exact, 0.0, 3);
    patient_init(&s, &p);
    patient_init(&e, &exact);
    reflex_sensors ref, in;
    patient_sense(&e, &exact, &ref);
    double l2 = 0, t2 = 0, f2 = 0;
    const int n = 20000;
    for (int i = 0; i < n; i++) {
        patient_sense(&s, &p, &in);
        l2 += pow(in.load_bw[0] - ref.load_bw[0], 2);
        t2 += pow(in.tilt_rad - ref.tilt_rad, 2);
        f2 += pow(in.force_norm[3] - ref.force_norm[3], 2);
        assert_true(in.phase[0] == ref.phase[0]); /* the phase is a clock: no noise */
    }
    *load_sd = sqrt(l2 / n), *tilt_sd = sqrt(t2 / n), *force_sd = sqrt(f2 / n);
}

static void test_noise_has_the_stated_size(void **state)
{
    (void)state;
    const patient_noise_sd *sd = &patient_noise_level1;
    for (double level = 0.5; level <= 2.0; level *= 2) {
        double l, t, f;
        reading_sd(level, &l, &t, &f);
        assert_near(l, level * sd->load_bw, 0.03 * level * sd->load_bw);
        assert_near(t, level * sd->tilt_rad, 0.03 * level * sd->tilt_rad);
        assert_near(f, level * sd->force_fmax, 0.03 * level * sd->force_fmax);
    }
    double l, t, f;
    reading_sd(0.0, &l, &t, &f);
    assert_true(l == 0.0 && t == 0.0 && f == 0.0);
}

/* The walker's pose after 0.5 s of its own control and no prosthesis torque. */
static void walk(double noise, uint64_t seed, double *q)
{
    static patient_params p;
    static patient_state s;
    params(&p, noise, seed);
    patient_init(&s, &p);
    for (int i = 0; i < 500; i++) {
        patient_control(&s, &p);
        patient_substep(&s, &p, 0.0, DT_CTL_S / 2);
        patient_substep(&s, &p, 0.0, DT_CTL_S / 2);
    }
    memcpy(q, s.w.q, sizeof s.w.q);
}

static void test_noise_repeats_for_a_seed(void **state)
{
    (void)state;
    double a[WALKER_DOF], b[WALKER_DOF], c[WALKER_DOF], exact[WALKER_DOF], off[WALKER_DOF];
    walk(1.0, 5, a);
    walk(1.0, 5, b);
    walk(1.0, 6, c);
    walk(0.0, 5, exact);
    walk(0.0, 6, off);
    assert_memory_equal(a, b, sizeof a);
    assert_memory_not_equal(a, c, sizeof a);
    assert_memory_not_equal(a, exact, sizeof a);
    assert_memory_equal(exact, off, sizeof exact); /* no noise: the seed does nothing */
}

/* The forward velocity of every body's COM at the start. */
static void start_velocities(double speed_m_s, double *vx)
{
    static patient_params p;
    static patient_state s;
    params(&p, 0.0, 1);
    p.init_speed_m_s = speed_m_s;
    patient_init(&s, &p);
    mbody_kin k;
    mbody_kinematics(&p.wk.mb, s.w.q, s.w.qd, &k);
    memcpy(vx, k.vx, sizeof k.vx);
}

static void test_starting_speed(void **state)
{
    (void)state;
    double v0[MBODY_MAX_BODIES], v[MBODY_MAX_BODIES];
    start_velocities(WALKER_INIT_SPEED_M_S, v0);
    for (double speed = 0.8; speed <= 1.6; speed += 0.4) {
        start_velocities(speed, v);
        /* the whole body moves speed - 1 m/s faster: the same gait, carried along */
        for (int b = 0; b < WALKER_B_FOOT_L + 1; b++)
            assert_near(v[b] - v0[b], speed - WALKER_INIT_SPEED_M_S, 1e-12);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_noise_has_the_stated_size),
        cmocka_unit_test(test_noise_repeats_for_a_seed),
        cmocka_unit_test(test_starting_speed),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
