/* SPDX-License-Identifier: Apache-2.0 */
#include "hal/can_socketcan.h"

#include <errno.h>
#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include "hal/can_error.h"

/* hal/can_error.h names the kernel's wire values: they must be the same. */
_Static_assert(CAN_ERRF_TX_TIMEOUT == CAN_ERR_TX_TIMEOUT && CAN_ERRF_LOSTARB == CAN_ERR_LOSTARB &&
                   CAN_ERRF_CRTL == CAN_ERR_CRTL && CAN_ERRF_PROT == CAN_ERR_PROT &&
                   CAN_ERRF_TRX == CAN_ERR_TRX && CAN_ERRF_ACK == CAN_ERR_ACK &&
                   CAN_ERRF_BUSOFF == CAN_ERR_BUSOFF && CAN_ERRF_BUSERROR == CAN_ERR_BUSERROR &&
                   CAN_ERRF_RESTARTED == CAN_ERR_RESTARTED && CAN_ERRF_CNT == CAN_ERR_CNT,
               "error class bits differ from linux/can/error.h");
_Static_assert(CAN_ERRF_CRTL_RX_OVERFLOW == CAN_ERR_CRTL_RX_OVERFLOW &&
                   CAN_ERRF_CRTL_TX_OVERFLOW == CAN_ERR_CRTL_TX_OVERFLOW &&
                   CAN_ERRF_CRTL_RX_WARNING == CAN_ERR_CRTL_RX_WARNING &&
                   CAN_ERRF_CRTL_TX_WARNING == CAN_ERR_CRTL_TX_WARNING &&
                   CAN_ERRF_CRTL_RX_PASSIVE == CAN_ERR_CRTL_RX_PASSIVE &&
                   CAN_ERRF_CRTL_TX_PASSIVE == CAN_ERR_CRTL_TX_PASSIVE &&
                   CAN_ERRF_CRTL_ACTIVE == CAN_ERR_CRTL_ACTIVE,
               "controller error bits differ from linux/can/error.h");

#ifndef SO_RXQ_OVFL
#define SO_RXQ_OVFL 40
#endif

typedef struct {
    can_port port; /* first */
    int fd;
    can_stats stats;
} sc_port;

static uint64_t mono_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000u + (uint64_t)ts.tv_nsec / 1000u;
}

static can_status sc_send(can_port *p, const can_frame *f)
{
    sc_port *s = (sc_port *)p;
    if (!can_frame_valid(f) || f->error) {
        s->stats.tx_errors++;
        return CAN_E_ARG;
    }
    struct can_frame kf;
    memset(&kf, 0, sizeof kf);
    kf.can_id = (f->extended ? (f->id | CAN_EFF_FLAG) : f->id) | (f->remote ? CAN_RTR_FLAG : 0);
    kf.can_dlc = f->len;
    if (!f->remote)
        memcpy(kf.data, f->data, f->len);
    const ssize_t n = write(s->fd, &kf, sizeof kf);
    if (n == (ssize_t)sizeof kf) {
        s->stats.tx_frames++;
        return CAN_OK;
    }
    if (n < 0 && (errno == ENOBUFS || errno == EAGAIN)) {
        s->stats.tx_full++;
        return CAN_E_FULL;
    }
    s->stats.tx_errors++;
    if (n < 0 && (errno == ENETDOWN || errno == ENETUNREACH))
        return CAN_E_DOWN;
    return CAN_E_IO;
}

static can_status sc_recv(can_port *p, can_frame *f, int timeout_us)
{
    sc_port *s = (sc_port *)p;
    struct pollfd pfd = {.fd = s->fd, .events = POLLIN};
    const uint64_t deadline = mono_us() + (uint64_t)(timeout_us > 0 ? timeout_us : 0);
    for (;;) {
        const uint64_t now = mono_us();
        const int wait_ms = now >= deadline ? 0 : (int)((deadline - now + 999) / 1000);
        const int r = poll(&pfd, 1, wait_ms);
        if (r < 0 && errno == EINTR)
            continue;
        if (r < 0)
            return CAN_E_IO;
        if (r == 0)
            return CAN_E_AGAIN;
        break;
    }
    struct can_frame kf;
    char ctrl[CMSG_SPACE(sizeof(uint32_t))];
    struct iovec iov = {.iov_base = &kf, .iov_len = sizeof kf};
    struct msghdr msg = {
        .msg_iov = &iov, .msg_iovlen = 1, .msg_control = ctrl, .msg_controllen = sizeof ctrl};
    const ssize_t n = recvmsg(s->fd, &msg, MSG_DONTWAIT);
    if (n < 0)
        return (errno == EAGAIN || errno == EWOULDBLOCK) ? CAN_E_AGAIN : CAN_E_IO;
    if (n != (ssize_t)sizeof kf || kf.can_dlc > HAL_CAN_MAX_DLEN)
        return CAN_E_IO;
    for (struct cmsghdr *c = CMSG_FIRSTHDR(&msg); c; c = CMSG_NXTHDR(&msg, c))
        if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) {
            uint32_t dropped;
            memcpy(&dropped, CMSG_DATA(c), sizeof dropped);
            s->stats.rx_dropped = dropped;
        }
    memset(f, 0, sizeof *f);
    f->t_us = mono_us();
    f->len = kf.can_dlc;
    f->remote = (kf.can_id & CAN_RTR_FLAG) && !(kf.can_id & CAN_ERR_FLAG);
    if (!f->remote)
        memcpy(f->data, kf.data, kf.can_dlc); /* a remote frame carries no data */
    if (kf.can_id & CAN_ERR_FLAG) {
        f->error = true;
        f->id = kf.can_id & CAN_ERR_MASK;
        s->stats.error_frames++;
        if (f->id & CAN_ERR_BUSOFF)
            s->stats.bus_off++;
    } else {
        f->extended = (kf.can_id & CAN_EFF_FLAG) != 0;
        f->id = kf.can_id & (f->extended ? HAL_CAN_EFF_MASK : HAL_CAN_SFF_MASK);
    }
    s->stats.rx_frames++;
    return CAN_OK;
}

