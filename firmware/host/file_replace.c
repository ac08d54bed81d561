/* SPDX-License-Identifier: Apache-2.0 */
#include "firmware/host/file_replace.h"

#include <errno.h>
#include <fcntl.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* The temporary file's name in the target's directory: short, so that the
 * temporary path is no longer than the target's when its name has at least
 * as many characters (mkstemp replaces the Xs). */
#define TMP_NAME "/.ankle-XXXXXX"

static void errno_msg(char *err, size_t err_len, const char *what, const char *path, int e)
{
    char text[128];
    if (strerror_r(e, text, sizeof text) != 0)
        snprintf(text, sizeof text, "error %d", e);
    snprintf(err, err_len, "%s %s: %s", what, path, text);
}

static void release(file_replace *r)
{
    free(r->target);
    free(r->tmp);
    r->target = r->tmp = NULL;
    r->f = NULL;
}

/* The path to replace: the one given, or the file its symbolic link names. */
static char *resolve_target(const char *path)
{
    struct stat st;
    if (lstat(path, &st) == 0 && S_ISLNK(st.st_mode))
        return realpath(path, NULL);
    return strdup(path);
}

/* "<directory of target>/.ankle-XXXXXX" (malloc'd). */
static char *temp_template(const char *target)
{
    const char *slash = strrchr(target, '/');
    const size_t dir_len = slash ? (size_t)(slash - target) : 1;
    char *t = malloc(dir_len + sizeof TMP_NAME);
    if (!t)
        return NULL;
    if (slash)
        memcpy(t, target, dir_len);
    else
        t[0] = '.';
    memcpy(t + dir_len, TMP_NAME, sizeof TMP_NAME);
    return t;
}

static mode_t new_file_mode(void)
{
    const mode_t mask = umask(0);
    umask(mask);
    return 0666 & ~mask;
}

/* The target's state: 1 when it exists (*st filled), 0 when not, -1 with a
 * message when it cannot be replaced (not a regular file, cannot stat). */
static int target_state(const char *target, struct stat *st, char *err, size_t err_len)
{
    if (stat(target, st) != 0) {
        if (errno == ENOENT)
            return 0;
        errno_msg(err, err_len, "cannot stat", target, errno);
        return -1;
    }
    if (!S_ISREG(st->st_mode)) {
        snprintf(err, err_len, "%s is not a regular file", target);
        return -1;
    }
    return 1;
}

/* Give the temporary file the target's mode (and owner, when allowed). */
static int copy_attributes(int fd, int exists, const struct stat *st, const char *target, char *err,
                           size_t err_len)
{
    if (!exists) {
        if (fchmod(fd, new_file_mode()) != 0) {
            errno_msg(err, err_len, "cannot set the mode of a temporary file for", target, errno);
            return -1;
        }
        return 0;
    }
    if (fchmod(fd, st->st_mode & 07777) != 0) {
        errno_msg(err, err_len, "cannot set the mode of a temporary file for", target, errno);
        return -1;
    }
    if (st->st_uid != geteuid() || st->st_gid != getegid()) {
        /* Best effort: only a privileged caller may give a file away. */
        const int ignored = fchown(fd, st->st_uid, st->st_gid);
        (void)ignored;
    }
    return 0;
}

int file_replace_begin(file_replace *r, const char *path, char *err, size_t err_len)
{
    r->f = NULL;
    if (err_len > 0)
        err[0] = '\0';
    errno = 0;
    r->target = resolve_target(path);
    r->tmp = r->target ? temp_template(r->target) : NULL;
    if (!r->target || !r->tmp) {
        errno_msg(err, err_len, "cannot resolve", path, errno ? errno : ENOMEM);
        release(r);
        return -1;
    }
    struct stat st;
    const int exists = target_state(r->target, &st, err, err_len);
    if (exists < 0) {
        release(r);
        return -1;
    }
    const int fd = mkstemp(r->tmp);
    if (fd < 0) {
        errno_msg(err, err_len, "cannot create a temporary file beside", r->target, errno);
        release(r);
        return -1;
    }
    if (copy_attributes(fd, exists, &st, r->target, err, err_len) != 0 ||
        !(r->f = fdopen(fd, "w"))) {
        if (!r->f && err[0] == '\0')
            errno_msg(err, err_len, "cannot open", r->tmp, errno);
        close(fd);
        unlink(r->tmp);
        release(r);
        return -1;
    }
    return 0;
}

void file_replace_abort(file_replace *r)
{
    if (r->f)
        fclose(r->f);
    if (r->tmp)
        unlink(r->tmp);
    release(r);
}

/* fsync the directory holding path, so the rename itself is durable. */
static int sync_directory(const char *target, char *err, size_t err_len)
{
    char *dir = strdup(target);
    if (!dir) {
        snprintf(err, err_len, "out of memory");
        return -1;
    }
    char *slash = strrchr(dir, '/');
    if (slash == dir)
        slash[1] = '\0';
    else if (slash)
        *slash = '\0';
    const char *d = slash ? dir : ".";
    const int fd = open(d, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    const int rc = fd >= 0 && fsync(fd) == 0 ? 0 : -1;
    if (rc != 0)
        errno_msg(err, err_len, "replaced, but cannot sync the directory", d, errno);
    if (fd >= 0)
        close(fd);
    free(dir);
    return rc;
}

int file_replace_commit(file_replace *r, char *err, size_t err_len)
{
    FILE *f = r->f;
    r->f = NULL;
    /* A write that failed earlier left only the error flag; its errno may be gone. */
    const bool earlier = ferror(f) != 0;
    int e = 0;
    if (!earlier && fflush(f) != 0)
        e = errno;
    if (!earlier && e == 0 && fsync(fileno(f)) != 0)
        e = errno;
    if (fclose(f) != 0 && !earlier && e == 0)
        e = errno;
    if (earlier || e != 0) {
        if (earlier)
            snprintf(err, err_len, "cannot write a new %s: write error", r->target);
        else
            errno_msg(err, err_len, "cannot write a new", r->target, e);
        file_replace_abort(r);
        return -1;
    }
    if (rename(r->tmp, r->target) != 0) {
        errno_msg(err, err_len, "cannot rename the new file over", r->target, errno);
        file_replace_abort(r);
        return -1;
    }
    const int rc = sync_directory(r->target, err, err_len);
    release(r);
    return rc;
}
