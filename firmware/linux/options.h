/* SPDX-License-Identifier: Apache-2.0 */
/* ankle-fw's command line: parsed and range-checked, nothing else. */
#ifndef FIRMWARE_LINUX_OPTIONS_H
#define FIRMWARE_LINUX_OPTIONS_H

#include <stdbool.h>

#include "hal/motor_mit.h"

typedef struct {
    const char *can, *driver, *profile, *log, *ranges;
    mit_model model;
    unsigned id, reply_id, loadcell_id;
    double rate_hz, duration_s, ratio, direction, loadcell_scale;
    bool activate;
} fw_options;

#define FW_OPT_LOADCELL_ID_DEFAULT 0xFFFFu /* the device default (hal/loadcell.h) */

/* 0: parsed; 2: usage error (message printed); -1: --help was printed. */
int fw_options_parse(int argc, char **argv, fw_options *o);

#endif
