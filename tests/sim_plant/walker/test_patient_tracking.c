/* SPDX-License-Identifier: Apache-2.0 */
/* The patient's tracking measures against Bovi 2011 (patient_tracking_of). */
#include <math.h>
#include <string.h>

#include "sim_plant/analysis/refdata.h"
#include "sim_plant/walker/patient.h"
#include "tests/test_util.h"

enum { HIP, KNEE, ANKLE, VGRF, APGRF };

static const size_t mean_field[PATIENT_TRACKED] = {
    REF_FIELD(hip_angle_deg), REF_FIELD(knee_angle_deg), REF_FIELD(ankle_angle_deg),
    REF_FIELD(vgrf_bw), REF_FIELD(apgrf_bw)};
static const size_t sd_field[PATIENT_TRACKED] = {REF_FIELD(hip_angle_sd), REF_FIELD(knee_angle_sd),
                                                 REF_FIELD(ankle_angle_sd), REF_FIELD(vgrf_sd),
                                                 REF_FIELD(apgrf_sd)};

static double phase(int b)
{
    return (b + 0.5) / PATIENT_BINS;
}

/* Every bin of both legs holds `count` samples at data + offset(channel, bin). */
static void fill(patient_cycle_bins bins[2], int count, double (*offset)(int channel, int bin))
{
    memset(bins, 0, 2 * sizeof bins[0]);
    for (int leg = 0; leg < 2; leg++)
        for (int b = 0; b < PATIENT_BINS; b++) {
            bins[leg].count[b] = count;
            for (int i = 0; i < PATIENT_TRACKED; i++) {
                double v = ref_interp(mean_field[i], phase(b)) + offset(i, b);
                if (i == ANKLE)
                    v += REF_ANKLE_OFFSET_DEG;
                bins[leg].sum[i][b] = count * v;
            }
        }
}

static double none(int i, int b)
{
    (void)i, (void)b;
    return 0.0;
}

static double one_sd_on_angles(int i, int b)
{
    return i <= ANKLE ? ref_interp(sd_field[i], phase(b)) : 0.0;
}

static double grf_off_by_a_tenth(int i, int b)
{
    (void)b;
    return i >= VGRF ? 0.1 : 0.0;
}

static void test_the_data_itself_is_tracked_perfectly(void **state)
{
    (void)state;
    patient_cycle_bins bins[2];
    fill(bins, 3, none);
    patient_tracking t;
    patient_tracking_of(bins, &t);
    assert_int_equal(t.samples, 2 * PATIENT_BINS * PATIENT_TRACKED);
    assert_near(t.sd_normalised_error, 0.0, 1e-9);
    assert_near(t.kinematics_rmse_deg, 0.0, 1e-6);
    assert_near(t.grf_rmse_bw, 0.0, 1e-9);
}

/* One SD off on the three angles everywhere, forces exact: three of the five
 * channels score 1 each (every angle SD is above the floor). */
static void test_one_sd_off_scores_one_per_channel(void **state)
{
    (void)state;
    patient_cycle_bins bins[2];
    fill(bins, 2, one_sd_on_angles);
    patient_tracking t;
    patient_tracking_of(bins, &t);
    assert_near(t.sd_normalised_error, 3.0 / PATIENT_TRACKED, 1e-6);
    assert_true(t.kinematics_rmse_deg > 2.0);
    assert_near(t.grf_rmse_bw, 0.0, 1e-9);
}

/* Forces 0.1 BW off: the RMSE says 0.1 BW; in Eq. 1 each bin divides by the
 * data's SD, floored at 0.05 BW where the data have none (swing). */
static void test_force_error_is_divided_by_the_floored_sd(void **state)
{
    (void)state;
    patient_cycle_bins bins[2];
    fill(bins, 1, grf_off_by_a_tenth);
    patient_tracking t;
    patient_tracking_of(bins, &t);
    double z2 = 0;
    for (int b = 0; b < PATIENT_BINS; b++)
        for (int i = VGRF; i <= APGRF; i++) {
            const double z = 0.1 / fmax(ref_interp(sd_field[i], phase(b)), 0.05);
            z2 += 2 * z * z; /* both legs */
        }
    assert_near(t.grf_rmse_bw, 0.1, 1e-9);
    assert_near(t.kinematics_rmse_deg, 0.0, 1e-6);
    assert_near(t.sd_normalised_error, z2 / t.samples, 1e-9);
    assert_true(t.sd_normalised_error <= 4.0 * 2 / PATIENT_TRACKED + 1e-9); /* no SD below 0.05 */
}

