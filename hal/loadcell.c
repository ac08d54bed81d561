/* SPDX-License-Identifier: Apache-2.0 */
#include "hal/loadcell.h"

#include <math.h>
#include <string.h>

void loadcell_default(loadcell_config *c)
{
    *c = (loadcell_config){.can_id = LOADCELL_DEFAULT_ID,
                           .extended = false,
                           .byte_offset = 0,
                           .width = 4,
                           .big_endian = false,
                           .scale_n_per_count = 0.01f,
                           .offset_counts = 0};
}

bool loadcell_config_valid(const loadcell_config *c)
{
    return (c->width == 2 || c->width == 4) && c->byte_offset + c->width <= HAL_CAN_MAX_DLEN &&
           isfinite(c->scale_n_per_count) && c->scale_n_per_count != 0.0f &&
           (c->extended ? c->can_id <= HAL_CAN_EFF_MASK : c->can_id <= HAL_CAN_SFF_MASK);
}

bool loadcell_decode(const loadcell_config *c, const can_frame *f, float *load_n)
{
    if (f->error || f->remote || f->extended != c->extended || f->id != c->can_id ||
        f->len < c->byte_offset + c->width)
        return false;
    const uint8_t *d = f->data + c->byte_offset;
    uint32_t u = 0;
    for (int i = 0; i < c->width; i++)
        u |= (uint32_t)d[c->big_endian ? c->width - 1 - i : i] << (8 * i);
    int64_t raw = c->width == 2 ? (int16_t)u : (int32_t)u;
    *load_n = c->scale_n_per_count * (float)(raw - c->offset_counts);
    return true;
}

void loadcell_encode(const loadcell_config *c, float load_n, uint64_t t_us, can_frame *f)
{
    memset(f, 0, sizeof *f);
    f->id = c->can_id;
    f->extended = c->extended;
    f->len = (uint8_t)(c->byte_offset + c->width);
    f->t_us = t_us;
    double raw = isfinite(load_n) ? round((double)load_n / (double)c->scale_n_per_count) : 0.0;
    raw += c->offset_counts;
    const double lim = c->width == 2 ? 32767.0 : 2147483647.0;
    raw = raw > lim ? lim : (raw < -lim - 1 ? -lim - 1 : raw);
    const uint32_t u = (uint32_t)(int32_t)raw;
    for (int i = 0; i < c->width; i++)
        f->data[c->byte_offset + (c->big_endian ? c->width - 1 - i : i)] = (uint8_t)(u >> (8 * i));
}
