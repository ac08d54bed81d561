/* SPDX-License-Identifier: Apache-2.0 */
/*
 * Read a small configuration file (a profile, walker parameters) into memory,
 * host side. Only a regular file is read: a directory, a FIFO, a device or a
 * socket is refused with a message naming what it is, and never blocks (the
 * open is non-blocking, the type is checked on the open descriptor). The size
 * is checked before reading, and a file that changes size while it is read is
 * refused, so a half-written file is not taken for a whole one by accident.
 * Reentrant: no static state; safe from a non-real-time loader thread.
 */
#ifndef FIRMWARE_FILE_READ_H
#define FIRMWARE_FILE_READ_H

#include <stddef.h>

/* Read all of `path` (at most max_bytes bytes) into a new malloc'd buffer,
 * NUL-terminated after its *len bytes (the file may hold NUL bytes itself).
 * Returns 0 with *buf and *len set (the caller frees *buf), or -1 with
 * *buf = NULL and a message in err without the path, e.g. "is a directory",
 * "is not a regular file (a FIFO)", "too large (70000 bytes, at most 65536)",
 * "cannot open: No such file or directory". err is always terminated when
 * err_len > 0. */
int file_read_regular(const char *path, size_t max_bytes, char **buf, size_t *len, char *err,
                      size_t err_len);

#endif
