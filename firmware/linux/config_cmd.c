/* SPDX-License-Identifier: Apache-2.0 */
#include "firmware/linux/config_cmd.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firmware/host/file_read.h"
#include "firmware/host/file_replace.h"
#include "firmware/host/output.h"
#include "firmware/linux/drive_setup.h"

#define DEFAULT_HEADER                                                                             \
    "# SPDX-License-Identifier: Apache-2.0\n"                                                      \
    "# The device configuration of ankle-fw (firmware/host/device_config.h): an AK80-9 in MIT\n"   \
    "# mode behind 8:1, the pylon load cell on 0x120, a 72.2 kg participant, 1 kHz. Edit, then\n"  \
    "# `ankle-fw config sign FILE` (it checks every value and writes the checksum line).\n"

static int print_error(const sy_error *err)
{
    char m[700];
    sy_format_error(err, m, sizeof m);
    fprintf(stderr, "%s\n", m);
    return 1;
}

static void describe(const char *file, const device_config *c)
{
    char drive[120];
    fw_drive_describe(c, drive, sizeof drive);
    printf("%s: ok (%s: %s, ratio %g, direction %+d, %.1f kg, %.0f Hz)\n", file, c->name, drive,
           (double)c->tx.ratio, (int)c->tx.direction, (double)c->body_mass_kg,
           (double)c->fw.rate_hz);
}

int fw_config_rewrite(const char *file, const device_config *c)
{
    char *buf;
    size_t len;
    char msg[4400];
    if (file_read_regular(file, DEVICE_CONFIG_MAX_BYTES, &buf, &len, msg, sizeof msg)) {
        fprintf(stderr, "%s: error: %s\n", file, msg);
        return 1;
    }
    char *header = sy_leading_comments(buf, len);
    free(buf);
    file_replace r;
    int rc = header ? file_replace_begin(&r, file, msg, sizeof msg) : -1;
    if (!header)
        snprintf(msg, sizeof msg, "out of memory reading %s", file);
    if (rc == 0 && device_config_write(r.f, header, c) != 0) {
        file_replace_abort(&r);
        snprintf(msg, sizeof msg, "cannot write a new %s", file);
        rc = -1;
    } else if (rc == 0) {
        rc = file_replace_commit(&r, msg, sizeof msg);
    }
    free(header);
    if (rc != 0)
        fprintf(stderr, "ankle-fw: %s\n", msg);
    return rc != 0;
}

int fw_config_load_for_rewrite(const char *file, device_config *c)
{
    sy_error err;
    return device_config_load_file(file, c, &err) != 0 ? print_error(&err) : 0;
}

static int sign(const char *file)
{
    device_config c;
    sy_error err;
    sy_crc crc;
    if (device_config_load_unsigned(file, &c, &err, &crc) != 0)
        return print_error(&err);
    if (fw_config_rewrite(file, &c) != 0)
        return 1;
    describe(file, &c);
    printf("%s: signed; the checksum %s\n", file,
           crc == SY_CRC_VALID ? "was already valid" : "was missing or stale");
    return 0;
}

int fw_config_command(const fw_options *o)
{
    const char *a = o->config_action, *file = o->config_file;
    device_config c;
    sy_error err;
    if (strcmp(a, "default") == 0) {
        device_config_default(&c);
        if (device_config_write(stdout, DEFAULT_HEADER, &c) != 0)
            return 1;
        return output_close_stdout("ankle-fw") == 0 ? 0 : 1;
    }
    if (strcmp(a, "sign") == 0)
        return sign(file);
    if (device_config_load_file(file, &c, &err) != 0)
        return print_error(&err);
    if (strcmp(a, "check") == 0)
        describe(file, &c);
    else if (device_config_write(stdout, NULL, &c) != 0)
        return 1;
    return output_close_stdout("ankle-fw") == 0 ? 0 : 1;
}
