/* SPDX-License-Identifier: Apache-2.0 */
/* The objective file's schema: what it reads, its defaults, and every
 * refusal at its node. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim_plant/tune/tune_objective.h"
#include "tests/test_util.h"

static const char full[] =
    "format: 1\n"
    "name: MC\n"
    "description: \"a test\"\n"
    "speed_m_s: 1.3\n"
    "evaluation_s: 12\n"
    "weights: {fall: 50, kinematics: 0.1, grf: 5, metabolic: 1, speed: 100,\n"
    "          knee_intact: 2, knee_residual: 3, wbam: 4, tracking: 6, tilt: 7, periodicity: 8}\n"
    "condition: [{term: metabolic, share: 0.2}, {term: wbam, share: 0.1}]\n"
    "tune: {timing: false, peaks: true, pd: false, walker: true, split_legs: true, feedforward: "
    "true}\n"
    "steps: {timing_pct: 2, peak_fraction: 0.2, pd_fraction: 0.3,\n"
    "        walker_fraction: 0.04, feedforward_timing_cycles: 0.2, feedforward_peak: 0.5}\n"
    "bounds: {peak_torque_nm: 127, max_net_work_j_per_stride: 20,\n"
    "         min_net_work_j_per_stride: -5, rate_clipped_fraction: 0.05,\n"
    "         penalty: 50}\n"
    "optimiser: {seed: 7, seeds: 3, generations: 40, population: 12,\n"
    "            sigma: 0.5, rounds: 4, tolerance: 0.01}\n"
    "cases: [{}, {init_speed_m_s: 1.3, push_off_scale: 0.9}]\n"
    "validation: [{init_speed_m_s: 1.15}, {push_off_scale: 1.1}]\n";

static int load(const char *text, tune_objective *o, sy_error *e)
{
    return tune_objective_load_buffer("obj.yaml", text, strlen(text), o, e);
}

static void test_every_key_is_read(void **state)
{
    (void)state;
    tune_objective o;
    sy_error e;
    assert_int_equal(load(full, &o, &e), 0);
    assert_string_equal(o.name, "MC");
    assert_string_equal(o.description, "a test");
    assert_near(o.speed_m_s, 1.3, 0);
    assert_near(o.evaluation_s, 12, 0);
    assert_near(o.fall, 50, 0);
    const double w[TUNE_TERMS] = {0.1, 5, 1, 100, 2, 3, 4, 6, 7, 8};
    for (int t = 0; t < TUNE_TERMS; t++)
        assert_near(o.weight[t], w[t], 0);
    assert_int_equal(o.n_conditions, 2);
    assert_int_equal(o.condition[0].term, TUNE_T_METABOLIC);
    assert_near(o.condition[1].share, 0.1, 0);
    assert_int_equal(o.condition[1].term, TUNE_T_WBAM);
    assert_false(o.moves.timing);
    assert_true(o.moves.peaks);
    assert_false(o.moves.pd);
    assert_true(o.moves.split_legs);
    assert_true(o.moves.feedforward);
    assert_near(o.steps.walker_fraction, 0.04, 0);
    assert_near(o.steps.feedforward_timing_cycles, 0.2, 0);
    assert_near(o.steps.feedforward_peak, 0.5, 0);
    assert_near(o.bounds.min_net_work_j_per_stride, -5, 0);
    assert_near(o.bounds.penalty, 50, 0);
    assert_int_equal(o.opt.seed, 7);
    assert_int_equal(o.opt.seeds, 3);
    assert_int_equal(o.opt.generations, 40);
    assert_int_equal(o.opt.population, 12);
    assert_int_equal(o.opt.rounds, 4);
    assert_near(o.opt.sigma, 0.5, 0);
    assert_near(o.opt.tolerance, 0.01, 0);
    assert_int_equal(o.n_cases, 2);
    assert_near(o.cases[0].init_speed_m_s, 0, 0); /* {}: the model's start, the profile as tuned */
    assert_near(o.cases[0].push_off_scale, 1, 0);
    assert_near(o.cases[1].init_speed_m_s, 1.3, 0);
    assert_near(o.cases[1].push_off_scale, 0.9, 0);
    assert_int_equal(o.n_validation, 2);
    assert_near(o.validation[0].init_speed_m_s, 1.15, 0);
    assert_near(o.validation[0].push_off_scale, 1, 0);
    assert_near(o.validation[1].init_speed_m_s, 0, 0);
    assert_near(o.validation[1].push_off_scale, 1.1, 0);
}

