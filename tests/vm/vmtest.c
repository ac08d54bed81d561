/* SPDX-License-Identifier: Apache-2.0 */
/*
 * Tests that need a real Linux CAN stack; run inside the QEMU VM
 * (tools/vm/socketcan-vm.sh), linked statically. Every check prints
 *   VMTEST PASS name | VMTEST FAIL name: reason
 * and the exit status is the number of failures.
 *   vmtest selftest IFACE         the SocketCAN backend against itself
 *   vmtest exchange IFACE CYCLES  host <-> MIT drive emulator process, 1 kHz
 *   vmtest controller A B         two real controllers (SJA1000) on one bus:
 *                                 across the bus, local echo, a full transmit
 *                                 queue, error frames sorted by class
 */
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "hal/can_error.h"
#include "hal/can_socketcan.h"
#include "hal/motor_mit.h"
#include "sim_plant/drives/mit_emulator.h"

static int failures;

static void result(const char *name, int ok, const char *why)
{
    if (ok)
        printf("VMTEST PASS %s\n", name);
    else
        printf("VMTEST FAIL %s: %s\n", name, why);
    fflush(stdout);
    failures += !ok;
}

static uint64_t now_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000u + (uint64_t)ts.tv_nsec / 1000u;
}

static can_port *open_or_die(const char *ifname, const can_socketcan_id *ids, size_t n)
{
    char err[256];
    can_port *p = can_socketcan_open(ifname, ids, n, err, sizeof err);
    if (!p) {
        printf("VMTEST FAIL open %s: %s\n", ifname, err);
        exit(100);
    }
    return p;
}

static can_frame std_frame(uint32_t id, uint32_t counter)
{
    can_frame f = {.id = id, .len = 8};
    memcpy(f.data, &counter, sizeof counter);
    return f;
}

static void selftest(const char *ifname)
{
    char err[200], why[256];
    /* a missing interface gives a clear error */
    can_port *none = can_socketcan_open("vcan9", NULL, 0, err, sizeof err);
    snprintf(why, sizeof why, "got '%s'", none ? "a port" : err);
    result("missing-interface-error", !none && strstr(err, "no such CAN interface 'vcan9'"), why);

    /* kernel filters: exact standard ID, extended with the same number refused */
    const can_socketcan_id only1[] = {{0x001, false}};
    can_port *a = open_or_die(ifname, only1, 1);
    can_port *b = open_or_die(ifname, NULL, 0);
    can_frame f = std_frame(0x002, 0);
    can_send(b, &f);
    f = std_frame(0x001, 0);
    f.extended = true;
    can_send(b, &f);
    f = std_frame(0x001, 42);
    can_send(b, &f);
    can_frame got;
    int n = 0, ok = 1;
    while (can_recv(a, &got, 20000) == CAN_OK) {
        n++;
        ok &= got.id == 0x001 && !got.extended && got.data[0] == 42;
    }
    snprintf(why, sizeof why, "%d frames passed the filter", n);
    result("kernel-filter", n == 1 && ok, why);

    /* 10,000 round trips, in order */
    const can_socketcan_id only2[] = {{0x002, false}};
    can_port *c = open_or_die(ifname, only2, 1);
    int lost = 0, order = 0;
    for (uint32_t i = 0; i < 10000; i++) {
        f = std_frame(0x001, i);
        can_send(b, &f);
        if (can_recv(a, &got, 100000) != CAN_OK) {
            lost++;
            continue;
        }
        got.id = 0x002;
        can_send(a, &got);
        if (can_recv(c, &got, 100000) != CAN_OK) {
            lost++;
            continue;
        }
        uint32_t v;
        memcpy(&v, got.data, sizeof v);
        order += v != i;
    }
    snprintf(why, sizeof why, "%d lost, %d out of order", lost, order);
    result("round-trips-10000", lost == 0 && order == 0, why);

    /* receive timeout */
    const uint64_t t0 = now_us();
    const can_status s = can_recv(a, &got, 2000);
    const uint64_t waited = now_us() - t0;
    snprintf(why, sizeof why, "status %d after %llu us", s, (unsigned long long)waited);
    result("recv-timeout", s == CAN_E_AGAIN && waited >= 1500 && waited < 200000, why);

    /* the socket's drop counter: a reader that falls behind */
    can_port *slow = open_or_die(ifname, only1, 1);
    for (uint32_t i = 0; i < 20000; i++) {
        f = std_frame(0x001, i);
        can_send(b, &f);
    }
    can_stats st;
    while (can_recv(slow, &got, 1000) == CAN_OK)
        ;
    /* the kernel reports the count with frames queued after the drops */
    f = std_frame(0x001, 20000);
    can_send(b, &f);
    while (can_recv(slow, &got, 20000) == CAN_OK)
        ;
    can_get_stats(slow, &st);
    snprintf(why, sizeof why, "rx_dropped %llu, rx %llu", (unsigned long long)st.rx_dropped,
             (unsigned long long)st.rx_frames);
    result("drop-counter", st.rx_dropped > 0 && st.rx_dropped + st.rx_frames == 20001, why);
    while (can_recv(a, &got, 0) == CAN_OK)
        ;

    /* invalid frames are refused before the kernel sees them */
    f = std_frame(0x900, 0);
    result("invalid-id-refused", can_send(b, &f) == CAN_E_ARG, "accepted");
    printf("VMTEST NOTE vcan has no error frames, bus-off or transmit queue: the backend's "
           "handling of those is tested on the host through can_socketcan_adopt\n");
    can_close(slow);
    can_close(c);
    can_close(b);
    can_close(a);
}

