/* SPDX-License-Identifier: Apache-2.0 */
/* `ankle-profile table` against an independent evaluation: the YAML is read
 * here with libyaml's document API (not the project's loader) and the
 * rise-fall formula evaluated in double precision. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

#include "tests/test_util.h"

typedef struct {
    double start, rise, fall, peak;
} pat;

static yaml_node_t *get(yaml_document_t *d, yaml_node_t *map, const char *key)
{
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top;
         p++) {
        yaml_node_t *k = yaml_document_get_node(d, p->key);
        if (strcmp((const char *)k->data.scalar.value, key) == 0)
            return yaml_document_get_node(d, p->value);
    }
    return NULL;
}

static double num(yaml_document_t *d, yaml_node_t *map, const char *key)
{
    yaml_node_t *n = get(d, map, key);
    assert_non_null(n);
    return strtod((const char *)n->data.scalar.value, NULL);
}

/* Read patterns (fractions) and the N*m scale from a profile file. */
static int read_profile(const char *path, pat pats[11], double *scale)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    yaml_parser_t parser;
    yaml_document_t doc;
    yaml_parser_initialize(&parser);
    yaml_parser_set_input_file(&parser, f);
    assert_true(yaml_parser_load(&parser, &doc));
    yaml_node_t *root = yaml_document_get_root_node(&doc);
    yaml_node_t *units = get(&doc, root, "torque_units");
    *scale = strcmp((const char *)units->data.scalar.value, "N*m/kg") == 0
                 ? num(&doc, root, "body_mass_kg")
                 : 1.0;
    yaml_node_t *seq = get(&doc, root, "patterns");
    int n = 0;
    for (yaml_node_item_t *it = seq->data.sequence.items.start;
         it < seq->data.sequence.items.top && n < 11; it++, n++) {
        yaml_node_t *m = yaml_document_get_node(&doc, *it);
        pats[n] = (pat){num(&doc, m, "start_pct") / 100, num(&doc, m, "rise_pct") / 100,
                        num(&doc, m, "fall_pct") / 100, num(&doc, m, "peak")};
    }
    yaml_document_delete(&doc);
    yaml_parser_delete(&parser);
    fclose(f);
    return n;
}

static double eval(const pat *p, double phase)
{
    double u = fmod(phase - p->start, 1.0);
    if (u < 0)
        u += 1.0;
    if (u < p->rise)
        return p->peak * sin(M_PI / 2 * u / p->rise);
    if (u < p->rise + p->fall)
        return p->peak * cos(M_PI / 2 * (u - p->rise) / p->fall);
    return 0.0;
}

static void check_file(const char *path, const char *extra, double mass_override)
{
    pat pats[11];
    double scale;
    assert_int_equal(read_profile(path, pats, &scale), 11);
    if (mass_override > 0)
        scale = mass_override;
    char cmd[512];
    snprintf(cmd, sizeof cmd, "build/ankle-profile table %s %s", path, extra);
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    char line[256];
    assert_non_null(fgets(line, sizeof line, p));
    assert_string_equal(line, "phase,torque_ff_nm,kp_nm_per_rad,kd_nm_s_per_rad,theta_ref_rad\n");
    int rows = 0;
    double worst = 0;
    while (fgets(line, sizeof line, p)) {
        double ph, tau, kp, kd, th;
        assert_int_equal(sscanf(line, "%lf,%lf,%lf,%lf,%lf", &ph, &tau, &kp, &kd, &th), 5);
        double want = 0;
        for (int i = 0; i < 11; i++)
            want += eval(&pats[i], ph);
        want *= scale;
        worst = fmax(worst, fabs(tau - want));
        rows++;
    }
    assert_int_equal(pclose(p), 0);
    if (worst > 1e-4)
        fail_msg("%s %s: worst difference %.3g N*m", path, extra, worst);
    if (rows < 100)
        fail_msg("%s: only %d rows", path, rows);
}

static void test_shipped_profiles_default_step(void **state)
{
    (void)state;
    const char *files[] = {"profiles/pow.yaml", "profiles/mc.yaml",   "profiles/ijl.yaml",
                           "profiles/rjl.yaml", "profiles/irjl.yaml", "profiles/dynbal.yaml",
                           "profiles/pass.yaml"};
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++)
        check_file(files[i], "", 0);
}

static void test_fine_step_and_mass(void **state)
{
    (void)state;
    check_file("profiles/pow.yaml", "--step 0.001", 0);
    check_file("profiles/irjl.yaml", "--step 0.0025 --mass 90", 90);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_shipped_profiles_default_step),
        cmocka_unit_test(test_fine_step_and_mass),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
