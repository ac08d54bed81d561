/* SPDX-License-Identifier: Apache-2.0 */
#include "firmware/host/json_out.h"

#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MAX_DECIMALS      9
#define EXACT_INTEGER_MAX 0x1p52 /* below this, a double holds every integer */
#define PRECISION_MASK    JSON_REAL_PRECISION(0x1F)

json_t *json_out_fixed(double v, int decimals)
{
    if (!isfinite(v))
        return json_null();
    decimals = decimals < 0 ? 0 : decimals > MAX_DECIMALS ? MAX_DECIMALS : decimals;
    const double scale = pow(10.0, decimals);
    /* round(v * scale) is an exact integer N: N / scale is the double nearest N / 10^decimals */
    if (fabs(v * scale) < EXACT_INTEGER_MAX)
        v = round(v * scale) / scale;
    return json_real(v);
}

json_t *json_out_sig(double v, int digits)
{
    if (!isfinite(v))
        return json_null();
    digits = digits < 1 ? 1 : digits > JSON_OUT_PRECISION ? JSON_OUT_PRECISION : digits;
    char text[40];
    snprintf(text, sizeof text, "%.*g", digits, v);
    return json_real(strtod(text, NULL));
}

json_t *json_out_uint(uint64_t v)
{
    return v <= (uint64_t)LLONG_MAX ? json_integer((json_int_t)v) : json_null();
}

json_t *json_out_str(const char *s)
{
    if (!s)
        return json_null();
    json_t *j = json_string(s);
    if (j)
        return j;
    /* not UTF-8: keep the ASCII, mark every other byte */
    static const char replacement[] = "\xEF\xBF\xBD"; /* U+FFFD */
    const size_t len = strlen(s);
    char *clean = malloc(3 * len + 1);
    if (!clean)
        return NULL;
    size_t k = 0;
    for (size_t i = 0; i < len; i++) {
        if ((unsigned char)s[i] < 0x80) {
            clean[k++] = s[i];
        } else {
            memcpy(clean + k, replacement, 3);
            k += 3;
        }
    }
    clean[k] = '\0';
    j = json_string(clean);
    free(clean);
    return j;
}

json_t *json_out_merge(json_t *j, json_t *more)
{
    if (!j || !more || json_object_update(j, more) != 0) {
        json_decref(j);
        json_decref(more);
        return NULL;
    }
    json_decref(more);
    return j;
}

int json_out_write(FILE *f, const json_t *v, size_t flags)
{
    if (!v)
        return -1;
    if (!(flags & PRECISION_MASK))
        flags |= JSON_REAL_PRECISION(JSON_OUT_PRECISION);
    if (json_dumpf(v, f, flags) != 0)
        return -1;
    if (!(flags & JSON_EMBED) && fputc('\n', f) == EOF)
        return -1;
    return 0;
}
