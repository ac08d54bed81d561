/* SPDX-License-Identifier: Apache-2.0 */
#include "firmware/profile_file.h"

#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "firmware/profile_bin.h"
#include "firmware/profile_yaml.h"

int profile_load_any(const char *path, float hw_torque_max_nm, prof_profile *out, char *err,
                     size_t err_len)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        snprintf(err, err_len, "%s: error: cannot open: %s", path, strerror(errno));
        return -1;
    }
    uint8_t buf[PROF_BIN_SIZE + 1];
    const size_t n = fread(buf, 1, sizeof buf, f);
    fclose(f);
    if (n >= 4 && memcmp(buf, "ANKP", 4) == 0) {
        const prof_bin_error e = prof_bin_decode(buf, n, hw_torque_max_nm, out);
        if (e == PROF_BIN_OK)
            return 0;
        snprintf(err, err_len, "%s: error: binary profile refused: %s", path,
                 prof_bin_error_text(e));
        return -1;
    }
    prof_yaml_error ye;
    if (prof_yaml_load_file(path, hw_torque_max_nm, out, &ye) == 0)
        return 0;
    prof_yaml_format_error(&ye, err, err_len);
    return -1;
}