static void test_the_least_file_takes_the_defaults(void **state)
{
    (void)state;
    tune_objective o, def;
    sy_error e;
    assert_int_equal(load("format: 1\nname: X\nspeed_m_s: 1.2\nweights: {metabolic: 1}\n", &o, &e),
                     0);
    tune_objective_default(&def);
    assert_near(o.evaluation_s, def.evaluation_s, 0);
    assert_near(o.fall, def.fall, 0);
    assert_near(o.weight[TUNE_T_METABOLIC], 1, 0);
    assert_near(o.weight[TUNE_T_GRF], 0, 0);
    assert_int_equal(o.n_conditions, 0);
    assert_memory_equal(&o.moves, &def.moves, sizeof o.moves);
    assert_false(def.moves.split_legs);  /* the legs share the set's reflexes unless asked */
    assert_false(def.moves.feedforward); /* and no excitation is added */
    assert_memory_equal(&o.steps, &def.steps, sizeof o.steps);
    assert_near(def.steps.feedforward_timing_cycles, 0.1, 0);
    assert_near(def.steps.feedforward_peak, 0.3, 0);
    assert_memory_equal(&o.opt, &def.opt, sizeof o.opt);
    assert_int_equal(o.n_cases, 1);
    assert_near(o.cases[0].init_speed_m_s, 0, 0);
    assert_near(o.cases[0].push_off_scale, 1, 0);
    /* the held-out starts and push-offs of profiles/objectives/README.md */
    const double speed[] = {1.1, 1.2, 0, 0}, scale[] = {1, 1, 0.95, 1.05};
    assert_int_equal(o.n_validation, 4);
    for (int c = 0; c < 4; c++) {
        assert_near(o.validation[c].init_speed_m_s, speed[c], 0);
        assert_near(o.validation[c].push_off_scale, scale[c], 0);
    }
    assert_int_equal(
        load("format: 1\nname: X\nspeed_m_s: 1.2\nweights: {metabolic: 1}\nvalidation: []\n", &o,
             &e),
        0);
    assert_int_equal(o.n_validation, 0);
}

/* A key of full replaced, and where and why the loader refuses it. */
static const struct {
    const char *find, *replace;
    int line, col;
    const char *msg;
} bad[] = {
    {"format: 1", "format: 2", 1, 9, "not supported"},
    {"name: MC\n", "", 1, 1, "name"},
    {"name: MC\n", "name: \"\"\n", 2, 7, "empty"},
    {"seeds: 3", "seeds: 020", 15, 29, "found 020"}, /* twenty, never octal sixteen */
    {"speed_m_s: 1.3", "speed_m_s: 9", 4, 12, "outside"},
    {"speed_m_s: 1.3", "speed_m_s: fast", 4, 12, "speed_m_s"},
    {"evaluation_s: 12", "evaluation_s: 0.5", 5, 15, "outside"},
    {"fall: 50", "fall: -1", 6, 17, "outside"},
    {"grf: 5", "gfr: 5", 6, 38, "gfr"},
    {"term: metabolic", "term: joy", 8, 20, "joy"},
    {"share: 0.2", "share: 0", 8, 38, "share"},
    {"share: 0.2}", "share: 0.2, extra: 1}", 8, 43, "extra"},
    {"timing: false", "timing: no", 9, 16, "timing"},
    {"tune: {timing: false, peaks: true, pd: false, walker: true, split_legs: true, feedforward: "
     "true}",
     "tune: {timing: false, peaks: false, pd: false, walker: false}", 9, 7, "nothing would move"},
    {"walker: true, split_legs", "walker: false, split_legs", 9, 7, "split_legs needs walker"},
    {"split_legs: true", "split_legs: 1", 9, 73, "split_legs"},
    {"walker: true, split_legs: true, feedforward", "walker: false, feedforward", 9, 7,
     "feedforward needs walker"},
    {"feedforward: true", "feedforward: yes", 9, 92, "feedforward"},
    {"feedforward_peak: 0.5", "feedforward_peak: 3", 11, 82, "outside"},
    {"timing_pct: 2", "timing_pct: 50", 10, 21, "outside"},
    {"penalty: 50", "penalty: -50", 14, 19, "outside"},
    {"min_net_work_j_per_stride: -5", "min_net_work_j_per_stride: 25", 12, 9, "is above"},
    {"seeds: 3", "seeds: 30", 15, 29, "seeds"},
    {"population: 12", "population: 1", 15, 61, "too small"},
    {"generations: 40", "generations: 4.5", 15, 45, "generations"},
    {"rounds: 4", "rounds: 4, rounds: 5", 16, 36, "rounds"},
    {"weights:", "wheights:", 6, 1, "wheights"},
    {"init_speed_m_s: 1.3", "init_speed_m_s: 5", 17, 30, "outside"},
    {"push_off_scale: 0.9", "push_off_scale: 2", 17, 51, "outside"},
    {"push_off_scale: 0.9", "push_off: 0.9", 17, 35, "push_off"},
    {"[{}, {init", "[{}, {}, {}, {}, {init", 17, 8, "1 to 4"},
    {"[{}, {init_speed_m_s: 1.3, push_off_scale: 0.9}]", "[]", 17, 8, "cases: 0"},
    {"[{}, {init_speed_m_s: 1.3, push_off_scale: 0.9}]", "{}", 17, 8, "cases"},
    {"[{init_speed_m_s: 1.15}", "[{}, {}, {}, {}, {}, {}, {}, {}, {init_speed_m_s: 1.15}", 18, 13,
     "0 to 8"},
    {"{push_off_scale: 1.1}]", "{push_off_scale: 1.6}]", 18, 55, "outside"},
};

