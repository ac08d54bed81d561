/* SPDX-License-Identifier: Apache-2.0 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firmware/profile_bin.h"
#include "firmware/host/profile_yaml.h"
#include "tests/test_util.h"

#define HW 150.0f

static const char base[] =
    "format: 1\n"
    "name: \"T\"\n"
    "mode: powered\n"
    "torque_units: N*m/kg\n"
    "body_mass_kg: 70\n"
    "patterns:\n"
    "  - {start_pct: 10, rise_pct: 20, fall_pct: 10, peak: 1}\n"
    "  - {start_pct: 0, rise_pct: 0, fall_pct: 0, peak: 0}\n"
    "  - {start_pct: 0, rise_pct: 0, fall_pct: 0, peak: 0}\n"
    "  - {start_pct: 0, rise_pct: 0, fall_pct: 0, peak: 0}\n"
    "  - {start_pct: 0, rise_pct: 0, fall_pct: 0, peak: 0}\n"
    "  - {start_pct: 0, rise_pct: 0, fall_pct: 0, peak: 0}\n"
    "  - {start_pct: 0, rise_pct: 0, fall_pct: 0, peak: 0}\n"
    "  - {start_pct: 0, rise_pct: 0, fall_pct: 0, peak: 0}\n"
    "  - {start_pct: 0, rise_pct: 0, fall_pct: 0, peak: 0}\n"
    "  - {start_pct: 0, rise_pct: 0, fall_pct: 0, peak: 0}\n"
    "  - {start_pct: 90, rise_pct: 20, fall_pct: 0, peak: 0}\n"
    "walk_pd:\n"
    "  - {phase_start_pct: 0, kp_nm_per_rad: 10, kd_nm_s_per_rad: 1, theta_ref_deg: 0}\n"
    "stand_pd: {kp_nm_per_rad: 100, kd_nm_s_per_rad: 2, theta_ref_deg: 0}\n"
    "limits:\n"
    "  peak_torque_nm: 120\n"
    "  torque_rate_nm_per_s: 3000\n"
    "  angle_min_deg: -30\n"
    "  angle_max_deg: 30\n";

/* base with the first occurrence of `find` replaced by `repl` (caller frees) */
static char *edit(const char *find, const char *repl)
{
    const char *at = strstr(base, find);
    assert_non_null(at);
    const size_t pre = (size_t)(at - base), flen = strlen(find), rlen = strlen(repl);
    char *out = malloc(sizeof base + rlen);
    memcpy(out, base, pre);
    memcpy(out + pre, repl, rlen);
    strcpy(out + pre + rlen, at + flen);
    return out;
}

/* text + "# crc32: xxxxxxxx\n" over text (caller frees) */
static char *sign_text(const char *text, size_t len, size_t *out_len)
{
    char *out = malloc(len + 32);
    assert_non_null(out);
    memcpy(out, text, len);
    const int n =
        snprintf(out + len, 32, "# crc32: %08x\n", prof_crc32((const uint8_t *)text, len));
    *out_len = len + (size_t)n;
    return out;
}

/* prof_yaml_load_buffer on text with a valid trailer appended. */
static int load_signed(const char *name, const char *text, size_t len, prof_profile *p,
                       prof_yaml_error *err)
{
    size_t n;
    char *sig = sign_text(text, len, &n);
    const int rc = prof_yaml_load_buffer(name, sig, n, HW, p, err);
    free(sig);
    return rc;
}

static void test_base_loads(void **state)
{
    (void)state;
    prof_profile p;
    prof_yaml_error err;
    if (load_signed("base.yaml", base, strlen(base), &p, &err) != 0)
        fail_msg("%d:%d: %s", err.line, err.col, err.msg);
    assert_string_equal(p.name, "T");
    assert_near(p.body_mass_kg, 70.0, 0.0);
    assert_near(p.patterns[0].start, 0.10, 1e-7);
    assert_near(p.patterns[0].rise, 0.20, 1e-7);
    assert_near(p.patterns[10].start, 0.90, 1e-7);
    assert_near(p.limits.angle_min_rad, -30.0 * M_PI / 180.0, 1e-7);
    assert_int_equal(p.walk.n, 1);
    assert_near(p.stand.kp_nm_per_rad, 100.0, 0.0);
}

