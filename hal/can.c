/* SPDX-License-Identifier: Apache-2.0 */
#include "hal/can.h"

#include <string.h>

bool can_frame_valid(const can_frame *f)
{
    if (f->len > HAL_CAN_MAX_DLEN || (f->remote && f->error))
        return false;
    /* an error frame's id is its error class, up to 29 bits */
    return (f->extended || f->error) ? f->id <= HAL_CAN_EFF_MASK : f->id <= HAL_CAN_SFF_MASK;
}

const char *can_status_text(can_status s)
{
    static const char *const text[] = {
        [CAN_OK] = "ok",
        [CAN_E_AGAIN] = "no frame",
        [CAN_E_FULL] = "transmit queue full",
        [CAN_E_DOWN] = "bus off or interface down",
        [CAN_E_IO] = "I/O error",
        [CAN_E_ARG] = "invalid argument",
    };
    return (unsigned)s < sizeof text / sizeof text[0] ? text[s] : "unknown";
}

void can_frame_make(can_frame *f, uint32_t id, bool extended, const uint8_t *data, uint8_t len,
                    uint64_t t_us)
{
    memset(f, 0, sizeof *f);
    f->id = id;
    f->extended = extended;
    f->len = len > HAL_CAN_MAX_DLEN ? HAL_CAN_MAX_DLEN : len;
    if (data && f->len)
        memcpy(f->data, data, f->len);
    f->t_us = t_us;
}
