/* SPDX-License-Identifier: Apache-2.0 */
/*
 * ankle-stm32: the STM32F405 board image. The firmware core (fw_tick) at
 * 1 kHz from the SysTick interrupt, the drive and the load cell on CAN1
 * (bxCAN, PB8 RX / PB9 TX, 1 Mbit/s), the profile from flash sector 11,
 * the independent watchdog, and a console on USART1 (115200 8N1).
 *
 * NOT YET RUN ON SILICON: the bxCAN driver and the clock set-up are written
 * against RM0090 and tested on the host and in QEMU only (README, STM32F405).
 *
 * Boot: the configuration and the profile are checked (a refused one: the
 * drive is never commanded, the reason on the console), CAN1 comes up, then
 * FW_REQ_START (CALIBRATE, then STANDBY: damping). After a watchdog reset
 * the damping command goes out before anything else. Console commands, one
 * letter: a ACTIVATE, s STANDBY, r RESET (a latched fault), x STOP.
 *
 * The tick: SysTick counts ticks; the main loop runs fw_tick at
 * t = tick x 1 ms for the newest tick and counts the ticks it missed
 * (fw_tick then sees the time step, and more than max_dt_s latches the time
 * fault). The watchdog is reloaded after each tick that finished within its
 * period; IWDG_TIMEOUT_MS without one resets the MCU.
 */
#include <stdint.h>
#include <stdio.h>

#include "firmware/stm32f4/board.h"
#include "firmware/stm32f4/bxcan.h"
#include "firmware/stm32f4/bxcan_regs.h"
#include "firmware/stm32f4/clock.h"
#include "firmware/stm32f4/console.h"
#include "firmware/stm32f4/iwdg.h"
#include "firmware/stm32f4/regs.h"
#include "firmware/stm32f4/startup.h"
#include "firmware/stm32f4/systick.h"
#include "firmware/stm32f4/usart.h"

#define CONSOLE_BAUD      115200u
#define CAN_BITRATE       1000000u
#define IWDG_TIMEOUT_MS   10u     /* 6.8 ms at the fastest LSI: beyond any healthy tick */
#define FAULT_TX_POLLS    100000u /* waits for the damping frames to leave, then reset */
#define PB8               8u
#define PB9               9u
#define STATUS_EVERY_TICK 1000u

extern const uint8_t profile_flash[]; /* stm32f405.ld: flash sector 11 */

static board the_board;
static bxcan_port the_can;
static volatile uint32_t ticks; /* SysTick interrupts since the start */
static uint32_t missed;

void systick_isr(void)
{
    ticks++;
}

void fault_stop(uint32_t cause)
{
    (void)cause;
    const can_frame *f = NULL;
    const int n = board_safe_frames(&the_board, &f);
    if (n > 0 && bxcan_send_raw(f, n) > 0)
        for (uint32_t i = 0;
             i < FAULT_TX_POLLS && (bxcan_read(CAN_TSR) & CAN_TSR_TME_ALL) != CAN_TSR_TME_ALL; i++)
            ; /* bounded; the mailboxes drain in ~0.1 ms at 1 Mbit/s */
}

static void can_pins(void)
{
    REG32(RCC_AHB1ENR) |= RCC_AHB1ENR_GPIOBEN;
    REG32(RCC_APB1ENR) |= RCC_APB1ENR_CAN1EN;
    const uint32_t pins[2] = {PB8, PB9};
    for (int i = 0; i < 2; i++) {
        const uint32_t p = pins[i];
        REG32(GPIOB_BASE + GPIO_MODER) =
            (REG32(GPIOB_BASE + GPIO_MODER) & ~(0x3u << (2 * p))) | GPIO_MODE_AF << (2 * p);
        const uint32_t shift = 4 * (p % 8);
        REG32(GPIOB_BASE + GPIO_AFRH) =
            (REG32(GPIOB_BASE + GPIO_AFRH) & ~(0xFu << shift)) | GPIO_AF9_CAN1 << shift;
    }
}

static void command(char c)
{
    static const struct {
        char key;
        fw_request req;
    } keys[] = {
        {'a', FW_REQ_ACTIVATE}, {'s', FW_REQ_STANDBY}, {'r', FW_REQ_RESET}, {'x', FW_REQ_STOP}};
    for (unsigned i = 0; i < sizeof keys / sizeof keys[0]; i++)
        if (keys[i].key == c)
            fw_request_mode(&the_board.fw, keys[i].req);
}

static void status(uint32_t tick)
{
    const fw_state *fw = &the_board.fw;
    char line[120];
    snprintf(line, sizeof line, "t %u s: %s, faults 0x%x, missed ticks %u, strikes %u",
             (unsigned)(tick / STATUS_EVERY_TICK), fw_mode_name(fw->mode), (unsigned)fw->out.faults,
             (unsigned)missed, (unsigned)fw->ctl.gait.strikes);
    console_line(line);
}

static void never_start(const char *why)
{
    console_line(why);
    console_line("ankle-stm32: not started: the drive is never commanded");
    for (;;)
        __asm__ volatile("wfi");
}

static void run(void)
{
    uint32_t done = ticks;
    for (;;) {
        while (ticks == done)
            __asm__ volatile("wfi");
        const uint32_t now = ticks;
        missed += now - done - 1u;
        done = now;
        uint8_t c;
        uint32_t overruns = 0;
        if (usart1_read(&c, &overruns))
            command((char)c);
        fw_tick(&the_board.fw, (uint64_t)now * BOARD_PERIOD_US);
        if (ticks == now)
            iwdg_reload(); /* finished within its period */
        if (now % STATUS_EVERY_TICK == 0)
            status(now);
    }
}

int main(void)
{
    clock_tree ck;
    clock_init(&ck);
    usart1_init(ck.apb2_hz, CONSOLE_BAUD);
    const bool after_watchdog = iwdg_caused_reset();
    console_line(after_watchdog ? "ankle-stm32: boot after a watchdog reset" : "ankle-stm32: boot");
    console_line(ck.pll ? "clock: 168 MHz from the PLL"
                        : "clock: no HSE/PLL: the 16 MHz HSI (tick still 1 kHz, CPU 10.5x slower)");
    console_line(board_drive_config.name);
    char why[96];
    if (board_setup(&the_board, &board_drive_config, &the_can.base, profile_flash, why,
                    sizeof why) != BOARD_OK)
        never_start(why);
    console_line(why);
    can_pins();
    const bxcan_config cc = {.apb1_hz = ck.apb1_hz,
                             .bitrate = CAN_BITRATE,
                             .ids = {board_drive_config.reply_id, the_board.cfg.loadcell.can_id},
                             .extended = {false, the_board.cfg.loadcell.extended},
                             .n_ids = 2};
    const can_status cs = bxcan_init(&the_can, &cc);
    if (cs != CAN_OK) {
        snprintf(why, sizeof why, "bxcan: %s (no initialisation acknowledge or no bit timing)",
                 can_status_text(cs));
        never_start(why);
    }
    if (after_watchdog) {
        const can_frame *f = NULL;
        const int n = board_safe_frames(&the_board, &f);
        if (n > 0)
            bxcan_send_raw(f, n);
    }
    fw_request_mode(&the_board.fw, FW_REQ_START);
    iwdg_start(IWDG_TIMEOUT_MS);
    systick_start_periodic(ck.sysclk_hz, BOARD_RATE_HZ);
    console_line("ankle-stm32: running (a: activate, s: standby, r: reset, x: stop)");
    run();
}
