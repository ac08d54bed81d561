/* SPDX-License-Identifier: Apache-2.0 */
/*
 * ankle-mitemu: the MIT drive emulator as a process, in real time, on a CAN
 * interface (vcan0 in the VM) or a unix: link to ankle-fw. The joint is a
 * stiff one-degree-of-freedom test fixture (inertia, spring, damper); a
 * load-cell node sends a walking-like load at a 1.1 s stride every 1 ms.
 * Exits after --duration seconds, or 2 s after the last frame it received.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sched.h>
#include <time.h>

#include "hal/can_socketcan.h"
#include "hal/can_unix.h"
#include "hal/loadcell.h"
#include "sim_plant/drives/mit_emulator.h"

#define MIT_EMU_FIFO_PRIORITY 70

static uint64_t now_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000u + (uint64_t)ts.tv_nsec / 1000u;
}

static double walking_load_n(double t_s)
{
    const double T = 1.1, st = 0.62 * T, u = fmod(t_s, T);
    if (u >= st)
        return 0.0;
    return 700.0 * sin(M_PI * u / st) + 50.0 * sin(u * 37.0);
}

int main(int argc, char **argv)
{
    const char *can = NULL;
    mit_model model = MIT_AK80_9;
    unsigned id = 1;
    double duration = 0;
    bool realtime = false;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (strcmp(a, "--help") == 0) {
            printf("usage: ankle-mitemu --can IFACE|unix:PATH [--model ak80-9] [--id 1] "
                   "[--duration S] [--realtime]\n"
                   "  --realtime  SCHED_FIFO priority %d (below ankle-fw's 80), as a drive's own\n"
                   "              controller would answer: tests on a busy machine\n",
                   MIT_EMU_FIFO_PRIORITY);
            return 0;
        } else if (strcmp(a, "--realtime") == 0) {
            realtime = true;
        } else if (strcmp(a, "--can") == 0 && v) {
            can = v, i++;
        } else if (strcmp(a, "--model") == 0 && v) {
            if (!mit_model_from_name(v, &model)) {
                fprintf(stderr, "ankle-mitemu: unknown model '%s'\n", v);
                return 2;
            }
            i++;
        } else if (strcmp(a, "--id") == 0 && v) {
            id = (unsigned)strtoul(v, NULL, 0), i++;
        } else if (strcmp(a, "--duration") == 0 && v) {
            duration = strtod(v, NULL), i++;
        } else {
            fprintf(stderr, "ankle-mitemu: unknown option %s\n", a);
            return 2;
        }
    }
    if (!can || id == 0 || id > HAL_CAN_SFF_MASK) {
        fprintf(stderr, "ankle-mitemu: --can is required and --id must be 1..2047\n");
        return 2;
    }
    if (realtime) {
        const struct sched_param sp = {.sched_priority = MIT_EMU_FIFO_PRIORITY};
        if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0)
            fprintf(stderr, "ankle-mitemu: warning: no SCHED_FIFO: %s\n", strerror(errno));
    }
    char err[300];
    can_port *p;
    if (strncmp(can, "unix:", 5) == 0) {
        p = can_unix_open(can + 5, 1, err, sizeof err);
    } else {
        const can_socketcan_id ids[] = {{id, false}};
        p = can_socketcan_open(can, ids, 1, err, sizeof err);
    }
    if (!p) {
        fprintf(stderr, "ankle-mitemu: %s: %s\n", can, err);
        return 1;
    }
    mit_emu_params prm;
    mit_emu_default_params(&prm, model, (uint8_t)id);
    mit_emu_state st;
    mit_emu_init(&st, &prm);
    loadcell_config lc;
    loadcell_default(&lc);
    const double inertia = 0.05 + (double)mit_emu_reflected_inertia(&prm);
    double angle = 0, vel = 0;
    const uint64_t t0 = now_us();
    uint64_t last = t0, next_load = t0, last_rx = 0;
    unsigned long replies = 0;
    for (;;) {
        const uint64_t t = now_us();
        if (duration > 0 && (double)(t - t0) * 1e-6 >= duration)
            break;
        if (last_rx && t - last_rx > 2000000)
            break;
        int wait = next_load > t ? (int)(next_load - t) : 0;
        can_frame in, reply;
        const can_status s = can_recv(p, &in, wait);
        const uint64_t tn = now_us();
        const float dt = fminf((float)(tn - last) * 1e-6f, 0.005f);
        last = tn;
        const float tau = mit_emu_step(&st, &prm, (float)angle, (float)vel, dt, tn);
        vel += (double)dt * ((double)tau - 2000.0 * angle - 20.0 * vel) / inertia;
        angle += (double)dt * vel;
        if (s == CAN_OK && mit_emu_receive(&st, &prm, &in, tn, &reply)) {
            last_rx = tn;
            if (can_send(p, &reply) == CAN_OK)
                replies++;
        }
        if (tn >= next_load) {
            can_frame lf;
            loadcell_encode(&lc, (float)walking_load_n((double)(tn - t0) * 1e-6), tn, &lf);
            can_send(p, &lf);
            next_load += 1000;
            if (next_load < tn)
                next_load = tn + 1000;
        }
    }
    printf("ankle-mitemu: %lu replies, %u commands, %u watchdog timeouts\n", replies, st.commands,
           st.timeouts);
    can_close(p);
    return 0;
}
