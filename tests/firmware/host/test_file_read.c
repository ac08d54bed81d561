/* SPDX-License-Identifier: Apache-2.0 */
/* file_read_regular: only regular files, never blocking, sizes checked before reading. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "firmware/host/file_read.h"
#include "tests/test_util.h"

typedef struct {
    char dir[64];
    char path[128];
} scratch;

static int setup(void **state)
{
    scratch *s = calloc(1, sizeof *s);
    if (!s)
        return -1;
    snprintf(s->dir, sizeof s->dir, "/tmp/file_read_XXXXXX");
    if (!mkdtemp(s->dir)) {
        free(s);
        return -1;
    }
    *state = s;
    return 0;
}

static int teardown(void **state)
{
    scratch *s = *state;
    unlink(s->path);
    rmdir(s->dir);
    free(s);
    return 0;
}

static void write_bytes(scratch *s, const char *name, const char *data, size_t n)
{
    snprintf(s->path, sizeof s->path, "%s/%s", s->dir, name);
    FILE *f = fopen(s->path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(data, 1, n, f), n);
    assert_int_equal(fclose(f), 0);
}

/* Expect a refusal whose message contains want; *buf stays NULL. */
static void expect_refused(const char *path, size_t max, const char *want)
{
    char *buf = (char *)1;
    size_t len = 99;
    char err[200];
    assert_int_equal(file_read_regular(path, max, &buf, &len, err, sizeof err), -1);
    assert_null(buf);
    assert_int_equal(len, 0);
    if (!strstr(err, want))
        fail_msg("%s: got '%s', want '...%s...'", path, err, want);
}

static void test_reads_a_regular_file_with_nul_bytes(void **state)
{
    scratch *s = *state;
    write_bytes(s, "a", "ab\0cd", 5);
    char *buf;
    size_t len;
    char err[200];
    assert_int_equal(file_read_regular(s->path, 100, &buf, &len, err, sizeof err), 0);
    assert_int_equal(len, 5);
    assert_memory_equal(buf, "ab\0cd", 6); /* and terminated */
    free(buf);
}

static void test_empty_file_and_exact_limit(void **state)
{
    scratch *s = *state;
    char *buf;
    size_t len;
    char err[200];
    write_bytes(s, "e", "", 0);
    assert_int_equal(file_read_regular(s->path, 10, &buf, &len, err, sizeof err), 0);
    assert_int_equal(len, 0);
    assert_int_equal(buf[0], '\0');
    free(buf);
    unlink(s->path);
    write_bytes(s, "l", "0123456789", 10);
    assert_int_equal(file_read_regular(s->path, 10, &buf, &len, err, sizeof err), 0);
    assert_int_equal(len, 10);
    free(buf);
    expect_refused(s->path, 9, "too large (10 bytes, at most 9)");
}

static void test_directory_is_named(void **state)
{
    scratch *s = *state;
    expect_refused(s->dir, 100, "is a directory");
}

static void test_fifo_returns_at_once(void **state)
{
    scratch *s = *state;
    snprintf(s->path, sizeof s->path, "%s/fifo", s->dir);
    assert_int_equal(mkfifo(s->path, 0600), 0);
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    expect_refused(s->path, 100, "is not a regular file (a FIFO)");
    clock_gettime(CLOCK_MONOTONIC, &t1);
    const double dt = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    assert_true(dt < 1.0);
}

static void test_devices_are_refused(void **state)
{
    (void)state;
    expect_refused("/dev/null", 100, "is not a regular file (a character device)");
    expect_refused("/dev/zero", 100, "is not a regular file (a character device)");
}

static void test_missing_file_says_why(void **state)
{
    (void)state;
    expect_refused("/nonexistent/x", 100, "cannot open: No such file or directory");
}

static void test_small_error_buffers_stay_terminated(void **state)
{
    (void)state;
    char *buf;
    size_t len;
    char err[8];
    memset(err, 'x', sizeof err);
    assert_int_equal(file_read_regular("/dev/null", 1, &buf, &len, err, sizeof err), -1);
    assert_int_equal(err[sizeof err - 1], '\0');
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_reads_a_regular_file_with_nul_bytes, setup, teardown),
        cmocka_unit_test_setup_teardown(test_empty_file_and_exact_limit, setup, teardown),
        cmocka_unit_test_setup_teardown(test_directory_is_named, setup, teardown),
        cmocka_unit_test_setup_teardown(test_fifo_returns_at_once, setup, teardown),
        cmocka_unit_test(test_devices_are_refused),
        cmocka_unit_test(test_missing_file_says_why),
        cmocka_unit_test(test_small_error_buffers_stay_terminated),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
