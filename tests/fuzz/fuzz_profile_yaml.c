/* SPDX-License-Identifier: Apache-2.0 */
/* libFuzzer target: the YAML profile loader must never crash, leak or read
 * out of bounds. The input is tried as it is (the checksum trailer refuses
 * almost all of it) and with a valid trailer appended, so that the parser
 * itself is exercised; whatever is accepted must validate, write back and
 * reload to the same profile. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firmware/profile_bin.h"
#include "firmware/host/profile_yaml.h"

#define HW_NM 150.0f

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void check_accepted(const prof_profile *p)
{
    int where;
    if (prof_validate(p, HW_NM, &where) != PROF_OK)
        abort();
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f)
        return;
    const int rc = prof_yaml_write(f, "# fuzz", p);
    fclose(f);
    prof_profile q;
    prof_yaml_error err;
    if (rc != 0 || prof_yaml_load_buffer("rewrite", buf, len, HW_NM, &q, &err) != 0)
        abort(); /* what was accepted must reload after writing */
    uint8_t a[PROF_BIN_SIZE], b[PROF_BIN_SIZE];
    prof_bin_encode(p, a);
    prof_bin_encode(&q, b);
    if (memcmp(a, b, sizeof a) != 0)
        abort(); /* and be the same profile */
    free(buf);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    prof_profile p;
    prof_yaml_error err;
    if (prof_yaml_load_buffer("fuzz", (const char *)data, size, HW_NM, &p, &err) == 0)
        check_accepted(&p);
    /* the same bytes, signed */
    char *s = malloc(size + 1 + PROF_YAML_TRAILER_LEN + 1);
    if (!s)
        return 0;
    memcpy(s, data, size);
    size_t n = size;
    if (n > 0 && s[n - 1] != '\n')
        s[n++] = '\n';
    n += (size_t)snprintf(s + n, PROF_YAML_TRAILER_LEN + 1, PROF_YAML_TRAILER_PREFIX "%08x\n",
                          (unsigned)prof_crc32((const uint8_t *)s, n));
    if (prof_yaml_load_buffer("fuzz-signed", s, n, HW_NM, &p, &err) == 0)
        check_accepted(&p);
    free(s);
    return 0;
}
