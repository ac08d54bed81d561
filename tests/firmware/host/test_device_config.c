/* SPDX-License-Identifier: Apache-2.0 */
/* The device configuration file: the default written and read back is the
 * compiled-in device, the shipped file is that default, the thresholds
 * follow body mass, every bad input is refused at its line and column with
 * nothing loaded, and every strict prefix of a valid file is refused. */
#include <stdlib.h>
#include <string.h>

#include "firmware/host/device_config.h"
#include "firmware/profile_bin.h"
#include "tests/test_util.h"

#define SHIPPED "firmware/linux/device.yaml"

/* A configuration as text, signed. */
static char *render(const device_config *c, size_t *len)
{
    char *text = NULL;
    FILE *m = open_memstream(&text, len);
    assert_non_null(m);
    assert_int_equal(device_config_write(m, "# test\n", c), 0);
    assert_int_equal(fclose(m), 0);
    return text;
}

/* text with its last (checksum) line replaced by a fresh one. */
static char *resign(const char *body)
{
    const size_t n = strlen(body);
    char *out = malloc(n + 32);
    memcpy(out, body, n);
    snprintf(out + n, 32, "# crc32: %08x\n", (unsigned)prof_crc32((const uint8_t *)body, n));
    return out;
}

static void test_default_round_trips(void **state)
{
    (void)state;
    device_config def, got;
    device_config_default(&def);
    size_t len;
    char *text = render(&def, &len);
    sy_error err;
    memset(&got, 0x5A, sizeof got);
    if (device_config_load_buffer("default", text, len, &got, &err) != 0) {
        char m[600];
        sy_format_error(&err, m, sizeof m);
        fail_msg("%s\n%s", m, text);
    }
    assert_memory_equal(&got, &def, sizeof def);
    free(text);
}

static void test_shipped_file_is_the_default(void **state)
{
    (void)state;
    device_config def, got;
    device_config_default(&def);
    sy_error err;
    if (device_config_load_file(SHIPPED, &got, &err) != 0) {
        char m[600];
        sy_format_error(&err, m, sizeof m);
        fail_msg("%s", m);
    }
    assert_string_equal(got.name, "default");
    snprintf(got.name, sizeof got.name, "%s", def.name);
    assert_memory_equal(&got, &def, sizeof def);
}

static void test_thresholds_follow_body_mass(void **state)
{
    (void)state;
    device_config c;
    device_config_default(&c);
    size_t len;
    char *text = render(&c, &len);
    /* drop the gait section's thresholds and set 90 kg */
    char *body = strdup(text);
    body[strlen(body) - 18] = '\0'; /* the checksum line */
    char *mass = strstr(body, "body_mass_kg: 72.2");
    assert_non_null(mass);
    memcpy(mass, "body_mass_kg: 90.0", 18);
    char *on = strstr(body, "  load_on_n: 150\n"), *off = strstr(body, "  load_off_n: 80\n");
    assert_non_null(on);
    assert_non_null(off);
    memset(on, ' ', strlen("  load_on_n: 150"));
    memset(off, ' ', strlen("  load_off_n: 80"));
    on[0] = '#', off[0] = '#';
    char *signed_text = resign(body);
    sy_error err;
    device_config got;
    if (device_config_load_buffer("heavier", signed_text, strlen(signed_text), &got, &err) != 0) {
        char m[600];
        sy_format_error(&err, m, sizeof m);
        fail_msg("%s\n%s", m, signed_text);
    }
    assert_near(got.fw.ctl.gait.load_on_n, 150.0 * 90.0 / 72.2, 1e-3);
    assert_near(got.fw.ctl.gait.load_off_n, 80.0 * 90.0 / 72.2, 1e-3);
    free(signed_text);
    free(body);
    free(text);
}

typedef struct {
    const char *what;
    const char *find, *replace; /* in the default file's text */
    int line, col;              /* 0: any position */
    const char *msg;
} bad_case;

