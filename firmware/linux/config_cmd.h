/* SPDX-License-Identifier: Apache-2.0 */
/*
 * `ankle-fw config`: the device configuration file.
 *   default       print the compiled-in default configuration (signed)
 *   check FILE    load it as ankle-fw would; "FILE: ok (...)" or the error
 *   show FILE     the configuration it gives, every value, derived ones too
 *   sign FILE     after a hand edit: validate in full, rewrite canonically
 *                 with a fresh checksum, atomically, keeping the leading
 *                 comment lines; says what was signed
 */
#ifndef FIRMWARE_LINUX_CONFIG_CMD_H
#define FIRMWARE_LINUX_CONFIG_CMD_H

#include "firmware/host/device_config.h"
#include "firmware/linux/options.h"

/* The exit status: 0, 1 (the file), 2 (usage). */
int fw_config_command(const fw_options *o);

/* For a command that changes one value of the file (selfcheck --tare,
 * zero): the file as it is (signed, no command-line override), 0 or 1 with
 * the error on stderr; then c rewritten into it, canonical, signed,
 * atomically, its leading comments kept: 0 or 1 with the reason on stderr. */
int fw_config_load_for_rewrite(const char *file, device_config *c);
int fw_config_rewrite(const char *file, const device_config *c);

#endif
