/* SPDX-License-Identifier: Apache-2.0 */
#include "hal/candump.h"

#include <stdint.h>
#include <string.h>

#define ERR_FLAG    0x20000000u
#define US_PER_S    1000000u
#define USEC_DIGITS 6
#define SFF_DIGITS  3
#define EFF_DIGITS  8

/* The bytes of an interface name: printable ASCII without the blank. */
static bool iface_char_ok(unsigned char c)
{
    return c > 0x20 && c <= 0x7e;
}

static bool iface_ok(const char *iface)
{
    const size_t len = strlen(iface);
    if (len == 0 || len >= CANDUMP_IFACE_MAX)
        return false;
    for (size_t i = 0; i < len; i++)
        if (!iface_char_ok((unsigned char)iface[i]))
            return false;
    return true;
}

size_t candump_format(const can_frame *f, const char *iface, char *buf, size_t n)
{
    static const char hex[] = "0123456789ABCDEF";
    if (!can_frame_valid(f) || !iface_ok(iface) || n < CANDUMP_LINE_MAX)
        return 0;
    const bool eff = f->error || f->extended;
    const unsigned id =
        f->error ? (unsigned)((f->id & HAL_CAN_EFF_MASK) | ERR_FLAG) : (unsigned)f->id;
    const int k = snprintf(
        buf, n, "(%llu.%06llu) %s %0*X#", (unsigned long long)(f->t_us / US_PER_S),
        (unsigned long long)(f->t_us % US_PER_S), iface, eff ? EFF_DIGITS : SFF_DIGITS, id);
    /* the data, the newline and the terminating 0 must fit behind the head */
    if (k < 0 || (size_t)k + 2u * f->len + 2u > n)
        return 0;
    size_t len = (size_t)k;
    for (int i = 0; i < f->len; i++) {
        buf[len++] = hex[f->data[i] >> 4];
        buf[len++] = hex[f->data[i] & 0xF];
    }
    buf[len++] = '\n';
    buf[len] = '\0';
    return len;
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

/* Read decimal digits at *p: exactly `digits` of them, or (digits 0) as
 * many as there are; false if there are none or the value exceeds 64 bits. */
static bool read_dec(const char **p, const char *end, int digits, uint64_t *out)
{
    uint64_t v = 0;
    int n = 0;
    while (*p < end && **p >= '0' && **p <= '9' && (digits == 0 || n < digits)) {
        const unsigned d = (unsigned)(**p - '0');
        if (v > (UINT64_MAX - d) / 10u)
            return false;
        v = v * 10u + d;
        (*p)++;
        n++;
    }
    *out = v;
    return n > 0 && (digits == 0 || n == digits);
}

/* "(SEC.USEC) " into *t_us; false if malformed or beyond 64 bits of microseconds. */
static bool read_time(const char **p, const char *end, uint64_t *t_us)
{
    uint64_t sec, usec;
    if (*p >= end || *(*p)++ != '(' || !read_dec(p, end, 0, &sec) || *p >= end || *(*p)++ != '.' ||
        !read_dec(p, end, USEC_DIGITS, &usec) || end - *p < 2 || *(*p)++ != ')' || *(*p)++ != ' ')
        return false;
    if (sec > (UINT64_MAX - usec) / US_PER_S)
        return false;
    *t_us = sec * US_PER_S + usec;
    return true;
}

/* "IFACE " into iface (at most CANDUMP_IFACE_MAX bytes with the 0). */
static bool read_iface(const char **p, const char *end, char iface[CANDUMP_IFACE_MAX])
{
    size_t ni = 0;
    while (*p < end && **p != ' ') {
        if (ni + 1 >= CANDUMP_IFACE_MAX || !iface_char_ok((unsigned char)**p))
            return false;
        iface[ni++] = *(*p)++;
    }
    iface[ni] = '\0';
    return ni > 0 && *p < end && *(*p)++ == ' ';
}

/* "ID#" into f's id and flags. */
static bool read_id(const char **p, const char *end, can_frame *f)
{
    const char *id_start = *p;
    uint32_t id = 0;
    while (*p < end && **p != '#') {
        const int h = hexval(*(*p)++);
        if (h < 0 || *p - id_start > EFF_DIGITS)
            return false;
        id = (id << 4) | (uint32_t)h;
    }
    const long id_digits = *p - id_start;
    if (*p >= end || *(*p)++ != '#' || (id_digits != SFF_DIGITS && id_digits != EFF_DIGITS))
        return false;
    if (id_digits == SFF_DIGITS) {
        f->id = id;
        return id <= HAL_CAN_SFF_MASK;
    }
    if (id & ERR_FLAG) {
        f->error = true;
        f->id = id & ~ERR_FLAG & HAL_CAN_EFF_MASK;
        return true;
    }
    f->extended = true;
    f->id = id;
    return id <= HAL_CAN_EFF_MASK;
}

/* The hex pairs up to end: at most HAL_CAN_MAX_DLEN bytes into f->data. */
static bool read_data(const char *p, const char *end, can_frame *f)
{
    while (p < end) {
        if (end - p < 2 || f->len >= HAL_CAN_MAX_DLEN)
            return false;
        const int hi = hexval(p[0]), lo = hexval(p[1]);
        if (hi < 0 || lo < 0)
            return false;
        f->data[f->len++] = (uint8_t)(hi << 4 | lo);
        p += 2;
    }
    return true;
}

bool candump_parse(const char *line, size_t len, can_frame *f, char iface[CANDUMP_IFACE_MAX])
{
    const char *p = line, *end = line + len;
    if (end > p && end[-1] == '\n')
        end--;
    if (end > p && end[-1] == '\r')
        end--;
    uint64_t t_us;
    if (!read_time(&p, end, &t_us) || !read_iface(&p, end, iface))
        return false;
    memset(f, 0, sizeof *f);
    if (!read_id(&p, end, f) || !read_data(p, end, f))
        return false;
    f->t_us = t_us;
    return true;
}

candump_line_status candump_read_line(FILE *in, char *buf, size_t n, size_t *len)
{
    *len = 0;
    if (n == 0)
        return CANDUMP_LINE_ERROR;
    size_t k = 0;
    bool too_long = false, any = false;
    int c;
    while ((c = getc(in)) != EOF) {
        any = true;
        if (k + 1 < n)
            buf[k++] = (char)c;
        else
            too_long = true;
        if (c == '\n')
            break;
    }
    buf[k] = '\0';
    *len = k;
    if (ferror(in))
        return CANDUMP_LINE_ERROR;
    if (!any)
        return CANDUMP_LINE_EOF;
    return too_long ? CANDUMP_LINE_TOO_LONG : CANDUMP_LINE_OK;
}
