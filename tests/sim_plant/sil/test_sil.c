/* SPDX-License-Identifier: Apache-2.0 */
/* Closed loop: the firmware over the loopback bus, the drive emulator and the
 * gait bench. Walking, speed changes, a stop, determinism, and every fault
 * kind with its documented reaction and latency bound at 1 kHz. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "control/guard.h"
#include "control/safety.h"
#include "firmware/fw.h"
#include "firmware/host/profile_yaml.h"
#include "sim_plant/sil/sil.h"
#include "tests/test_util.h"

#define LIMIT_NM 140.0 /* the shipped powered profiles' peak_torque_nm */

/* Each fault: the spec, the fault bit that must latch (0: tolerated), and the
 * bound on the time from injection to the safe output. */
typedef struct {
    const char *spec;
    uint32_t must_latch;
    double bound_ms;
} fault_case;

static sil_result run(sil_options *o)
{
    sil_result r;
    char err[600];
    if (sil_run(o, &r, err, sizeof err) != 0)
        fail_msg("sil_run: %s", err);
    assert_false(r.nonfinite_torque);
    assert_true(r.max_abs_torque_nm <= LIMIT_NM + 1e-3);
    return r;
}

static void test_pow_walks_with_positive_work(void **state)
{
    (void)state;
    sil_options o;
    sil_default_options(&o);
    o.strides = 20;
    const sil_result r = run(&o);
    assert_int_equal(r.strides, 20);
    assert_int_equal(r.faults, 0);
    assert_true(r.net_work_j_per_stride > 0.0);
    assert_true(r.walking_fraction > 0.95);
    assert_near(r.stride_time_s, 1.1, 0.01);
    /* peak torque within 10 % of the profile's own peak */
    assert_near(r.peak_torque_nm, r.profile_peak_nm, 0.1 * r.profile_peak_nm);
    assert_true(r.torque_tracking_rmse_nm < 10.0);
    assert_string_equal(r.final_mode, "ACTIVE");
}

static void test_cia402_drive_walks_too(void **state)
{
    (void)state;
    sil_options o;
    sil_default_options(&o);
    o.driver = "cia402";
    o.strides = 10;
    const sil_result r = run(&o);
    assert_int_equal(r.faults, 0);
    assert_true(r.net_work_j_per_stride > 0.0);
    assert_near(r.peak_torque_nm, r.profile_peak_nm, 0.1 * r.profile_peak_nm);
}

static void test_cia402_faults(void **state)
{
    (void)state;
    static const fault_case c4cases[] = {
        {"driver-error@8", SAFE_F_DRIVER, 3.0},
        {"driver-overtemp@8", SAFE_F_DRIVER, 3.0}, /* the drive faults itself */
        {"driver-silent@8", SAFE_F_STALE_DRIVER, 5.0},
    };
    for (size_t i = 0; i < sizeof c4cases / sizeof c4cases[0]; i++) {
        sil_options o;
        sil_default_options(&o);
        o.driver = "cia402";
        o.duration_s = 9;
        char err[200];
        assert_true(sil_parse_fault(&o, c4cases[i].spec, err, sizeof err));
        const sil_result r = run(&o);
        if (!(r.faults & c4cases[i].must_latch) || r.time_to_safe_ms[0] < 0 ||
            r.time_to_safe_ms[0] > c4cases[i].bound_ms)
            fail_msg("cia402 %s: mask 0x%x, safe after %.1f ms", c4cases[i].spec, r.faults,
                     r.time_to_safe_ms[0]);
    }
    sil_options o;
    sil_default_options(&o);
    o.driver = "cia402";
    o.duration_s = 9;
    char err[200];
    assert_true(sil_parse_fault(&o, "angle-spike@8", err, sizeof err));
    const sil_result r = run(&o);
    assert_int_equal(r.faults, 0);
    assert_true(r.glitches >= 1);
}

static void test_pass_has_negative_work(void **state)
{
    (void)state;
    sil_options o;
    sil_default_options(&o);
    o.profile_path = "profiles/pass.yaml";
    o.strides = 15;
    const sil_result r = run(&o);
    assert_int_equal(r.faults, 0);
    assert_true(r.net_work_j_per_stride < 0.0);
}

