/* SPDX-License-Identifier: Apache-2.0 */
/* profile_load_any: both forms from one read, and what is not a regular file refused at once. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "firmware/profile_bin.h"
#include "firmware/host/profile_file.h"
#include "firmware/host/profile_yaml.h"
#include "tests/test_util.h"

#define HW 150.0f

static void write_file(const char *path, const void *data, size_t n)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(data, 1, n, f), n);
    assert_int_equal(fclose(f), 0);
}

static void expect_refused(const char *path, const char *want)
{
    prof_profile p, before;
    memset(&p, 0x5a, sizeof p);
    before = p;
    char err[600];
    assert_int_equal(profile_load_any(path, HW, &p, err, sizeof err), -1);
    assert_memory_equal(&p, &before, sizeof p);
    if (!strstr(err, want))
        fail_msg("%s: got '%s', want '...%s...'", path, err, want);
}

static void test_yaml_and_binary_give_the_same_profile(void **state)
{
    (void)state;
    prof_profile y, b;
    char err[600];
    if (profile_load_any("profiles/pow.yaml", HW, &y, err, sizeof err) != 0)
        fail_msg("%s", err);
    uint8_t bin[PROF_BIN_SIZE];
    prof_bin_encode(&y, bin);
    char path[] = "/tmp/profile_file_XXXXXX";
    close(mkstemp(path));
    write_file(path, bin, sizeof bin);
    if (profile_load_any(path, HW, &b, err, sizeof err) != 0)
        fail_msg("%s", err);
    uint8_t again[PROF_BIN_SIZE];
    prof_bin_encode(&b, again);
    assert_memory_equal(bin, again, sizeof bin);
    /* a flipped bit and a short file are refused with the reason */
    bin[300] ^= 4;
    write_file(path, bin, sizeof bin);
    expect_refused(path, "binary profile refused: CRC mismatch");
    write_file(path, bin, 100);
    expect_refused(path, "binary profile refused: wrong size (100 bytes");
    unlink(path);
}

static void test_not_a_regular_file(void **state)
{
    (void)state;
    expect_refused("profiles", "profiles: error: is a directory");
    expect_refused("/dev/null", "/dev/null: error: is not a regular file (a character device)");
    char dir[] = "/tmp/profile_fifo_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char fifo[64];
    snprintf(fifo, sizeof fifo, "%s/p.yaml", dir);
    assert_int_equal(mkfifo(fifo, 0600), 0);
    expect_refused(fifo, "is not a regular file (a FIFO)"); /* and does not block */
    unlink(fifo);
    rmdir(dir);
    expect_refused("/nonexistent/p.yaml", "/nonexistent/p.yaml: error: cannot open: No such file");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_yaml_and_binary_give_the_same_profile),
        cmocka_unit_test(test_not_a_regular_file),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
