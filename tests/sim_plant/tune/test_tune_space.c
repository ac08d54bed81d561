/* SPDX-License-Identifier: Apache-2.0 */
/* The search space: the base at z = 0, valid profiles everywhere else, the
 * moves an objective asks for and no others. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firmware/fw.h"
#include "firmware/host/profile_yaml.h"
#include "sim_plant/tune/tune_space.h"
#include "tests/test_util.h"

typedef struct {
    prof_profile pow, pass;
    walker_params_set w;
    float hw;
    tune_objective o;
} inputs;

static inputs in;

static int set_up(void **state)
{
    (void)state;
    fw_config cfg;
    fw_default_config(&cfg, 1000.0f);
    in.hw = cfg.ctl.safety.hw_torque_max_nm;
    prof_yaml_error e;
    char err[600];
    if (prof_yaml_load_file("profiles/pow.yaml", in.hw, &in.pow, &e) != 0 ||
        prof_yaml_load_file("profiles/pass.yaml", in.hw, &in.pass, &e) != 0 ||
        walker_params_load("sim_plant/walker/params/walker_pow.yaml", &in.w, err, sizeof err) != 0)
        return -1;
    tune_objective_default(&in.o);
    return 0;
}

static tune_space s; /* large */

static void test_zero_is_the_base_bit_for_bit(void **state)
{
    (void)state;
    assert_int_equal(tune_space_init(&s, &in.o, &in.pow, &in.w, in.hw), 0);
    double x[WALKER_PARAMS_MAX_VECTOR];
    const int m = walker_params_vector(&in.w, x, NULL);
    assert_int_equal(s.n_profile, RF_NUM_PATTERNS * 4 + in.pow.walk.n * 3);
    assert_int_equal(s.n, s.n_profile + m);
    const double z[TUNE_MAX_DIM] = {0};
    prof_profile p;
    walker_params_set w;
    assert_int_equal(tune_space_point(&s, z, &p, &w), 0);
    assert_memory_equal(&p, &in.pow, sizeof p);
    double y[WALKER_PARAMS_MAX_VECTOR];
    walker_params_vector(&w, y, NULL);
    assert_memory_equal(x, y, sizeof(double) * (size_t)m);
}

/* p written as YAML and loaded back: the same struct, bit for bit. */
static void assert_round_trips(const prof_profile *p)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    assert_int_equal(prof_yaml_write(f, NULL, p), 0);
    assert_int_equal(fclose(f), 0);
    prof_profile back;
    prof_yaml_error e;
    if (prof_yaml_load_buffer("point.yaml", buf, len, in.hw, &back, &e) != 0) {
        char m[600];
        prof_yaml_format_error(&e, m, sizeof m);
        fail_msg("%s", m);
    }
    assert_memory_equal(&back, p, sizeof back);
    free(buf);
}

/* Far points (z up to +-30 steps), for bases of many masses and torque
 * limits, still give a profile the firmware accepts and the YAML loader
 * reads back as it was: a peak clamped at the limit included. */
static void test_every_point_is_made_valid(void **state)
{
    (void)state;
    test_rng r = {42};
    for (int base = 0; base < 40; base++) {
        prof_profile b = in.pow;
        b.body_mass_kg = (float)rng_uniform(&r, 40, 150);
        b.limits.torque_max_nm = (float)rng_uniform(&r, 50, in.hw);
        int where;
        for (int i = 0; i < RF_NUM_PATTERNS; i++) /* the base itself within the new limit */
            b.patterns[i].peak *= 0.3f;
        assert_int_equal(prof_validate(&b, in.hw, &where), PROF_OK);
        assert_int_equal(tune_space_init(&s, &in.o, &b, &in.w, in.hw), 0);
        for (int k = 0; k < 100; k++) {
            double z[TUNE_MAX_DIM];
            for (int i = 0; i < s.n; i++)
                z[i] = rng_uniform(&r, -30, 30);
            prof_profile p;
            walker_params_set w;
            if (tune_space_point(&s, z, &p, &w) != 0) {
                char err[300]; /* only the walker may be out of its ranges */
                assert_int_equal(prof_validate(&p, in.hw, &where), PROF_OK);
                assert_int_equal(walker_params_check(&w, err, sizeof err), -1);
                continue;
            }
            assert_int_equal(prof_validate(&p, in.hw, &where), PROF_OK);
            assert_round_trips(&p);
        }
    }
}

/* A base whose rise and fall are long, or whose theta_ref is beyond the
 * angle limits, is still the base at z = 0. */
static void test_an_unusual_base_stays_itself(void **state)
{
    (void)state;
    prof_profile b = in.pow;
    b.patterns[2].rise = 0.7f;
    b.patterns[2].fall = 0.3f;
    b.walk.seg[1].theta_ref_rad = b.limits.angle_max_rad + 0.1f;
    int where;
    assert_int_equal(prof_validate(&b, in.hw, &where), PROF_OK);
    assert_int_equal(tune_space_init(&s, &in.o, &b, &in.w, in.hw), 0);
    const double z[TUNE_MAX_DIM] = {0};
    prof_profile p;
    walker_params_set w;
    assert_int_equal(tune_space_point(&s, z, &p, &w), 0);
    assert_memory_equal(&p, &b, sizeof p);
}