/* The drive: the MIT emulator on a 1-DOF joint (inertia, a soft spring). */
static void emulator_process(const char *ifname, uint8_t id, volatile sig_atomic_t *stop)
{
    (void)stop;
    const can_socketcan_id ids[] = {{id, false}};
    can_port *p = open_or_die(ifname, ids, 1);
    mit_emu_params prm;
    mit_emu_default_params(&prm, MIT_AK80_9, id);
    mit_emu_state st;
    mit_emu_init(&st, &prm);
    double angle = 0, vel = 0;
    uint64_t last = now_us();
    for (;;) {
        can_frame in, reply;
        const can_status s = can_recv(p, &in, 200000);
        const uint64_t t = now_us();
        const float dt = (float)(t - last) * 1e-6f;
        last = t;
        const float tau = mit_emu_step(&st, &prm, (float)angle, (float)vel, fminf(dt, 0.01f), t);
        const double inertia = 0.02 + (double)mit_emu_reflected_inertia(&prm);
        vel += (double)dt * ((double)tau - 200.0 * angle - 2.0 * vel) / inertia;
        angle += (double)dt * vel;
        if (s == CAN_E_AGAIN)
            break; /* the host has finished */
        if (s == CAN_OK && mit_emu_receive(&st, &prm, &in, t, &reply))
            can_send(p, &reply);
    }
    can_close(p);
    _exit(0);
}

static void exchange(const char *ifname, int cycles)
{
    const uint8_t id = 1;
    const pid_t child = fork();
    if (child == 0)
        emulator_process(ifname, id, NULL);
    usleep(100000);
    const can_socketcan_id ids[] = {{0x000, false}};
    can_port *host = open_or_die(ifname, ids, 1);
    mit_driver drv;
    const motor_transmission tx = {8.0f, 1.0f, 0.0f};
    mit_driver_init(&drv, mit_model_ranges(MIT_AK80_9), id, 0x000, &tx);
    can_frame out[2], got;
    bool ready = false;
    drv.base.ops->start(&drv.base, now_us(), out, 2, &ready);
    can_send(host, &out[0]);
    can_recv(host, &got, 100000);

    int missing = 0, late = 0;
    double max_err = 0;
    motor_state joint = {0};
    struct timespec next;
    clock_gettime(CLOCK_MONOTONIC, &next);
    for (int k = 0; k < cycles; k++) {
        next.tv_nsec += 1000000;
        if (next.tv_nsec >= 1000000000) {
            next.tv_nsec -= 1000000000;
            next.tv_sec++;
        }
        const float tau_cmd = 40.0f * sinf((float)k * 0.0057f); /* joint N*m */
        const motor_command cmd = {.torque_nm = tau_cmd};
        const int nf = motor_send(&drv.base, &cmd, now_us(), out, 2);
        if (nf != 1 || can_send(host, &out[0]) != CAN_OK) {
            missing++;
            continue;
        }
        if (can_recv(host, &got, 20000) != CAN_OK || !motor_receive(&drv.base, &got, &joint)) {
            missing++;
            continue;
        }
        /* the reply reports the torque of the previous command (lag, one cycle) */
        if (k > 10)
            max_err = fmax(max_err, fabs((double)joint.torque_nm - 40.0 * sin((k - 1) * 0.0057)));
        if (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, NULL) != 0)
            late++;
    }
    drv.base.ops->stop(&drv.base, now_us(), out, 2);
    can_send(host, &out[0]);
    char why[200];
    snprintf(why, sizeof why, "%d of %d replies missing, torque error up to %.2f N*m, %llu foreign",
             missing, cycles, max_err, (unsigned long long)drv.foreign_replies);
    printf("VMTEST NOTE exchange: %s\n", why);
    /* TCG emulation is slow and not real time: require 99 % of replies, and
     * torque within the emulator's current lag plus one cycle. */
    result("mit-exchange", missing <= cycles / 100 && max_err < 6.0 && drv.foreign_replies == 0,
           why);
    int status = 0;
    waitpid(child, &status, 0);
    result("emulator-exit", WIFEXITED(status) && WEXITSTATUS(status) == 0, "emulator crashed");
    can_close(host);
}

/* Frames sent on a arrive on b (the bus), and on a second socket of a (the
 * kernel's local echo), in order. */
