/* SPDX-License-Identifier: Apache-2.0 */
/* The cost of a run: the weighted terms, the fall, the bounds, and the
 * condition weights that make a term 20 % of the base cost. */
#include <math.h>
#include <string.h>

#include "sim_plant/tune/tune_cost.h"
#include "tests/test_util.h"

static tune_objective objective(void)
{
    tune_objective o;
    tune_objective_default(&o);
    o.speed_m_s = 1.3;
    o.weight[TUNE_T_METABOLIC] = 1.0;
    o.weight[TUNE_T_SPEED] = 100.0;
    o.weight[TUNE_T_KINEMATICS] = 0.1;
    return o;
}

/* A walker run of 20 s that walked the whole 18 s after calibration. */
static sil_result walked(void)
{
    sil_result r;
    memset(&r, 0, sizeof r);
    r.walker = true;
    r.sim_s = 20.0;
    r.pt.sim_s = 18.0;
    r.pt.strides_residual = 10;
    r.pt.walking_speed_m_s = 1.25;
    r.pt.metabolic_cost_j_per_kg_m = 4.0;
    r.pt.kinematics_rmse_deg = 8.0;
    r.pt.tracking.sd_normalised_error = 2.5;
    r.pt.pelvis_tilt_mean_abs_deg = 3.0;
    r.pt.stride_time_cv = 0.07;
    r.pt.knee_load_peak_bw_intact = 4.0;
    r.pt.knee_load_peak_bw_residual = 3.0;
    r.pt.wbam_range_difference = -0.02;
    r.peak_torque_nm = 120.0;
    r.net_work_j_per_stride = 10.0;
    r.ticks = 20000;
    return r;
}

static void test_the_weighted_terms(void **state)
{
    (void)state;
    const tune_objective o = objective();
    const sil_result r = walked();
    tune_measures m;
    tune_measure(&o, &r, true, 20.0, &m);
    assert_true(m.gait);
    assert_near(m.walked_fraction, 1.0, 1e-12);
    assert_near(m.term[TUNE_T_SPEED], 0.05, 1e-12);
    assert_near(m.term[TUNE_T_WBAM], 0.02, 1e-12);
    assert_near(m.term[TUNE_T_TRACKING], 2.5, 1e-12);
    assert_near(m.term[TUNE_T_TILT], 3.0, 1e-12);
    assert_near(tune_cost(&o, NULL, &m), 4.0 + 100 * 0.05 + 0.1 * 8.0, 1e-9);
    tune_objective eq1 = o; /* the study's tracking in place of the RMSE */
    eq1.weight[TUNE_T_KINEMATICS] = 0.0;
    eq1.weight[TUNE_T_TRACKING] = 2.0;
    assert_near(tune_cost(&eq1, NULL, &m), 4.0 + 100 * 0.05 + 2.0 * 2.5, 1e-9);
    assert_near(m.term[TUNE_T_PERIODICITY], 7.0, 1e-12); /* per cent */
    eq1.weight[TUNE_T_PERIODICITY] = 0.5;
    assert_near(tune_cost(&eq1, NULL, &m), 4.0 + 100 * 0.05 + 2.0 * 2.5 + 0.5 * 7.0, 1e-9);
}

static void test_a_fall_costs_more_than_any_walk(void **state)
{
    (void)state;
    const tune_objective o = objective();
    sil_result r = walked();
    r.pt.fell = true;
    r.pt.t_fell_s = 4.5;
    r.pt.distance_m = 4.5 * 1.3;
    tune_measures m;
    tune_measure(&o, &r, true, 20.0, &m);
    assert_false(m.gait);
    assert_near(m.walked_fraction, 0.25, 1e-12);
    assert_near(m.term[TUNE_T_SPEED], 0.0, 1e-12);
    assert_near(tune_cost(&o, NULL, &m), 100 * 0.75 + 1000.0, 1e-9);
    tune_measure(&o, &r, false, 20.0, &m); /* no result */
    assert_true(isnan(tune_cost(&o, NULL, &m)));
}

static void test_each_bound_adds_its_relative_excess(void **state)
{
    (void)state;
    tune_objective o = objective();
    const sil_result r = walked();
    tune_measures m;
    tune_measure(&o, &r, true, 20.0, &m);
    assert_near(tune_penalty(&o, &m), 0.0, 0);
    o.bounds.peak_torque_nm = 100.0; /* 20 % over */
    assert_near(tune_penalty(&o, &m), 100 * 0.2, 1e-9);
    o.bounds.peak_torque_nm = 0.0;
    o.bounds.min_net_work_j_per_stride = 12.0;
    o.bounds.max_net_work_j_per_stride = 16.0; /* 2 J below 12 J */
    assert_near(tune_penalty(&o, &m), 100 * 2.0 / 12.0, 1e-9);
    o.bounds.min_net_work_j_per_stride = -INFINITY;
    o.bounds.max_net_work_j_per_stride = 8.0; /* one-sided: 2 J above 8 J */
    assert_near(tune_penalty(&o, &m), 100 * 2.0 / 8.0, 1e-9);
    o.bounds.max_net_work_j_per_stride = INFINITY;
    o.bounds.rate_clipped_fraction = 0.01; /* none clipped */
    assert_near(tune_penalty(&o, &m), 0.0, 0);
}

/* Falling at 95 % of the run with perfect measures still costs more than
 * walking slowly and expensively to the end. */
