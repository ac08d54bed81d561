/* SPDX-License-Identifier: Apache-2.0 */
#include "control/gait.h"
#include "firmware/device.h"
#include "tests/test_util.h"

#define BW_N   700.0
#define DT_US  1000u
#define STANCE 0.62

/* The device's gait parameters (firmware/device.c). */
static gait_params P;

static void load_params(void)
{
    ctl_config c;
    device_default_config(&c, 1000.0f);
    P = c.gait;
}

/* Foot load s seconds after heel strike in a stride of T seconds: a 20 ms
 * rise to 0.9 BW, a stance plateau, a 60 ms unloading, then swing. */
static double stride_load(double s, double T)
{
    const double st = STANCE * T;
    if (s < 0.020)
        return 0.9 * BW_N * s / 0.020;
    if (s < st - 0.060)
        return BW_N * (0.9 + 0.2 * sin(M_PI * s / st));
    if (s < st)
        return 0.9 * BW_N * (st - s) / 0.060;
    return 0.0;
}

typedef struct {
    gait_state st;
    uint64_t t_us;
    int strikes;
    double noise_n;
    double drop_prob;
    test_rng rng;
    gait_out last;
} sim;

static void sim_init(sim *s)
{
    *s = (sim){.t_us = 1000000u, .rng = {42}};
    gait_init(&s->st);
}

/* One sample; returns the output. */
static gait_out sim_sample(sim *s, double load, bool valid)
{
    if (s->noise_n > 0)
        load += rng_uniform(&s->rng, -s->noise_n, s->noise_n);
    if (s->drop_prob > 0 && rng_uniform(&s->rng, 0, 1) < s->drop_prob)
        valid = false;
    gait_out o;
    gait_step(&s->st, &P, s->t_us, (float)load, valid, &o);
    assert_true(o.phase >= 0.0f && o.phase <= GAIT_PHASE_MAX);
    assert_true(isfinite(o.phase));
    if (o.heel_strike)
        s->strikes++;
    s->t_us += DT_US;
    s->last = o;
    return o;
}

/* Walk one stride of T seconds; check the phase against the truth while walking. */
static void sim_stride(sim *s, double T, bool check_phase)
{
    const int n = (int)lround(T * 1e6 / DT_US);
    for (int i = 0; i < n; i++) {
        const double t = i * DT_US * 1e-6;
        const gait_out o = sim_sample(s, stride_load(t, T), true);
        if (check_phase && o.walking && t > 0.03) {
            const double want = fmin(t / T, GAIT_PHASE_MAX);
            assert_near(o.phase, want, 0.012);
        }
    }
}

static void gp_off_at_on(gait_params *q)
{
    q->load_off_n = q->load_on_n;
}
static void gp_off_negative(gait_params *q)
{
    q->load_off_n = -1.0f;
}
static void gp_debounce_negative(gait_params *q)
{
    q->debounce_s = -0.01f;
}
static void gp_min_stride_negative(gait_params *q)
{
    q->min_stride_s = -0.1f;
}
static void gp_stop_nan(gait_params *q)
{
    q->stop_factor = NAN;
}
static void gp_no_strides(gait_params *q)
{
    q->walk_strides = 0;
}
static void gp_strides_beyond_history(gait_params *q)
{
    q->walk_strides = GAIT_HISTORY + 1; /* could never be reached: never walking */
}
static void gp_off_zero(gait_params *q)
{
    q->load_off_n = 0.0f;
}
static void gp_no_debounce(gait_params *q)
{
    q->debounce_s = 0.0f;
}
static void gp_strides_whole_history(gait_params *q)
{
    q->walk_strides = GAIT_HISTORY;
}

