/* SPDX-License-Identifier: Apache-2.0 */
/* The walker parameter files: strict loading with file:line:col errors,
 * exact save/load, the optimiser's vector, and the expansion to both legs. */
#include <glob.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "sim_plant/walker/patient.h"
#include "sim_plant/walker/walker_params.h"
#include "tests/test_util.h"

static const char *const shipped[] = {"sim_plant/walker/params/walker.yaml",
                                      "sim_plant/walker/params/walker_pow.yaml",
                                      "sim_plant/walker/params/walker_pass.yaml"};

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static void test_shipped_files_load_and_round_trip(void **state)
{
    (void)state;
    for (size_t i = 0; i < sizeof shipped / sizeof shipped[0]; i++) {
        walker_params_set a, b;
        char err[400];
        if (walker_params_load(shipped[i], &a, err, sizeof err) != 0)
            fail_msg("%s", err);
        assert_true(a.n >= 10);
        char tmp[] = "/tmp/wp_rt_XXXXXX";
        close(mkstemp(tmp));
        assert_int_equal(walker_params_save(tmp, &a, "round trip\nsecond line", err, sizeof err),
                         0);
        if (walker_params_load(tmp, &b, err, sizeof err) != 0)
            fail_msg("%s", err);
        remove(tmp);
        assert_memory_equal(&a.sp, &b.sp, sizeof a.sp);
        assert_memory_equal(a.init_offsets_rad, b.init_offsets_rad, sizeof a.init_offsets_rad);
        assert_int_equal(a.n, b.n);
        for (int r = 0; r < a.n; r++) {
            assert_int_equal(a.r[r].states, b.r[r].states);
            assert_int_equal(a.r[r].present, b.r[r].present);
            assert_memory_equal(a.r[r].gain, b.r[r].gain, sizeof a.r[r].gain);
        }
    }
}

static void test_vector_round_trip_and_names(void **state)
{
    (void)state;
    walker_params_set a;
    char err[400];
    assert_int_equal(walker_params_load(shipped[0], &a, err, sizeof err), 0);
    double x[WALKER_PARAMS_MAX_VECTOR];
    char names[WALKER_PARAMS_MAX_VECTOR][40];
    const int n = walker_params_vector(&a, x, names);
    assert_true(n > 30);
    assert_string_equal(names[0], "stance_load_threshold");
    for (int i = 0; i < n; i++)
        x[i] += 0.001 * (i + 1);
    walker_params_set b = a;
    walker_params_from_vector(&b, x);
    double y[WALKER_PARAMS_MAX_VECTOR];
    assert_int_equal(walker_params_vector(&b, y, NULL), n);
    for (int i = 0; i < n; i++)
        assert_near(y[i], x[i], 0.0);
    assert_near(b.sp.stance_load_threshold, a.sp.stance_load_threshold + 0.001, 1e-15);
    /* the liftoff threshold is not tuned */
    assert_near(b.sp.liftoff_threshold, a.sp.liftoff_threshold, 0.0);
}

static void test_build_leaves_out_missing_residual_muscles(void **state)
{
    (void)state;
    walker_params_set a;
    char err[400];
    assert_int_equal(walker_params_load(shipped[0], &a, err, sizeof err), 0);
    walker_model wk;
    walker_default_model(&wk);
    reflex_params rx;
    walker_params_build(&a, &wk, 0.001, &rx);
    int per_leg[2] = {0};
    for (int i = 0; i < rx.n; i++) {
        per_leg[rx.r[i].leg]++;
        assert_int_equal(wk.muscle[rx.r[i].target].leg, rx.r[i].leg);
        const char *t = wk.muscle[rx.r[i].target].name;
        if (rx.r[i].leg == 0)
            assert_true(strcmp(t, "sol") && strcmp(t, "gas") && strcmp(t, "ta"));
    }
    assert_int_equal(per_leg[1], a.n);     /* every reflex on the intact leg */
    assert_int_equal(per_leg[0], a.n - 4); /* TA x2, SOL, GAS are not on the residual leg */
}

typedef struct {
    const char *edit_from, *edit_to;
    const char *where; /* expected "line:col" */
    const char *msg;   /* a part of the message */
} bad_case;

