/* SPDX-License-Identifier: Apache-2.0 */
/* USART1 on PA9 (TX) / PA10 (RX), 8N1, polled: the PIL link and the
 * board image's console. */
#ifndef FIRMWARE_STM32F4_USART_H
#define FIRMWARE_STM32F4_USART_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/* Clocks, pins and baud rate from the APB2 clock (Hz). */
void usart1_init(uint32_t apb2_hz, uint32_t baud);

/* Blocks until each byte is in the transmit register. */
void usart1_write(const uint8_t *data, size_t n);

/* A received byte, if there is one (no wait). An overrun is cleared and
 * counted in *overruns. */
bool usart1_read(uint8_t *byte, uint32_t *overruns);

/* Received bytes from the receive interrupt: usart1_rx_irq_enable once,
 * then usart1_rx_take (no wait) or usart1_rx_wait (sleeps in WFI until a
 * byte is there). The buffer holds USART1_RX_BUF - 1 bytes; beyond, a byte
 * is lost and counted. */
#define USART1_RX_BUF 512u
void usart1_rx_irq_enable(void);
bool usart1_rx_take(uint8_t *byte);
uint8_t usart1_rx_wait(void);
uint32_t usart1_rx_lost(void);
void usart1_isr(void);

#endif
