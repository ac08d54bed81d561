/* SPDX-License-Identifier: Apache-2.0 */
#include "hal/can_unix.h"

#include <errno.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include "hal/can_socketcan.h"

/* The datagram socket reads and writes struct can_frame like a CAN_RAW
 * socket, so the SocketCAN backend does the framing; this wrapper only
 * connects to the peer once it exists. */
typedef struct {
    can_port port; /* first */
    can_port *inner;
    int fd;
    bool connected;
    struct sockaddr_un self, peer;
} ux_port;

static can_status ux_send(can_port *p, const can_frame *f)
{
    ux_port *u = (ux_port *)p;
    if (!u->connected)
        u->connected = connect(u->fd, (struct sockaddr *)&u->peer, sizeof u->peer) == 0;
    if (!u->connected)
        return CAN_E_DOWN; /* the other process is not there (yet) */
    const can_status s = can_send(u->inner, f);
    if (s == CAN_E_IO || s == CAN_E_DOWN)
        u->connected = false;
    return s;
}

static can_status ux_recv(can_port *p, can_frame *f, int timeout_us)
{
    return can_recv(((ux_port *)p)->inner, f, timeout_us);
}

static void ux_stats(const can_port *p, can_stats *out)
{
    can_get_stats(((const ux_port *)p)->inner, out);
}

static void ux_close(can_port *p)
{
    ux_port *u = (ux_port *)p;
    can_close(u->inner); /* closes fd */
    unlink(u->self.sun_path);
    free(u);
}

static const can_port_ops ux_ops = {ux_send, ux_recv, ux_stats, ux_close};

can_port *can_unix_open(const char *path, int role, char *err, size_t err_len)
{
    ux_port *u = calloc(1, sizeof *u);
    if (!u) {
        snprintf(err, err_len, "out of memory");
        return NULL;
    }
    u->self.sun_family = u->peer.sun_family = AF_UNIX;
    if (strlen(path) + 3 > sizeof u->self.sun_path || (role != 0 && role != 1)) {
        snprintf(err, err_len, "socket path too long or bad role");
        free(u);
        return NULL;
    }
    snprintf(u->self.sun_path, sizeof u->self.sun_path, "%s.%d", path, role);
    snprintf(u->peer.sun_path, sizeof u->peer.sun_path, "%s.%d", path, 1 - role);
    u->fd = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (u->fd < 0) {
        snprintf(err, err_len, "socket: %s", strerror(errno));
        free(u);
        return NULL;
    }
    unlink(u->self.sun_path);
    if (bind(u->fd, (struct sockaddr *)&u->self, sizeof u->self) < 0) {
        snprintf(err, err_len, "%s: %s", u->self.sun_path, strerror(errno));
        close(u->fd);
        free(u);
        return NULL;
    }
    u->inner = can_socketcan_adopt(u->fd);
    if (!u->inner) {
        snprintf(err, err_len, "out of memory");
        close(u->fd);
        free(u);
        return NULL;
    }
    u->port.ops = &ux_ops;
    return &u->port;
}
