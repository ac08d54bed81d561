/* SPDX-License-Identifier: Apache-2.0 */
/*
 * CAN transport interface. A backend (can_socketcan, can_loopback) fills a
 * can_port with its operations; callers use only the functions below.
 * Frames carry a monotonic timestamp in microseconds (the receive time, or
 * the send time for frames handed to can_send).
 */
#ifndef HAL_CAN_H
#define HAL_CAN_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define HAL_CAN_MAX_DLEN 8
#define HAL_CAN_SFF_MASK 0x7FFu
#define HAL_CAN_EFF_MASK 0x1FFFFFFFu

typedef struct {
    uint32_t id; /* 11-bit, or 29-bit when extended */
    bool extended;
    bool error;  /* a controller error frame (SocketCAN CAN_ERR_FLAG); id holds the class */
    bool remote; /* a remote frame (CAN_RTR_FLAG): a request without data; len is the DLC it
                    carries and data means nothing (never decode it); never an error frame */
    uint8_t len; /* 0..8 */
    uint8_t data[HAL_CAN_MAX_DLEN];
    uint64_t t_us;
} can_frame;

typedef enum {
    CAN_OK = 0,
    CAN_E_AGAIN, /* no frame within the timeout */
    CAN_E_FULL,  /* transmit queue full (ENOBUFS): a comms problem; do not resend old data */
    CAN_E_DOWN,  /* bus off or interface down */
    CAN_E_IO,    /* any other I/O error */
    CAN_E_ARG,   /* invalid frame or argument */
} can_status;

typedef struct {
    uint64_t tx_frames;
    uint64_t rx_frames;
    uint64_t tx_full;      /* sends refused with a full queue */
    uint64_t tx_errors;    /* other failed sends */
    uint64_t rx_dropped;   /* frames the kernel (or bus) dropped before we read them */
    uint64_t error_frames; /* controller error frames received */
    uint64_t bus_off;      /* bus-off events seen */
} can_stats;

typedef struct can_port can_port;

typedef struct {
    can_status (*send)(can_port *p, const can_frame *f);
    can_status (*recv)(can_port *p, can_frame *f, int timeout_us);
    void (*stats)(const can_port *p, can_stats *out);
    void (*close)(can_port *p);
} can_port_ops;

struct can_port {
    const can_port_ops *ops;
};

/* Send one frame without blocking. */
static inline can_status can_send(can_port *p, const can_frame *f)
{
    return p->ops->send(p, f);
}

/* Receive one frame, waiting at most timeout_us (0: do not wait). */
static inline can_status can_recv(can_port *p, can_frame *f, int timeout_us)
{
    return p->ops->recv(p, f, timeout_us);
}

static inline void can_get_stats(const can_port *p, can_stats *out)
{
    p->ops->stats(p, out);
}

static inline void can_close(can_port *p)
{
    p->ops->close(p);
}

/* True when the frame is well formed (id within its width, len <= 8; an
 * error frame's id is a 29-bit error class; a remote frame is not an error
 * frame). */
bool can_frame_valid(const can_frame *f);

const char *can_status_text(can_status s);

/* A standard (or extended) data frame with len bytes of data (data may be
 * NULL when len is 0), stamped t_us. */
void can_frame_make(can_frame *f, uint32_t id, bool extended, const uint8_t *data, uint8_t len,
                    uint64_t t_us);

#endif