typedef struct {
    const char *what, *find, *repl;
    int line, col;
    const char *msg; /* must appear in the message */
} bad_case;

static const bad_case bad[] = {
    {"unknown key", "mode: powered\n", "mode: powered\ncolour: red\n", 4, 1,
     "unknown key 'colour'"},
    {"duplicate key", "mode: powered\n", "mode: powered\nmode: passive\n", 4, 1,
     "duplicate key 'mode'"},
    {"missing key", "mode: powered\n", "", 1, 1, "missing required key 'mode'"},
    {"missing key in a pattern", "fall_pct: 10, peak: 1}", "fall_pct: 10}", 7, 5,
     "missing required key 'peak'"},
    {"wrong type", "body_mass_kg: 70", "body_mass_kg: [70]", 5, 15, "found a sequence"},
    {"wrong type, mapping for a list", "walk_pd:\n  - {", "walk_pd:\n  x: {", 19, 3,
     "walk_pd must be a sequence"},
    {"number with junk", "body_mass_kg: 70", "body_mass_kg: 70kg", 5, 15, "decimal number"},
    {"hex number", "body_mass_kg: 70", "body_mass_kg: 0x46", 5, 15, "decimal number"},
    {"quoted number", "body_mass_kg: 70", "body_mass_kg: \"70\"", 5, 15, "quoted string"},
    {"nan", "peak: 1}", "peak: .nan}", 7, 55, "NaN and Inf"},
    {"inf", "body_mass_kg: 70", "body_mass_kg: .inf", 5, 15, "NaN and Inf"},
    {"overflow", "body_mass_kg: 70", "body_mass_kg: 1e999", 5, 15, "representable"},
    {"negative rise", "rise_pct: 20", "rise_pct: -5", 7, 31, "rise_pct must be in [0, 100]"},
    {"longer than a stride", "rise_pct: 20, fall_pct: 10", "rise_pct: 80, fall_pct: 30", 7, 5,
     "longer than a stride"},
    {"start at 100", "start_pct: 10,", "start_pct: 100,", 7, 17, "start_pct must be in [0, 100)"},
    {"negative gain", "kp_nm_per_rad: 10", "kp_nm_per_rad: -1", 19, 41, "kp_nm_per_rad"},
    {"limit above hardware", "peak_torque_nm: 120", "peak_torque_nm: 200", 22, 19, "(0, 150]"},
    {"peak above limit", "peak: 1}", "peak: 2}", 7, 55, "above limits.peak_torque_nm"},
    {"12 patterns", "walk_pd:\n",
     "  - {start_pct: 0, rise_pct: 0, fall_pct: 0, peak: 0}\nwalk_pd:\n", 18, 5,
     "more than 11 patterns"},
    {"10 patterns", "  - {start_pct: 0, rise_pct: 0, fall_pct: 0, peak: 0}\n", "", 7, 3,
     "exactly 11 patterns"},
    {"anchor", "body_mass_kg: 70", "body_mass_kg: &m 70", 5, 15, "anchors are not allowed"},
    {"alias", "angle_max_deg: 30", "angle_max_deg: *m", 25, 18, "aliases are not allowed"},
    {"tag", "body_mass_kg: 70", "body_mass_kg: !!float 70", 5, 15, "tags are not allowed"},
    {"syntax error", "mode: powered\n", "mode: [powered\n", 4, 13, "syntax"},
    {"tab indentation", "  angle_min_deg: -30\n", "\tangle_min_deg: -30\n", 24, 1, "syntax"},
    {"too deep", "body_mass_kg: 70", "body_mass_kg: [[[[[[[1]]]]]]]", 5, 20, "nesting deeper"},
    {"format 2", "format: 1", "format: 2", 1, 9, "not supported"},
    {"mass with N*m", "torque_units: N*m/kg", "torque_units: N*m", 5, 15, "only allowed"},
    {"mass missing", "body_mass_kg: 70\n", "", 4, 15, "needs body_mass_kg"},
    {"walk order", "walk_pd:\n",
     "walk_pd:\n  - {phase_start_pct: 50, kp_nm_per_rad: 1, kd_nm_s_per_rad: 1, theta_ref_deg: "
     "0}\n",
     20, 23, "must be greater"},
    {"unknown key in a pattern", "peak: 1}", "peak: 1, width: 3}", 7, 58, "unknown key 'width'"},
    {"bad mode", "mode: powered", "mode: turbo", 3, 7, "powered or passive"},
    {"passive with pattern torque", "mode: powered", "mode: passive", 7, 55, "passive"},
    {"empty name", "name: \"T\"", "name: \"\"", 2, 7, "must not be empty"},
    {"name too long", "name: \"T\"", "name: \"0123456789012345678901234567890123\"", 2, 7,
     "too long"},
    {"angle range empty", "angle_max_deg: 30", "angle_max_deg: -40", 25, 18, "greater than"},
    /* a value just inside an open bound that rounds onto it in single
     * precision: at the value, not at the root */
    {"start rounds to 100", "start_pct: 10,", "start_pct: 99.9999999,", 7, 17,
     "start_pct must be in [0, 100), found 99.9999999 (100 in single precision)"},
    {"phase start rounds to 100", "theta_ref_deg: 0}\nstand_pd",
     "theta_ref_deg: 0}\n  - {phase_start_pct: 99.99999999, kp_nm_per_rad: 10, "
     "kd_nm_s_per_rad: 1, theta_ref_deg: 0}\nstand_pd",
     20, 23, "phase_start_pct must be in [0, 100)"},
    {"peak torque limit rounds to 0", "peak_torque_nm: 120", "peak_torque_nm: 1e-50", 22, 19,
     "peak_torque_nm must be in (0, 150], found 1e-50 (0 in single precision)"},
    {"torque rate rounds to 0", "torque_rate_nm_per_s: 3000", "torque_rate_nm_per_s: 1e-46", 23, 25,
     "torque_rate_nm_per_s must be in (0, 100000]"},
    {"body mass rounds to 0", "body_mass_kg: 70", "body_mass_kg: 1e-50", 5, 15,
     "body_mass_kg must be in (0, 250]"},
    /* reader errors: at the offending byte, not at 1:1 */
    {"C1 control", "mode: powered",
     "mode: pow\xC2\x80"
     "ered",
     3, 10, "invalid text: control characters are not allowed (0x80"},
    {"bad UTF-8", "mode: powered",
     "mode: pow\xFF"
     "ered",
     3, 10, "invalid text: invalid leading UTF-8 octet (0xFF"},
    {"bad UTF-8 after multi-byte text", "name: \"T\"", "name: \"\xE2\x82\xAC\xE2\x82\"", 2, 10,
     "invalid text"},
};

