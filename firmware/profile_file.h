/* SPDX-License-Identifier: Apache-2.0 */
/* Load a profile file in either form: the binary form (starts with "ANKP")
 * or YAML. Host side. On failure *out is untouched and err holds
 * "FILE:LINE:COL: error: ..." (YAML) or "FILE: error: ..." (binary). */
#ifndef FIRMWARE_PROFILE_FILE_H
#define FIRMWARE_PROFILE_FILE_H

#include <stddef.h>

#include "control/profile.h"

int profile_load_any(const char *path, float hw_torque_max_nm, prof_profile *out, char *err,
                     size_t err_len);

#endif