static void test_speed_changes_30_percent(void **state)
{
    (void)state;
    sil_options o;
    sil_default_options(&o);
    o.duration_s = 40;
    /* +-30 % stride time, each change ramped over 2 s */
    o.duration_s = 45;
    o.speed_t_s[0] = 10.0, o.speed_stride_s[0] = 1.1 / 1.3;
    o.speed_t_s[1] = 20.0, o.speed_stride_s[1] = 1.1;
    o.speed_t_s[2] = 30.0, o.speed_stride_s[2] = 1.1 * 1.3;
    o.n_speeds = 3;
    const sil_result r = run(&o);
    assert_int_equal(r.faults, 0);
    assert_true(r.walking_fraction > 0.85);
    assert_true(r.net_work_j_per_stride > 0.0);
}

static void test_stop_goes_to_standing(void **state)
{
    (void)state;
    sil_options o;
    sil_default_options(&o);
    o.duration_s = 16;
    o.stop_at_s = 10.0;
    const sil_result r = run(&o);
    assert_int_equal(r.faults, 0);
    /* walking until the stop, standing for the last ~5 s */
    assert_true(r.walking_fraction > 0.3 && r.walking_fraction < 0.8);
    assert_string_equal(r.final_mode, "ACTIVE");
}

static char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    fseek(f, 0, SEEK_END);
    *len = (size_t)ftell(f);
    fseek(f, 0, SEEK_SET);
    char *buf = malloc(*len + 1);
    assert_int_equal(fread(buf, 1, *len, f), *len);
    fclose(f);
    return buf;
}

/* A profile given in memory runs like its file, and one that fails
 * prof_validate is refused before the run with the rule it breaks. */
static void test_a_profile_in_memory(void **state)
{
    (void)state;
    fw_config cfg;
    fw_default_config(&cfg, 1000.0f);
    prof_profile p;
    prof_yaml_error ye;
    assert_int_equal(
        prof_yaml_load_file("profiles/pow.yaml", cfg.ctl.safety.hw_torque_max_nm, &p, &ye), 0);
    sil_options o;
    sil_default_options(&o);
    o.duration_s = 4;
    o.profile_path = "profiles/pow.yaml";
    const sil_result from_file = run(&o);
    o.profile = &p;
    o.profile_path = "no such file";
    const sil_result in_memory = run(&o);
    assert_int_equal(in_memory.ticks, from_file.ticks);
    assert_true(in_memory.peak_torque_nm == from_file.peak_torque_nm);
    assert_true(in_memory.net_work_j_per_stride == from_file.net_work_j_per_stride);
    p.patterns[3].rise = 0.8f;
    p.patterns[3].fall = 0.4f; /* rise + fall > 1 */
    sil_result r;
    char err[600];
    assert_int_equal(sil_run(&o, &r, err, sizeof err), -1);
    assert_non_null(strstr(err, "the profile given in memory"));
    assert_non_null(strstr(err, "(at 3)"));
}

static void test_same_seed_same_bytes(void **state)
{
    (void)state;
    char d1[] = "/tmp/ankle-sil-a-XXXXXX", d2[] = "/tmp/ankle-sil-b-XXXXXX";
    assert_non_null(mkdtemp(d1));
    assert_non_null(mkdtemp(d2));
    for (int i = 0; i < 2; i++) {
        sil_options o;
        sil_default_options(&o);
        o.duration_s = 6;
        o.seed = 77;
        o.out_dir = i ? d2 : d1;
        char err[200];
        assert_true(sil_parse_fault(&o, "can-drop=0.02", err, sizeof err));
        run(&o);
    }
    const char *files[] = {"log.csv", "can.log", "report.svg"};
    for (size_t k = 0; k < 3; k++) {
        char p1[300], p2[300];
        snprintf(p1, sizeof p1, "%s/%s", d1, files[k]);
        snprintf(p2, sizeof p2, "%s/%s", d2, files[k]);
        size_t n1, n2;
        char *a = slurp(p1, &n1), *b = slurp(p2, &n2);
        assert_true(n1 > 1000);
        assert_int_equal(n1, n2);
        assert_memory_equal(a, b, n1);
        free(a);
        free(b);
        unlink(p1);
        unlink(p2);
    }
    rmdir(d1);
    rmdir(d2);
}

static const fault_case cases[] = {
    {"angle-nan@8", SAFE_F_NONFINITE, 3.0},
    {"driver-error@8", SAFE_F_DRIVER, 3.0},
    {"driver-overtemp@8", SAFE_F_OVERTEMP, 3.0},
    {"profile-corrupt@8", SAFE_F_PROFILE, GUARD_SLICES + 3.0},
    {"driver-silent@8", SAFE_F_STALE_DRIVER, 5.0},
    {"busoff@8+0.05", SAFE_F_COMMS, 5.0},
    {"load-stuck@8", SAFE_F_LOAD_STUCK, 2100.0},
};