static int check_error_soft(const char *what, const char *text, size_t len, int line, int col,
                            const char *msg)
{
    prof_profile p;
    prof_yaml_error err;
    if (load_signed("t.yaml", text, len, &p, &err) == 0) {
        print_error("%s: accepted\n", what);
        return 1;
    }
    if (err.line != line || err.col != col || !strstr(err.msg, msg)) {
        print_error("%s: got %d:%d '%s', want %d:%d '...%s...'\n", what, err.line, err.col, err.msg,
                    line, col, msg);
        return 1;
    }
    return 0;
}

/* The strict form: the position and message, plus the caller's profile left
 * untouched and the formatted "FILE:LINE:COL: error: " prefix. The text gets
 * a valid checksum trailer, so the error found is the one in the text. */
static void check_error(const char *what, const char *text, size_t len, int line, int col,
                        const char *msg)
{
    if (check_error_soft(what, text, len, line, col, msg))
        fail_msg("%s: wrong error (see above)", what);
    prof_profile p, before;
    memset(&p, 0x5a, sizeof p);
    memcpy(&before, &p, sizeof p);
    prof_yaml_error err;
    assert_int_equal(load_signed("t.yaml", text, len, &p, &err), -1);
    assert_memory_equal(&p, &before, sizeof p);
    char formatted[600];
    prof_yaml_format_error(&err, formatted, sizeof formatted);
    char want_prefix[64];
    if (line > 0)
        snprintf(want_prefix, sizeof want_prefix, "t.yaml:%d:%d: error: ", line, col);
    else
        snprintf(want_prefix, sizeof want_prefix, "t.yaml: error: ");
    assert_memory_equal(formatted, want_prefix, strlen(want_prefix));
}

