/* SPDX-License-Identifier: Apache-2.0 */
/*
 * ankle-fw's command line: a command, then its options (table-driven,
 * firmware/host/cli_opt.h). The device configuration (--config FILE, else
 * the compiled-in default) says what the device is; the options below it
 * override single values of it for this run (a note says so).
 *
 *   ankle-fw [run] --profile FILE [--config FILE] [--can IFACE] [...]
 *   ankle-fw selfcheck [--config FILE] [--can IFACE] [--tare]
 *   ankle-fw latency [--rate HZ] [--duration S]
 *   ankle-fw config default | check FILE | sign FILE | show FILE
 */
#ifndef FIRMWARE_LINUX_OPTIONS_H
#define FIRMWARE_LINUX_OPTIONS_H

#include <stdbool.h>
#include <stddef.h>

#include "firmware/host/device_config.h"

typedef enum {
    FW_CMD_RUN,
    FW_CMD_SELFCHECK,
    FW_CMD_ZERO,
    FW_CMD_MONITOR,
    FW_CMD_LATENCY,
    FW_CMD_CONFIG
} fw_command;

typedef struct {
    fw_command cmd;
    const char *config_action, *config_file; /* FW_CMD_CONFIG */
    const char *config, *can, *profile, *log, *telemetry, *ranges, *driver, *model;
    bool activate, tare;
    const char *histogram; /* FW_CMD_LATENCY: "us count" lines */
    double duration_s;
    /* overrides of the device configuration; NaN: not given */
    double rate_hz, ratio, direction, loadcell_scale, id, reply_id, loadcell_id;
    int cpu; /* --cpu: the tick's CPU, -1 when not given */
} fw_options;

#define FW_OPT_DEFAULT_CAN "can0"

/* 0: parsed; 2: usage error (message printed); -1: help or version printed. */
int fw_options_parse(int argc, char **argv, fw_options *o);

/* The configuration for this run: --config's file (or the default) with
 * the overrides applied and checked. 0, or an exit status with the reason
 * printed (1: the file, 2: an override). */
int fw_options_config(const fw_options *o, device_config *c);

#endif
