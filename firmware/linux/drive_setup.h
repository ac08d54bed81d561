/* SPDX-License-Identifier: Apache-2.0 */
/* The firmware-side driver a device configuration names (MIT or CiA 402),
 * and the CAN IDs the firmware must hear for it. */
#ifndef FIRMWARE_LINUX_DRIVE_SETUP_H
#define FIRMWARE_LINUX_DRIVE_SETUP_H

#include "firmware/host/device_config.h"
#include "hal/can_socketcan.h"

#define FW_DRIVE_MAX_RX_IDS 8

typedef struct {
    mit_driver mit;
    cia402_driver c4;
    motor_driver *base; /* the one in use */
} fw_drive;

void fw_drive_init(fw_drive *d, const device_config *c);

/* The IDs of the drive's frames and the load cell's, for a kernel filter;
 * returns how many (at most FW_DRIVE_MAX_RX_IDS). */
int fw_drive_rx_ids(const device_config *c, can_socketcan_id ids[FW_DRIVE_MAX_RX_IDS]);

/* Open the CAN interface `name` (SocketCAN, kernel-filtered to the drive's
 * and the load cell's IDs) or "unix:PATH" (role 0 of the local link); the
 * interface name for a candump log goes to iface. NULL with err set. */
can_port *fw_open_can(const device_config *c, const char *name, char iface[16], char *err,
                      size_t n);

/* "MIT ak80-9, ID 1, replies on 0x000" / "CiA 402 node 1": for messages. */
void fw_drive_describe(const device_config *c, char *buf, size_t n);

/* The driver's own counters, one line for the exit summary and the
 * bring-up failure: MIT enter commands, bad replies, replies of other
 * motors, frames on other IDs; CiA 402 the mode download (confirmed, the
 * last abort code), NMT starts, the node's NMT state, EMCYs and the last
 * code, bad frames, refused and clamped commands. */
void fw_drive_counters(const fw_drive *d, const device_config *c, char *buf, size_t n);

#endif