static void test_each_bad_input_names_line_and_column(void **state)
{
    (void)state;
    int failures = 0;
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char *text = edit(bad[i].find, bad[i].repl);
        failures +=
            check_error_soft(bad[i].what, text, strlen(text), bad[i].line, bad[i].col, bad[i].msg);
        free(text);
    }
    assert_int_equal(failures, 0);
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char *text = edit(bad[i].find, bad[i].repl);
        check_error(bad[i].what, text, strlen(text), bad[i].line, bad[i].col, bad[i].msg);
        free(text);
    }
}

static void test_whole_file_errors(void **state)
{
    (void)state;
    /* a second document */
    char two[sizeof base + 32];
    snprintf(two, sizeof two, "%s---\nformat: 1\n", base);
    check_error("two documents", two, strlen(two), 26, 1, "only one document");
    check_error("empty", "", 0, 1, 1, "empty file");
    check_error("comment only", "# nothing\n", 10, 1, 1, "empty file");
    check_error("scalar root", "42\n", 3, 1, 1, "a profile must be a mapping");
    /* too large: the size limit is checked before parsing */
    const size_t big = PROF_YAML_MAX_BYTES + 1;
    char *huge = malloc(big);
    memset(huge, '#', big);
    check_error("too large", huge, big, 0, 0, "too large");
    free(huge);
    /* a NUL byte inside a scalar */
    char nul[] = "format: 1\nname: \"a\\0b\"\n";
    check_error("NUL", nul, strlen(nul), 2, 7, "NUL");
    prof_yaml_error err;
    prof_profile p;
    assert_int_equal(prof_yaml_load_file("/nonexistent/x.yaml", HW, &p, &err), -1);
    assert_non_null(strstr(err.msg, "cannot open"));
    assert_string_equal(err.file, "/nonexistent/x.yaml");
}

static const char *const shipped[] = {
    "profiles/pass.yaml", "profiles/pow.yaml",  "profiles/mc.yaml",    "profiles/ijl.yaml",
    "profiles/rjl.yaml",  "profiles/irjl.yaml", "profiles/dynbal.yaml"};

static void assert_same(const prof_profile *a, const prof_profile *b)
{
    uint8_t ea[PROF_BIN_SIZE], eb[PROF_BIN_SIZE];
    prof_bin_encode(a, ea);
    prof_bin_encode(b, eb);
    assert_memory_equal(ea, eb, PROF_BIN_SIZE);
}

static void roundtrip(const prof_profile *p)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    assert_int_equal(prof_yaml_write(f, NULL, p), 0);
    fclose(f);
    prof_profile q;
    prof_yaml_error err;
    if (prof_yaml_load_buffer("rt.yaml", buf, len, HW, &q, &err) != 0)
        fail_msg("reload: %d:%d %s\n%s", err.line, err.col, err.msg, buf);
    assert_same(p, &q);
    free(buf);
}

static void test_shipped_profiles_roundtrip(void **state)
{
    (void)state;
    for (size_t i = 0; i < sizeof shipped / sizeof shipped[0]; i++) {
        prof_profile p;
        prof_yaml_error err;
        if (prof_yaml_load_file(shipped[i], HW, &p, &err) != 0)
            fail_msg("%s:%d:%d: %s", shipped[i], err.line, err.col, err.msg);
        roundtrip(&p);
    }
}

static void test_random_values_roundtrip(void **state)
{
    (void)state;
    test_rng rng = {7};
    prof_profile p;
    prof_yaml_error err;
    assert_int_equal(load_signed("base", base, strlen(base), &p, &err), 0);
    for (int n = 0; n < 300; n++) {
        for (int i = 0; i < RF_NUM_PATTERNS; i++) {
            const double rise = rng_uniform(&rng, 0, 0.5);
            p.patterns[i] =
                (rf_pattern){(float)rng_uniform(&rng, 0, 0.99), (float)rise,
                             (float)rng_uniform(&rng, 0, 0.5), (float)rng_uniform(&rng, -1.2, 1.2)};
        }
        p.walk.seg[0].theta_ref_rad = (float)rng_uniform(&rng, -1, 1);
        p.walk.seg[0].kd_nm_s_per_rad = (float)rng_uniform(&rng, 0, 20);
        p.walk.seg[0].omega_ref_rad_s = (float)rng_uniform(&rng, -1, 1);
        p.limits.angle_max_rad = (float)rng_uniform(&rng, 0.1, 1.5);
        p.body_mass_kg = (float)rng_uniform(&rng, 40, 120);
        p.limits.torque_max_nm = 150.0f;
        int where;
        assert_int_equal(prof_validate(&p, HW, &where), PROF_OK);
        roundtrip(&p);
    }
}