static char *edited(const char *find, const char *replace)
{
    const char *at = strstr(full, find);
    if (!at)
        fail_msg("'%s' is not in the test file", find);
    char *out = malloc(sizeof full + strlen(replace));
    memcpy(out, full, (size_t)(at - full));
    strcpy(out + (at - full), replace);
    strcat(out, at + strlen(find));
    return out;
}

static void test_each_bad_input_is_refused_at_its_node(void **state)
{
    (void)state;
    int failed = 0;
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char *text = edited(bad[i].find, bad[i].replace);
        tune_objective o;
        memset(&o, 0x5a, sizeof o);
        const tune_objective keep = o;
        sy_error e;
        const int rc = load(text, &o, &e);
        if (rc == 0 || !strstr(e.msg, bad[i].msg) || e.line != bad[i].line ||
            (bad[i].line && e.col != bad[i].col))
            print_error("'%s': rc %d at %d:%d '%s' (want %d:%d '%s')\n", bad[i].replace, rc, e.line,
                        e.col, e.msg, bad[i].line, bad[i].col, bad[i].msg),
                failed++;
        failed += memcmp(&o, &keep, sizeof o) != 0; /* nothing loaded */
        free(text);
    }
    assert_int_equal(failed, 0);
}

static void test_too_many_conditions_and_too_large_a_file(void **state)
{
    (void)state;
    char *text = edited("condition: [{term: metabolic, share: 0.2}, {term: wbam, share: 0.1}]",
                        "condition: [{term: grf, share: 0.1}, {term: grf, share: 0.1}, "
                        "{term: grf, share: 0.1}, {term: grf, share: 0.1}, {term: grf, share: "
                        "0.1}]");
    tune_objective o;
    sy_error e;
    assert_int_equal(load(text, &o, &e), -1);
    assert_non_null(strstr(e.msg, "at most 4"));
    free(text);
    char *big = calloc(TUNE_OBJECTIVE_MAX_BYTES + 2, 1);
    memset(big, '#', TUNE_OBJECTIVE_MAX_BYTES + 1);
    assert_int_equal(tune_objective_load_buffer("big.yaml", big, strlen(big), &o, &e), -1);
    assert_non_null(strstr(e.msg, "too large"));
    free(big);
}

