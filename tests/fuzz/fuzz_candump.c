/* SPDX-License-Identifier: Apache-2.0 */
/* libFuzzer target: the candump line parser and the line reader.
 *  - What candump_parse accepts is a valid frame (a remote one with no
 *    data) and formats back to a line that parses to the same record:
 *    frame, interface and direction.
 *  - Read line by line (candump_read_line, a buffer smaller than many
 *    lines), the input gives exactly one call per line whatever the line
 *    lengths, every byte is seen once, nothing is written past the buffer,
 *    and every whole line that parses round-trips too. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hal/candump.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define SMALL_BUF    24 /* shorter than most candump lines: long lines are common */
#define LONGEST_LINE 69 /* hal/candump.h: the longest line format writes, with its 0 */

static bool same_record(const candump_record *a, const candump_record *b)
{
    const can_frame *f = &a->frame, *g = &b->frame;
    return f->id == g->id && f->len == g->len && f->extended == g->extended &&
           f->error == g->error && f->remote == g->remote && f->t_us == g->t_us &&
           memcmp(f->data, g->data, sizeof f->data) == 0 && strcmp(a->iface, b->iface) == 0 &&
           a->dir == b->dir;
}

static void check_round_trip(const char *line, size_t len)
{
    candump_record r;
    if (candump_parse(line, len, &r) != CANDUMP_OK)
        return;
    if (memchr(line, '\0', len) || !can_frame_valid(&r.frame))
        abort(); /* a NUL byte is never part of a frame line; what is read is a valid frame */
    static const uint8_t zero[HAL_CAN_MAX_DLEN];
    if (r.frame.remote && memcmp(r.frame.data, zero, sizeof zero) != 0)
        abort(); /* a request has no data */
    char out[CANDUMP_LINE_MAX], again[CANDUMP_LINE_MAX];
    const size_t n = candump_format(&r.frame, r.iface, r.dir, out, sizeof out);
    if (n == 0 || n + 1 > LONGEST_LINE)
        abort();
    candump_record back;
    if (candump_parse(out, n, &back) != CANDUMP_OK || !same_record(&r, &back))
        abort();
    /* what format writes is canonical: written again, the same bytes */
    if (candump_format(&back.frame, back.iface, back.dir, again, sizeof again) != n ||
        memcmp(out, again, n) != 0)
        abort();
}

static size_t count_lines(const uint8_t *data, size_t size)
{
    size_t lines = 0;
    for (size_t i = 0; i < size; i++)
        lines += data[i] == '\n';
    return lines + (size > 0 && data[size - 1] != '\n');
}

static void check_reader(const uint8_t *data, size_t size, size_t buf_size)
{
    FILE *in = fmemopen((void *)data, size, "r");
    if (!in)
        abort();
    char buf[CANDUMP_LINE_MAX + 1];
    size_t lines = 0, bytes = 0, len;
    candump_line_status st;
    while ((st = candump_read_line(in, buf, buf_size, &len)) != CANDUMP_LINE_EOF) {
        if (st == CANDUMP_LINE_ERROR || len >= buf_size || buf[len] != '\0' ||
            memcmp(buf, data + bytes, len) != 0)
            abort();
        const char *nl = memchr(buf, '\n', len);
        if (nl && (nl != buf + len - 1 || st != CANDUMP_LINE_OK))
            abort(); /* a newline only ends a whole line */
        const uint8_t *end = memchr(data + bytes, '\n', size - bytes);
        bytes = end ? (size_t)(end - data) + 1 : size; /* the call consumed the whole line */
        if (st == CANDUMP_LINE_OK)
            check_round_trip(buf, len);
        lines++;
    }
    fclose(in);
    if (lines != count_lines(data, size) || bytes != size)
        abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    check_round_trip((const char *)data, size);
    if (size == 0)
        return 0;
    check_reader(data, size, SMALL_BUF);
    check_reader(data, size, CANDUMP_LINE_MAX);
    return 0;
}
