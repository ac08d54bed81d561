/* SPDX-License-Identifier: Apache-2.0 */
/* libFuzzer target: the walker parameter loader must never crash, leak or
 * read out of bounds; whatever it accepts is inside the ranges, writes back
 * and loads again. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "sim_plant/walker/walker_params.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static walker_params_set w, again; /* large: keep them off the fuzzer's stack */
    char err[400];
    if (walker_params_load_buffer("fuzz", (const char *)data, size, &w, err, sizeof err) != 0)
        return 0;
    if (walker_params_check(&w, err, sizeof err) != 0)
        abort(); /* accepted but out of range */
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f)
        return 0;
    const int rc = walker_params_write(f, &w, "fuzz");
    fclose(f);
    if (rc != 0 || walker_params_load_buffer("rewrite", buf, len, &again, err, sizeof err) != 0)
        abort(); /* what was accepted must reload after writing */
    free(buf);
    return 0;
}
