/* SPDX-License-Identifier: Apache-2.0 */
/*
 * Start-up of the STM32F405 images: the vector table, the reset handler
 * (copy .data, zero .bss, enable the FPU and the configurable fault
 * handlers, then main) and the fault handlers. Each image provides:
 *   main                 never returns
 *   systick_isr          the SysTick exception
 *   fault_stop           called by every fault handler (HardFault, MemManage,
 *                        BusFault, UsageFault, NMI, an unexpected interrupt),
 *                        with interrupts masked: put the drive in its safe
 *                        state with as little of the program as possible,
 *                        then reset (fault_reset)
 */
#ifndef FIRMWARE_STM32F4_STARTUP_H
#define FIRMWARE_STM32F4_STARTUP_H

#include <stdint.h>

int main(void);
void systick_isr(void);
void usart1_isr_entry(void); /* optional: USART1's interrupt (default: unexpected) */
void fault_stop(uint32_t cause);

/* fault_stop causes */
#define FAULT_HARD      1u
#define FAULT_MEMMANAGE 2u
#define FAULT_BUS       3u
#define FAULT_USAGE     4u
#define FAULT_NMI       5u
#define FAULT_IRQ       6u /* an interrupt with no handler */

/* A system reset request (AIRCR.SYSRESETREQ); never returns. */
void fault_reset(void) __attribute__((noreturn));

#endif
