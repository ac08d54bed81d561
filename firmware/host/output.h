/* SPDX-License-Identifier: Apache-2.0 */
/*
 * Checked output for the programs that write results. stdio keeps a sticky
 * error indicator per stream: a write that failed at any point (a full
 * disk, an I/O error, a closed pipe, /dev/full) is still seen when the
 * stream is flushed and closed here. So a writer writes freely and checks
 * once, where it closes the stream; what it wrote is only a result if that
 * check passed.
 */
#ifndef TOOLS_OUTPUT_H
#define TOOLS_OUTPUT_H

#include <stddef.h>
#include <stdio.h>

#define OUT_STDOUT_NAME "standard output"

/* Flush and close f (stdout too: nothing may be written to it afterwards).
 * Returns 0 if every write since f was opened reached the file; -1
 * otherwise, with "cannot write NAME: REASON" in err. A NULL f is nothing
 * to close: 0. f is closed in every case. */
int output_close(FILE *f, const char *name, char *err, size_t n);

/* output_close(stdout): 0, or -1 with the reason printed on stderr after
 * "PROGRAM: ". For the last line of a program's main. */
int output_close_stdout(const char *program);

#endif