static void sc_stats(const can_port *p, can_stats *out)
{
    *out = ((const sc_port *)p)->stats;
}

static void sc_close(can_port *p)
{
    sc_port *s = (sc_port *)p;
    close(s->fd);
    free(s);
}

static const can_port_ops sc_ops = {sc_send, sc_recv, sc_stats, sc_close};

/* "what 'ifname' (strerror)", or "what (strerror)" without an interface. */
static can_port *fail(int fd, char *err, size_t n, const char *what, const char *ifname, int e)
{
    if (fd >= 0)
        close(fd);
    if (ifname)
        snprintf(err, n, "%s '%s' (%s)", what, ifname, strerror(e));
    else
        snprintf(err, n, "%s (%s)", what, strerror(e));
    return NULL;
}

can_port *can_socketcan_open(const char *ifname, const can_socketcan_id *ids, size_t n, char *err,
                             size_t err_len)
{
    if (!ifname || strlen(ifname) >= IFNAMSIZ || n > CAN_SOCKETCAN_MAX_IDS) {
        snprintf(err, err_len, "invalid interface name or too many IDs");
        return NULL;
    }
    const int fd = socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
    if (fd < 0) {
        const int e = errno;
        if (e == EAFNOSUPPORT || e == EPROTONOSUPPORT)
            return fail(fd, err, err_len, "this kernel has no CAN support", NULL, e);
        if (e == EPERM || e == EACCES)
            return fail(fd, err, err_len, "permission denied opening a CAN socket", NULL, e);
        return fail(fd, err, err_len, "cannot open a CAN socket", NULL, e);
    }
    struct ifreq ifr;
    memset(&ifr, 0, sizeof ifr);
    snprintf(ifr.ifr_name, sizeof ifr.ifr_name, "%s", ifname);
    if (ioctl(fd, SIOCGIFINDEX, &ifr) < 0)
        return fail(fd, err, err_len, "no such CAN interface", ifname, errno);

    struct can_filter filters[CAN_SOCKETCAN_MAX_IDS];
    for (size_t i = 0; i < n; i++) {
        filters[i].can_id = ids[i].extended ? (ids[i].id | CAN_EFF_FLAG) : ids[i].id;
        filters[i].can_mask =
            (ids[i].extended ? HAL_CAN_EFF_MASK : HAL_CAN_SFF_MASK) | CAN_EFF_FLAG | CAN_RTR_FLAG;
    }
    if (n > 0 && setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters,
                            (socklen_t)(n * sizeof filters[0])) < 0)
        return fail(fd, err, err_len, "cannot set CAN filters on", ifname, errno);
    /* every class hal/can_error.h sorts (bus errors arrive only with berr-reporting on) */
    const can_err_mask_t err_mask = CAN_ERR_TX_TIMEOUT | CAN_ERR_LOSTARB | CAN_ERR_CRTL |
                                    CAN_ERR_PROT | CAN_ERR_TRX | CAN_ERR_ACK | CAN_ERR_BUSOFF |
                                    CAN_ERR_BUSERROR | CAN_ERR_RESTARTED;
    if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) < 0)
        return fail(fd, err, err_len, "cannot enable CAN error frames on", ifname, errno);
    const int one = 1;
    if (setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one) < 0)
        return fail(fd, err, err_len, "cannot enable the drop counter on", ifname, errno);

    struct sockaddr_can addr;
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = ifr.ifr_ifindex;
    if (bind(fd, (struct sockaddr *)&addr, sizeof addr) < 0) {
        const int e = errno;
        if (e == EPERM || e == EACCES)
            return fail(fd, err, err_len, "permission denied binding", ifname, e);
        return fail(fd, err, err_len, "cannot bind", ifname, e);
    }
    can_port *p = can_socketcan_adopt(fd);
    if (!p)
        return fail(fd, err, err_len, "cannot set up the socket of", ifname, errno);
    return p;
}

can_port *can_socketcan_adopt(int fd)
{
    const int flags = fcntl(fd, F_GETFL);
    if (flags < 0 || fcntl(fd, F_SETFL, flags | O_NONBLOCK) < 0)
        return NULL;
    sc_port *s = calloc(1, sizeof *s);
    if (!s)
        return NULL;
    s->port.ops = &sc_ops;
    s->fd = fd;
    return &s->port;
}