static void test_params_valid(void **state)
{
    (void)state;
    static const struct {
        const char *what;
        void (*set)(gait_params *q);
        bool valid;
    } cases[] = {
        {"load_off = load_on", gp_off_at_on, false},
        {"negative load_off", gp_off_negative, false},
        {"negative debounce", gp_debounce_negative, false},
        {"negative min stride", gp_min_stride_negative, false},
        {"stop factor nan", gp_stop_nan, false},
        {"no strides to walk", gp_no_strides, false},
        {"more strides than the history", gp_strides_beyond_history, false},
        {"load_off 0", gp_off_zero, true},
        {"no debounce", gp_no_debounce, true},
        {"the whole history to walk", gp_strides_whole_history, true},
    };
    assert_true(gait_params_valid(&P));
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        gait_params q = P;
        cases[i].set(&q);
        if (gait_params_valid(&q) != cases[i].valid)
            fail_msg("%s: %s", cases[i].what, cases[i].valid ? "refused" : "accepted");
    }
}

static void test_steady_walking(void **state)
{
    (void)state;
    sim s;
    sim_init(&s);
    for (int k = 0; k < 3; k++)
        sim_stride(&s, 1.1, false);
    /* Two strides are closed by the third strike: not yet walking at strike 3? The third
     * strike closes stride 2, so walking starts there. */
    assert_int_equal(s.strikes, 3);
    for (int k = 0; k < 10; k++) {
        sim_stride(&s, 1.1, true);
        assert_true(s.last.walking);
    }
    assert_int_equal(s.strikes, 13);
    assert_near(s.last.period_s, 1.1, 0.002);
}

static void test_stance_ends_at_toe_off(void **state)
{
    (void)state;
    sim s;
    sim_init(&s);
    for (int k = 0; k < 3; k++)
        sim_stride(&s, 1.1, false);
    /* one more stride, sample by sample: stance from the strike to the unloading */
    int first_swing = -1;
    for (int i = 0; i < 1100; i++) {
        const gait_out o = sim_sample(&s, stride_load(i * 1e-3, 1.1), true);
        if (i > 20 && i < 600)
            assert_true(o.stance);
        if (!o.stance && i > 20 && first_swing < 0)
            first_swing = i;
        if (first_swing >= 0 && !o.stance)
            assert_near(o.since_toe_off_s, (i - first_swing) * 1e-3, 1.5e-6);
    }
    /* the load falls below 80 N about 8 ms before the end of stance (682 ms) */
    assert_true(first_swing > 665 && first_swing <= 682);
}

static void test_not_walking_before_first_strides(void **state)
{
    (void)state;
    sim s;
    sim_init(&s);
    sim_stride(&s, 1.1, false);
    assert_false(s.last.walking);
    assert_near(s.last.phase, 0.0, 0.0);
    sim_stride(&s, 1.1, false);
    assert_false(s.last.walking); /* one stride closed, two needed */
    sim_stride(&s, 1.1, false);
    assert_true(s.last.walking);
}

static void test_speed_change_30_percent(void **state)
{
    (void)state;
    sim s;
    sim_init(&s);
    for (int k = 0; k < 6; k++)
        sim_stride(&s, 1.1, false);
    /* 30 % faster: stride 1.1 / 1.3 = 0.846 s, inside the outlier band: no interruption. */
    for (int k = 0; k < 6; k++) {
        sim_stride(&s, 1.1 / 1.3, k >= 4);
        assert_true(s.last.walking);
    }
    assert_near(s.last.period_s, 1.1 / 1.3, 0.01);
    /* 30 % slower than that: 1.1 / 0.91 ... use the full -30 %: stride x 1/0.7. */
    const double slow = (1.1 / 1.3) / 0.7;
    int walking_strides = 0;
    for (int k = 0; k < 6; k++) {
        sim_stride(&s, slow, k >= 3);
        walking_strides += s.last.walking;
    }
    assert_true(walking_strides >= 4); /* at most two strides to re-learn */
    assert_true(s.last.walking);
    assert_near(s.last.period_s, slow, 0.01);
}