static void test_bad_files_name_the_place(void **state)
{
    (void)state;
    const char *good = "state:\n"
                       "  stance_load_threshold: 0.1\n"
                       "  swing_load_threshold: 0.1\n"
                       "  late_stance_threshold: 0\n"
                       "  liftoff_threshold: -1\n"
                       "  landing_threshold: 0\n"
                       "init_offsets_rad: {tilt: 0, hip_r: 0, knee_r: 0, ankle_r: 0, hip_l: 0, "
                       "knee_l: 0, ankle_l: 0}\n"
                       "reflexes:\n"
                       "  - {states: \"11100\", target: sol, delay_s: 0.02, KF: 1.2}\n";
    const bad_case cases[] = {
        {"KF: 1.2", "KF: 1.2x", "9:55", "finite decimal"},
        {"KF: 1.2", "KF: nan", "9:55", "finite decimal"},
        {"KF: 1.2", "KQ: 1.2", "9:51", "unknown key 'KQ'"},
        {"target: sol", "target: soleus", "9:31", "unknown muscle"},
        {"\"11100\"", "\"1110\"", "9:14", "5 digits"},
        {"delay_s: 0.02", "delay_s: 0.5", "9:45", "delay_s"},
        {"  landing_threshold: 0\n", "", "2:3", "needs all"},
        {"  swing_load_threshold: 0.1\n", "  stance_load_threshold: 0.2\n", "3:3", "duplicate"},
        {"reflexes:", "reflex:", "8:1", "unknown key 'reflex'"},
        {"target: sol, ", "", "9:5", "needs states, target"},
        {"KF: 1.2}", "KF: [1]}", "9:55", "must be a number"},
        {"KF: 1.2}", "KF: \"1.2\"}", "9:55", "must be a number"},
        /* every value has a physiological range */
        {"KF: 1.2", "KF: 1e300", "9:55", "'KF' must be in [-10, 10], got 1e300"},
        {"KF: 1.2", "KF: 1e30", "9:55", "'KF' must be in [-10, 10]"},
        {"KF: 1.2", "C0: 5", "9:55", "'C0' must be in [-3, 3]"},
        {"KF: 1.2", "L0: -0.1", "9:55", "'L0' must be in [0, 2] l_opt"},
        {"KF: 1.2", "P0: 1", "9:55", "'P0' must be in [-0.5, 0.5] rad"},
        {"KF: 1.2", "knee_max: 1e30", "9:61", "'knee_max' must be in [-2.5, 0.3] rad"},
        {"KF: 1.2", "KP: -11", "9:55", "'KP' must be in [-10, 10]"},
        {"KF: 1.2", "KV: 1e300", "9:55", "'KV' must be in"},
        {"KF: 1.2", "KL: 1e300", "9:55", "'KL' must be in"},
        {"liftoff_threshold: -1", "liftoff_threshold: -1e300", "5:22",
         "'liftoff_threshold' must be in [-1.5, 1.5] leg lengths"},
        {"stance_load_threshold: 0.1", "stance_load_threshold: 1e30", "2:26",
         "must be in [0, 1] BW"},
        {"swing_load_threshold: 0.1", "swing_load_threshold: -0.1", "3:25", "must be in [0, 1] BW"},
        {"landing_threshold: 0", "landing_threshold: 2", "6:22", "must be in [-1.5, 1.5]"},
        {"late_stance_threshold: 0", "late_stance_threshold: -1e300", "4:26", "must be in"},
        {"tilt: 0", "tilt: 1e300", "7:26", "'tilt' must be in [-0.8, 0.8] rad"},
        {"ankle_l: 0", "ankle_l: -0.9", "7:92", "'ankle_l' must be in [-0.8, 0.8] rad"},
        {"delay_s: 0.02", "delay_s: 1e300", "9:45", "'delay_s' must be in [0, 0.06] s"},
        {"delay_s: 0.02", "delay_s: -0.001", "9:45", "'delay_s' must be in [0, 0.06] s"},
        /* a NUL byte would cut a key or a value short */
        {"KF: 1.2", "\"KF\\0x\": 1.2", "9:51", "contains NUL"},
        {"\"11100\"", "\"11100\\0\"", "9:14", "contains NUL"},
        /* a feed-forward reflex: the whole pattern, in range, within one cycle, no feedback */
        {"KF: 1.2", "ff_start: 0.1, ff_rise: 0.2, ff_fall: 0.3", "9:5", "needs ff_start, ff_rise"},
        {"KF: 1.2", "ff_start: 0.1, ff_rise: 0.2, ff_fall: 0.3, ff_peak: 0.4, KL: 1", "9:5",
         "no source, trunk or feedback gain"},
        {"delay_s: 0.02, KF: 1.2",
         "delay_s: 0, ff_start: 0.1, ff_rise: 0.6, ff_fall: 0.5, ff_peak: 0.4", "9:5",
         "ff_rise + ff_fall is above one cycle"},
        {"KF: 1.2", "ff_start: 0.1, ff_rise: 0.2, ff_fall: 0.3, ff_peak: 0.4", "9:5",
         "delay_s 0"}, /* it reads the phase now: a delay would be ignored */
        {"KF: 1.2", "ff_start: 1, ff_rise: 0.2, ff_fall: 0.3, ff_peak: 0.4", "9:61",
         "'ff_start' must be in [0, 0.999] cycles"},
        {"KF: 1.2", "ff_start: 0.1, ff_rise: 0.2, ff_fall: 0.3, ff_peak: 2", "9:103",
         "'ff_peak' must be in [-1, 1]"},
        /* reader errors at their real place, not at 1:1 */
        {"target: sol", "target: s\xc2\x80ol", "9:32", "invalid text: control characters"},
        {"target: sol", "target: s\xffol", "9:32", "invalid text: invalid leading UTF-8 octet"},
    };
    int failures = 0;
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char text[2048];
        const char *at = strstr(good, cases[i].edit_from);
        assert_non_null(at);
        snprintf(text, sizeof text, "%.*s%s%s", (int)(at - good), good, cases[i].edit_to,
                 at + strlen(cases[i].edit_from));
        char tmp[] = "/tmp/wp_bad_XXXXXX";
        close(mkstemp(tmp));
        write_file(tmp, text);
        walker_params_set w;
        memset(&w, 0x5A, sizeof w);
        const walker_params_set before = w;
        char err[400] = "";
        const int rc = walker_params_load(tmp, &w, err, sizeof err);
        remove(tmp);
        if (rc != -1) {
            print_error("case %zu (%s): accepted\n", i, cases[i].edit_to);
            failures++;
            continue;
        }
        char where[64];
        snprintf(where, sizeof where, "%s:%s: error:", tmp, cases[i].where);
        if (!strstr(err, where) || !strstr(err, cases[i].msg)) {
            print_error("case %zu: got '%s', expected '%s' and '%s'\n", i, err, where,
                        cases[i].msg);
            failures++;
        }
        assert_memory_equal(&w, &before, sizeof w); /* untouched */
    }
    assert_int_equal(failures, 0);
    /* the good text loads */
    char tmp[] = "/tmp/wp_good_XXXXXX";
    close(mkstemp(tmp));
    write_file(tmp, good);
    walker_params_set w;
    char err[400];
    if (walker_params_load(tmp, &w, err, sizeof err) != 0)
        fail_msg("%s", err);
    remove(tmp);
    assert_int_equal(w.n, 1);
    assert_int_equal(w.r[0].states, 0x7);
    char missing[400];
    assert_int_equal(walker_params_load("/nonexistent/w.yaml", &w, missing, sizeof missing), -1);
    assert_non_null(strstr(missing, "/nonexistent/w.yaml: error: cannot open"));
    /* a directory or a FIFO is named, and does not block */
    char dir[] = "/tmp/wp_dir_XXXXXX";
    assert_non_null(mkdtemp(dir));
    assert_int_equal(walker_params_load(dir, &w, err, sizeof err), -1);
    assert_non_null(strstr(err, ": error: is a directory"));
    char fifo[64];
    snprintf(fifo, sizeof fifo, "%s/w.yaml", dir);
    assert_int_equal(mkfifo(fifo, 0600), 0);
    assert_int_equal(walker_params_load(fifo, &w, err, sizeof err), -1);
    assert_non_null(strstr(err, ": error: is not a regular file (a FIFO)"));
    unlink(fifo);
    rmdir(dir);
}

