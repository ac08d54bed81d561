/* SPDX-License-Identifier: Apache-2.0 */
/* The drive emulators behind one interface (sil_drive_ops): the MIT-mode
 * AK80-9 and the CiA 402 CST drive. Each names the bus ids of the firmware's
 * node and its own, sets up the firmware-side driver, answers the frames that
 * reached it (carrying an armed angle spike) and steps its actuator. */
#include <string.h>

#include "sim_plant/sil/sil_world.h"

/* ---- MIT ---------------------------------------------------------------------- */

static void mit_node_ids(const sil_world *w, uint32_t host[8], int *n_host, uint32_t drive[8],
                         int *n_drive)
{
    host[0] = w->ep.reply_can_id;
    host[1] = w->cfg.loadcell.can_id;
    *n_host = 2;
    drive[0] = w->ep.id;
    *n_drive = 1;
}

static motor_driver *mit_firmware_driver(sil_world *w)
{
    mit_driver_init(&w->mit, &w->ep.ranges, 1, w->ep.reply_can_id, &w->ep.tx);
    return &w->mit.base;
}

static void mit_answer(sil_world *w, uint64_t t_us, sil_result *r)
{
    const double t_s = (double)t_us * 1e-6;
    can_frame in, reply;
    while (can_recv(&w->drive->port, &in, 0) == CAN_OK)
        if (mit_emu_receive(&w->es, &w->ep, &in, t_us, &reply)) {
            const bool spiked = w->fs.spike >= 0;
            if (spiked)
                sil_spike_mit_reply(w, &reply);
            sil_drive_send(w, &reply, spiked, t_s, r);
        }
}

static double mit_step(sil_world *w, float theta_rad, float omega_rad_s, float h_s, uint64_t t_us)
{
    return mit_emu_step(&w->es, &w->ep, theta_rad, omega_rad_s, h_s, t_us);
}

static double mit_inertia(const sil_world *w)
{
    return mit_emu_reflected_inertia(&w->ep);
}

static const sil_drive_ops mit_ops = {mit_node_ids, mit_firmware_driver, mit_answer, mit_step,
                                      mit_inertia};

/* ---- CiA 402 ------------------------------------------------------------------- */

static void c4_node_ids(const sil_world *w, uint32_t host[8], int *n_host, uint32_t drive[8],
                        int *n_drive)
{
    const uint32_t nd = w->cp.cfg.node, hn = w->cp.cfg.host_node;
    const uint32_t h[] = {CIA402_COB_TPDO1 + nd,  CIA402_COB_TPDO2 + nd,
                          CIA402_COB_EMCY + nd,   CIA402_COB_HEARTBEAT + nd,
                          CIA402_COB_SDO_TX + nd, w->cfg.loadcell.can_id};
    const uint32_t d[] = {CIA402_COB_NMT, CIA402_COB_SYNC, CIA402_COB_RPDO1 + nd,
                          CIA402_COB_SDO_RX + nd, CIA402_COB_HEARTBEAT + hn};
    *n_host = (int)(sizeof h / sizeof h[0]);
    *n_drive = (int)(sizeof d / sizeof d[0]);
    memcpy(host, h, sizeof h);
    memcpy(drive, d, sizeof d);
}

static motor_driver *c4_firmware_driver(sil_world *w)
{
    cia402_driver_init(&w->c4, &w->cp.cfg, &w->cp.tx);
    return &w->c4.base;
}

/* The frames of one emulator call; the TPDO2 carries the spike if the call
 * consumed it, and a lost one re-arms it for the next TPDO2. */
static void c4_send_all(sil_world *w, const can_frame *out, int n, bool spike_consumed, double t_s,
                        sil_result *r)
{
    const uint32_t tpdo2 = CIA402_COB_TPDO2 + w->cp.cfg.node;
    for (int j = 0; j < n; j++)
        sil_drive_send(w, &out[j], spike_consumed && out[j].id == tpdo2, t_s, r);
    if (spike_consumed && w->fs.spike >= 0)
        sil_rearm_c4_spike(w);
}

static void c4_answer(sil_world *w, uint64_t t_us, sil_result *r)
{
    const double t_s = (double)t_us * 1e-6;
    can_frame in, out[4];
    while (can_recv(&w->drive->port, &in, 0) == CAN_OK) {
        const bool armed = w->fs.spike >= 0 && w->cs.p_spike_rad != 0.0f;
        const int k = cia402_emu_receive(&w->cs, &w->cp, &in, t_us, out, 4);
        c4_send_all(w, out, k, armed && w->cs.p_spike_rad == 0.0f, t_s, r);
    }
    const int k = cia402_emu_poll(&w->cs, &w->cp, t_us, out, 4);
    c4_send_all(w, out, k, false, t_s, r);
}

static double c4_step(sil_world *w, float theta_rad, float omega_rad_s, float h_s, uint64_t t_us)
{
    (void)t_us;
    return cia402_emu_step(&w->cs, &w->cp, theta_rad, omega_rad_s, h_s);
}

static double c4_inertia(const sil_world *w)
{
    return cia402_emu_reflected_inertia(&w->cp);
}

static const sil_drive_ops c4_ops = {c4_node_ids, c4_firmware_driver, c4_answer, c4_step,
                                     c4_inertia};

const sil_drive_ops *sil_drive_by_name(const char *name)
{
    if (strcmp(name, "mit") == 0)
        return &mit_ops;
    if (strcmp(name, "cia402") == 0)
        return &c4_ops;
    return NULL;
}
