/* SPDX-License-Identifier: Apache-2.0 */
/* libFuzzer target: the YAML profile loader must never crash, leak or read
 * out of bounds, and whatever it accepts must validate and write back. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firmware/profile_yaml.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    prof_profile p;
    prof_yaml_error err;
    if (prof_yaml_load_buffer("fuzz", (const char *)data, size, 150.0f, &p, &err) != 0)
        return 0;
    int where;
    if (prof_validate(&p, 150.0f, &where) != PROF_OK)
        abort();
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f)
        return 0;
    prof_yaml_write(f, &p);
    fclose(f);
    prof_profile q;
    if (prof_yaml_load_buffer("rewrite", buf, len, 150.0f, &q, &err) != 0)
        abort(); /* what was accepted must reload after writing */
    free(buf);
    return 0;
}
