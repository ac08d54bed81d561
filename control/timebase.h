/* SPDX-License-Identifier: Apache-2.0 */
/* Microsecond time differences as seconds, without 64-bit float conversion
 * (which would pull a runtime helper into the Cortex-M4F build). */
#ifndef CONTROL_TIMEBASE_H
#define CONTROL_TIMEBASE_H

#include <stdint.h>

/* dt_us in seconds, saturating at UINT32_MAX us (about 71.6 minutes). */
static inline float tb_us_to_s(uint64_t dt_us)
{
    const uint32_t d = dt_us > UINT32_MAX ? UINT32_MAX : (uint32_t)dt_us;
    return (float)d * 1e-6f;
}

#endif