/* Every shipped set loads and is inside the ranges; one outside them is
 * neither saved nor run. */
static void test_every_shipped_set_is_in_range(void **state)
{
    (void)state;
    glob_t g;
    assert_int_equal(glob("sim_plant/walker/params/*.yaml", 0, NULL, &g), 0);
    assert_true(g.gl_pathc >= 9);
    int bad = 0;
    for (size_t i = 0; i < g.gl_pathc; i++) {
        walker_params_set w;
        char err[400];
        const int loaded = walker_params_load(g.gl_pathv[i], &w, err, sizeof err) == 0;
        if (!loaded || walker_params_check(&w, err, sizeof err) != 0) {
            print_error("%s: %s\n", g.gl_pathv[i], err);
            bad++;
        }
    }
    globfree(&g);
    assert_int_equal(bad, 0);
    walker_params_set w;
    char err[400];
    assert_int_equal(walker_params_load(shipped[1], &w, err, sizeof err), 0);
    w.r[2].gain[WALKER_PARAMS_KF] = 1e300;
    assert_int_equal(walker_params_check(&w, err, sizeof err), -1);
    assert_non_null(strstr(err, "reflex 3: KF 1e+300 is outside [-10, 10]"));
    char tmp[] = "/tmp/wp_out_XXXXXX";
    close(mkstemp(tmp));
    assert_int_equal(walker_params_save(tmp, &w, NULL, err, sizeof err), -1);
    remove(tmp);
    assert_int_equal(walker_params_load(shipped[1], &w, err, sizeof err), 0);
    w.sp.liftoff_threshold = -1e300;
    assert_int_equal(walker_params_check(&w, err, sizeof err), -1);
    assert_non_null(strstr(err, "liftoff_threshold"));
}

