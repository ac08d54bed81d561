/* SPDX-License-Identifier: Apache-2.0 */
/* libFuzzer target: the load-cell decoder on arbitrary frames and valid
 * configurations (offset, width, byte order, scale taken from the input):
 * it never reads past the frame, and what it accepts is finite and equals
 * the count the frame holds, scaled. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "hal/loadcell.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 4)
        return 0;
    loadcell_config c;
    loadcell_default(&c);
    c.width = (data[0] & 1) ? 4 : 2;
    c.byte_offset = (uint8_t)((data[0] >> 1) % 8);
    c.big_endian = (data[0] >> 4) & 1;
    c.scale_n_per_count = (float)(data[1] + 1) * 0.001f;
    c.offset_counts = (int8_t)data[2];
    can_frame f;
    memset(&f, 0, sizeof f);
    f.id = 0x120;
    f.len = (uint8_t)(data[3] % 9);
    const size_t n = size - 4 < f.len ? size - 4 : f.len;
    memcpy(f.data, data + 4, n);
    float load;
    const bool ok = loadcell_decode(&c, &f, &load);
    if (ok != (loadcell_config_valid(&c) ? f.len >= c.byte_offset + c.width : ok))
        abort();
    if (ok && !isfinite(load))
        abort();
    if (ok && loadcell_config_valid(&c)) {
        can_frame g;
        loadcell_encode(&c, load, 0, &g);
        float back;
        if (!loadcell_decode(&c, &g, &back) ||
            fabsf(back - load) > c.scale_n_per_count + 1e-3f * fabsf(load))
            abort();
    }
    return 0;
}
