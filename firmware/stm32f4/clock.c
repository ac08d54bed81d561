/* SPDX-License-Identifier: Apache-2.0 */
#include "firmware/stm32f4/clock.h"

#include "firmware/stm32f4/regs.h"

#define READY_WAIT 200000u /* polls: HSE start-up is ~2 ms at most; PLL lock ~0.1 ms */
#define PLL_M      8u
#define PLL_N      336u
#define PLL_P_DIV2 0u /* PLLP field 00: divide by 2 */
#define PLL_Q      7u

static bool wait_set(uint32_t reg, uint32_t mask, uint32_t value)
{
    for (uint32_t i = 0; i < READY_WAIT; i++)
        if ((REG32(reg) & mask) == value)
            return true;
    return false;
}

void clock_init(clock_tree *c)
{
    *c = (clock_tree){CLOCK_HSI_HZ, CLOCK_HSI_HZ, CLOCK_HSI_HZ, false};
    REG32(RCC_CR) |= RCC_CR_HSEON;
    if (!wait_set(RCC_CR, RCC_CR_HSERDY, RCC_CR_HSERDY))
        return;
    REG32(RCC_PLLCFGR) = PLL_M | PLL_N << 6 | PLL_P_DIV2 << 16 | RCC_PLLCFGR_SRC_HSE | PLL_Q << 24;
    REG32(RCC_CR) |= RCC_CR_PLLON;
    if (!wait_set(RCC_CR, RCC_CR_PLLRDY, RCC_CR_PLLRDY))
        return;
    REG32(FLASH_ACR) = FLASH_ACR_5WS | FLASH_ACR_PRFTEN | FLASH_ACR_ICEN | FLASH_ACR_DCEN;
    REG32(RCC_CFGR) = RCC_CFGR_PPRE1_DIV4 | RCC_CFGR_PPRE2_DIV2 | RCC_CFGR_SW_PLL;
    if (!wait_set(RCC_CFGR, RCC_CFGR_SWS_MASK, RCC_CFGR_SWS_PLL)) {
        REG32(RCC_CFGR) = 0; /* back to the HSI, buses undivided: what *c says */
        return;
    }
    *c = (clock_tree){CLOCK_SYSCLK_HZ, CLOCK_SYSCLK_HZ / 4, CLOCK_SYSCLK_HZ / 2, true};
}