static void test_a_late_fall_costs_more_than_a_poor_walk(void **state)
{
    (void)state;
    const tune_objective o = objective();
    sil_result poor = walked(), late = walked();
    poor.pt.metabolic_cost_j_per_kg_m = 12.0;
    poor.pt.walking_speed_m_s = 0.6;
    poor.pt.kinematics_rmse_deg = 40.0;
    late.pt.fell = true;
    late.pt.t_fell_s = 0.95 * 18.0;
    late.pt.distance_m = 1.3 * late.pt.t_fell_s;
    late.pt.metabolic_cost_j_per_kg_m = 1.0;
    late.pt.kinematics_rmse_deg = 0.0;
    tune_measures mp, ml;
    tune_measure(&o, &poor, true, 20.0, &mp);
    tune_measure(&o, &late, true, 20.0, &ml);
    assert_true(tune_cost(&o, NULL, &ml) > tune_cost(&o, NULL, &mp));
}

/* A term with weight 0 cannot spoil the cost, even when it is not finite. */
static void test_an_unweighted_term_is_left_out(void **state)
{
    (void)state;
    const tune_objective o = objective();
    sil_result r = walked();
    r.pt.grf_rmse_bw = NAN; /* weight 0 */
    tune_measures m;
    tune_measure(&o, &r, true, 20.0, &m);
    assert_true(isfinite(tune_cost(&o, NULL, &m)));
}

/* The study's scaling: at the base the condition term is share x the cost. */
static void test_a_condition_term_is_its_share_of_the_base_cost(void **state)
{
    (void)state;
    tune_objective o = objective();
    o.condition[0] = (tune_condition){TUNE_T_KNEE_INTACT, 0.2};
    o.n_conditions = 1;
    const sil_result r = walked();
    tune_measures base;
    tune_measure(&o, &r, true, 20.0, &base);
    double w[TUNE_MAX_CONDITIONS];
    tune_condition_weights(&o, &base, w);
    const double j = tune_cost(&o, NULL, &base);
    assert_near(w[0] * base.term[TUNE_T_KNEE_INTACT], 0.2 * j, 1e-9);
    assert_near(tune_cost(&o, w, &base), 1.2 * j, 1e-9);
    assert_near(w[1], 0.0, 0);
    base.gait = false; /* a base that fell gives no scale */
    tune_condition_weights(&o, &base, w);
    assert_near(w[0], 0.0, 0);
}

/* Two cases: the means, the largest peak and clipped fraction, and a fall in
 * either is the candidate's. */
static void test_cases_combine_into_one_candidate(void **state)
{
    (void)state;
    const tune_objective o = objective();
    sil_result a = walked(), b = walked();
    b.pt.metabolic_cost_j_per_kg_m = 5.0;
    b.pt.walking_speed_m_s = 1.35;
    b.peak_torque_nm = 130.0;
    b.clip[SIL_CLIP_RATE].cycles = 200;
    tune_measures each[2], m;
    tune_measure(&o, &a, true, 20.0, &each[0]);
    tune_measure(&o, &b, true, 20.0, &each[1]);
    tune_measures_combine(each, 2, &m);
    assert_true(m.ran && m.gait);
    assert_near(m.term[TUNE_T_METABOLIC], 4.5, 1e-12);
    assert_near(m.term[TUNE_T_SPEED], (0.05 + 0.05) / 2, 1e-12);
    assert_near(m.walking_speed_m_s, 1.3, 1e-12);
    assert_near(m.term[TUNE_T_KINEMATICS], 8.0, 1e-12);
    assert_near(m.peak_torque_nm, 130.0, 0);
    assert_near(m.rate_clipped_fraction, 0.01, 1e-12);
    /* net work of 10 and -10 J: the mean is 0, and the bounds see both */
    tune_objective ob = o;
    ob.bounds.max_net_work_j_per_stride = 5.0;
    ob.bounds.min_net_work_j_per_stride = -5.0;
    b.net_work_j_per_stride = -10.0;
    tune_measure(&o, &b, true, 20.0, &each[1]);
    tune_measures_combine(each, 2, &m);
    assert_near(m.net_work_j_per_stride, 0.0, 1e-12);
    const double w = ob.bounds.penalty;
    assert_near(tune_penalty(&ob, &m), w * (5.0 / 5.0 + 5.0 / 5.0), 1e-9);
    tune_measures one;
    tune_measures_combine(each, 1, &one);
    assert_memory_equal(&one, &each[0], sizeof one);
    /* the second case falls at 9 of its 18 s: the candidate did not walk */
    b.pt.fell = true;
    b.pt.t_fell_s = 9.0;
    tune_measure(&o, &b, true, 20.0, &each[1]);
    tune_measures_combine(each, 2, &m);
    assert_false(m.gait);
    assert_near(m.walked_fraction, 0.75, 1e-12);
    assert_true(tune_cost(&o, NULL, &m) > tune_cost(&o, NULL, &each[0]) + 1000.0 - 1.0);
    /* and one that did not run leaves the candidate without a cost */
    tune_measure(&o, &b, false, 20.0, &each[1]);
    tune_measures_combine(each, 2, &m);
    assert_false(m.ran);
    assert_true(isnan(tune_cost(&o, NULL, &m)));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_the_weighted_terms),
        cmocka_unit_test(test_a_fall_costs_more_than_any_walk),
        cmocka_unit_test(test_each_bound_adds_its_relative_excess),
        cmocka_unit_test(test_a_late_fall_costs_more_than_a_poor_walk),
        cmocka_unit_test(test_an_unweighted_term_is_left_out),
        cmocka_unit_test(test_a_condition_term_is_its_share_of_the_base_cost),
        cmocka_unit_test(test_cases_combine_into_one_candidate),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
