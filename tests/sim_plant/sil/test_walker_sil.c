/* SPDX-License-Identifier: Apache-2.0 */
/* The walker in closed loop with the whole firmware and CAN path: it walks
 * with the shipped parameter sets, PASS versus POW goes the study's way,
 * a fall is reported (never a crash or a NaN), and bad parameter files are
 * refused with their place. */
#include <stdio.h>
#include <stdlib.h>
#include <math.h>
#include <string.h>
#include <unistd.h>

#include "sim_plant/sil/sil.h"
#include "sim_plant/walker/walker_params.h"
#include "tests/test_util.h"

static sil_result walk_at(const char *profile, const char *params, double duration_s,
                          double rate_hz)
{
    sil_options o;
    sil_default_options(&o);
    o.rate_hz = rate_hz;
    o.plant = "walker";
    o.profile_path = profile;
    o.walker_params = params;
    o.duration_s = duration_s;
    sil_result r;
    char err[600];
    if (sil_run(&o, &r, err, sizeof err) != 0)
        fail_msg("sil_run: %s", err);
    assert_true(r.walker);
    assert_false(r.nonfinite_torque);
    return r;
}

static sil_result walk(const char *profile, const char *params, double duration_s)
{
    return walk_at(profile, params, duration_s, 1000.0);
}

static void test_pow_walks_10_s(void **state)
{
    (void)state;
    const sil_result r = walk("profiles/pow.yaml", "sim_plant/walker/params/walker_pow.yaml", 10.0);
    const patient_result *p = &r.pt;
    if (p->fell)
        fail_msg("fell at %.2f s", p->t_fell_s);
    assert_true(p->walking_speed_m_s > 1.1 && p->walking_speed_m_s < 1.4);
    assert_true(p->strides_residual >= 4 && p->strides_intact >= 4);
    assert_true(r.heel_strikes >= 6); /* the firmware saw the steps */
    assert_true(r.walking_fraction > 0.9);
    assert_true(isfinite(p->metabolic_cost_j_per_kg_m) && p->metabolic_cost_j_per_kg_m > 1.0);
    /* Uchida 2016: the basal 1.2 W/kg is 1.2 / speed J/(kg m) of it */
    assert_true(p->metabolic_cost_uchida2016_net_j_per_kg_m > 1.0);
    assert_near(p->metabolic_cost_uchida2016_j_per_kg_m -
                    p->metabolic_cost_uchida2016_net_j_per_kg_m,
                1.2 / p->walking_speed_m_s, 1e-9);
    assert_true(p->knee_load_peak_bw_intact > 1.0 && p->knee_load_peak_bw_residual > 1.0);
    assert_true(p->wbam_range_first_half > 0 && p->wbam_range_second_half > 0);
    assert_true(p->kinematics_rmse_deg > 0 && p->grf_rmse_bw > 0);
    assert_int_equal(r.faults, 0);
}

static void test_pass_versus_pow_goes_the_studys_way(void **state)
{
    (void)state;
    const sil_result pow =
        walk("profiles/pow.yaml", "sim_plant/walker/params/walker_pow.yaml", 20.0);
    const sil_result pass =
        walk("profiles/pass.yaml", "sim_plant/walker/params/walker_pass.yaml", 20.0);
    assert_false(pow.pt.fell);
    assert_false(pass.pt.fell);
    printf("POW: metabolic %.3f J/(kg m), intact knee %.2f BW, net work %+.2f J; "
           "PASS: %.3f, %.2f, %+.2f\n",
           pow.pt.metabolic_cost_j_per_kg_m, pow.pt.knee_load_peak_bw_intact,
           pow.net_work_j_per_stride, pass.pt.metabolic_cost_j_per_kg_m,
           pass.pt.knee_load_peak_bw_intact, pass.net_work_j_per_stride);
    assert_true(pow.pt.metabolic_cost_j_per_kg_m < pass.pt.metabolic_cost_j_per_kg_m);
    assert_true(pow.pt.metabolic_cost_uchida2016_j_per_kg_m <
                pass.pt.metabolic_cost_uchida2016_j_per_kg_m);
    assert_true(pow.pt.knee_load_peak_bw_intact < pass.pt.knee_load_peak_bw_intact);
    assert_true(pass.net_work_j_per_stride < 0);
    assert_true(pow.net_work_j_per_stride > 0);
    assert_true(pow.peak_torque_nm > pass.peak_torque_nm);
}

