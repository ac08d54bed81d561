/* SPDX-License-Identifier: Apache-2.0 */
#include "firmware/stm32f4/startup.h"

#include <stddef.h>

#include "firmware/stm32f4/regs.h"

#define STM32F405_IRQS 82 /* RM0090 table 61: positions 0..81 */

/* From the linker script. */
extern uint32_t _estack[], _sidata[], _sdata[], _edata[], _sbss[], _ebss[];

void reset_handler(void) __attribute__((noreturn));
void nmi_handler(void);
void hard_fault_handler(void);
void mem_manage_handler(void);
void bus_fault_handler(void);
void usage_fault_handler(void);
void unexpected_handler(void);

void fault_reset(void)
{
    __asm__ volatile("dsb" ::: "memory");
    REG32(SCB_AIRCR) = SCB_AIRCR_VECTKEY | SCB_AIRCR_SYSRESETREQ;
    __asm__ volatile("dsb" ::: "memory");
    for (;;)
        ;
}

static void enable_fpu(void)
{
    REG32(SCB_CPACR) |= SCB_CPACR_CP10_CP11;
    __asm__ volatile("dsb\n\tisb" ::: "memory");
}

void reset_handler(void)
{
    /* word counts from the linker's symbols (addresses only, no object behind them) */
    const size_t data_words = ((uintptr_t)_edata - (uintptr_t)_sdata) / sizeof(uint32_t);
    const size_t bss_words = ((uintptr_t)_ebss - (uintptr_t)_sbss) / sizeof(uint32_t);
    for (size_t i = 0; i < data_words; i++)
        _sdata[i] = _sidata[i];
    for (size_t i = 0; i < bss_words; i++)
        _sbss[i] = 0;
    enable_fpu();
    /* MemManage, BusFault and UsageFault get their own handlers (else they
     * escalate to HardFault); an integer division by zero traps. */
    REG32(SCB_SHCSR) |= SCB_SHCSR_MEMFAULTENA | SCB_SHCSR_BUSFAULTENA | SCB_SHCSR_USGFAULTENA;
    REG32(SCB_CCR) |= SCB_CCR_DIV_0_TRP;
    main();
    fault_reset(); /* main does not return; if it did, start again */
}

static void stop(uint32_t cause)
{
    __asm__ volatile("cpsid i" ::: "memory");
    fault_stop(cause);
    fault_reset();
}

void nmi_handler(void)
{
    stop(FAULT_NMI);
}

void hard_fault_handler(void)
{
    stop(FAULT_HARD);
}

void mem_manage_handler(void)
{
    stop(FAULT_MEMMANAGE);
}

void bus_fault_handler(void)
{
    stop(FAULT_BUS);
}

void usage_fault_handler(void)
{
    stop(FAULT_USAGE);
}

void unexpected_handler(void)
{
    stop(FAULT_IRQ);
}

/* USART1's receive interrupt: the image's (weak: an image that does not
 * enable it links none). */
void usart1_isr_entry(void) __attribute__((weak, alias("unexpected_handler")));

typedef void (*vector)(void);

/* Cortex-M4 system exceptions, then the STM32F405's interrupts. */
__attribute__((section(".isr_vector"), used)) const vector vector_table[16 + STM32F405_IRQS] = {
    [0] = (vector)(uintptr_t)_estack,
    [1] = reset_handler,
    [2] = nmi_handler,
    [3] = hard_fault_handler,
    [4] = mem_manage_handler,
    [5] = bus_fault_handler,
    [6] = usage_fault_handler,
    [11] = unexpected_handler, /* SVCall */
    [12] = unexpected_handler, /* debug monitor */
    [14] = unexpected_handler, /* PendSV */
    [15] = systick_isr,
    [16 ... 16 + USART1_IRQ - 1] = unexpected_handler,
    [16 + USART1_IRQ] = usart1_isr_entry,
    [16 + USART1_IRQ + 1 ... 16 + STM32F405_IRQS - 1] = unexpected_handler,
};