/* The patient of sets a and b, 3 s without a prosthesis torque: the same
 * pose and excitations bit for bit. */
static void assert_same_walk(const walker_params_set *a, const walker_params_set *b)
{
    patient_params pa, pb;
    patient_state sa, sb;
    patient_params_from(&pa, a, 0.001);
    patient_params_from(&pb, b, 0.001);
    patient_init(&sa, &pa);
    patient_init(&sb, &pb);
    for (int k = 0; k < 3000; k++) {
        patient_control(&sa, &pa);
        patient_control(&sb, &pb);
        for (int h = 0; h < 2; h++) {
            patient_substep(&sa, &pa, 0.0, 0.0005);
            patient_substep(&sb, &pb, 0.0, 0.0005);
        }
    }
    assert_memory_equal(sa.w.q, sb.w.q, sizeof sa.w.q);
    assert_memory_equal(sa.u, sb.u, sizeof sa.u);
}

/* op on a copy of a filled up to WALKER_PARAMS_MAX_REFLEXES with a's own
 * reflexes: refused, the set untouched. */
static void assert_full_set_refused(const walker_params_set *a, const walker_model *wk,
                                    int (*op)(walker_params_set *, const walker_model *, char *,
                                              size_t))
{
    walker_params_set full = *a;
    for (full.n = a->n; full.n < WALKER_PARAMS_MAX_REFLEXES; full.n++)
        full.r[full.n] = a->r[full.n % a->n];
    const walker_params_set before = full;
    char err[400];
    assert_int_equal(op(&full, wk, err, sizeof err), -1);
    assert_non_null(strstr(err, "more than"));
    assert_memory_equal(&full, &before, sizeof full);
}

/* Per-leg reflexes: every shared reflex becomes an intact copy in place and
 * a residual copy at the end (none for a muscle the residual leg lacks);
 * the patient walks bit for bit as before; a split set saves and loads. */
