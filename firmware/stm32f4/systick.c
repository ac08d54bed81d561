/* SPDX-License-Identifier: Apache-2.0 */
#include "firmware/stm32f4/systick.h"

#define SYSTICK_PRIORITY_LOWEST (0xFFu << 24)

void systick_start_periodic(uint32_t core_hz, uint32_t rate_hz)
{
    REG32(SYST_CSR) = 0;
    REG32(SYST_RVR) = core_hz / rate_hz - 1u;
    REG32(SYST_CVR) = 0;
    REG32(SCB_SHPR3) |= SYSTICK_PRIORITY_LOWEST;
    REG32(SYST_CSR) = SYST_CSR_ENABLE | SYST_CSR_TICKINT | SYST_CSR_CLKSOURCE;
}

void systick_start_free(void)
{
    REG32(SYST_CSR) = 0;
    REG32(SYST_RVR) = SYST_MAX_RELOAD;
    REG32(SYST_CVR) = 0;
    REG32(SYST_CSR) = SYST_CSR_ENABLE | SYST_CSR_CLKSOURCE;
}