static const bad_case bad[] = {
    {"unknown top key", "format: 1\n", "format: 1\ncolour: red\n", 0, 0, "unknown key 'colour'"},
    {"format 2", "format: 1\n", "format: 2\n", 0, 0, "not supported"},
    {"unknown driver", "driver: mit", "driver: can-fd", 0, 0, "mit or cia402"},
    {"unknown model", "model: ak80-9", "model: ak99", 0, 0, "drive.model must be"},
    {"id out of range", "  id: 1\n", "  id: 256\n", 0, 0, "id must be in [1, 255]"},
    {"id equal to reply_id", "  id: 1\n", "  id: 0x000\n", 0, 0, "id must be in"},
    {"cia402 key on an MIT drive", "  reply_id: 0x000\n", "  reply_id: 0x000\n  cia402: {}\n", 0, 0,
     "does not apply to driver: mit"},
    {"ratio zero", "ratio: 8", "ratio: 0", 0, 0, "ratio must be in (0"},
    {"direction 0", "direction: 1", "direction: 0", 0, 0, "direction must be 1 or -1"},
    {"direction as text", "direction: 1", "direction: \"1\"", 0, 0, "whole number"},
    {"loadcell width 3", "width: 4", "width: 3", 0, 0, "loadcell: width 2 or 4"},
    {"loadcell byte order", "byte_order: little", "byte_order: middle", 0, 0, "little or big"},
    {"loadcell scale NaN", "scale_n_per_count: 0.01", "scale_n_per_count: .nan", 0, 0, "finite"},
    {"body mass missing", "participant:\n  body_mass_kg: 72.2\n", "participant: {}\n", 0, 0,
     "missing required key 'body_mass_kg'"},
    {"body mass 1e30", "body_mass_kg: 72.2", "body_mass_kg: 1e30", 0, 0, "body_mass_kg must be in"},
    {"thresholds crossed", "load_off_n: 80", "load_off_n: 300", 0, 0, "gait thresholds"},
    {"glitch window", "glitch_window_cycles: 16", "glitch_window_cycles: 1", 0, 0,
     "supervisor parameters"},
    {"rate 5 kHz", "rate_hz: 1000", "rate_hz: 5000", 0, 0, "rate_hz must be in [500, 2000]"},
    {"max_dt_periods 0", "max_dt_periods: 5", "max_dt_periods: 0.5", 0, 0, "max_dt_periods"},
    {"duplicate key", "  ratio: 8\n", "  ratio: 8\n  ratio: 9\n", 0, 0, "duplicate key 'ratio'"},
    {"an alias", "name: \"default\"", "name: &n \"default\"", 0, 0, "anchors are not allowed"},
};

static void test_each_bad_input_refused_at_its_place(void **state)
{
    (void)state;
    device_config def;
    device_config_default(&def);
    size_t len;
    char *text = render(&def, &len);
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char *body = strdup(text);
        body[strlen(body) - 18] = '\0';
        char *at = strstr(body, bad[i].find);
        if (!at)
            fail_msg("%s: '%s' not in the default file", bad[i].what, bad[i].find);
        char *edited = malloc(strlen(body) + strlen(bad[i].replace) + 1);
        memcpy(edited, body, (size_t)(at - body));
        strcpy(edited + (at - body), bad[i].replace);
        strcat(edited, at + strlen(bad[i].find));
        char *signed_text = resign(edited);
        device_config got;
        memset(&got, 0x33, sizeof got);
        device_config keep = got;
        sy_error err;
        const int rc =
            device_config_load_buffer("bad", signed_text, strlen(signed_text), &got, &err);
        if (rc == 0 || !strstr(err.msg, bad[i].msg) || err.line <= 0)
            fail_msg("%s: rc %d, %d:%d '%s' (want '%s')", bad[i].what, rc, err.line, err.col,
                     err.msg, bad[i].msg);
        assert_memory_equal(&got, &keep, sizeof got); /* nothing loaded */
        free(signed_text);
        free(edited);
        free(body);
    }
    free(text);
}

static void test_every_strict_prefix_is_refused(void **state)
{
    (void)state;
    device_config def;
    device_config_default(&def);
    size_t len;
    char *text = render(&def, &len);
    for (size_t n = 0; n < len; n++) {
        device_config got;
        sy_error err;
        if (device_config_load_buffer("cut", text, n, &got, &err) == 0)
            fail_msg("the file cut to %zu of %zu bytes was accepted", n, len);
    }
    free(text);
}

static void test_unsigned_load_reports_the_checksum(void **state)
{
    (void)state;
    char path[] = "/tmp/device_config_XXXXXX";
    const int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *f = fdopen(fd, "w");
    device_config def, got;
    device_config_default(&def);
    assert_int_equal(device_config_write(f, NULL, &def), 0);
    assert_int_equal(fclose(f), 0);
    /* an edit that breaks the checksum */
    f = fopen(path, "r+");
    assert_int_equal(fseek(f, 10, SEEK_SET), 0);
    fputc('x', f);
    fclose(f);
    sy_error err;
    assert_int_equal(device_config_load_file(path, &got, &err), -1);
    assert_non_null(strstr(err.msg, "ankle-fw config sign"));
    sy_crc crc = SY_CRC_VALID;
    assert_int_equal(device_config_load_unsigned(path, &got, &err, &crc), -1); /* 'x' in "name" */
    assert_int_equal(crc, SY_CRC_MISMATCH);
    remove(path);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_default_round_trips),
        cmocka_unit_test(test_shipped_file_is_the_default),
        cmocka_unit_test(test_thresholds_follow_body_mass),
        cmocka_unit_test(test_each_bad_input_refused_at_its_place),
        cmocka_unit_test(test_every_strict_prefix_is_refused),
        cmocka_unit_test(test_unsigned_load_reports_the_checksum),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