static void test_split_legs_keeps_the_walker(void **state)
{
    (void)state;
    walker_params_set a, b;
    char err[400];
    assert_int_equal(walker_params_load(shipped[1], &a, err, sizeof err), 0);
    walker_model wk;
    walker_default_model(&wk);
    b = a;
    assert_int_equal(walker_params_split_legs(&b, &wk, err, sizeof err), 0);
    int residual = 0;
    for (int i = 0; i < a.n; i++) {
        assert_int_equal(a.r[i].leg, WALKER_PARAMS_LEG_BOTH);
        assert_int_equal(b.r[i].leg, WALKER_PARAMS_LEG_INTACT);
        assert_int_equal(b.r[i].target, a.r[i].target);
        assert_memory_equal(b.r[i].gain, a.r[i].gain, sizeof a.r[i].gain);
        residual += a.r[i].target < 4 && a.r[i].source < 4; /* hams gmax ilps vas */
    }
    assert_int_equal(b.n, a.n + residual);
    for (int i = a.n; i < b.n; i++)
        assert_int_equal(b.r[i].leg, WALKER_PARAMS_LEG_RESIDUAL);
    walker_params_set again = b; /* nothing shared is left to split */
    assert_int_equal(walker_params_split_legs(&again, &wk, err, sizeof err), 0);
    assert_int_equal(again.n, b.n);
    assert_same_walk(&a, &b);

    char tmp[] = "/tmp/wp_split_XXXXXX";
    close(mkstemp(tmp));
    assert_int_equal(walker_params_save(tmp, &b, NULL, err, sizeof err), 0);
    walker_params_set c;
    assert_int_equal(walker_params_load(tmp, &c, err, sizeof err), 0);
    remove(tmp);
    assert_int_equal(c.n, b.n);
    assert_int_equal(c.r[b.n - 1].leg, WALKER_PARAMS_LEG_RESIDUAL);

    assert_full_set_refused(&a, &wk, walker_params_split_legs); /* too many to split */
}

/* A feed-forward reflex loads, saves and loads back the same, becomes a
 * REFLEX_FEEDFORWARD arc with its pattern, and its numbers join the vector. */
static void test_feedforward_reflexes(void **state)
{
    (void)state;
    const char *text = "state: {stance_load_threshold: 0.1, swing_load_threshold: 0.1, "
                       "late_stance_threshold: 0, liftoff_threshold: -1, landing_threshold: 0}\n"
                       "init_offsets_rad: {tilt: 0, hip_r: 0, knee_r: 0, ankle_r: 0, hip_l: 0, "
                       "knee_l: 0, ankle_l: 0}\n"
                       "reflexes:\n"
                       "  - {states: \"11111\", target: vas, leg: residual, delay_s: 0, C0: 0.05,"
                       " ff_start: 0.9, ff_rise: 0.15, ff_fall: 0.2, ff_peak: 0.3}\n";
    char tmp[] = "/tmp/wp_ff_XXXXXX";
    close(mkstemp(tmp));
    write_file(tmp, text);
    walker_params_set a, b;
    char err[400];
    assert_int_equal(walker_params_load(tmp, &a, err, sizeof err), 0);
    assert_int_equal(a.n, 1);
    assert_int_equal(a.r[0].present & WALKER_PARAMS_FF_BITS, WALKER_PARAMS_FF_BITS);
    assert_int_equal(walker_params_save(tmp, &a, NULL, err, sizeof err), 0);
    assert_int_equal(walker_params_load(tmp, &b, err, sizeof err), 0);
    remove(tmp);
    assert_memory_equal(&a.r[0], &b.r[0], sizeof a.r[0]);
    walker_model wk;
    walker_default_model(&wk);
    reflex_params rx;
    walker_params_build(&a, &wk, 0.001, &rx);
    assert_int_equal(rx.n, 1); /* the residual leg only */
    assert_int_equal(rx.r[0].kind, REFLEX_FEEDFORWARD);
    assert_int_equal(rx.r[0].leg, 0);
    assert_near(rx.r[0].ff.start, 0.9, 1e-7);
    assert_near(rx.r[0].ff.peak, 0.3, 1e-7);
    assert_near(rx.r[0].C0, 0.05, 0);
    double x[WALKER_PARAMS_MAX_VECTOR];
    char names[WALKER_PARAMS_MAX_VECTOR][40];
    const int n = walker_params_vector(&a, x, names);
    assert_int_equal(n, 5 - 1 + 7 + 5); /* thresholds but liftoff, offsets, C0 and the pattern */
    assert_near(x[n - 1], 0.3, 0);
    const double starts[][2] = {{1.25, 0.25}, {-0.1, 0.9}, {0.9995, 0.0}}; /* a phase wraps */
    for (int i = 0; i < 3; i++) {
        x[n - 4] = starts[i][0];
        walker_params_from_vector(&a, x);
        assert_near(a.r[0].gain[WALKER_PARAMS_FF_START], starts[i][1], 1e-12);
        assert_int_equal(walker_params_check(&a, err, sizeof err), 0);
    }
    x[n - 3] = 0.9; /* rise 0.15 -> 0.9: with fall 0.2 past one cycle, both shortened */
    walker_params_from_vector(&a, x);
    assert_int_equal(walker_params_check(&a, err, sizeof err), 0);
    const double *g = a.r[0].gain;
    assert_true(g[WALKER_PARAMS_FF_RISE] + g[WALKER_PARAMS_FF_FALL] <= 1.0);
    assert_near(g[WALKER_PARAMS_FF_RISE] / g[WALKER_PARAMS_FF_FALL], 0.9 / 0.2, 1e-9);
    x[n - 3] = -0.5, x[n - 2] = 1.5, x[n - 1] = 3; /* each past its range: clamped */
    walker_params_from_vector(&a, x);
    assert_int_equal(walker_params_check(&a, err, sizeof err), 0);
    assert_near(g[WALKER_PARAMS_FF_RISE], 0, 0);
    assert_near(g[WALKER_PARAMS_FF_FALL], 1, 0);
    assert_near(g[WALKER_PARAMS_FF_PEAK], 1, 0);
    a.r[0].gain[WALKER_PARAMS_FF_RISE] = 0.9; /* a file is not made valid: it is refused */
    assert_int_equal(walker_params_check(&a, err, sizeof err), -1);
    assert_non_null(strstr(err, "feed-forward"));
}

