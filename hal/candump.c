/* SPDX-License-Identifier: Apache-2.0 */
#include "hal/candump.h"

#include <stdint.h>
#include <string.h>

#define ERR_FLAG            0x20000000u
#define US_PER_S            1000000u
#define USEC_DIGITS         6
#define SEC_DIGITS          10 /* candump -L: "%010" */
#define SEC_DIGITS_RELATIVE 3  /* candump -L -t z: "%03" */
#define SFF_DIGITS          3
#define EFF_DIGITS          8

static const char hex_upper[] = "0123456789ABCDEF";

const char *candump_error_text(candump_error e)
{
    static const char *const text[] = {
        [CANDUMP_OK] = "a candump line",
        [CANDUMP_E_NUL] = "a NUL byte in the line",
        [CANDUMP_E_TIME] = "the time stamp is not (SECONDS.MICROSECONDS) with 6 digits of "
                           "microseconds, followed by a blank",
        [CANDUMP_E_TIME_PADDING] = "the seconds are zero-padded to a width candump never writes "
                                   "(10 digits, or 3 with -t z)",
        [CANDUMP_E_TIME_RANGE] = "the time stamp does not fit 64 bits of microseconds",
        [CANDUMP_E_IFACE] = "no interface name of 1..15 printable bytes (with candump's padding) "
                            "followed by a blank",
        [CANDUMP_E_ID] = "the identifier is not 3 or 8 hex digits followed by '#'",
        [CANDUMP_E_ID_RANGE] = "the identifier is out of range (3 digits up to 7FF, 8 up to "
                               "1FFFFFFF or an error frame 2xxxxxxx)",
        [CANDUMP_E_FD] = "a CAN FD frame (##): classic CAN only",
        [CANDUMP_E_DATA] = "the data is not 0..8 bytes as pairs of hex digits",
        [CANDUMP_E_RAW_DLC] = "a raw DLC (_9.._F) is not supported",
        [CANDUMP_E_REMOTE] = "a remote frame is written R or R1..R8, and never with the error bit",
        [CANDUMP_E_SUFFIX] = "after the frame only \" R\" or \" T\" (the direction of candump -x)",
    };
    return (unsigned)e < sizeof text / sizeof text[0] ? text[e] : "unknown";
}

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

static const char *dir_suffix(candump_dir dir)
{
    return dir == CANDUMP_DIR_RX ? " R" : dir == CANDUMP_DIR_TX ? " T" : "";
}

