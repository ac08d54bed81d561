/* SPDX-License-Identifier: Apache-2.0 */
/* bxCAN register access on the target: CAN1's registers, volatile. */
#include "firmware/stm32f4/bxcan.h"
#include "firmware/stm32f4/bxcan_regs.h"
#include "firmware/stm32f4/regs.h"

uint32_t bxcan_read(uint32_t offset)
{
    return REG32(CAN1_BASE + offset);
}

void bxcan_write(uint32_t offset, uint32_t value)
{
    REG32(CAN1_BASE + offset) = value;
}