static double knee_off_by_6_deg(int i, int b)
{
    (void)b;
    return i == KNEE ? 6.0 : 0.0;
}

/* Each leg's channels: an error where it is, nothing elsewhere, and the
 * RMSEs over the legs made of them. */
static void test_each_channel_of_each_leg_is_reported(void **state)
{
    (void)state;
    patient_cycle_bins bins[2];
    fill(bins, 2, knee_off_by_6_deg);
    for (int b = 0; b < PATIENT_BINS; b++)
        bins[0].sum[VGRF][b] += 2 * 0.2; /* the residual leg's vertical force 0.2 BW high */
    patient_tracking t;
    patient_tracking_of(bins, &t);
    for (int leg = 0; leg < 2; leg++)
        for (int i = 0; i < PATIENT_TRACKED; i++) {
            const double want = i == KNEE ? 6.0 : i == VGRF && leg == 0 ? 0.2 : 0.0;
            assert_near(t.channel_rmse[leg][i], want, 1e-6);
        }
    assert_near(t.kinematics_rmse_deg, sqrt(2 * 36.0 / 6), 1e-6);
    assert_near(t.grf_rmse_bw, sqrt(0.04 / 4), 1e-9);
    assert_string_equal(patient_tracked_name[KNEE], "knee_deg");
    assert_string_equal(patient_tracked_name[APGRF], "apgrf_bw");
}

/* Bins without samples (a stride that never reached them) count for nothing. */
static void test_empty_bins_are_left_out(void **state)
{
    (void)state;
    patient_cycle_bins bins[2];
    fill(bins, 1, one_sd_on_angles);
    for (int b = 0; b < PATIENT_BINS / 2; b++) {
        bins[1].count[b] = 0;
        for (int i = 0; i < PATIENT_TRACKED; i++)
            bins[1].sum[i][b] = 1e9; /* never read */
    }
    patient_tracking t;
    patient_tracking_of(bins, &t);
    assert_int_equal(t.samples, (2 * PATIENT_BINS - PATIENT_BINS / 2) * PATIENT_TRACKED);
    assert_near(t.sd_normalised_error, 3.0 / PATIENT_TRACKED, 1e-6);
    /* the intact leg's channels over its sampled bins only: the knee is one
     * SD off in each, so its RMSE is the RMS of the SD over those bins */
    double sd2 = 0;
    for (int b = PATIENT_BINS / 2; b < PATIENT_BINS; b++)
        sd2 += ref_interp(sd_field[KNEE], phase(b)) * ref_interp(sd_field[KNEE], phase(b));
    assert_near(t.channel_rmse[1][KNEE], sqrt(sd2 / (PATIENT_BINS - PATIENT_BINS / 2)), 1e-6);
    assert_near(t.channel_rmse[1][VGRF], 0.0, 1e-9);
    for (int b = 0; b < PATIENT_BINS; b++)
        bins[1].count[b] = 0;
    patient_tracking_of(bins, &t); /* a leg with no data: no RMSE, the other leg's stays */
    for (int i = 0; i < PATIENT_TRACKED; i++)
        assert_true(isnan(t.channel_rmse[1][i]) && isfinite(t.channel_rmse[0][i]));
    memset(bins, 0, 2 * sizeof bins[0]);
    patient_tracking_of(bins, &t);
    assert_int_equal(t.samples, 0);
    assert_near(t.sd_normalised_error, 0.0, 0.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_the_data_itself_is_tracked_perfectly),
        cmocka_unit_test(test_one_sd_off_scores_one_per_channel),
        cmocka_unit_test(test_force_error_is_divided_by_the_floored_sd),
        cmocka_unit_test(test_empty_bins_are_left_out),
        cmocka_unit_test(test_each_channel_of_each_leg_is_reported),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
