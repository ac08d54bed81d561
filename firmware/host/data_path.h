/* SPDX-License-Identifier: Apache-2.0 */
/*
 * The files a program ships with (the default profile, the walker's
 * parameter sets) are found beside the program, not in the working
 * directory: for PROGRAM_DIR/PROGRAM, in PROGRAM_DIR/.. (the source tree
 * when it runs from build/ or build-arm64/), then in ANKLE_CTL_DATADIR when
 * the build defines it (an install). A path the user gives on the command
 * line is theirs and stays relative to the working directory.
 */
#ifndef FIRMWARE_HOST_DATA_PATH_H
#define FIRMWARE_HOST_DATA_PATH_H

#include <stddef.h>

/* The readable file for rel (e.g. "profiles/pow.yaml") in out: 0, or -1
 * when none of the places has it (out then holds rel itself: a program
 * embedding the library, python3 say, lives elsewhere, and its caller may
 * run from the tree). */
int data_path(const char *rel, char *out, size_t n);

#endif
