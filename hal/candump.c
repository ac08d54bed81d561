/* SPDX-License-Identifier: Apache-2.0 */
#include "hal/candump.h"

#include <stdio.h>
#include <string.h>

#define ERR_FLAG 0x20000000u

size_t candump_format(const can_frame *f, const char *iface, char *buf, size_t n)
{
    if (!can_frame_valid(f) || strlen(iface) >= CANDUMP_IFACE_MAX || n < CANDUMP_LINE_MAX)
        return 0;
    int k = snprintf(buf, n, "(%llu.%06llu) %s ", (unsigned long long)(f->t_us / 1000000u),
                     (unsigned long long)(f->t_us % 1000000u), iface);
    if (f->error)
        k += snprintf(buf + k, n - (size_t)k, "%08X#",
                      (unsigned)((f->id & HAL_CAN_EFF_MASK) | ERR_FLAG));
    else if (f->extended)
        k += snprintf(buf + k, n - (size_t)k, "%08X#", (unsigned)f->id);
    else
        k += snprintf(buf + k, n - (size_t)k, "%03X#", (unsigned)f->id);
    for (int i = 0; i < f->len; i++)
        k += snprintf(buf + k, n - (size_t)k, "%02X", f->data[i]);
    k += snprintf(buf + k, n - (size_t)k, "\n");
    return (size_t)k;
}

static int hexval(char c)
{
    if (c >= '0' && c <= '9')
        return c - '0';
    if (c >= 'A' && c <= 'F')
        return c - 'A' + 10;
    if (c >= 'a' && c <= 'f')
        return c - 'a' + 10;
    return -1;
}

/* Read exactly `digits` decimal digits at *p. */
static bool read_dec(const char **p, const char *end, int digits, unsigned long long *out)
{
    unsigned long long v = 0;
    int n = 0;
    while (*p < end && **p >= '0' && **p <= '9' && (digits == 0 || n < digits)) {
        if (v > 1844674407370955160ull)
            return false;
        v = v * 10 + (unsigned)(**p - '0');
        (*p)++;
        n++;
    }
    *out = v;
    return n > 0 && (digits == 0 || n == digits);
}

bool candump_parse(const char *line, size_t len, can_frame *f, char iface[CANDUMP_IFACE_MAX])
{
    const char *p = line, *end = line + len;
    if (end > p && end[-1] == '\n')
        end--;
    if (end > p && end[-1] == '\r')
        end--;
    unsigned long long sec, usec;
    if (p >= end || *p++ != '(' || !read_dec(&p, end, 0, &sec) || p >= end || *p++ != '.' ||
        !read_dec(&p, end, 6, &usec) || p + 1 >= end || *p++ != ')' || *p++ != ' ')
        return false;
    if (sec > 18446744073709ull)
        return false;
    size_t ni = 0;
    while (p < end && *p != ' ') {
        const unsigned char c = (unsigned char)*p;
        if (ni + 1 >= CANDUMP_IFACE_MAX || c <= 0x20 || c > 0x7e)
            return false;
        iface[ni++] = *p++;
    }
    iface[ni] = '\0';
    if (ni == 0 || p >= end || *p++ != ' ')
        return false;
    const char *id_start = p;
    uint32_t id = 0;
    while (p < end && *p != '#') {
        const int h = hexval(*p++);
        if (h < 0 || p - id_start > 8)
            return false;
        id = (id << 4) | (uint32_t)h;
    }
    const long id_digits = p - id_start;
    if (p >= end || *p++ != '#' || (id_digits != 3 && id_digits != 8))
        return false;
    memset(f, 0, sizeof *f);
    if (id_digits == 3) {
        if (id > HAL_CAN_SFF_MASK)
            return false;
        f->id = id;
    } else if (id & ERR_FLAG) {
        f->error = true;
        f->id = id & ~ERR_FLAG & HAL_CAN_EFF_MASK;
    } else {
        if (id > HAL_CAN_EFF_MASK)
            return false;
        f->extended = true;
        f->id = id;
    }
    while (p < end) {
        if (end - p < 2 || f->len >= HAL_CAN_MAX_DLEN)
            return false;
        const int hi = hexval(p[0]), lo = hexval(p[1]);
        if (hi < 0 || lo < 0)
            return false;
        f->data[f->len++] = (uint8_t)(hi << 4 | lo);
        p += 2;
    }
    f->t_us = sec * 1000000u + usec;
    return true;
}
