/* SPDX-License-Identifier: Apache-2.0 */
/*
 * LD_PRELOAD shim for the firmware tests: makes opening a matching path take
 * a long time, as a hung NFS or FUSE mount would. Environment:
 *   SLOW_OPEN_MATCH     substring of the paths to delay (required)
 *   SLOW_OPEN_MS        delay in milliseconds (default 3000)
 *   SLOW_OPEN_AFTER_MS  only delay opens this long after the program started
 *                       (default 0: every matching open)
 *   SLOW_OPEN_COUNT     delay only this many matching opens (default: all)
 * Interposes open, open64, openat, openat64, fopen and fopen64.
 */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static struct timespec loaded_at;

__attribute__((constructor)) static void remember_start(void)
{
    clock_gettime(CLOCK_MONOTONIC, &loaded_at);
}

static long env_ms(const char *name, long dflt)
{
    const char *v = getenv(name);
    return v ? strtol(v, NULL, 10) : dflt;
}

static void maybe_stall(const char *path)
{
    const char *match = getenv("SLOW_OPEN_MATCH");
    if (!match || !path || !strstr(path, match))
        return;
    struct timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    const long since_ms =
        (now.tv_sec - loaded_at.tv_sec) * 1000 + (now.tv_nsec - loaded_at.tv_nsec) / 1000000;
    if (since_ms < env_ms("SLOW_OPEN_AFTER_MS", 0))
        return;
    static long stalled;
    const long count = env_ms("SLOW_OPEN_COUNT", -1);
    if (count >= 0 && stalled >= count)
        return;
    stalled++;
    const long ms = env_ms("SLOW_OPEN_MS", 3000);
    const struct timespec d = {ms / 1000, (ms % 1000) * 1000000};
    struct timespec rem = d;
    while (nanosleep(&rem, &rem) != 0)
        ;
}

#define FORWARD_OPEN(name, ...)                                                                    \
    static int (*real)(__VA_ARGS__);                                                               \
    if (!real)                                                                                     \
    real = (int (*)(__VA_ARGS__))dlsym(RTLD_NEXT, name)

int open(const char *path, int flags, ...);
int open(const char *path, int flags, ...)
{
    va_list ap;
    va_start(ap, flags);
    const mode_t mode = (flags & O_CREAT) ? (mode_t)va_arg(ap, int) : 0;
    va_end(ap);
    maybe_stall(path);
    FORWARD_OPEN("open", const char *, int, ...);
    return real(path, flags, mode);
}

int open64(const char *path, int flags, ...);
int open64(const char *path, int flags, ...)
{
    va_list ap;
    va_start(ap, flags);
    const mode_t mode = (flags & O_CREAT) ? (mode_t)va_arg(ap, int) : 0;
    va_end(ap);
    maybe_stall(path);
    FORWARD_OPEN("open64", const char *, int, ...);
    return real(path, flags, mode);
}

int openat(int dir, const char *path, int flags, ...);
int openat(int dir, const char *path, int flags, ...)
{
    va_list ap;
    va_start(ap, flags);
    const mode_t mode = (flags & O_CREAT) ? (mode_t)va_arg(ap, int) : 0;
    va_end(ap);
    maybe_stall(path);
    FORWARD_OPEN("openat", int, const char *, int, ...);
    return real(dir, path, flags, mode);
}

int openat64(int dir, const char *path, int flags, ...);
int openat64(int dir, const char *path, int flags, ...)
{
    va_list ap;
    va_start(ap, flags);
    const mode_t mode = (flags & O_CREAT) ? (mode_t)va_arg(ap, int) : 0;
    va_end(ap);
    maybe_stall(path);
    FORWARD_OPEN("openat64", int, const char *, int, ...);
    return real(dir, path, flags, mode);
}

FILE *fopen(const char *path, const char *mode);
FILE *fopen(const char *path, const char *mode)
{
    static FILE *(*real)(const char *, const char *);
    if (!real)
        real = (FILE * (*)(const char *, const char *)) dlsym(RTLD_NEXT, "fopen");
    maybe_stall(path);
    return real(path, mode);
}

FILE *fopen64(const char *path, const char *mode);
FILE *fopen64(const char *path, const char *mode)
{
    static FILE *(*real)(const char *, const char *);
    if (!real)
        real = (FILE * (*)(const char *, const char *)) dlsym(RTLD_NEXT, "fopen64");
    maybe_stall(path);
    return real(path, mode);
}