/* Load base with `description: <desc>` added (desc as written in YAML). */
static int load_with_description(const char *desc, prof_profile *p, prof_yaml_error *err)
{
    char line[2048];
    snprintf(line, sizeof line, "name: \"T\"\ndescription: %s\n", desc);
    char *text = edit("name: \"T\"\n", line);
    size_t len;
    char *sig = sign_text(text, strlen(text), &len);
    const int rc = prof_yaml_load_buffer("d.yaml", sig, len, HW, p, err);
    free(sig);
    free(text);
    return rc;
}

static char *repeat(const char *unit, int times)
{
    const size_t u = strlen(unit);
    char *out = malloc(u * (size_t)times + 1);
    assert_non_null(out);
    for (int i = 0; i < times; i++)
        memcpy(out + u * (size_t)i, unit, u);
    out[u * (size_t)times] = '\0';
    return out;
}

/* Escapes that decode to more bytes than they take in the file ("\L" is 2
 * bytes of input, 3 of UTF-8) must not overrun the loader's text store. */
static void test_expanding_escapes_never_overflow(void **state)
{
    (void)state;
    static const char *const units[] = {"\\L", "\\P", "\\L\\P\\x41", "\\u2028\\L"};
    for (size_t u = 0; u < sizeof units / sizeof units[0]; u++) {
        char *scalar = repeat(units[u], 84 / (int)strlen(units[u]) * 2);
        const size_t cap = PROF_YAML_MAX_BYTES - 64;
        char *text = malloc(cap + 1);
        assert_non_null(text);
        size_t n = 0;
        text[n++] = '[';
        while (n + strlen(scalar) + 8 < cap)
            n += (size_t)snprintf(text + n, cap - n, "\"%s\",\n", scalar);
        text[n++] = ']';
        text[n++] = '\n';
        size_t len;
        char *sig = sign_text(text, n, &len);
        assert_true(len <= PROF_YAML_MAX_BYTES);
        prof_profile p;
        prof_yaml_error err;
        assert_int_equal(prof_yaml_load_buffer("esc.yaml", sig, len, HW, &p, &err), -1);
        assert_true(err.line > 0);
        free(sig);
        free(text);
        free(scalar);
    }
}

/* Multi-byte text at every limit: the byte counts are those of the decoded
 * UTF-8, what is accepted is printable and writes back to the same bytes. */