size_t candump_format(const can_frame *f, const char *iface, candump_dir dir, char *buf, size_t n)
{
    if (!can_frame_valid(f) || !iface_ok(iface) || (unsigned)dir > CANDUMP_DIR_TX ||
        n < CANDUMP_LINE_MAX)
        return 0;
    const bool eff = f->error || f->extended;
    const unsigned id =
        f->error ? (unsigned)((f->id & HAL_CAN_EFF_MASK) | ERR_FLAG) : (unsigned)f->id;
    const int k = snprintf(buf, n, "(%0*llu.%0*llu) %s %0*X#", SEC_DIGITS,
                           (unsigned long long)(f->t_us / US_PER_S), USEC_DIGITS,
                           (unsigned long long)(f->t_us % US_PER_S), iface,
                           eff ? EFF_DIGITS : SFF_DIGITS, id);
    /* the payload, the suffix, the newline and the terminating 0 must fit behind the head */
    const size_t payload = f->remote ? 2u : 2u * f->len;
    if (k < 0 || (size_t)k + payload + 2u + 2u > n)
        return 0;
    size_t len = (size_t)k;
    if (f->remote) {
        /* lib.c snprintf_canframe: 'R', then the DLC unless it is 0 */
        buf[len++] = 'R';
        if (f->len > 0)
            buf[len++] = hex_upper[f->len];
    } else {
        for (int i = 0; i < f->len; i++) {
            buf[len++] = hex_upper[f->data[i] >> 4];
            buf[len++] = hex_upper[f->data[i] & 0xF];
        }
    }
    for (const char *s = dir_suffix(dir); *s; s++)
        buf[len++] = *s;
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

static bool is_digit(char c)
{
    return c >= '0' && c <= '9';
}

typedef struct {
    const char *p, *end;
} cursor;

static bool at(const cursor *c, char ch)
{
    return c->p < c->end && *c->p == ch;
}

/* Decimal digits at c: their value (*overflow when beyond 64 bits) and count. */
static int read_dec(cursor *c, uint64_t *v, bool *overflow)
{
    int n = 0;
    *v = 0;
    *overflow = false;
    while (c->p < c->end && is_digit(*c->p)) {
        const unsigned d = (unsigned)(*c->p++ - '0');
        if (*v > (UINT64_MAX - d) / 10u)
            *overflow = true;
        *v = *v * 10u + d;
        n++;
    }
    return n;
}

/* Seconds padded to a width some writer pads to, or not padded at all. */
static bool seconds_padding_ok(const char *digits, int n)
{
    return digits[0] != '0' || n == 1 || n == SEC_DIGITS || n == SEC_DIGITS_RELATIVE;
}

/* "(SEC.USEC) " into *t_us. */
static candump_error read_time(cursor *c, uint64_t *t_us)
{
    if (!at(c, '('))
        return CANDUMP_E_TIME;
    c->p++;
    const char *sec_digits = c->p;
    uint64_t sec, usec;
    bool sec_overflow, usec_overflow;
    const int n_sec = read_dec(c, &sec, &sec_overflow);
    if (n_sec == 0 || !at(c, '.'))
        return CANDUMP_E_TIME;
    c->p++;
    if (read_dec(c, &usec, &usec_overflow) != USEC_DIGITS || !at(c, ')'))
        return CANDUMP_E_TIME;
    c->p++;
    if (!at(c, ' '))
        return CANDUMP_E_TIME;
    c->p++;
    if (!seconds_padding_ok(sec_digits, n_sec))
        return CANDUMP_E_TIME_PADDING;
    if (sec_overflow || sec > (UINT64_MAX - usec) / US_PER_S)
        return CANDUMP_E_TIME_RANGE;
    *t_us = sec * US_PER_S + usec;
    return CANDUMP_OK;
}

/* "[BLANKS]IFACE " into iface: candump.c prints "%*s " with the longest
 * name's width (below IFNAMSIZ), so blanks and name fit 15 bytes. */
static candump_error read_iface(cursor *c, char iface[CANDUMP_IFACE_MAX])
{
    const char *field = c->p;
    while (at(c, ' '))
        c->p++;
    size_t ni = 0;
    while (c->p < c->end && *c->p != ' ') {
        if (c->p - field >= CANDUMP_IFACE_MAX - 1 || !iface_char_ok((unsigned char)*c->p))
            return CANDUMP_E_IFACE;
        iface[ni++] = *c->p++;
    }
    iface[ni] = '\0';
    if (ni == 0 || !at(c, ' '))
        return CANDUMP_E_IFACE;
    c->p++;
    return CANDUMP_OK;
}

/* "ID#" into f's id and flags. */
static candump_error read_id(cursor *c, can_frame *f)
{
    const char *start = c->p;
    uint32_t id = 0;
    while (c->p < c->end && *c->p != '#') {
        const int h = hexval(*c->p++);
        if (h < 0 || c->p - start > EFF_DIGITS)
            return CANDUMP_E_ID;
        id = (id << 4) | (uint32_t)h;
    }
    const long digits = c->p - start;
    if (!at(c, '#') || (digits != SFF_DIGITS && digits != EFF_DIGITS))
        return CANDUMP_E_ID;
    c->p++;
    if (digits == SFF_DIGITS) {
        f->id = id;
        return id <= HAL_CAN_SFF_MASK ? CANDUMP_OK : CANDUMP_E_ID_RANGE;
    }
    /* lib.c writes an error frame's id as can_id & (CAN_ERR_MASK | CAN_ERR_FLAG) */
    if (id & ERR_FLAG) {
        f->error = true;
        f->id = id & ~ERR_FLAG;
        return f->id <= HAL_CAN_EFF_MASK ? CANDUMP_OK : CANDUMP_E_ID_RANGE;
    }
    f->extended = true;
    f->id = id;
    return id <= HAL_CAN_EFF_MASK ? CANDUMP_OK : CANDUMP_E_ID_RANGE;
}

/* "R" or "R1".."R8": the request's DLC into f->len. */
static candump_error read_remote(cursor *c, can_frame *f)
{
    if (f->error || !at(c, 'R'))
        return CANDUMP_E_REMOTE;
    c->p++;
    f->remote = true;
    if (c->p < c->end && *c->p >= '1' && *c->p <= '0' + HAL_CAN_MAX_DLEN)
        f->len = (uint8_t)(*c->p++ - '0');
    if (f->len == HAL_CAN_MAX_DLEN && at(c, '_'))
        return CANDUMP_E_RAW_DLC;
    return c->p == c->end || at(c, ' ') ? CANDUMP_OK : CANDUMP_E_REMOTE;
}

/* Hex pairs, at most HAL_CAN_MAX_DLEN bytes into f->data. */
static candump_error read_data(cursor *c, can_frame *f)
{
    while (c->p < c->end && hexval(*c->p) >= 0) {
        if (c->end - c->p < 2 || hexval(c->p[1]) < 0 || f->len >= HAL_CAN_MAX_DLEN)
            return CANDUMP_E_DATA;
        f->data[f->len++] = (uint8_t)(hexval(c->p[0]) << 4 | hexval(c->p[1]));
        c->p += 2;
    }
    if (at(c, '_'))
        return f->len == HAL_CAN_MAX_DLEN ? CANDUMP_E_RAW_DLC : CANDUMP_E_DATA;
    return c->p == c->end || at(c, ' ') ? CANDUMP_OK : CANDUMP_E_DATA;
}

/* The payload after "ID#": remote, CAN FD or data. */
static candump_error read_payload(cursor *c, can_frame *f)
{
    if (at(c, '#'))
        return CANDUMP_E_FD;
    if (at(c, 'R') || at(c, 'r'))
        return read_remote(c, f);
    return read_data(c, f);
}

/* Nothing, " R" or " T" up to the end. */
static candump_error read_suffix(const cursor *c, candump_dir *dir)
{
    const size_t rest = (size_t)(c->end - c->p);
    if (rest == 0) {
        *dir = CANDUMP_DIR_NONE;
        return CANDUMP_OK;
    }
    if (rest == 2 && c->p[0] == ' ' && (c->p[1] == 'R' || c->p[1] == 'T')) {
        *dir = c->p[1] == 'R' ? CANDUMP_DIR_RX : CANDUMP_DIR_TX;
        return CANDUMP_OK;
    }
    return CANDUMP_E_SUFFIX;
}

candump_error candump_parse(const char *line, size_t len, candump_record *out)
{
    if (memchr(line, '\0', len))
        return CANDUMP_E_NUL;
    cursor c = {line, line + len};
    if (c.end > c.p && c.end[-1] == '\n')
        c.end--;
    if (c.end > c.p && c.end[-1] == '\r')
        c.end--;
    memset(out, 0, sizeof *out);
    uint64_t t_us = 0;
    candump_error e;
    if ((e = read_time(&c, &t_us)) != CANDUMP_OK ||
        (e = read_iface(&c, out->iface)) != CANDUMP_OK ||
        (e = read_id(&c, &out->frame)) != CANDUMP_OK ||
        (e = read_payload(&c, &out->frame)) != CANDUMP_OK ||
        (e = read_suffix(&c, &out->dir)) != CANDUMP_OK)
        return e;
    out->frame.t_us = t_us;
    return CANDUMP_OK;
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