/* model: H0918 lets reflexes drive BFSH and RF, and is written back; an
 * H0914 set (no key: every older file) naming them is refused at the reflex. */
static void test_the_h0918_model(void **state)
{
    (void)state;
    const char *body = "state: {stance_load_threshold: 0.1, swing_load_threshold: 0.1, "
                       "late_stance_threshold: 0, liftoff_threshold: -1, landing_threshold: 0}\n"
                       "init_offsets_rad: {tilt: 0, hip_r: 0, knee_r: 0, ankle_r: 0, hip_l: 0, "
                       "knee_l: 0, ankle_l: 0}\n"
                       "reflexes:\n"
                       "  - {states: \"11000\", target: vas, delay_s: 0.02, KF: 1}\n"
                       "  - {states: \"00111\", target: rf, delay_s: 0.015, KL: 0.5, L0: 1.2}\n";
    char text[2048], tmp[] = "/tmp/wp_h18_XXXXXX", err[400];
    close(mkstemp(tmp));
    walker_params_set w, back;
    snprintf(text, sizeof text, "model: H0918\n%s", body);
    write_file(tmp, text);
    assert_int_equal(walker_params_load(tmp, &w, err, sizeof err), 0);
    assert_int_equal(w.muscle_set, WALKER_H0918);
    walker_model wk;
    walker_model_init(&wk, w.muscle_set);
    reflex_params rx;
    walker_params_build(&w, &wk, 0.001, &rx);
    assert_int_equal(rx.n, 4); /* both reflexes on both legs */
    assert_int_equal(rx.n_muscles, 15);
    assert_string_equal(wk.muscle[rx.r[2].target].name, "rf");
    assert_int_equal(walker_params_save(tmp, &w, NULL, err, sizeof err), 0);
    assert_int_equal(walker_params_load(tmp, &back, err, sizeof err), 0);
    assert_int_equal(back.muscle_set, WALKER_H0918);
    w.muscle_set = WALKER_H0914; /* the same reflexes on H0914 */
    assert_int_equal(walker_params_check(&w, err, sizeof err), -1);
    assert_non_null(strstr(err, "reflex 2"));
    write_file(tmp, body);
    assert_int_equal(walker_params_load(tmp, &w, err, sizeof err), -1);
    assert_non_null(strstr(err, ":5:31: error: muscle 'rf' is not in H0914 (add model: H0918)"));
    const char *by_source =
        "state: {stance_load_threshold: 0.1, swing_load_threshold: 0.1, "
        "late_stance_threshold: 0, liftoff_threshold: -1, "
        "landing_threshold: 0}\n"
        "init_offsets_rad: {tilt: 0, hip_r: 0, knee_r: 0, ankle_r: 0, "
        "hip_l: 0, knee_l: 0, ankle_l: 0}\n"
        "reflexes:\n"
        "  - {states: \"11000\", target: vas, source: bfsh, delay_s: 0.02, KF: 1}\n";
    write_file(tmp, by_source); /* named as a source: the place is the source's */
    assert_int_equal(walker_params_load(tmp, &w, err, sizeof err), -1);
    assert_non_null(strstr(err, ":4:44: error: muscle 'bfsh' is not in H0914"));
    assert_int_equal(walker_params_load(shipped[1], &w, err, sizeof err), 0);
    w.muscle_set = WALKER_MUSCLE_SETS; /* no such set */
    assert_int_equal(walker_params_check(&w, err, sizeof err), -1);
    assert_non_null(strstr(err, "neither H0914 nor H0918"));
    snprintf(text, sizeof text, "model: H0920\n%s", body);
    write_file(tmp, text);
    assert_int_equal(walker_params_load(tmp, &w, err, sizeof err), -1);
    assert_non_null(strstr(err, ":1:8: error: 'model' must be H0914 or H0918"));
    remove(tmp);
}

