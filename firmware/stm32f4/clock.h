/* SPDX-License-Identifier: Apache-2.0 */
/*
 * The clock tree: 168 MHz from an 8 MHz HSE crystal through the PLL
 * (M 8, N 336, P 2, Q 7: 48 MHz for USB), APB1 42 MHz, APB2 84 MHz, flash
 * at 5 wait states with the caches on. Every wait for a ready bit is
 * bounded: without a crystal (or in QEMU, whose RCC reads 0) the clock
 * stays on the 16 MHz HSI and clock_init says so.
 */
#ifndef FIRMWARE_STM32F4_CLOCK_H
#define FIRMWARE_STM32F4_CLOCK_H

#include <stdbool.h>
#include <stdint.h>

#define CLOCK_HSE_HZ    8000000u
#define CLOCK_HSI_HZ    16000000u
#define CLOCK_SYSCLK_HZ 168000000u

typedef struct {
    uint32_t sysclk_hz, apb1_hz, apb2_hz;
    bool pll; /* false: the HSI, every bus at 16 MHz */
} clock_tree;

void clock_init(clock_tree *c);

#endif