static void test_faults_reach_the_safe_state_in_time(void **state)
{
    (void)state;
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        sil_options o;
        sil_default_options(&o);
        o.duration_s = 11;
        char err[200];
        assert_true(sil_parse_fault(&o, cases[i].spec, err, sizeof err));
        const sil_result r = run(&o);
        if (!(r.faults & cases[i].must_latch))
            fail_msg("%s: %s not latched (mask 0x%x)", cases[i].spec,
                     safe_fault_name(cases[i].must_latch), r.faults);
        if (r.time_to_safe_ms[0] < 0 || r.time_to_safe_ms[0] > cases[i].bound_ms)
            fail_msg("%s: safe after %.1f ms, bound %.1f ms", cases[i].spec, r.time_to_safe_ms[0],
                     cases[i].bound_ms);
        assert_near(r.fault_applied_s[0], 8.0, 1e-9);
        assert_string_equal(r.final_mode, "FAULT");
        assert_true(r.max_abs_delivered_nm <= LIMIT_NM + 10.0);
    }
}

static void test_tolerated_faults(void **state)
{
    (void)state;
    char err[200];
    sil_options o;

    sil_default_options(&o);
    o.duration_s = 11;
    assert_true(sil_parse_fault(&o, "angle-spike@8", err, sizeof err));
    sil_result r = run(&o);
    assert_int_equal(r.faults, 0);
    assert_true(r.glitches >= 1);
    assert_true(r.time_to_safe_ms[0] < 0);
    assert_near(r.fault_applied_s[0], 8.0, 1e-9); /* tolerated, and it was applied */

    sil_default_options(&o);
    o.duration_s = 11;
    assert_true(sil_parse_fault(&o, "can-delay=3", err, sizeof err));
    r = run(&o);
    assert_int_equal(r.faults, 0);

    /* random drops: counted; the only possible reaction is a stale-driver fault */
    sil_default_options(&o);
    o.duration_s = 11;
    assert_true(sil_parse_fault(&o, "can-drop=0.01", err, sizeof err));
    r = run(&o);
    assert_true(r.frames_dropped > 100);
    assert_true(r.fault_applied_s[0] > 0); /* at the first dropped frame */
    assert_int_equal(r.faults & ~(uint32_t)(SAFE_F_STALE_DRIVER | SAFE_F_STALE_LOAD), 0);
}

/* A fault that takes effect while the firmware is already damping (before
 * ACTIVE, or after an earlier fault) gets no "safe after" credit. */
static void test_no_credit_when_already_safe(void **state)
{
    (void)state;
    char err[200];
    sil_options o;
    sil_default_options(&o);
    o.plant = "bench";
    o.duration_s = 3;
    assert_true(sil_parse_fault(&o, "driver-silent@0.005", err, sizeof err));
    assert_true(sil_parse_fault(&o, "angle-nan@1", err, sizeof err));
    sil_result r = run(&o);
    assert_true(r.fault_applied_s[0] >= 0 && r.already_safe[0] && r.time_to_safe_ms[0] < 0);
    assert_true(r.fault_applied_s[1] >= 0 && r.already_safe[1] && r.time_to_safe_ms[1] < 0);

    sil_default_options(&o);
    o.plant = "bench";
    o.duration_s = 3;
    assert_true(sil_parse_fault(&o, "driver-silent@0.3", err, sizeof err));
    r = run(&o);
    assert_false(r.already_safe[0]);
    assert_true(r.time_to_safe_ms[0] >= 0 && r.time_to_safe_ms[0] <= 3.0 + 1e-9);
}

/* A drive that never answers (every frame lost) ends bring-up in a named
 * fault after the calibration timeout, never in CALIBRATE for ever. */
static void test_silent_bus_ends_in_bringup_fault(void **state)
{
    (void)state;
    char err[200];
    sil_options o;
    sil_default_options(&o);
    o.plant = "bench";
    o.duration_s = 4;
    assert_true(sil_parse_fault(&o, "can-drop=1", err, sizeof err));
    const sil_result r = run(&o);
    assert_string_equal(r.final_mode, "FAULT");
    assert_int_equal(r.fw_faults, FW_FAULT_BRINGUP);
}