/* Only what the objective moves, moves. */
static void test_only_the_chosen_numbers_move(void **state)
{
    (void)state;
    in.o.moves = (tune_moves){.peaks = true};
    assert_int_equal(tune_space_init(&s, &in.o, &in.pow, &in.w, in.hw), 0);
    assert_int_equal(s.n, RF_NUM_PATTERNS);
    double z[TUNE_MAX_DIM];
    for (int i = 0; i < s.n; i++)
        z[i] = 1.0;
    prof_profile p;
    walker_params_set w;
    assert_int_equal(tune_space_point(&s, z, &p, &w), 0);
    for (int i = 0; i < RF_NUM_PATTERNS; i++) {
        assert_true(p.patterns[i].peak != in.pow.patterns[i].peak);
        assert_true(p.patterns[i].start == in.pow.patterns[i].start);
        assert_true(p.patterns[i].rise == in.pow.patterns[i].rise);
    }
    assert_memory_equal(&p.walk, &in.pow.walk, sizeof p.walk);
    assert_memory_equal(&w, &in.w, sizeof w);
    char name[40];
    tune_space_name(&s, 2, name, sizeof name);
    assert_string_equal(name, "pattern 3 peak");
    in.o.moves = (tune_moves){.timing = true, .peaks = true, .pd = true, .walker = true};
}

/* A passive foot's spring stays one spring: only the walker moves, and with
 * nothing else to move there is nothing to tune. */
static void test_a_passive_profile_keeps_its_spring(void **state)
{
    (void)state;
    assert_int_equal(tune_space_init(&s, &in.o, &in.pass, &in.w, in.hw), 0);
    assert_int_equal(s.n_profile, 0);
    double z[TUNE_MAX_DIM];
    for (int i = 0; i < s.n; i++)
        z[i] = 0.5;
    prof_profile p;
    walker_params_set w;
    assert_int_equal(tune_space_point(&s, z, &p, &w), 0);
    assert_memory_equal(&p, &in.pass, sizeof p);
    in.o.moves.walker = false;
    assert_int_equal(tune_space_init(&s, &in.o, &in.pass, &in.w, in.hw), -1);
    in.o.moves.walker = true;
}

/* A walker number pushed out of its range is refused, not run. */
static void test_a_walker_out_of_range_is_refused(void **state)
{
    (void)state;
    in.o.moves = (tune_moves){.walker = true};
    assert_int_equal(tune_space_init(&s, &in.o, &in.pow, &in.w, in.hw), 0);
    double z[TUNE_MAX_DIM] = {0};
    z[0] = 1e9;
    prof_profile p;
    walker_params_set w;
    assert_int_equal(tune_space_point(&s, z, &p, &w), -1);
    in.o.moves = (tune_moves){.timing = true, .peaks = true, .pd = true, .walker = true};
}

/* A feed-forward pattern moves by the objective's own steps, absolute (its
 * peak starts at 0, where a step in proportion would not move it); the
 * reflex gains keep theirs. */
static void test_feedforward_moves_by_its_own_steps(void **state)
{
    (void)state;
    walker_params_set ff = in.w;
    walker_model wk;
    walker_default_model(&wk);
    char err[200];
    assert_int_equal(walker_params_add_feedforward(&ff, &wk, err, sizeof err), 7);
    in.o.moves = (tune_moves){.walker = true};
    in.o.steps.feedforward_timing_cycles = 0.07, in.o.steps.feedforward_peak = 0.4;
    assert_int_equal(tune_space_init(&s, &in.o, &in.pow, &ff, in.hw), 0);
    const int first = s.n - 7 * 4; /* the patterns, at the end of the vector */
    for (int i = first; i < s.n; i++)
        assert_near(s.step[i], (i - first) % 4 == 3 ? 0.4 : 0.07, 0);
    double z[TUNE_MAX_DIM] = {0};
    z[s.n - 1] = 1.0; /* ta's peak, one step */
    prof_profile p;
    walker_params_set w;
    assert_int_equal(tune_space_point(&s, z, &p, &w), 0);
    assert_near(w.r[w.n - 1].gain[WALKER_PARAMS_FF_PEAK], 0.4, 1e-15);
    z[s.n - 1] = 0.0, z[s.n - 3] = -3.0; /* ta's rise 0.05 - 0.21: made 0, the point runs */
    assert_int_equal(tune_space_point(&s, z, &p, &w), 0);
    assert_near(w.r[w.n - 1].gain[WALKER_PARAMS_FF_RISE], 0, 0);
    assert_int_equal(tune_space_init(&s, &in.o, &in.pow, &in.w, in.hw), 0);
    for (int i = 0; i < s.n; i++)
        assert_true(s.step[i] == in.o.steps.walker_fraction * fabs(s.x0[i]) + 0.01);
    tune_objective_default(&in.o);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_zero_is_the_base_bit_for_bit),
        cmocka_unit_test(test_every_point_is_made_valid),
        cmocka_unit_test(test_an_unusual_base_stays_itself),
        cmocka_unit_test(test_only_the_chosen_numbers_move),
        cmocka_unit_test(test_a_passive_profile_keeps_its_spring),
        cmocka_unit_test(test_a_walker_out_of_range_is_refused),
        cmocka_unit_test(test_feedforward_moves_by_its_own_steps),
    };
    return cmocka_run_group_tests(tests, set_up, NULL);
}