static void test_multibyte_text_at_the_limits(void **state)
{
    (void)state;
    prof_profile p;
    prof_yaml_error err;
    char *euro53 = repeat("\xE2\x82\xAC", 53); /* 159 bytes */
    char *esc53 = repeat("\\u20AC", 53);       /* the same, as escapes */
    char desc[1200];
    snprintf(desc, sizeof desc, "\"%s\"", euro53);
    if (load_with_description(desc, &p, &err) != 0)
        fail_msg("159 bytes of UTF-8: %d:%d %s", err.line, err.col, err.msg);
    assert_string_equal(p.description, euro53);
    roundtrip(&p);
    snprintf(desc, sizeof desc, "\"%s\"", esc53);
    assert_int_equal(load_with_description(desc, &p, &err), 0);
    assert_string_equal(p.description, euro53);
    snprintf(desc, sizeof desc, "\"%sx\"", euro53);
    assert_int_equal(load_with_description(desc, &p, &err), -1);
    assert_non_null(strstr(err.msg, "too long (160 bytes, at most 159)"));
    char *a158 = repeat("a", 158);
    snprintf(desc, sizeof desc, "\"%s\\u00E9\"", a158); /* 158 + 2 bytes */
    assert_int_equal(load_with_description(desc, &p, &err), -1);
    assert_non_null(strstr(err.msg, "too long (160 bytes"));
    /* NBSP is printable and round-trips */
    assert_int_equal(load_with_description("\"a\\_b\"", &p, &err), 0);
    assert_string_equal(p.description, "a\xC2\xA0"
                                       "b");
    roundtrip(&p);
    /* so is a character outside the BMP, escaped or not */
    assert_int_equal(load_with_description("\"\\U0001F600 \xF0\x9F\x98\x80\"", &p, &err), 0);
    assert_string_equal(p.description, "\xF0\x9F\x98\x80 \xF0\x9F\x98\x80");
    roundtrip(&p);
    /* controls, C1 controls, line and paragraph separators, BOM: refused */
    static const char *const unprintable[] = {
        "\"a\\x80\"",  "\"\\x9F\"", "\"a\\Nb\"", "\"a\\Lb\"",   "\"a\\Pb\"",
        "\"\\uFEFF\"", "\"a\\tb\"", "\"\\e\"",   "\"\\uFFFF\"", "\"\\uFFFE\""};
    for (size_t i = 0; i < sizeof unprintable / sizeof unprintable[0]; i++) {
        if (load_with_description(unprintable[i], &p, &err) != -1)
            fail_msg("description %s accepted", unprintable[i]);
        if (err.line != 3 || !strstr(err.msg, "printable"))
            fail_msg("description %s: %d:%d %s", unprintable[i], err.line, err.col, err.msg);
    }
    /* a scalar of 256 decoded bytes reaches the schema; 257 do not */
    char *s256 = repeat("\\u20AC", 85), *s257;
    snprintf(desc, sizeof desc, "\"%sa\"", s256);
    assert_int_equal(load_with_description(desc, &p, &err), -1);
    assert_non_null(strstr(err.msg, "description is too long (256 bytes"));
    snprintf(desc, sizeof desc, "\"%saa\"", s256);
    assert_int_equal(load_with_description(desc, &p, &err), -1);
    assert_non_null(strstr(err.msg, "scalar too long"));
    s257 = repeat("\\L", 86); /* 172 bytes of input, 258 decoded */
    snprintf(desc, sizeof desc, "\"%s\"", s257);
    assert_int_equal(load_with_description(desc, &p, &err), -1);
    assert_non_null(strstr(err.msg, "scalar too long"));
    /* the name is ASCII only, 31 bytes at most */
    char *text = edit("name: \"T\"", "name: \"0123456789012345678901234567890\"");
    size_t len;
    char *sig = sign_text(text, strlen(text), &len);
    assert_int_equal(prof_yaml_load_buffer("n.yaml", sig, len, HW, &p, &err), 0);
    free(sig);
    free(text);
    text = edit("name: \"T\"", "name: \"012345678901234567890123456789\\u00E9\"");
    sig = sign_text(text, strlen(text), &len);
    assert_int_equal(prof_yaml_load_buffer("n.yaml", sig, len, HW, &p, &err), -1);
    assert_non_null(strstr(err.msg, "name"));
    free(sig);
    free(text);
    free(s257);
    free(s256);
    free(a158);
    free(esc53);
    free(euro53);
}

/* The whole file, read for the tests (caller frees). */
static char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    char *buf = malloc(PROF_YAML_MAX_BYTES + 1);
    assert_non_null(buf);
    *len = fread(buf, 1, PROF_YAML_MAX_BYTES + 1, f);
    fclose(f);
    return buf;
}

/* A half-written profile is never accepted: every strict prefix of every
 * shipped profile is refused, the whole file loads. */
static void test_every_strict_prefix_is_refused(void **state)
{
    (void)state;
    for (size_t i = 0; i < sizeof shipped / sizeof shipped[0]; i++) {
        size_t len;
        char *buf = slurp(shipped[i], &len);
        prof_profile p;
        prof_yaml_error err;
        if (prof_yaml_load_buffer(shipped[i], buf, len, HW, &p, &err) != 0)
            fail_msg("%s:%d:%d: %s", shipped[i], err.line, err.col, err.msg);
        for (size_t n = 0; n < len; n++) {
            /* a copy of exactly n bytes, so ASan sees any read past the end */
            char *cut = malloc(n ? n : 1);
            memcpy(cut, buf, n);
            const int rc = prof_yaml_load_buffer(shipped[i], cut, n, HW, &p, &err);
            free(cut);
            if (rc == 0)
                fail_msg("%s cut to %zu of %zu bytes was accepted", shipped[i], n, len);
        }
        free(buf);
    }
}

