/* SPDX-License-Identifier: Apache-2.0 */
/* The patient's perturbations (issue 13, item 5): sensor noise of the stated
 * size, repeatable for a seed and different between seeds; exact sensors
 * when it is off; the starting speed. */
#include <math.h>
#include <string.h>

#include "sim_plant/rng/rng.h"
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

/* Every reading of reflex_sensors with the SD its noise should have at level 1 (0: none). */
typedef struct {
    const char *name;
    double (*get)(const reflex_sensors *, int);
    int n; /* how many: legs or muscles */
    double sd;
} channel;

static double load(const reflex_sensors *r, int i)
{
    return r->load_bw[i];
}
static double foot(const reflex_sensors *r, int i)
{
    return r->foot_pos[i];
}
static double knee(const reflex_sensors *r, int i)
{
    return r->knee_rad[i];
}
static double force(const reflex_sensors *r, int i)
{
    return r->force_norm[i];
}
static double length(const reflex_sensors *r, int i)
{
    return r->length_norm[i];
}
static double velocity(const reflex_sensors *r, int i)
{
    return r->velocity_norm[i];
}
static double tilt(const reflex_sensors *r, int i)
{
    return (void)i, r->tilt_rad;
}
static double tilt_rate(const reflex_sensors *r, int i)
{
    return (void)i, r->tilt_rate_rad_s;
}
static double phase(const reflex_sensors *r, int i)
{
    return r->phase[i];
}

/* The SD of each reading's error over n readings of one frozen state
 * (sd[c][i], channel c, leg or muscle i) at the level. */
static void reading_sd(double level, const channel *ch, int n_ch, double sd[][WALKER_MAX_MUSCLES])
{
    static patient_params p, exact;
    static patient_state s, e;
    params(&p, level, 3);
    params(&exact, 0.0, 3);
    patient_init(&e, &exact);
    for (int k = 0; k < 100; k++) { /* 0.1 s: the right foot takes the load */
        patient_control(&e, &exact);
        patient_substep(&e, &exact, 0.0, DT_CTL_S);
    }
    reflex_sensors ref, in;
    patient_sense(&e, &exact, &ref);
    assert_true(ref.load_bw[0] > 0.3); /* so no noisy reading sits at its floor of 0 */
    s = e;                             /* the same state, the noisy stream */
    s.noise_rng = rng_seed(p.noise_seed);
    memset(sd, 0, sizeof(double) * WALKER_MAX_MUSCLES * (size_t)n_ch);
    const int n = 4000;
    for (int k = 0; k < n; k++) {
        patient_sense(&s, &p, &in);
        for (int c = 0; c < n_ch; c++)
            for (int i = 0; i < ch[c].n; i++)
                sd[c][i] += pow(ch[c].get(&in, i) - ch[c].get(&ref, i), 2) / n;
    }
    for (int c = 0; c < n_ch; c++)
        for (int i = 0; i < ch[c].n; i++)
            sd[c][i] = sqrt(sd[c][i]);
}

static void test_noise_has_the_stated_size(void **state)
{
    (void)state;
    const patient_noise_sd *l1 = &patient_noise_level1;
    static patient_params p;
    params(&p, 0.0, 3);
    const int nm = p.wk.n_muscles;
    const channel ch[] = {
        {"load_bw", load, 1, l1->load_bw}, /* the stance leg's: the swing leg's sits at 0 */
        {"foot_pos", foot, 2, l1->foot_pos_leg},
        {"knee_rad", knee, 2, l1->knee_rad},
        {"force_norm", force, nm, l1->force_fmax},
        {"length_norm", length, nm, l1->length_lopt},
        {"velocity_norm", velocity, nm, l1->velocity_lopt_s},
        {"tilt_rad", tilt, 1, l1->tilt_rad},
        {"tilt_rate", tilt_rate, 1, l1->tilt_rate_rad_s},
        {"phase", phase, 2, 0.0}, /* a clock: no noise */
    };
    const int n_ch = (int)(sizeof ch / sizeof ch[0]);
    double sd[sizeof ch / sizeof ch[0]][WALKER_MAX_MUSCLES];
    for (double level = 0.0; level <= 2.0; level += 1.0) {
        reading_sd(level, ch, n_ch, sd);
        for (int c = 0; c < n_ch; c++)
            for (int i = 0; i < ch[c].n; i++)
                if (!(fabs(sd[c][i] - level * ch[c].sd) <= 0.06 * level * ch[c].sd))
                    fail_msg("level %g: %s[%d] has noise SD %g, not %g", level, ch[c].name, i,
                             sd[c][i], level * ch[c].sd);
    }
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

/* Every body's COM velocity at the start. */
static void start_velocities(double speed_m_s, double *vx, double *vy)
{
    static patient_params p;
    static patient_state s;
    params(&p, 0.0, 1);
    p.init_speed_m_s = speed_m_s;
    patient_init(&s, &p);
    mbody_kin k;
    mbody_kinematics(&p.wk.mb, s.w.q, s.w.qd, &k);
    memcpy(vx, k.vx, sizeof k.vx);
    memcpy(vy, k.vy, sizeof k.vy);
}

static void test_starting_speed(void **state)
{
    (void)state;
    double vx0[MBODY_MAX_BODIES], vy0[MBODY_MAX_BODIES], vx[MBODY_MAX_BODIES], vy[MBODY_MAX_BODIES];
    start_velocities(WALKER_INIT_SPEED_M_S, vx0, vy0);
    for (double speed = 0.8; speed <= 1.6; speed += 0.4) {
        start_velocities(speed, vx, vy);
        /* the same gait, faster: every body's velocity scaled, so the stance
         * foot moves no more than it did (and the pelvis at speed) */
        const double k = speed / WALKER_INIT_SPEED_M_S;
        for (int b = 0; b <= WALKER_B_FOOT_L; b++) {
            assert_near(vx[b], k * vx0[b], 1e-12);
            assert_near(vy[b], k * vy0[b], 1e-12);
        }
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
