/* SPDX-License-Identifier: Apache-2.0 */
/* The version of the build: `git describe --always --dirty` when it was
 * built (build/gen/version.c, made by the Makefile), "unknown" outside git.
 * Every program prints it for --version and writes it into its logs,
 * reports and JSON, so a result names the code that made it. */
#ifndef FIRMWARE_HOST_VERSION_H
#define FIRMWARE_HOST_VERSION_H

extern const char ankle_version[];

#endif
