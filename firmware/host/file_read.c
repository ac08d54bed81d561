/* SPDX-License-Identifier: Apache-2.0 */
#include "firmware/host/file_read.h"

#include <errno.h>
#include <fcntl.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* strerror is not reentrant for every errno; the XSI strerror_r is. */
static void set_errno_msg(char *err, size_t err_len, const char *what, int e)
{
    char text[128];
    if (strerror_r(e, text, sizeof text) != 0)
        snprintf(text, sizeof text, "error %d", e);
    snprintf(err, err_len, "%s: %s", what, text);
}

static const char *kind_of(mode_t m)
{
    if (S_ISDIR(m))
        return "a directory";
    if (S_ISFIFO(m))
        return "a FIFO";
    if (S_ISCHR(m))
        return "a character device";
    if (S_ISBLK(m))
        return "a block device";
    if (S_ISSOCK(m))
        return "a socket";
    return "a special file";
}

/* 0 when m is a regular file, else -1 with the message. */
static int check_regular(mode_t m, char *err, size_t err_len)
{
    if (S_ISREG(m))
        return 0;
    if (S_ISDIR(m))
        snprintf(err, err_len, "is a directory");
    else
        snprintf(err, err_len, "is not a regular file (%s)", kind_of(m));
    return -1;
}

/* Read up to cap bytes; returns the count, or -1 with errno set. */
static ssize_t read_full(int fd, char *dst, size_t cap)
{
    size_t got = 0;
    while (got < cap) {
        const ssize_t n = read(fd, dst + got, cap - got);
        if (n < 0 && errno == EINTR)
            continue;
        if (n < 0)
            return -1;
        if (n == 0)
            break;
        got += (size_t)n;
    }
    return (ssize_t)got;
}

static int read_open_file(int fd, size_t max_bytes, char **buf, size_t *len, char *err,
                          size_t err_len)
{
    struct stat st;
    if (fstat(fd, &st) != 0) {
        set_errno_msg(err, err_len, "cannot stat", errno);
        return -1;
    }
    if (check_regular(st.st_mode, err, err_len))
        return -1;
    if (st.st_size < 0 || (uintmax_t)st.st_size > (uintmax_t)max_bytes) {
        snprintf(err, err_len, "too large (%jd bytes, at most %zu)", (intmax_t)st.st_size,
                 max_bytes);
        return -1;
    }
    /* A regular file: reads need not be non-blocking (that was for the open). */
    const int fl = fcntl(fd, F_GETFL);
    if (fl < 0 || fcntl(fd, F_SETFL, fl & ~O_NONBLOCK) != 0) {
        set_errno_msg(err, err_len, "cannot set up reading", errno);
        return -1;
    }
    const size_t size = (size_t)st.st_size;
    /* one byte more than expected, so a file that grows is seen, and the NUL */
    char *b = malloc(size + 2);
    if (!b) {
        snprintf(err, err_len, "out of memory");
        return -1;
    }
    const ssize_t n = read_full(fd, b, size + 1);
    if (n < 0) {
        set_errno_msg(err, err_len, "read error", errno);
        free(b);
        return -1;
    }
    if ((size_t)n != size) {
        snprintf(err, err_len, "changed size while being read (%zu bytes, then %s%zd)", size,
                 (size_t)n > size ? "more than " : "", n);
        free(b);
        return -1;
    }
    b[n] = '\0';
    *buf = b;
    *len = (size_t)n;
    return 0;
}

int file_read_regular(const char *path, size_t max_bytes, char **buf, size_t *len, char *err,
                      size_t err_len)
{
    *buf = NULL;
    *len = 0;
    if (err_len > 0)
        err[0] = '\0';
    if (max_bytes >= SIZE_MAX - 2) {
        snprintf(err, err_len, "size limit too large");
        return -1;
    }
    /* Refuse what is known not to be a regular file before opening it: an
     * open can have side effects on a device. The check on the open
     * descriptor below is the one that counts (the path may change between). */
    struct stat st;
    if (stat(path, &st) == 0 && check_regular(st.st_mode, err, err_len))
        return -1;
    const int fd = open(path, O_RDONLY | O_NOCTTY | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0) {
        set_errno_msg(err, err_len, "cannot open", errno);
        return -1;
    }
    const int rc = read_open_file(fd, max_bytes, buf, len, err, err_len);
    close(fd);
    return rc;
}