static void test_profile_swap_at_heel_strike_and_corrupt_file_refused(void **state)
{
    (void)state;
    char err[200];
    sil_options o;
    sil_default_options(&o);
    o.duration_s = 11;
    assert_true(sil_parse_fault(&o, "profile-swap@8=profiles/irjl.yaml", err, sizeof err));
    sil_result r = run(&o);
    assert_int_equal(r.faults, 0);
    assert_int_equal(r.profile_swaps, 1);

    /* a half-written file: irjl.yaml cut inside its last number, which
     * parses as a profile with other limits; refused by its checksum */
    char path[] = "/tmp/ankle-corrupt-XXXXXX";
    const int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *in = fopen("profiles/irjl.yaml", "rb");
    assert_non_null(in);
    char text[8192];
    const size_t n = fread(text, 1, sizeof text, in);
    fclose(in);
    const size_t cut = n - PROF_YAML_TRAILER_LEN - 2; /* "angle_max_deg: 3" */
    assert_int_equal(write(fd, text, cut), (ssize_t)cut);
    close(fd);
    sil_default_options(&o);
    o.duration_s = 11;
    char spec[300];
    snprintf(spec, sizeof spec, "profile-swap@8=%s", path);
    assert_true(sil_parse_fault(&o, spec, err, sizeof err));
    r = run(&o);
    unlink(path);
    assert_int_equal(r.faults, 0); /* refused at load; the walking profile stays */
    assert_int_equal(r.profile_swaps, 0);
    assert_int_equal(r.profile_rejects, 1);
    assert_string_equal(r.final_mode, "ACTIVE");
}

static void test_fault_spec_parsing(void **state)
{
    (void)state;
    sil_options o;
    sil_default_options(&o);
    char err[300];
    assert_true(sil_parse_fault(&o, "busoff@1.5+0.2", err, sizeof err));
    assert_near(o.faults[0].t_s, 1.5, 0);
    assert_near(o.faults[0].value, 0.2, 0);
    const char *bad[] = {"can-drop=2",      "busoff@1",       "angle-nan",  "warp@3",
                         "driver-error@-1", "profile-swap@2", "can-delay=x"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++)
        if (sil_parse_fault(&o, bad[i], err, sizeof err))
            fail_msg("accepted '%s'", bad[i]);
}

/* Arguments the microsecond clock cannot hold, or that would inject
 * nothing, are refused naming the argument and its range (they used to
 * overflow and silently skip the fault). */
static void test_fault_arguments_out_of_range_refused(void **state)
{
    (void)state;
    static const struct {
        const char *spec, *range;
    } bad[] = {
        {"busoff@1e300+1", "T in [0, 36000] s"},
        {"busoff@1+1e300", "DUR in [1e-06, 36000] s"},
        {"busoff@1+1e14", "DUR in [1e-06, 36000] s"},
        {"busoff@1+1e-9", "DUR in [1e-06, 36000] s"},
        {"busoff@1+0", "DUR in [1e-06, 36000] s"},
        {"busoff@1+nan", "DUR in [1e-06, 36000] s"},
        {"driver-silent@1e19", "T in [0, 36000] s"},
        {"driver-silent@36000.001", "T in [0, 36000] s"},
        {"angle-nan@nan", "T in [0, 36000] s"},
        {"angle-spike@-inf", "T in [0, 36000] s"},
        {"load-stuck@-0.001", "T in [0, 36000] s"},
        {"can-drop=nan", "P in (0, 1]"},
        {"can-drop=0", "P in (0, 1]"},
        {"can-drop=1.0000001", "P in (0, 1]"},
        {"can-delay=2.5", "CYCLES a whole number in [1, 50]"},
        {"can-delay=0", "CYCLES a whole number in [1, 50]"},
        {"can-delay=51", "CYCLES a whole number in [1, 50]"},
    };
    char err[300];
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        sil_options o;
        sil_default_options(&o);
        if (sil_parse_fault(&o, bad[i].spec, err, sizeof err))
            fail_msg("accepted '%s' as t %g value %g", bad[i].spec, o.faults[0].t_s,
                     o.faults[0].value);
        if (!strstr(err, bad[i].spec) || !strstr(err, bad[i].range))
            fail_msg("'%s': message '%s' lacks the argument or '%s'", bad[i].spec, err,
                     bad[i].range);
    }
    static const char *const edges[] = {"can-drop=1",        "can-delay=50", "driver-silent@36000",
                                        "busoff@0+0.000001", "angle-nan@0",  "busoff@36000+36000"};
    for (size_t i = 0; i < sizeof edges / sizeof edges[0]; i++) {
        sil_options o;
        sil_default_options(&o);
        if (!sil_parse_fault(&o, edges[i], err, sizeof err))
            fail_msg("refused '%s': %s", edges[i], err);
    }
    sil_options o;
    sil_default_options(&o);
    assert_true(sil_parse_fault(&o, "can-drop=0.1", err, sizeof err));
    assert_false(sil_parse_fault(&o, "can-drop=0.2", err, sizeof err)); /* one per run */
}

