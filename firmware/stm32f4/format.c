/* SPDX-License-Identifier: Apache-2.0 */
/*
 * snprintf and vsnprintf for the images, replacing newlib-nano's, whose
 * string output can grow a buffer with malloc: with this one no allocator
 * is linked (tools/mcu-size.sh fails on malloc in an image). Only what the
 * firmware's messages use: %s %c %d %i %u %x %g %f %% with flags, width and
 * precision (`.N`, `.*`) parsed and ignored, except a precision on %s; %g
 * and %f print 3 decimals. The result is always NUL-terminated when n > 0;
 * the return value is the length the whole text would have had.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

typedef struct {
    char *buf;
    size_t n, len;
} sink;

static void put(sink *s, char c)
{
    if (s->len + 1 < s->n)
        s->buf[s->len] = c;
    s->len++;
}

static void put_str(sink *s, const char *p, int max)
{
    for (int i = 0; *p && (max < 0 || i < max); i++)
        put(s, *p++);
}

static void put_unsigned(sink *s, uint32_t v, uint32_t base)
{
    char d[12];
    int k = 0;
    do {
        const uint32_t r = v % base;
        d[k++] = (char)(r < 10 ? '0' + r : 'a' + r - 10);
        v /= base;
    } while (v && k < (int)sizeof d);
    while (k > 0)
        put(s, d[--k]);
}

#define FIXED_DECIMALS 1000.0

static void put_double(sink *s, double x)
{
    if (x != x) {
        put_str(s, "nan", -1);
        return;
    }
    if (x < 0) {
        put(s, '-');
        x = -x;
    }
    if (x > 4e9) {
        put_str(s, "inf", -1);
        return;
    }
    const double scaled = x * FIXED_DECIMALS + 0.5;
    const uint32_t whole = (uint32_t)(scaled / FIXED_DECIMALS);
    const uint32_t frac = (uint32_t)(scaled - (double)whole * FIXED_DECIMALS);
    put_unsigned(s, whole, 10);
    if (frac == 0)
        return;
    const char digits[3] = {(char)('0' + frac / 100), (char)('0' + frac / 10 % 10),
                            (char)('0' + frac % 10)};
    int last = 2;
    while (digits[last] == '0')
        last--; /* frac > 0: some digit is not 0 */
    put(s, '.');
    for (int i = 0; i <= last; i++)
        put(s, digits[i]);
}

static const char *skip_spec(const char *f, va_list *ap, int *precision)
{
    while (*f == '-' || *f == '+' || *f == ' ' || *f == '#' || *f == '0')
        f++;
    while (*f >= '0' && *f <= '9')
        f++;
    *precision = -1;
    if (*f == '.') {
        f++;
        if (*f == '*') {
            *precision = va_arg(*ap, int);
            f++;
        } else {
            *precision = 0;
            while (*f >= '0' && *f <= '9')
                *precision = *precision * 10 + (*f++ - '0');
        }
    }
    while (*f == 'l' || *f == 'z' || *f == 'h')
        f++;
    return f;
}

static void convert(sink *s, char c, va_list *ap, int precision)
{
    switch (c) {
    case 's':
        put_str(s, va_arg(*ap, const char *), precision);
        break;
    case 'c':
        put(s, (char)va_arg(*ap, int));
        break;
    case 'd':
    case 'i': {
        const int v = va_arg(*ap, int);
        if (v < 0)
            put(s, '-');
        put_unsigned(s, v < 0 ? 0u - (uint32_t)v : (uint32_t)v, 10);
        break;
    }
    case 'u':
        put_unsigned(s, va_arg(*ap, unsigned), 10);
        break;
    case 'x':
        put_unsigned(s, va_arg(*ap, unsigned), 16);
        break;
    case 'g':
    case 'f':
        put_double(s, va_arg(*ap, double));
        break;
    default:
        put(s, c);
        break;
    }
}

int vsnprintf(char *restrict buf, size_t n, const char *restrict fmt, va_list ap)
{
    sink s = {buf, n, 0};
    va_list aq;
    va_copy(aq, ap);
    for (const char *f = fmt; *f; f++) {
        if (*f != '%') {
            put(&s, *f);
            continue;
        }
        int precision;
        f = skip_spec(f + 1, &aq, &precision);
        if (!*f)
            break;
        convert(&s, *f, &aq, precision);
    }
    va_end(aq);
    if (n > 0)
        buf[s.len < n ? s.len : n - 1] = '\0';
    return (int)s.len;
}

int snprintf(char *restrict buf, size_t n, const char *restrict fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    const int r = vsnprintf(buf, n, fmt, ap);
    va_end(ap);
    return r;
}