static void test_plant_step_is_independent_of_the_controller_rate(void **state)
{
    (void)state;
    /* the walker sub-steps at <= 0.5 ms whatever the firmware's rate */
    const sil_result base =
        walk("profiles/pow.yaml", "sim_plant/walker/params/walker_pow.yaml", 10.0);
    const double rates[] = {500.0, 2000.0};
    for (int i = 0; i < 2; i++) {
        const sil_result r =
            walk_at("profiles/pow.yaml", "sim_plant/walker/params/walker_pow.yaml", 10.0, rates[i]);
        if (r.pt.fell)
            fail_msg("fell at %.2f s with the firmware at %.0f Hz", r.pt.t_fell_s, rates[i]);
        assert_near(r.pt.walking_speed_m_s, base.pt.walking_speed_m_s,
                    0.03 * base.pt.walking_speed_m_s);
    }
}

static void test_a_fall_is_reported(void **state)
{
    (void)state;
    /* SCONE's starting values were tuned for another engine: this model falls with them */
    const sil_result r = walk("profiles/pow.yaml", "sim_plant/walker/params/walker.yaml", 10.0);
    assert_true(r.pt.fell);
    assert_true(r.pt.t_fell_s > 0.2 && r.pt.t_fell_s < 10.0);
    assert_true(r.sim_s < 10.0); /* the run stops at the fall */
    assert_true(isfinite(r.max_abs_torque_nm) && r.max_abs_torque_nm <= 140.0 + 1e-3);
}

static void all_finite(const patient_result *p)
{
    const double v[] = {p->walking_speed_m_s,
                        p->metabolic_cost_j_per_kg_m,
                        p->metabolic_cost_uchida2016_j_per_kg_m,
                        p->knee_load_peak_bw_intact,
                        p->knee_load_peak_bw_residual,
                        p->wbam_range_first_half,
                        p->wbam_range_second_half,
                        p->wbam_range_difference,
                        p->kinematics_rmse_deg,
                        p->grf_rmse_bw,
                        p->step_length_asymmetry,
                        p->stride_time_intact_s,
                        p->stride_time_residual_s,
                        p->stride_time_cv,
                        p->distance_m,
                        p->sim_s};
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++)
        if (!isfinite(v[i]))
            fail_msg("measure %zu is %g", i, v[i]);
}

static void test_a_silent_drive_under_the_walker_goes_safe_in_time(void **state)
{
    (void)state;
    /* the safety bound holds with the patient on the prosthesis: the drive
     * stops answering mid-walk, the firmware damps within 3 ms, and the
     * patient's fate (limping on or falling) is reported with finite numbers */
    sil_options o;
    sil_default_options(&o);
    o.plant = "walker";
    o.walker_params = "sim_plant/walker/params/walker_pow.yaml";
    o.duration_s = 20.0;
    char err[600];
    assert_true(sil_parse_fault(&o, "driver-silent@8", err, sizeof err));
    sil_result r;
    if (sil_run(&o, &r, err, sizeof err) != 0)
        fail_msg("sil_run: %s", err);
    assert_true(r.time_to_safe_ms[0] >= 0 && r.time_to_safe_ms[0] <= 3.0 + 1e-6);
    assert_false(r.nonfinite_torque);
    assert_string_equal(r.final_mode, "FAULT");
    if (r.pt.fell)
        assert_true(r.pt.t_fell_s > 6.0); /* not before the fault (walker time starts later) */
    all_finite(&r.pt);
}

static int count_in_file(const char *path, const char *needle, long *lines)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return -1;
    char buf[4096];
    int n = 0;
    *lines = 0;
    while (fgets(buf, sizeof buf, f)) {
        (*lines)++;
        for (const char *p = buf; (p = strstr(p, needle)); p++)
            n++;
    }
    fclose(f);
    return n;
}

static int field_index(const char *header, const char *name, int *n_fields)
{
    int i = 0, found = -1;
    const size_t len = strlen(name);
    for (const char *p = header;; i++) {
        const char *end = p + strcspn(p, ",\n");
        if ((size_t)(end - p) == len && strncmp(p, name, len) == 0)
            found = i;
        if (*end != ',')
            break;
        p = end + 1;
    }
    *n_fields = i + 1;
    return found;
}

/* Every row of walker.csv has the header's fields; the angular momentum
 * column is finite and swings with the gait (a person's spans several
 * kg*m^2/s in a stride), never the constant a dead column would be. */
