/* SPDX-License-Identifier: Apache-2.0 */
#include "firmware/stm32f4/usart.h"

#include "firmware/stm32f4/regs.h"

#define PA9  9u
#define PA10 10u

static void pin_af(uint32_t gpio, uint32_t pin, uint32_t af)
{
    const uint32_t moder = REG32(gpio + GPIO_MODER) & ~(0x3u << (2 * pin));
    REG32(gpio + GPIO_MODER) = moder | GPIO_MODE_AF << (2 * pin);
    const uint32_t afr = pin < 8 ? GPIO_AFRL : GPIO_AFRH;
    const uint32_t shift = 4 * (pin % 8);
    REG32(gpio + afr) = (REG32(gpio + afr) & ~(0xFu << shift)) | af << shift;
}

void usart1_init(uint32_t apb2_hz, uint32_t baud)
{
    REG32(RCC_AHB1ENR) |= RCC_AHB1ENR_GPIOAEN;
    REG32(RCC_APB2ENR) |= RCC_APB2ENR_USART1EN;
    pin_af(GPIOA_BASE, PA9, GPIO_AF7_USART1);
    pin_af(GPIOA_BASE, PA10, GPIO_AF7_USART1);
    /* oversampling by 16: BRR = f / baud, mantissa and 4-bit fraction (RM0090 30.3.4) */
    REG32(USART1_BASE + USART_BRR) = (apb2_hz + baud / 2) / baud;
    REG32(USART1_BASE + USART_CR1) = USART_CR1_UE | USART_CR1_TE | USART_CR1_RE;
}

void usart1_write(const uint8_t *data, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        while (!(REG32(USART1_BASE + USART_SR) & USART_SR_TXE))
            ;
        REG32(USART1_BASE + USART_DR) = data[i];
    }
}

bool usart1_read(uint8_t *byte, uint32_t *overruns)
{
    const uint32_t sr = REG32(USART1_BASE + USART_SR);
    if (sr & USART_SR_ORE)
        (*overruns)++; /* reading DR after SR clears it */
    if (!(sr & (USART_SR_RXNE | USART_SR_ORE)))
        return false;
    *byte = (uint8_t)REG32(USART1_BASE + USART_DR);
    return (sr & USART_SR_RXNE) != 0;
}

static volatile uint8_t rx_buf[USART1_RX_BUF];
static volatile uint32_t rx_head, rx_tail, rx_lost, rx_overruns;

void usart1_isr(void)
{
    uint8_t b;
    while (usart1_read(&b, (uint32_t *)&rx_overruns)) {
        const uint32_t next = (rx_head + 1) % USART1_RX_BUF;
        if (next == rx_tail) {
            rx_lost++;
            continue;
        }
        rx_buf[rx_head] = b;
        rx_head = next;
    }
}

void usart1_rx_irq_enable(void)
{
    REG32(USART1_BASE + USART_CR1) |= USART_CR1_RXNEIE;
    REG32(NVIC_ISER0 + 4u * (USART1_IRQ / 32u)) = 1u << (USART1_IRQ % 32u);
}

bool usart1_rx_take(uint8_t *byte)
{
    if (rx_tail == rx_head)
        return false;
    *byte = rx_buf[rx_tail];
    rx_tail = (rx_tail + 1) % USART1_RX_BUF;
    return true;
}

uint8_t usart1_rx_wait(void)
{
    uint8_t b;
    for (;;) {
        /* masked, check, sleep: an interrupt between the check and WFI still wakes it */
        __asm__ volatile("cpsid i" ::: "memory");
        if (usart1_rx_take(&b)) {
            __asm__ volatile("cpsie i" ::: "memory");
            return b;
        }
        __asm__ volatile("wfi\n\tcpsie i\n\tisb" ::: "memory");
    }
}

uint32_t usart1_rx_lost(void)
{
    return rx_lost + rx_overruns;
}
