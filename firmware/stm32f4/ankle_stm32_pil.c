/* SPDX-License-Identifier: Apache-2.0 */
/*
 * ankle-stm32-pil: the STM32F405 image for processor-in-the-loop. The same
 * firmware core and set-up as the board image (board.h); its CAN bus is the
 * USART1 link (hal/can_link.h) to a host that simulates the drive and the
 * patient (ankle-sil --pil).
 *
 * Lockstep: the host is the clock. It sends the frames that arrived on its
 * bus for the firmware, then TICK k; the image runs fw_tick at t = k * 1 ms
 * (time is the tick count, never a clock), sends the frames the tick sent,
 * then DONE with the tick's report, and waits for the next TICK. SysTick
 * runs free on the core clock and times fw_tick alone (tick_counts of the
 * report); under QEMU -icount shift=0 a count is 1/0.168 instructions.
 * A CRASH message executes an undefined instruction: the fault path's test
 * (UsageFault -> damping frames -> reset), present only in this image.
 */
#include <stdint.h>
#include <stdio.h>

#include "firmware/stm32f4/board.h"
#include "firmware/stm32f4/clock.h"
#include "firmware/stm32f4/iwdg.h"
#include "firmware/stm32f4/link_port.h"
#include "firmware/stm32f4/startup.h"
#include "firmware/stm32f4/systick.h"
#include "firmware/stm32f4/usart.h"

#define LINK_BAUD        115200u
#define PIL_WATCHDOG_MS  500u /* the host may take its time between ticks */
#define MAX_LINK_REQUEST FW_REQ_STOP

extern const uint8_t profile_flash[]; /* stm32f405.ld: flash sector 11 */

static board the_board;
static link_port the_port;
static canlink_decoder the_link;
static uint32_t last_tick;

void usart1_isr_entry(void)
{
    usart1_isr();
}

void systick_isr(void)
{
    /* SysTick runs without its interrupt in this image */
}

void fault_stop(uint32_t cause)
{
    const can_frame *f;
    const int n = board_safe_frames(&the_board, &f);
    for (int i = 0; i < n; i++) {
        uint8_t msg[CANLINK_MAX_MSG];
        usart1_write(msg, canlink_encode_frame(&f[i], msg));
    }
    char text[] = "fault 0: damping sent, reset";
    text[6] = (char)('0' + cause % 10);
    link_say(text);
}

static void report(uint32_t tick, uint32_t counts)
{
    const fw_state *fw = &the_board.fw;
    const canlink_report r = {
        .tick = tick,
        .tick_counts = counts,
        .mode = (uint8_t)fw->mode,
        .flags = (uint8_t)((fw->rec.walking ? CANLINK_R_WALKING : 0) |
                           (fw->rec.heel_strike ? CANLINK_R_HEEL : 0) |
                           (fw->out.cmd.safe ? CANLINK_R_SAFE : 0)),
        .faults = fw->rec.faults,
        .fw_faults = fw->rec.fw_faults,
        .torque_cmd_nm = fw->rec.torque_cmd_nm,
        .phase = fw->rec.phase,
        .angle_rad = fw->rec.angle_rad,
        .load_n = fw->rec.load_n,
        .heel_strikes = fw->ctl.gait.strikes,
        .glitches = fw->ctl.safe.glitches,
        .frames_tx = (uint32_t)fw->n.frames_tx,
    };
    uint8_t p[CANLINK_REPORT_SIZE];
    canlink_pack_report(&r, p);
    link_write(CANLINK_DONE, p, sizeof p);
}

static void run_tick(uint32_t tick, uint8_t request)
{
    fw_state *fw = &the_board.fw;
    if (request != FW_REQ_NONE && request <= MAX_LINK_REQUEST)
        fw_request_mode(fw, (fw_request)request);
    const uint32_t t0 = systick_now();
    fw_tick(fw, (uint64_t)tick * BOARD_PERIOD_US);
    const uint32_t counts = systick_elapsed(t0, systick_now());
    last_tick = tick;
    iwdg_reload();
    report(tick, counts);
}

/* SysTick counts for CALIBRATION_LOOPS x 2 instructions (subs, bne): the
 * host's conversion from counts to instructions, checked on every boot. */
#define CALIBRATION_LOOPS 10000u
static uint32_t calibrate_counts(void)
{
    uint32_t n = CALIBRATION_LOOPS;
    const uint32_t t0 = systick_now();
    __asm__ volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(n)::"cc");
    return systick_elapsed(t0, systick_now());
}

static void crash(void)
{
    __asm__ volatile("udf #0");
}

static void handle_message(void)
{
    const canlink_decoder *d = &the_link;
    can_frame f;
    uint32_t tick;
    uint8_t request;
    switch (d->kind) {
    case CANLINK_FRAME:
        if (canlink_decode_frame(d->payload, d->len, (uint64_t)(last_tick + 1) * BOARD_PERIOD_US,
                                 &f))
            link_port_deliver(&the_port, &f);
        break;
    case CANLINK_TICK:
        canlink_unpack_tick(d->payload, &tick, &request);
        run_tick(tick, request);
        break;
    case CANLINK_CRASH:
        crash();
        break;
    default:
        break;
    }
}

int main(void)
{
    clock_tree ck;
    clock_init(&ck);
    usart1_init(ck.apb2_hz, LINK_BAUD);
    systick_start_free();
    link_port_init(&the_port);
    canlink_decoder_init(&the_link);
    link_say(iwdg_caused_reset() ? "ankle-stm32-pil: boot after a watchdog reset"
                                 : "ankle-stm32-pil: boot");
    link_say(board_drive_config.name);
    char why[96];
    const board_status st = board_setup(&the_board, &board_drive_config, &the_port.base,
                                        profile_flash, why, sizeof why);
    link_say(why);
    if (st != BOARD_OK) {
        link_say("not started: the drive is never commanded");
        for (;;)
            __asm__ volatile("wfi");
    }
    iwdg_start(PIL_WATCHDOG_MS);
    snprintf(why, sizeof why, "calibration: %u instructions, %u counts", 2u * CALIBRATION_LOOPS,
             (unsigned)calibrate_counts());
    link_say(why);
    usart1_rx_irq_enable();
    link_say("ankle-stm32-pil: ready");
    for (;;)
        if (canlink_decoder_push(&the_link, usart1_rx_wait()))
            handle_message();
}
