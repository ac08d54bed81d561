/* SPDX-License-Identifier: Apache-2.0 */
#include "firmware/host/profile_file.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firmware/host/file_read.h"
#include "firmware/profile_bin.h"
#include "firmware/host/profile_yaml.h"

#define BIN_MAGIC     "ANKP"
#define BIN_MAGIC_LEN 4

int profile_load_any(const char *path, float hw_torque_max_nm, prof_profile *out, char *err,
                     size_t err_len)
{
    /* One read of the file for both forms: what is checked is what is used. */
    char *buf;
    size_t len;
    char why[256];
    if (file_read_regular(path, PROF_YAML_MAX_BYTES, &buf, &len, why, sizeof why)) {
        snprintf(err, err_len, "%s: error: %s", path, why);
        return -1;
    }
    int rc = 0;
    if (len >= BIN_MAGIC_LEN && memcmp(buf, BIN_MAGIC, BIN_MAGIC_LEN) == 0) {
        const prof_bin_error e = prof_bin_decode((const uint8_t *)buf, len, hw_torque_max_nm, out);
        if (e != PROF_BIN_OK) {
            snprintf(err, err_len,
                     "%s: error: binary profile refused: %s (%zu bytes, the form has %d)", path,
                     prof_bin_error_text(e), len, PROF_BIN_SIZE);
            rc = -1;
        }
    } else {
        prof_yaml_error ye;
        rc = prof_yaml_load_buffer(path, buf, len, hw_torque_max_nm, out, &ye);
        if (rc != 0)
            prof_yaml_format_error(&ye, err, err_len);
    }
    free(buf);
    return rc;
}