static void expect_trailer_error(const char *what, const char *text, prof_yaml_crc want, int line,
                                 const char *msg)
{
    prof_profile p;
    prof_yaml_error err;
    prof_yaml_crc crc = PROF_YAML_CRC_VALID;
    const size_t len = strlen(text);
    if (prof_yaml_load_buffer_ex("c.yaml", text, len, HW, 0, &p, &err, &crc) != -1)
        fail_msg("%s: accepted", what);
    if ((int)crc != (int)want || err.line != line || err.col != 1 || !strstr(err.msg, msg) ||
        !strstr(err.msg, "if you edited the file by hand, check it and run `ankle-profile sign "
                         "FILE`"))
        fail_msg("%s: got %d at %d:%d '%s', want %d at %d:1 '...%s...'", what, (int)crc, err.line,
                 err.col, err.msg, (int)want, line, msg);
    /* the one relaxed caller loads it and is told what the trailer was */
    crc = PROF_YAML_CRC_VALID;
    if (prof_yaml_load_buffer_ex("c.yaml", text, len, HW, PROF_YAML_ACCEPT_UNSIGNED, &p, &err,
                                 &crc) != 0)
        fail_msg("%s: not accepted unsigned: %d:%d %s", what, err.line, err.col, err.msg);
    assert_int_equal(crc, want);
}

static void test_trailer_missing_malformed_or_stale(void **state)
{
    (void)state;
    size_t n;
    char *good = sign_text(base, strlen(base), &n);
    const int last = 25, trailer = 26; /* base has 25 lines */
    expect_trailer_error("unsigned", base, PROF_YAML_CRC_MISSING, last, "no checksum");
    char text[4096];
    snprintf(text, sizeof text, "%s# a comment\n", good);
    expect_trailer_error("comment after the trailer", text, PROF_YAML_CRC_MISSING, trailer + 1,
                         "no checksum");
    const size_t t = n - PROF_YAML_TRAILER_LEN; /* where the trailer starts */
    const unsigned crc = prof_crc32((const uint8_t *)base, strlen(base));
    char hex[16], hex_upper[16];
    snprintf(hex, sizeof hex, "%08x", crc);
    snprintf(hex_upper, sizeof hex_upper, "%08X", crc);
    const struct {
        const char *what, *before, *digits, *after;
    } malformed[] = {
        {"upper-case hex", "# crc32: ", hex_upper, "\n"},
        {"no newline", "# crc32: ", hex, ""},
        {"CR LF", "# crc32: ", hex, "\r\n"},
        {"two spaces", "# crc32:  ", hex, "\n"},
        {"7 digits", "# crc32: ", hex + 1, "\n"},
        {"0x", "# crc32: 0x", hex, "\n"},
        {"no space", "# crc32:", hex, "\n"},
        {"9 digits", "# crc32: 0", hex, "\n"},
    };
    for (size_t i = 0; i < sizeof malformed / sizeof malformed[0]; i++) {
        snprintf(text, sizeof text, "%.*s%s%s%s", (int)t, good, malformed[i].before,
                 malformed[i].digits, malformed[i].after);
        expect_trailer_error(malformed[i].what, text, PROF_YAML_CRC_MALFORMED, trailer,
                             "malformed checksum line");
    }
    /* one changed byte in the content, or a stale trailer */
    snprintf(text, sizeof text, "%s", good);
    char *peak = strstr(text, "peak_torque_nm: 120");
    peak[17] = '3';
    expect_trailer_error("edited", text, PROF_YAML_CRC_MISMATCH, trailer, "checksum mismatch");
    snprintf(text, sizeof text, "%.*s# crc32: %08x\n", (int)t, good, crc ^ 1u);
    expect_trailer_error("stale", text, PROF_YAML_CRC_MISMATCH, trailer, "checksum mismatch");
    /* the relaxed flag relaxes nothing else */
    prof_profile p;
    prof_yaml_error err;
    char *turbo = edit("mode: powered", "mode: turbo");
    assert_int_equal(prof_yaml_load_buffer_ex("b.yaml", turbo, strlen(turbo), HW,
                                              PROF_YAML_ACCEPT_UNSIGNED, &p, &err, NULL),
                     -1);
    assert_non_null(strstr(err.msg, "powered or passive"));
    free(turbo);
    free(good);
}

