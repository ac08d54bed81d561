/* SPDX-License-Identifier: Apache-2.0 */
/* libFuzzer target: the candump line parser. What it accepts must format
 * back to a line that parses to the same frame. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "hal/candump.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    can_frame f;
    char iface[CANDUMP_IFACE_MAX];
    if (!candump_parse((const char *)data, size, &f, iface))
        return 0;
    char line[CANDUMP_LINE_MAX];
    const size_t n = candump_format(&f, iface, line, sizeof line);
    if (n == 0)
        abort();
    can_frame g;
    char iface2[CANDUMP_IFACE_MAX];
    if (!candump_parse(line, n, &g, iface2) || g.id != f.id || g.len != f.len ||
        g.extended != f.extended || g.error != f.error || g.t_us != f.t_us ||
        memcmp(g.data, f.data, f.len) != 0 || strcmp(iface, iface2) != 0)
        abort();
    return 0;
}