static void across_the_bus(const char *a_name, const char *b_name)
{
    can_port *a = open_or_die(a_name, NULL, 0), *a2 = open_or_die(a_name, NULL, 0);
    can_port *b = open_or_die(b_name, NULL, 0);
    int got_b = 0, got_echo = 0, order = 0;
    for (uint32_t i = 0; i < 200; i++) {
        can_frame f = std_frame(0x123, i), g;
        while (can_send(a, &f) == CAN_E_FULL)
            usleep(1000);
        if (can_recv(b, &g, 100000) == CAN_OK && !g.error) {
            uint32_t v;
            memcpy(&v, g.data, sizeof v);
            got_b++;
            order += v != i;
        }
        if (can_recv(a2, &g, 100000) == CAN_OK && !g.error && g.id == 0x123)
            got_echo++;
    }
    char why[160];
    snprintf(why, sizeof why, "%d of 200 across, %d echoed, %d out of order", got_b, got_echo,
             order);
    printf("VMTEST NOTE controller: %s\n", why);
    result("controller-across-the-bus", got_b == 200 && order == 0, why);
    result("controller-local-echo", got_echo == 200, why);
    can_close(a);
    can_close(a2);
    can_close(b);
}

/* A burst of 5000 frames through the real transmit path (run with the
 * default txqueuelen of 10): a send is accepted or refused as full (CAN_E_FULL,
 * ENOBUFS), never an I/O error, and sends work again afterwards. QEMU's
 * SJA1000 completes a transmission at once, so under -icount the queue may
 * not fill: how many were refused goes to the note. The receiver that does
 * not read meanwhile loses frames from its socket buffer and its drop counter
 * says how many: every frame accepted is received or counted. Every error
 * frame sorts into a known class. */
static void full_queue(const char *a_name, const char *b_name)
{
    can_port *a = open_or_die(a_name, NULL, 0), *b = open_or_die(b_name, NULL, 0);
    int full = 0, other = 0, sent = 0;
    for (uint32_t i = 0; i < 5000; i++) {
        const can_frame f = std_frame(0x321, i);
        const can_status st = can_send(a, &f);
        sent += st == CAN_OK;
        full += st == CAN_E_FULL;
        other += st != CAN_OK && st != CAN_E_FULL;
    }
    usleep(2000000); /* 5000 frames at 1 Mbit/s take about 0.6 s */
    uint32_t classes = 0;
    int errors = 0, frames = 0;
    can_frame g;
    can_status after = CAN_E_IO; /* the sends after the burst */
    for (uint32_t pass = 0; pass < 3; pass++) {
        /* the drop count comes with the first frame queued after the drops */
        const can_frame f = std_frame(0x321, 10000 + pass);
        if (pass > 0) {
            after = can_send(a, &f);
            sent += after == CAN_OK;
        }
        while (can_recv(b, &g, 200000) == CAN_OK) {
            frames += !g.error;
            if (g.error) {
                errors++;
                classes |= can_error_classes(&g);
            }
        }
    }
    while (can_recv(a, &g, 0) == CAN_OK)
        if (g.error) {
            errors++;
            classes |= can_error_classes(&g);
        }
    can_stats bst;
    can_get_stats(b, &bst);
    char why[360], names[160] = "";
    size_t at = 0;
    for (int c = 0; c < CAN_EC_COUNT; c++)
        if (classes & (1u << c))
            at += (size_t)snprintf(names + at, sizeof names - at, " %s",
                                   can_error_class_name((can_error_class)c));
    snprintf(why, sizeof why,
             "5000 sent at once: %d queued, %d refused full, %d other errors; %d received, %llu "
             "dropped by the receiver's socket; send after the drain %s; %d error frames "
             "(classes:%s)",
             sent, full, other, frames, (unsigned long long)bst.rx_dropped, can_status_text(after),
             errors, at ? names : " none");
    printf("VMTEST NOTE controller: %s\n", why);
    result("controller-burst", sent + full >= 5000 && other == 0 && after == CAN_OK, why);
    result("controller-received-or-counted", (uint64_t)frames + bst.rx_dropped == (uint64_t)sent,
           why);
    result("controller-error-classes-known",
           (classes & (1u << CAN_EC_CONTROLLER)) == 0 && (classes & (1u << CAN_EC_BUS_OFF)) == 0,
           why);
    can_close(a);
    can_close(b);
}

int main(int argc, char **argv)
{
    if (argc >= 3 && strcmp(argv[1], "selftest") == 0) {
        selftest(argv[2]);
    } else if (argc >= 4 && strcmp(argv[1], "exchange") == 0) {
        exchange(argv[2], atoi(argv[3]));
    } else if (argc >= 4 && strcmp(argv[1], "controller") == 0) {
        across_the_bus(argv[2], argv[3]);
        full_queue(argv[2], argv[3]);
    } else {
        fprintf(stderr, "usage: vmtest selftest IFACE | exchange IFACE CYCLES | controller A B\n");
        return 2;
    }
    return failures;
}