static void test_writer_header_and_trailer(void **state)
{
    (void)state;
    prof_profile p;
    prof_yaml_error err;
    assert_int_equal(load_signed("base", base, strlen(base), &p, &err), 0);
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    assert_int_equal(prof_yaml_write(f, "# one\n# two, no newline", &p), 0);
    fclose(f);
    assert_memory_equal(buf, "# one\n# two, no newline\nformat: 1\n", 34);
    prof_yaml_crc crc = PROF_YAML_CRC_MISSING;
    assert_int_equal(prof_yaml_check_trailer(buf, len, &err), PROF_YAML_CRC_VALID);
    assert_int_equal(prof_yaml_load_buffer_ex("w", buf, len, HW, 0, &p, &err, &crc), 0);
    assert_int_equal(crc, PROF_YAML_CRC_VALID);
    free(buf);
    /* a header line that is not a comment would not load back: refused, nothing written */
    buf = NULL;
    f = open_memstream(&buf, &len);
    assert_int_equal(prof_yaml_write(f, "# fine\nnot a comment\n", &p), -1);
    fclose(f);
    assert_int_equal(len, 0);
    free(buf);
}

static void test_binary_roundtrip_and_bit_flips(void **state)
{
    (void)state;
    assert_int_equal(prof_crc32((const uint8_t *)"123456789", 9), 0xCBF43926u);
    prof_profile p, q;
    prof_yaml_error err;
    assert_int_equal(prof_yaml_load_file("profiles/pow.yaml", HW, &p, &err), 0);
    uint8_t buf[PROF_BIN_SIZE];
    assert_int_equal(prof_bin_encode(&p, buf), PROF_BIN_SIZE);
    assert_int_equal(prof_bin_decode(buf, sizeof buf, HW, &q), PROF_BIN_OK);
    assert_same(&p, &q);
    for (size_t bit = 0; bit < 8 * sizeof buf; bit++) {
        buf[bit / 8] ^= (uint8_t)(1u << (bit % 8));
        memset(&q, 0x33, sizeof q);
        prof_profile before = q;
        const prof_bin_error e = prof_bin_decode(buf, sizeof buf, HW, &q);
        if (e == PROF_BIN_OK)
            fail_msg("bit %zu flipped and accepted", bit);
        assert_memory_equal(&q, &before, sizeof q);
        buf[bit / 8] ^= (uint8_t)(1u << (bit % 8));
    }
    assert_int_equal(prof_bin_decode(buf, sizeof buf - 1, HW, &q), PROF_BIN_E_SIZE);
    /* a valid CRC over an invalid profile is still refused */
    p.patterns[0].rise = -1.0f;
    prof_bin_encode(&p, buf);
    assert_int_equal(prof_bin_decode(buf, sizeof buf, HW, &q), PROF_BIN_E_INVALID);
    assert_string_equal(prof_bin_error_text(PROF_BIN_E_CRC), "CRC mismatch (corrupt)");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_base_loads),
        cmocka_unit_test(test_each_bad_input_names_line_and_column),
        cmocka_unit_test(test_whole_file_errors),
        cmocka_unit_test(test_shipped_profiles_roundtrip),
        cmocka_unit_test(test_random_values_roundtrip),
        cmocka_unit_test(test_binary_roundtrip_and_bit_flips),
        cmocka_unit_test(test_expanding_escapes_never_overflow),
        cmocka_unit_test(test_multibyte_text_at_the_limits),
        cmocka_unit_test(test_every_strict_prefix_is_refused),
        cmocka_unit_test(test_trailer_missing_malformed_or_stale),
        cmocka_unit_test(test_writer_header_and_trailer),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
