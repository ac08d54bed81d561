/* SPDX-License-Identifier: Apache-2.0 */
/* SysTick on the processor clock: the board image's 1 kHz tick interrupt,
 * or (PIL) a free-running down-counter that times the tick. */
#ifndef FIRMWARE_STM32F4_SYSTICK_H
#define FIRMWARE_STM32F4_SYSTICK_H

#include <stdint.h>

#include "firmware/stm32f4/regs.h"

/* An interrupt every core_hz / rate_hz processor cycles, at the lowest priority. */
void systick_start_periodic(uint32_t core_hz, uint32_t rate_hz);

/* Counting down from SYST_MAX_RELOAD forever, no interrupt. */
void systick_start_free(void);

static inline uint32_t systick_now(void)
{
    return REG32(SYST_CVR);
}

/* Counts from an earlier systick_now() to a later one (free-running, less
 * than 2^24 counts apart). */
static inline uint32_t systick_elapsed(uint32_t earlier, uint32_t later)
{
    return (earlier - later) & SYST_MAX_RELOAD;
}

#endif
