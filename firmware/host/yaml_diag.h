/* SPDX-License-Identifier: Apache-2.0 */
/*
 * Where and why libyaml stopped, for "FILE:LINE:COL: error: ..." messages.
 * libyaml reports scanner, parser and composer errors at problem_mark, but
 * reader errors (bad UTF-8, control characters) only as a byte offset in
 * the input (problem_mark is then left at 0:0): this turns that offset into
 * a line and column counted as libyaml counts them. Host side, reentrant.
 */
#ifndef FIRMWARE_YAML_DIAG_H
#define FIRMWARE_YAML_DIAG_H

#include <stddef.h>
#include <yaml.h>

/* 1-based line and column (in characters) of byte `offset` of buf[0..len):
 * CR LF, CR, LF, NEL, LS and PS end a line; a leading UTF-8 BOM is not a
 * column. An offset past the end gives the position just after the end. */
void yaml_diag_position(const char *buf, size_t len, size_t offset, int *line, int *col);

/* After yaml_parser_parse or yaml_parser_load failed on buf[0..len): the
 * 1-based position of the problem (0 and 0 when there is none, as for "out
 * of memory") and a message into msg[n]. */
void yaml_diag_problem(const yaml_parser_t *p, const char *buf, size_t len, int *line, int *col,
                       char *msg, size_t n);

#endif