static void test_stumble_restarts_phase(void **state)
{
    (void)state;
    sim s;
    sim_init(&s);
    for (int k = 0; k < 6; k++)
        sim_stride(&s, 1.1, false);
    /* A stride that is cut short at 0.6 s by an early heel strike. */
    for (int i = 0; i < 50; i++)
        sim_sample(&s, stride_load(i * 1e-3, 1.1), true);
    const float period_before = s.last.period_s;
    const int strikes_before = s.strikes;
    for (int i = 50; i < 600; i++)
        sim_sample(&s, stride_load(i * 1e-3, 1.1), true);
    bool struck = false;
    for (int i = 0; i < 30; i++) {
        const gait_out o = sim_sample(&s, stride_load(i * 1e-3, 1.1), true);
        if (o.heel_strike) {
            struck = true;
        }
    }
    assert_true(struck);
    assert_int_equal(s.strikes, strikes_before + 1);
    /* The period estimate is not pulled by the outlier and the controller
     * drops to standing until the gait is regular again. */
    assert_near(s.last.period_s, period_before, 1e-6);
    assert_false(s.last.walking);
    /* finish the stride that began at the early strike */
    for (int i = 30; i < 1100; i++)
        sim_sample(&s, stride_load(i * 1e-3, 1.1), true);
    sim_stride(&s, 1.1, false);
    sim_stride(&s, 1.1, true);
    assert_true(s.last.walking);
    assert_near(s.last.period_s, 1.1, 0.005);
}

static void test_stop_while_standing(void **state)
{
    (void)state;
    sim s;
    sim_init(&s);
    for (int k = 0; k < 5; k++)
        sim_stride(&s, 1.1, false);
    assert_true(s.last.walking);
    /* Stand on the prosthesis: loaded, no new heel strike. */
    int i;
    for (i = 0; i < 3000; i++) {
        const gait_out o = sim_sample(&s, i < 20 ? stride_load(i * 1e-3, 1.1) : 0.95 * BW_N, true);
        if (!o.walking)
            break;
    }
    /* Stops 1.5 periods after the last strike, which was timed at the load
     * crossing 150 N about 5 ms into the stride. */
    assert_near(i * 1e-3, 1.5 * 1.1 + 0.005, 0.003);
    for (int j = 0; j < 1000; j++) {
        const gait_out o = sim_sample(&s, 0.95 * BW_N, true);
        assert_false(o.walking);
        assert_near(o.phase, 0.0, 0.0);
    }
    /* Walking again needs the first strides again. */
    for (int j = 0; j < 200; j++)
        sim_sample(&s, 0.0, true);
    sim_stride(&s, 1.1, false);
    sim_stride(&s, 1.1, false);
    assert_false(s.last.walking);
    sim_stride(&s, 1.1, false);
    assert_true(s.last.walking);
}

static void test_noise_and_spikes_make_no_false_strikes(void **state)
{
    (void)state;
    sim s;
    sim_init(&s);
    s.noise_n = 30.0;
    for (int k = 0; k < 20; k++) {
        const int n = 1100;
        for (int i = 0; i < n; i++) {
            double load = stride_load(i * 1e-3, 1.1);
            /* one-sample spikes during swing */
            if (i == 800 || i == 950)
                load = 400.0;
            sim_sample(&s, load, true);
        }
    }
    assert_int_equal(s.strikes, 20);
    assert_near(s.last.period_s, 1.1, 0.005);
}

static void test_heel_bounce_is_one_strike(void **state)
{
    (void)state;
    sim s;
    sim_init(&s);
    for (int k = 0; k < 4; k++) {
        for (int i = 0; i < 1100; i++) {
            double load = stride_load(i * 1e-3, 1.1);
            if (i >= 40 && i < 70)
                load = 0.0; /* the heel bounces off for 30 ms */
            sim_sample(&s, load, true);
        }
    }
    assert_int_equal(s.strikes, 4);
}

