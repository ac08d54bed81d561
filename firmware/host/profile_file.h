/* SPDX-License-Identifier: Apache-2.0 */
/* Load a profile file in either form: the binary form (starts with "ANKP")
 * or YAML (firmware/host/profile_yaml.h), validated against the hardware torque
 * limit. Host side. The file is read once, with file_read_regular: it must
 * be a regular file of at most PROF_YAML_MAX_BYTES (a directory, FIFO or
 * device is refused at once, never blocks). Reentrant (no static buffers):
 * may run in a non-real-time loader thread. Returns 0 and fills *out, or -1
 * with *out untouched and err holding "FILE:LINE:COL: error: ..." (YAML) or
 * "FILE: error: ..." (binary, I/O). */
#ifndef FIRMWARE_PROFILE_FILE_H
#define FIRMWARE_PROFILE_FILE_H

#include <stddef.h>

#include "control/profile.h"

int profile_load_any(const char *path, float hw_torque_max_nm, prof_profile *out, char *err,
                     size_t err_len);

#endif
