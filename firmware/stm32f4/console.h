/* SPDX-License-Identifier: Apache-2.0 */
/* The board image's console on USART1: plain text lines out, one-letter
 * commands in. */
#ifndef FIRMWARE_STM32F4_CONSOLE_H
#define FIRMWARE_STM32F4_CONSOLE_H

/* text and CR LF. */
void console_line(const char *text);

#endif
