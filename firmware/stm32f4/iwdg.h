/* SPDX-License-Identifier: Apache-2.0 */
/*
 * The independent watchdog (IWDG, RM0090 section 21), clocked by the ~32 kHz
 * LSI: once started it cannot be stopped, and a missed reload resets the
 * MCU. QEMU 7.2's netduinoplus2 does not model it (its registers read 0),
 * so in QEMU it never fires: tested only as register writes, not as a reset.
 */
#ifndef FIRMWARE_STM32F4_IWDG_H
#define FIRMWARE_STM32F4_IWDG_H

#include <stdbool.h>
#include <stdint.h>

#define IWDG_LSI_HZ 32000u /* nominal; RM0090: 17..47 kHz over temperature */

/* Start with a timeout of about timeout_ms at the nominal LSI (prescaler
 * 4: 0.125 ms per count, 1..4095 counts). The real timeout lies between
 * 0.68x and 1.9x of it with the LSI's spread: choose it above the longest
 * healthy gap between reloads divided by 0.68. */
void iwdg_start(uint32_t timeout_ms);

/* Reload the counter: call once per healthy tick. */
void iwdg_reload(void);

/* The last reset came from the watchdog (RCC_CSR.IWDGRSTF); the flags are
 * then cleared so the next reset reads afresh. */
bool iwdg_caused_reset(void);

#endif
