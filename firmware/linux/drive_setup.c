/* SPDX-License-Identifier: Apache-2.0 */
#include "firmware/linux/drive_setup.h"

#include <stdio.h>
#include <string.h>

#include "hal/can_unix.h"

#define UNIX_PREFIX "unix:"

void fw_drive_init(fw_drive *d, const device_config *c)
{
    if (c->drive == DEVICE_DRIVE_CIA402) {
        cia402_driver_init(&d->c4, &c->cia402, &c->tx);
        d->base = &d->c4.base;
    } else {
        mit_driver_init(&d->mit, &c->mit_ranges, (uint8_t)c->drive_id, c->reply_id, &c->tx);
        d->base = &d->mit.base;
    }
}

int fw_drive_rx_ids(const device_config *c, can_socketcan_id ids[FW_DRIVE_MAX_RX_IDS])
{
    int n = 0;
    if (c->drive == DEVICE_DRIVE_CIA402) {
        const uint32_t node = c->cia402.node;
        const uint32_t cob[] = {CIA402_COB_TPDO1, CIA402_COB_TPDO2, CIA402_COB_EMCY,
                                CIA402_COB_HEARTBEAT, CIA402_COB_SDO_TX};
        for (size_t i = 0; i < sizeof cob / sizeof cob[0]; i++)
            ids[n++] = (can_socketcan_id){cob[i] + node, false};
    } else {
        ids[n++] = (can_socketcan_id){c->reply_id, false};
    }
    ids[n++] = (can_socketcan_id){c->fw.loadcell.can_id, c->fw.loadcell.extended};
    return n;
}

void fw_drive_describe(const device_config *c, char *buf, size_t n)
{
    if (c->drive == DEVICE_DRIVE_CIA402)
        snprintf(buf, n, "CiA 402 node %u", (unsigned)c->cia402.node);
    else
        snprintf(buf, n, "MIT %s, motor ID %u, replies expected on ID 0x%03X",
                 mit_model_name(c->mit_model), (unsigned)c->drive_id, (unsigned)c->reply_id);
}

can_port *fw_open_can(const device_config *c, const char *name, char iface[16], char *err, size_t n)
{
    if (strncmp(name, UNIX_PREFIX, strlen(UNIX_PREFIX)) == 0) {
        snprintf(iface, 16, "unix0");
        return can_unix_open(name + strlen(UNIX_PREFIX), 0, err, n);
    }
    can_socketcan_id ids[FW_DRIVE_MAX_RX_IDS];
    const int k = fw_drive_rx_ids(c, ids);
    snprintf(iface, 16, "%s", name);
    return can_socketcan_open(name, ids, (size_t)k, err, n);
}