static void test_dropouts(void **state)
{
    (void)state;
    sim s;
    sim_init(&s);
    s.drop_prob = 0.05;
    for (int k = 0; k < 10; k++)
        sim_stride(&s, 1.1, true);
    assert_int_equal(s.strikes, 10);
    assert_true(s.last.walking);
    /* A long dropout (no valid sample for 2 s) stops walking. */
    s.drop_prob = 0.0;
    for (int i = 0; i < 2000; i++)
        sim_sample(&s, NAN, false);
    assert_false(s.last.walking);
    /* NaN marked valid is ignored too */
    const gait_out o = sim_sample(&s, NAN, true);
    assert_false(o.heel_strike);
}

/* Hysteresis: a load between load_off_n and load_on_n neither starts a
 * stance nor ends one. */
static void test_contact_hysteresis(void **state)
{
    (void)state;
    const double mid = 0.5 * (double)(P.load_on_n + P.load_off_n);
    sim s;
    sim_init(&s);
    const struct {
        double load;
        int ms;
        bool stance; /* at the end of the segment */
        int strikes; /* so far */
    } script[] = {
        {0.0, 100, false, 0}, /* swing */
        {mid, 500, false, 0}, /* above load_off, below load_on: no contact */
        {600.0, 200, true, 1},
        {mid, 300, true, 1}, /* below load_on, above load_off: still in stance */
        {0.5 * (double)P.load_off_n, 50, false, 1}, /* toe-off */
        {mid, 300, false, 1},
    };
    for (size_t k = 0; k < sizeof script / sizeof script[0]; k++) {
        gait_out o = {0};
        for (int i = 0; i < script[k].ms; i++)
            o = sim_sample(&s, script[k].load, true);
        if (o.stance != script[k].stance || s.strikes != script[k].strikes)
            fail_msg("segment %zu (%g N): stance %d, %d strikes; want %d, %d", k, script[k].load,
                     o.stance, s.strikes, script[k].stance, script[k].strikes);
    }
}

/* A sample marked not valid (the load cell did not send again; the caller
 * holds its last value) is no evidence of contact: held over the debounce
 * time it completes no heel strike, and the next valid low sample cancels the
 * pending one. */
static void test_invalid_samples_hold_the_contact_state(void **state)
{
    (void)state;
    sim s;
    sim_init(&s);
    for (int i = 0; i < 100; i++)
        sim_sample(&s, 0.0, true);
    for (int i = 0; i < 6; i++) /* 6 ms of the 10 ms debounce */
        sim_sample(&s, 600.0, true);
    for (int i = 0; i < 20; i++)
        assert_false(sim_sample(&s, 600.0, false).heel_strike);
    for (int i = 0; i < 100; i++)
        assert_false(sim_sample(&s, 0.0, true).heel_strike);
    assert_int_equal(s.strikes, 0);
}

/* Strides shorter than period_min_s (but longer than min_stride_s, so each is
 * a heel strike) are never accepted: no period, never walking. */
static void test_strides_below_the_period_range_never_walk(void **state)
{
    (void)state;
    const double T = 0.5 * (double)(P.min_stride_s + P.period_min_s);
    sim s;
    sim_init(&s);
    for (int k = 0; k < 10; k++) {
        sim_stride(&s, T, false);
        assert_false(s.last.walking);
        assert_near(s.last.period_s, 0.0, 0.0);
    }
    assert_int_equal(s.strikes, 10);
}

int main(void)
{
    load_params();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_params_valid),
        cmocka_unit_test(test_steady_walking),
        cmocka_unit_test(test_stance_ends_at_toe_off),
        cmocka_unit_test(test_not_walking_before_first_strides),
        cmocka_unit_test(test_speed_change_30_percent),
        cmocka_unit_test(test_stumble_restarts_phase),
        cmocka_unit_test(test_stop_while_standing),
        cmocka_unit_test(test_noise_and_spikes_make_no_false_strikes),
        cmocka_unit_test(test_heel_bounce_is_one_strike),
        cmocka_unit_test(test_dropouts),
        cmocka_unit_test(test_contact_hysteresis),
        cmocka_unit_test(test_invalid_samples_hold_the_contact_state),
        cmocka_unit_test(test_strides_below_the_period_range_never_walk),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