/* The shipped objectives load, and each variant adds its study term. */
static void test_the_shipped_objectives(void **state)
{
    (void)state;
    static const struct {
        const char *file;
        int n;
        tune_term term;
        bool profile_moves;
        bool variants_search; /* the control's: from the tuned POW */
        double share;         /* the condition terms' together, of POW's cost */
    } shipped[] = {
        {"profiles/objectives/pass.yaml", 0, 0, false, false, 0},
        {"profiles/objectives/pow.yaml", 0, 0, true, false, 0},
        /* not the study's 20 %: at 20 % the knees' and MC's changes lay within the
         * spread over seeds in this search (profiles/objectives/README.md) */
        {"profiles/objectives/mc.yaml", 1, TUNE_T_METABOLIC, true, true, 1.0},
        {"profiles/objectives/ijl.yaml", 1, TUNE_T_KNEE_INTACT, true, true, 1.0},
        {"profiles/objectives/rjl.yaml", 1, TUNE_T_KNEE_RESIDUAL, true, true, 1.0},
        {"profiles/objectives/irjl.yaml", 2, TUNE_T_KNEE_INTACT, true, true, 1.0},
        {"profiles/objectives/dynbal.yaml", 1, TUNE_T_WBAM, true, true, 0.2}, /* the study's */
        {"profiles/objectives/pow_continued.yaml", 0, 0, true, true, 0},
    };
    tune_objective pow, control;
    sy_error pe;
    assert_int_equal(tune_objective_load("profiles/objectives/pow.yaml", &pow, &pe), 0);
    assert_int_equal(tune_objective_load("profiles/objectives/pow_continued.yaml", &control, &pe),
                     0);
    /* Eq. 1: tracking dominates, metabolic cost at weight 1 (profiles/objectives/README.md) */
    assert_true(pow.weight[TUNE_T_TRACKING] >= 10.0 && pow.weight[TUNE_T_METABOLIC] == 1.0);
    /* a gait that repeats itself, at the weight the objectives' README measured
     * letting three variants' terms show beyond the spread (1 too little) */
    assert_near(pow.weight[TUNE_T_PERIODICITY], 2.0, 0);
    /* IRJL: both knees, half each */
    tune_objective irjl;
    assert_int_equal(tune_objective_load("profiles/objectives/irjl.yaml", &irjl, &pe), 0);
    assert_int_equal(irjl.condition[1].term, TUNE_T_KNEE_RESIDUAL);
    assert_near(irjl.condition[0].share, 0.5, 0);
    assert_near(irjl.condition[1].share, 0.5, 0);
    /* the tables read POW's first case (cases.csv) as its nominal one */
    assert_near(pow.cases[0].push_off_scale, 1.0, 0);
    assert_near(pow.cases[0].init_speed_m_s, 0.0, 0);
    for (size_t i = 0; i < sizeof shipped / sizeof shipped[0]; i++) {
        tune_objective o;
        sy_error e;
        if (tune_objective_load(shipped[i].file, &o, &e) != 0) {
            char m[600];
            sy_format_error(&e, m, sizeof m);
            fail_msg("%s", m);
        }
        /* one objective for every condition: only the condition terms differ */
        assert_memory_equal(o.weight, pow.weight, sizeof o.weight);
        assert_true(o.fall == pow.fall);
        assert_int_equal(o.n_conditions, shipped[i].n);
        double share = 0;
        for (int c = 0; c < o.n_conditions; c++)
            share += o.condition[c].share;
        if (o.n_conditions) {
            assert_int_equal(o.condition[0].term, shipped[i].term);
            assert_near(share, shipped[i].share, 1e-12);
        }
        assert_true(o.evaluation_s >= 20.0); /* the study's protocol */
        assert_true(o.moves.walker);
        assert_int_equal(o.moves.peaks, shipped[i].profile_moves);
        /* the control and the variants: one search, with feed-forward
         * excitations, so that only the condition term differs */
        if (shipped[i].variants_search) {
            assert_true(o.moves.feedforward);
            assert_int_equal(o.opt.generations, control.opt.generations);
            assert_int_equal(o.opt.rounds, control.opt.rounds);
            assert_near(o.opt.sigma, control.opt.sigma, 0);
            assert_int_equal(o.n_cases, 1);
            assert_near(o.speed_m_s, control.speed_m_s, 0);
            assert_near(o.evaluation_s, control.evaluation_s, 0);
            assert_memory_equal(&o.bounds, &control.bounds, sizeof o.bounds);
        }
        assert_int_equal(o.moves.feedforward, shipped[i].variants_search);
    }
    /* POW tuned over the push-off's variation (its cases; robustness.csv
     * measures whether the tuned pair walks so) */
    assert_int_equal(pow.n_cases, 3);
    assert_near(pow.cases[1].push_off_scale, 0.9, 0);
    assert_near(pow.cases[2].push_off_scale, 1.1, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_key_is_read),
        cmocka_unit_test(test_the_least_file_takes_the_defaults),
        cmocka_unit_test(test_each_bad_input_is_refused_at_its_node),
        cmocka_unit_test(test_too_many_conditions_and_too_large_a_file),
        cmocka_unit_test(test_the_shipped_objectives),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