/* Feed-forward excitations added for a search: one per muscle of the set's
 * model, peak 0 (the patient walks bit for bit as before), none twice; their
 * numbers are the pattern's in the vector; an H0918 set gets BFSH's and RF's
 * too and still splits per leg; a full set is refused, untouched. */
static void test_add_feedforward(void **state)
{
    (void)state;
    walker_params_set a, b;
    char err[400];
    assert_int_equal(walker_params_load(shipped[1], &a, err, sizeof err), 0);
    walker_model wk;
    walker_default_model(&wk);
    b = a;
    assert_int_equal(walker_params_add_feedforward(&b, &wk, err, sizeof err), 7);
    assert_int_equal(b.n, a.n + 7);
    unsigned targets = 0;
    for (int i = a.n; i < b.n; i++) {
        assert_int_equal(b.r[i].present, WALKER_PARAMS_FF_BITS);
        assert_int_equal(b.r[i].leg, WALKER_PARAMS_LEG_BOTH);
        assert_int_equal(b.r[i].states, 0x1F);
        assert_near(b.r[i].gain[WALKER_PARAMS_FF_PEAK], 0, 0);
        targets |= 1u << b.r[i].target;
    }
    assert_int_equal(targets, 0x7F); /* hams gmax ilps vas gas sol ta */
    assert_int_equal(walker_params_check(&b, err, sizeof err), 0);
    walker_params_set again = b;
    assert_int_equal(walker_params_add_feedforward(&again, &wk, err, sizeof err), 0);
    assert_int_equal(again.n, b.n);
    assert_same_walk(&a, &b);

    double x[WALKER_PARAMS_MAX_VECTOR];
    int gain[WALKER_PARAMS_MAX_VECTOR];
    static char names[WALKER_PARAMS_MAX_VECTOR][40];
    static const char *const gain_name[WALKER_PARAMS_GAINS] = {
        ".C0", ".KF",       ".KL",       ".L0",      ".KV",      ".KP",
        ".P0", ".knee_max", ".ff_start", ".ff_rise", ".ff_fall", ".ff_peak"};
    const int n = walker_params_vector(&b, x, names);
    assert_int_equal(walker_params_vector_gains(&b, gain), n);
    for (int i = 0; i < n; i++) { /* each number's gain is the one its name says */
        if (names[i][0] != 'r' || !strchr(names[i], '.')) {
            assert_int_equal(gain[i], -1);
            continue;
        }
        assert_true(gain[i] >= 0 && gain[i] < WALKER_PARAMS_GAINS);
        const char *tail = names[i] + strlen(names[i]) - strlen(gain_name[gain[i]]);
        assert_string_equal(tail, gain_name[gain[i]]);
    }
    assert_int_equal(gain[10], -1); /* the last offset */
    for (int i = 0; i < 4; i++)
        assert_int_equal(gain[n - 4 + i], WALKER_PARAMS_FF_START + i);
    const int n_a = walker_params_vector(&a, x, NULL);
    assert_int_equal(walker_params_vector_gains(&a, gain), n_a);
    assert_int_equal(n, n_a + 7 * 4);

    walker_params_set h;
    assert_int_equal(
        walker_params_load("sim_plant/walker/params/walker_pow_h0918.yaml", &h, err, sizeof err),
        0);
    walker_model wk18;
    walker_model_init(&wk18, h.muscle_set);
    const int h_shared = h.n;
    assert_int_equal(walker_params_add_feedforward(&h, &wk18, err, sizeof err), 9);
    if (walker_params_split_legs(&h, &wk18, err, sizeof err) != 0 ||
        walker_params_check(&h, err, sizeof err) != 0)
        fail_msg("H0918 with feed-forward, split: %s", err);
    assert_int_equal(h_shared, 20); /* split 36, and 51 with the 9 + 6 feed-forward copies, */
    assert_int_equal(h.n, 51);      /* what WALKER_PARAMS_MAX_REFLEXES is sized for */
    walker_params_set h0914 = a;    /* H0918's model for an H0914 set: H0914's kinds only */
    assert_int_equal(walker_params_add_feedforward(&h0914, &wk18, err, sizeof err), 7);
    assert_int_equal(walker_params_check(&h0914, err, sizeof err), 0);

    assert_full_set_refused(&a, &wk, walker_params_add_feedforward);
}

