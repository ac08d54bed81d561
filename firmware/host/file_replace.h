/* SPDX-License-Identifier: Apache-2.0 */
/*
 * Replace a file atomically, host side (the tools; never the real-time
 * path). The new content goes to a temporary file made with mkstemp in the
 * target's own directory; commit checks every write, flushes, fsyncs and
 * closes it, then renames it over the target and fsyncs the directory. On
 * any failure before the rename the target is untouched and the temporary
 * file removed: a reader sees the old file or the new one, never a part.
 *
 *   file_replace r;
 *   if (file_replace_begin(&r, path, err, sizeof err)) ...;
 *   fprintf(r.f, ...);                        any stdio writes
 *   if (file_replace_commit(&r, err, sizeof err)) ...;   or file_replace_abort(&r)
 *
 * A symbolic link is followed (the file it names is replaced, the link
 * stays). An existing target keeps its permission bits (and its owner when
 * the caller may set it); a new one gets 0666 less the umask, as fopen.
 */
#ifndef FIRMWARE_FILE_REPLACE_H
#define FIRMWARE_FILE_REPLACE_H

#include <stddef.h>
#include <stdio.h>

typedef struct {
    FILE *f;      /* write the new content here */
    char *target; /* the file that is replaced */
    char *tmp;    /* the temporary file, in the target's directory */
} file_replace;

/* 0 with r->f open for writing, or -1 with a message in err (no file made).
 * A target that exists must be a regular file. */
int file_replace_begin(file_replace *r, const char *path, char *err, size_t err_len);

/* Finish: 0 when the target now holds what was written, or -1 with a
 * message in err (the target untouched unless the message says it was
 * replaced). r is released either way. */
int file_replace_commit(file_replace *r, char *err, size_t err_len);

/* Give up: the temporary file is removed, the target untouched; r released. */
void file_replace_abort(file_replace *r);

#endif
