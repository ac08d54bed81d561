/* SPDX-License-Identifier: Apache-2.0 */
/*
 * STM32F405 and Cortex-M4 registers this target uses, with the addresses
 * and bits of the reference manual (RM0090 rev 19) and the Cortex-M4
 * generic user guide. Only what the code touches; every one is named.
 */
#ifndef FIRMWARE_STM32F4_REGS_H
#define FIRMWARE_STM32F4_REGS_H

#include <stdint.h>

#define REG32(addr) (*(volatile uint32_t *)(uintptr_t)(addr))

/* ---- Cortex-M4 system control (ARMv7-M) ---- */
#define SYST_CSR           0xE000E010u /* SysTick control and status */
#define SYST_RVR           0xE000E014u /* reload value */
#define SYST_CVR           0xE000E018u /* current value */
#define SYST_CSR_ENABLE    (1u << 0)
#define SYST_CSR_TICKINT   (1u << 1)
#define SYST_CSR_CLKSOURCE (1u << 2) /* 1: the processor clock */
#define SYST_CSR_COUNTFLAG (1u << 16)
#define SYST_MAX_RELOAD    0x00FFFFFFu

#define SCB_ICSR              0xE000ED04u
#define SCB_AIRCR             0xE000ED0Cu
#define SCB_AIRCR_VECTKEY     (0x05FAu << 16)
#define SCB_AIRCR_SYSRESETREQ (1u << 2)
#define SCB_CCR               0xE000ED14u
#define SCB_CCR_DIV_0_TRP     (1u << 4)
#define SCB_SHPR3             0xE000ED20u /* SysTick priority in bits 31:24 */
#define SCB_SHCSR             0xE000ED24u
#define SCB_SHCSR_MEMFAULTENA (1u << 16)
#define SCB_SHCSR_BUSFAULTENA (1u << 17)
#define SCB_SHCSR_USGFAULTENA (1u << 18)
#define SCB_CFSR              0xE000ED28u
#define SCB_CPACR             0xE000ED88u
#define SCB_CPACR_CP10_CP11   (0xFu << 20) /* full access to the FPU */

/* ---- RCC (RM0090 section 7.3) ---- */
#define RCC_BASE             0x40023800u
#define RCC_CR               (RCC_BASE + 0x00u)
#define RCC_CR_HSEON         (1u << 16)
#define RCC_CR_HSERDY        (1u << 17)
#define RCC_CR_PLLON         (1u << 24)
#define RCC_CR_PLLRDY        (1u << 25)
#define RCC_PLLCFGR          (RCC_BASE + 0x04u)
#define RCC_PLLCFGR_SRC_HSE  (1u << 22)
#define RCC_CFGR             (RCC_BASE + 0x08u)
#define RCC_CFGR_SW_PLL      0x2u
#define RCC_CFGR_SWS_MASK    (0x3u << 2)
#define RCC_CFGR_SWS_PLL     (0x2u << 2)
#define RCC_CFGR_PPRE1_DIV4  (0x5u << 10) /* APB1 = HCLK / 4 */
#define RCC_CFGR_PPRE2_DIV2  (0x4u << 13) /* APB2 = HCLK / 2 */
#define RCC_AHB1ENR          (RCC_BASE + 0x30u)
#define RCC_AHB1ENR_GPIOAEN  (1u << 0)
#define RCC_AHB1ENR_GPIOBEN  (1u << 1)
#define RCC_APB1ENR          (RCC_BASE + 0x40u)
#define RCC_APB1ENR_CAN1EN   (1u << 25)
#define RCC_APB2ENR          (RCC_BASE + 0x44u)
#define RCC_APB2ENR_USART1EN (1u << 4)
#define RCC_CSR              (RCC_BASE + 0x74u)
#define RCC_CSR_LSION        (1u << 0)
#define RCC_CSR_RMVF         (1u << 24)
#define RCC_CSR_IWDGRSTF     (1u << 29)

/* ---- flash interface (RM0090 section 3.9) ---- */
#define FLASH_ACR        0x40023C00u
#define FLASH_ACR_5WS    0x5u /* 150..168 MHz at 2.7..3.6 V */
#define FLASH_ACR_PRFTEN (1u << 8)
#define FLASH_ACR_ICEN   (1u << 9)
#define FLASH_ACR_DCEN   (1u << 10)

/* ---- GPIO (RM0090 section 8.4) ---- */
#define GPIOA_BASE      0x40020000u
#define GPIOB_BASE      0x40020400u
#define GPIO_MODER      0x00u
#define GPIO_AFRL       0x20u
#define GPIO_AFRH       0x24u
#define GPIO_MODE_AF    0x2u
#define GPIO_AF7_USART1 7u
#define GPIO_AF9_CAN1   9u

/* ---- USART1 (RM0090 section 30.6) ---- */
#define USART1_BASE      0x40011000u
#define USART_SR         0x00u
#define USART_DR         0x04u
#define USART_BRR        0x08u
#define USART_CR1        0x0Cu
#define USART_SR_ORE     (1u << 3)
#define USART_SR_RXNE    (1u << 5)
#define USART_SR_TC      (1u << 6)
#define USART_SR_TXE     (1u << 7)
#define USART_CR1_RE     (1u << 2)
#define USART_CR1_TE     (1u << 3)
#define USART_CR1_RXNEIE (1u << 5)
#define USART_CR1_UE     (1u << 13)
#define USART1_IRQ       37u /* RM0090 table 61 */

/* ---- NVIC ---- */
#define NVIC_ISER0 0xE000E100u /* set-enable, 32 interrupts per word */

/* ---- independent watchdog (RM0090 section 21.4) ---- */
#define IWDG_BASE       0x40003000u
#define IWDG_KR         (IWDG_BASE + 0x00u)
#define IWDG_PR         (IWDG_BASE + 0x04u)
#define IWDG_RLR        (IWDG_BASE + 0x08u)
#define IWDG_SR         (IWDG_BASE + 0x0Cu)
#define IWDG_KEY_RELOAD 0xAAAAu
#define IWDG_KEY_ACCESS 0x5555u
#define IWDG_KEY_START  0xCCCCu
#define IWDG_SR_PVU     (1u << 0)
#define IWDG_SR_RVU     (1u << 1)

#endif
