/* SPDX-License-Identifier: Apache-2.0 */
#include "firmware/stm32f4/iwdg.h"

#include "firmware/stm32f4/regs.h"

#define IWDG_PR_DIV4       0u
#define IWDG_COUNTS_PER_MS (IWDG_LSI_HZ / 4u / 1000u)
#define IWDG_RLR_MAX       0x0FFFu
#define IWDG_UPDATE_WAIT   100000u /* polls of SR: the update takes ~5 LSI periods */

void iwdg_start(uint32_t timeout_ms)
{
    uint32_t counts = timeout_ms * IWDG_COUNTS_PER_MS;
    if (counts < 1)
        counts = 1;
    if (counts > IWDG_RLR_MAX)
        counts = IWDG_RLR_MAX;
    REG32(IWDG_KR) = IWDG_KEY_START; /* starts the LSI too */
    REG32(IWDG_KR) = IWDG_KEY_ACCESS;
    REG32(IWDG_PR) = IWDG_PR_DIV4;
    REG32(IWDG_RLR) = counts;
    /* bounded: a model without the status bits (QEMU) reads 0 at once */
    for (uint32_t i = 0; i < IWDG_UPDATE_WAIT && (REG32(IWDG_SR) & (IWDG_SR_PVU | IWDG_SR_RVU));
         i++)
        ;
    REG32(IWDG_KR) = IWDG_KEY_RELOAD;
}

void iwdg_reload(void)
{
    REG32(IWDG_KR) = IWDG_KEY_RELOAD;
}

bool iwdg_caused_reset(void)
{
    const bool wd = (REG32(RCC_CSR) & RCC_CSR_IWDGRSTF) != 0;
    REG32(RCC_CSR) |= RCC_CSR_RMVF;
    return wd;
}
