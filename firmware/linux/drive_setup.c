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

void fw_drive_counters(const fw_drive *d, const device_config *c, char *buf, size_t n)
{
    if (c->drive == DEVICE_DRIVE_MIT) {
        const mit_driver *m = &d->mit;
        snprintf(buf, n,
                 "%u enter commands, %u replies, %u bad replies, %u replies of other motors, %u "
                 "frames on other IDs, %u clamped and %u refused commands",
                 m->enter_commands, m->base.state.replies, m->bad_replies, m->foreign_replies,
                 m->foreign_ids, m->clamped_commands, m->refused_commands);
        return;
    }
    const cia402_driver *k = &d->c4;
    snprintf(buf, n,
             "mode download %s (%u sent, last abort 0x%08X), %u NMT starts, NMT state %u, "
             "heartbeat %s, state %s, %u EMCY (last 0x%04X), %u bad frames, %u clamped and %u "
             "refused commands",
             k->sdo_confirmed ? "confirmed" : "not confirmed", k->sdo_requests,
             (unsigned)k->sdo_abort_code, k->nmt_starts, (unsigned)k->nmt_state,
             k->heartbeat_seen ? "seen" : "never seen", cia402_state_name(k->state), k->emcy_count,
             (unsigned)k->last_emcy.code, k->bad_frames, k->clamped_commands, k->refused_commands);
}
