/* SPDX-License-Identifier: Apache-2.0 */
#include "firmware/stm32f4/console.h"

#include <string.h>

#include "firmware/stm32f4/usart.h"

void console_line(const char *text)
{
    usart1_write((const uint8_t *)text, strlen(text));
    usart1_write((const uint8_t *)"\r\n", 2);
}