/* A search's steps: in proportion for reflex gains, thresholds and offsets,
 * absolute for feed-forward timing and peaks (which start at 0). */
static void test_vector_steps(void **state)
{
    (void)state;
    walker_params_set w;
    char err[400];
    assert_int_equal(walker_params_load(shipped[1], &w, err, sizeof err), 0);
    walker_model wk;
    walker_default_model(&wk);
    assert_int_equal(walker_params_add_feedforward(&w, &wk, err, sizeof err), 7);
    w.r[w.n - 1].gain[WALKER_PARAMS_FF_PEAK] = 0.4;
    double x[WALKER_PARAMS_MAX_VECTOR], step[WALKER_PARAMS_MAX_VECTOR];
    int gain[WALKER_PARAMS_MAX_VECTOR];
    const int n = walker_params_vector(&w, x, NULL);
    walker_params_vector_gains(&w, gain);
    const walker_params_steps st = {.fraction = 0.05, .ff_timing_cycles = 0.03, .ff_peak = 0.07};
    assert_int_equal(walker_params_vector_steps(&w, &st, step), n);
    int n_ff = 0;
    for (int i = 0; i < n; i++) {
        const bool ff = gain[i] >= WALKER_PARAMS_FF_START && gain[i] <= WALKER_PARAMS_FF_PEAK;
        const double want = gain[i] == WALKER_PARAMS_FF_PEAK ? 0.07
                            : ff                             ? 0.03
                                                             : 0.05 * fabs(x[i]) + 0.01;
        assert_near(step[i], want, 0);
        n_ff += ff;
    }
    assert_int_equal(n_ff, 7 * 4);
    assert_near(step[n - 1], 0.07, 0); /* a peak of 0.4 still moves by its own step */
}

/* Every shipped set, H0918's included, can be split per leg (the refits
 * start from them) and stays valid. */
static void test_every_shipped_set_splits(void **state)
{
    (void)state;
    glob_t g;
    assert_int_equal(glob("sim_plant/walker/params/*.yaml", 0, NULL, &g), 0);
    int h0918 = 0;
    for (size_t i = 0; i < g.gl_pathc; i++) {
        walker_params_set w;
        char err[400];
        if (walker_params_load(g.gl_pathv[i], &w, err, sizeof err) != 0)
            continue; /* walker.yaml's own test covers the loading */
        walker_model wk;
        walker_model_init(&wk, w.muscle_set);
        h0918 += w.muscle_set == WALKER_H0918;
        if (walker_params_split_legs(&w, &wk, err, sizeof err) != 0 ||
            walker_params_check(&w, err, sizeof err) != 0)
            fail_msg("%s: %s", g.gl_pathv[i], err);
    }
    globfree(&g);
    assert_true(h0918 >= 2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_shipped_files_load_and_round_trip),
        cmocka_unit_test(test_vector_round_trip_and_names),
        cmocka_unit_test(test_build_leaves_out_missing_residual_muscles),
        cmocka_unit_test(test_bad_files_name_the_place),
        cmocka_unit_test(test_every_shipped_set_is_in_range),
        cmocka_unit_test(test_split_legs_keeps_the_walker),
        cmocka_unit_test(test_feedforward_reflexes),
        cmocka_unit_test(test_add_feedforward),
        cmocka_unit_test(test_vector_steps),
        cmocka_unit_test(test_the_h0918_model),
        cmocka_unit_test(test_every_shipped_set_splits),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
