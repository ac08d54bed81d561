/* SPDX-License-Identifier: Apache-2.0 */
#include "firmware/host/yaml_diag.h"

#include <stdio.h>

/* Length of the line break starting at s[0..n), or 0 when there is none. */
static size_t break_len(const unsigned char *s, size_t n)
{
    if (s[0] == '\r')
        return (n >= 2 && s[1] == '\n') ? 2 : 1;
    if (s[0] == '\n')
        return 1;
    if (n >= 2 && s[0] == 0xC2 && s[1] == 0x85) /* NEL */
        return 2;
    if (n >= 3 && s[0] == 0xE2 && s[1] == 0x80 && (s[2] == 0xA8 || s[2] == 0xA9)) /* LS, PS */
        return 3;
    return 0;
}

void yaml_diag_position(const char *buf, size_t len, size_t offset, int *line, int *col)
{
    const unsigned char *s = (const unsigned char *)buf;
    const size_t end = offset < len ? offset : len;
    size_t i = 0;
    long ln = 1, cl = 1;
    if (len >= 3 && s[0] == 0xEF && s[1] == 0xBB && s[2] == 0xBF)
        i = 3;
    while (i < end) {
        const size_t b = break_len(s + i, len - i);
        if (b > 0) {
            i += b;
            ln++;
            cl = 1;
            continue;
        }
        if ((s[i] & 0xC0) != 0x80) /* not a UTF-8 continuation byte: a new character */
            cl++;
        i++;
    }
    *line = ln > 0x7fffffffL ? 0x7fffffff : (int)ln;
    *col = cl > 0x7fffffffL ? 0x7fffffff : (int)cl;
}

static int clamp_int(size_t v)
{
    return v >= 0x7fffffff ? 0x7fffffff : (int)v;
}

void yaml_diag_problem(const yaml_parser_t *p, const char *buf, size_t len, int *line, int *col,
                       char *msg, size_t n)
{
    const char *problem = p->problem ? p->problem : "invalid YAML";
    switch (p->error) {
    case YAML_MEMORY_ERROR:
        *line = *col = 0;
        snprintf(msg, n, "out of memory while parsing");
        break;
    case YAML_READER_ERROR:
        yaml_diag_position(buf, len, p->problem_offset, line, col);
        if (p->problem_value >= 0)
            snprintf(msg, n, "invalid text: %s (0x%X at byte offset %zu)", problem,
                     (unsigned)p->problem_value, p->problem_offset);
        else
            snprintf(msg, n, "invalid text: %s (at byte offset %zu)", problem, p->problem_offset);
        break;
    default:
        *line = clamp_int(p->problem_mark.line + 1);
        *col = clamp_int(p->problem_mark.column + 1);
        snprintf(msg, n, "syntax: %s%s%s", problem, p->context ? " " : "",
                 p->context ? p->context : "");
        break;
    }
}