static void check_walker_rows(const char *path)
{
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    static char line[8192];
    assert_non_null(fgets(line, sizeof line, f));
    int n_fields;
    const int k = field_index(line, "wbam_kgm2_s", &n_fields);
    assert_true(k > 0);
    double lo = INFINITY, hi = -INFINITY;
    long rows = 0;
    while (fgets(line, sizeof line, f)) {
        int n = 1;
        for (const char *c = line; *c; c++)
            n += *c == ',';
        assert_int_equal(n, n_fields);
        const char *p = line;
        for (int i = 0; i < k; i++)
            p = strchr(p, ',') + 1;
        const double L = strtod(p, NULL);
        assert_true(isfinite(L) && fabs(L) < 50.0);
        if (++rows > 1000) /* after the first second */
            lo = fmin(lo, L), hi = fmax(hi, L);
    }
    fclose(f);
    if (!(hi - lo > 2.0))
        fail_msg("wbam_kgm2_s spans %g..%g", lo, hi);
}

static void test_out_dir_has_the_walker_report(void **state)
{
    (void)state;
    char dir[] = "/tmp/walker_out_XXXXXX";
    assert_non_null(mkdtemp(dir));
    sil_options o;
    sil_default_options(&o);
    o.plant = "walker";
    o.walker_params = "sim_plant/walker/params/walker_pow.yaml";
    o.duration_s = 8.0;
    o.out_dir = dir;
    sil_result r;
    char err[600], path[700];
    if (sil_run(&o, &r, err, sizeof err) != 0)
        fail_msg("sil_run: %s", err);
    long lines;
    snprintf(path, sizeof path, "%s/walker.csv", dir);
    assert_int_equal(count_in_file(path, "u_ta_l", &lines), 1); /* the header names the muscles */
    assert_int_equal(count_in_file(path, "knee_load_l_n,wbam_kgm2_s,u_", &lines), 1);
    check_walker_rows(path);
    const long walked_ms = lround(r.pt.sim_s * 1000.0);
    assert_true(lines >= walked_ms && lines <= walked_ms + 2);
    snprintf(path, sizeof path, "%s/walker.svg", dir);
    /* 4 cycle panels x 3 lines + 11 excitations + 5 poses x 11 segments */
    const int polylines = count_in_file(path, "<polyline", &lines);
    if (polylines < 4 * 3 + 11 + 5 * 11)
        fail_msg("walker.svg has %d lines drawn", polylines);
    const char *files[] = {"walker.csv", "walker.svg", "log.csv", "can.log", "report.svg"};
    for (size_t i = 0; i < 5; i++) {
        snprintf(path, sizeof path, "%s/%s", dir, files[i]);
        assert_int_equal(remove(path), 0);
    }
    assert_int_equal(rmdir(dir), 0);
}

static void test_bad_parameter_file_is_refused(void **state)
{
    (void)state;
    char tmp[] = "/tmp/walker_bad_XXXXXX";
    const int fd = mkstemp(tmp);
    assert_true(fd >= 0);
    FILE *f = fdopen(fd, "w");
    fputs("state: {stance_load_threshold: 0.1}\n", f);
    fclose(f);
    sil_options o;
    sil_default_options(&o);
    o.plant = "walker";
    o.walker_params = tmp;
    sil_result r;
    char err[600];
    assert_int_equal(sil_run(&o, &r, err, sizeof err), -1);
    remove(tmp);
    char where[64];
    snprintf(where, sizeof where, "%s:1:8: error:", tmp);
    if (!strstr(err, where))
        fail_msg("got '%s'", err);
    /* a value no walker would have (the file case is test_walker_params):
     * refused, never run as if it walked */
    walker_params_set w;
    assert_int_equal(
        walker_params_load("sim_plant/walker/params/walker_pow.yaml", &w, err, sizeof err), 0);
    w.sp.liftoff_threshold = -1e300;
    sil_default_options(&o);
    o.plant = "walker";
    o.walker_set = &w;
    o.duration_s = 2.0;
    assert_int_equal(sil_run(&o, &r, err, sizeof err), -1);
    assert_non_null(strstr(err, "walker parameters out of range: liftoff_threshold"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pow_walks_10_s),
        cmocka_unit_test(test_pass_versus_pow_goes_the_studys_way),
        cmocka_unit_test(test_plant_step_is_independent_of_the_controller_rate),
        cmocka_unit_test(test_a_fall_is_reported),
        cmocka_unit_test(test_a_silent_drive_under_the_walker_goes_safe_in_time),
        cmocka_unit_test(test_out_dir_has_the_walker_report),
        cmocka_unit_test(test_bad_parameter_file_is_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
