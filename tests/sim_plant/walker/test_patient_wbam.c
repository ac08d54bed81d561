/* SPDX-License-Identifier: Apache-2.0 */
/* The whole-body angular momentum about the centre of mass (patient_wbam),
 * against what mechanics says it must be: nothing for a translation, the
 * body's moment of inertia about its COM times the rate for a rigid
 * rotation (whatever the translation beside it), and linear in the rates. */
#include <math.h>
#include <string.h>

#include "sim_plant/walker/patient.h"
#include "tests/test_util.h"

#define DT_CTL_S 0.001

static void setup(patient_params *p, patient_state *s)
{
    walker_params_set w;
    char err[300];
    if (walker_params_load("sim_plant/walker/params/walker_pow.yaml", &w, err, sizeof err) != 0)
        fail_msg("%s", err);
    patient_params_from(p, &w, DT_CTL_S);
    patient_init(s, p);
    memset(s->w.qd, 0, sizeof s->w.qd);
}

/* sum of I_b + m_b |r_b - r_com|^2, from the bodies' positions alone */
static double inertia_about_com_kgm2(const patient_state *s, const patient_params *p)
{
    const mbody_model *m = &p->wk.mb;
    mbody_kin k;
    mbody_kinematics(m, s->w.q, s->w.qd, &k);
    double M = 0, cx = 0, cy = 0;
    for (int b = 0; b < m->n_bodies; b++)
        M += m->body[b].mass_kg, cx += m->body[b].mass_kg * k.cx[b],
            cy += m->body[b].mass_kg * k.cy[b];
    cx /= M, cy /= M;
    double I = 0;
    for (int b = 0; b < m->n_bodies; b++)
        I += m->body[b].inertia_kgm2 + m->body[b].mass_kg * ((k.cx[b] - cx) * (k.cx[b] - cx) +
                                                             (k.cy[b] - cy) * (k.cy[b] - cy));
    return I;
}

static void test_translation_has_none(void **state)
{
    (void)state;
    static patient_params p;
    static patient_state s;
    setup(&p, &s);
    s.w.qd[WALKER_X] = 1.3, s.w.qd[WALKER_Y] = -0.2;
    assert_true(fabs(patient_wbam(&s, &p)) < 1e-9);
}

static void test_rigid_rotation_is_inertia_times_rate(void **state)
{
    (void)state;
    static patient_params p;
    static patient_state s;
    setup(&p, &s);
    const double omega_rad_s = 0.7;
    s.w.qd[WALKER_TILT] = omega_rad_s; /* the joints held: the whole body turns about the hip */
    s.w.qd[WALKER_X] = 1.1;
    const double I = inertia_about_com_kgm2(&s, &p);
    assert_true(I > 5.0 && I < 40.0); /* a standing adult about the sagittal axis */
    assert_float_equal(patient_wbam(&s, &p), I * omega_rad_s, 1e-9 * I);
}

static void test_linear_in_the_rates(void **state)
{
    (void)state;
    static patient_params p;
    static patient_state s;
    setup(&p, &s);
    for (int j = 0; j < WALKER_DOF; j++)
        s.w.qd[j] = 0.3 * sin(1.0 + j);
    const double L = patient_wbam(&s, &p);
    assert_true(fabs(L) > 0.1);
    for (int j = 0; j < WALKER_DOF; j++)
        s.w.qd[j] *= -2.0;
    assert_float_equal(patient_wbam(&s, &p), -2.0 * L, 1e-9 * fabs(L));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_translation_has_none),
        cmocka_unit_test(test_rigid_rotation_is_inertia_times_rate),
        cmocka_unit_test(test_linear_in_the_rates),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