/* A fault time at or beyond the end of a --duration run is refused before it runs. */
static void test_fault_beyond_the_run_refused(void **state)
{
    (void)state;
    sil_options o;
    sil_default_options(&o);
    o.duration_s = 5;
    char err[300];
    assert_true(sil_parse_fault(&o, "driver-silent@5", err, sizeof err));
    assert_false(sil_check_faults(&o, err, sizeof err));
    assert_non_null(strstr(err, "beyond the run: T in [0, 5) s"));
    sil_result r;
    assert_int_equal(sil_run(&o, &r, err, sizeof err), -1);
    o.faults[0].t_s = 4.999;
    assert_true(sil_check_faults(&o, err, sizeof err));
    o.faults[0].t_s = NAN; /* built without the parser: still refused */
    assert_false(sil_check_faults(&o, err, sizeof err));
}

/* A fault the run never reached, or whose only frame never reached the
 * firmware, is not applied: no verdict, never "tolerated". */
static void test_fault_not_applied_has_no_verdict(void **state)
{
    (void)state;
    char err[300];
    sil_options o;
    sil_default_options(&o);
    o.strides = 1; /* ends after about 4.4 s */
    assert_true(sil_parse_fault(&o, "driver-silent@300", err, sizeof err));
    sil_result r = run(&o);
    assert_true(r.fault_applied_s[0] < 0);
    assert_true(r.time_to_safe_ms[0] < 0);

    for (int c4 = 0; c4 < 2; c4++) {
        sil_default_options(&o);
        o.duration_s = 9;
        o.driver = c4 ? "cia402" : "mit";
        assert_true(sil_parse_fault(&o, "driver-silent@7.9", err, sizeof err));
        assert_true(sil_parse_fault(&o, "angle-spike@8", err, sizeof err));
        r = run(&o);
        assert_near(r.fault_applied_s[0], 7.9, 1e-9);
        if (r.fault_applied_s[1] >= 0) /* the drive is silent: no spiked reply gets out */
            fail_msg("%s: spike applied at %.3f s", o.driver, r.fault_applied_s[1]);

        sil_default_options(&o);
        o.duration_s = 9;
        o.driver = c4 ? "cia402" : "mit";
        assert_true(sil_parse_fault(&o, "busoff@7.99+0.1", err, sizeof err));
        assert_true(sil_parse_fault(&o, "angle-spike@8", err, sizeof err));
        r = run(&o);
        if (!(r.fault_applied_s[1] >= 8.09 - 1e-9)) /* the first frame after the bus-off */
            fail_msg("%s: spike applied at %.4f s, in the bus-off window", o.driver,
                     r.fault_applied_s[1]);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fault_spec_parsing),
        cmocka_unit_test(test_fault_arguments_out_of_range_refused),
        cmocka_unit_test(test_fault_beyond_the_run_refused),
        cmocka_unit_test(test_fault_not_applied_has_no_verdict),
        cmocka_unit_test(test_pow_walks_with_positive_work),
        cmocka_unit_test(test_pass_has_negative_work),
        cmocka_unit_test(test_cia402_drive_walks_too),
        cmocka_unit_test(test_cia402_faults),
        cmocka_unit_test(test_speed_changes_30_percent),
        cmocka_unit_test(test_stop_goes_to_standing),
        cmocka_unit_test(test_same_seed_same_bytes),
        cmocka_unit_test(test_a_profile_in_memory),
        cmocka_unit_test(test_faults_reach_the_safe_state_in_time),
        cmocka_unit_test(test_tolerated_faults),
        cmocka_unit_test(test_silent_bus_ends_in_bringup_fault),
        cmocka_unit_test(test_no_credit_when_already_safe),
        cmocka_unit_test(test_profile_swap_at_heel_strike_and_corrupt_file_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
