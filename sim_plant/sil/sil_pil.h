/* SPDX-License-Identifier: Apache-2.0 */
/*
 * Processor in the loop, the host's side: the STM32F405 PIL image
 * (firmware/stm32f4/ankle_stm32_pil.c) runs in QEMU's netduinoplus2 under
 * -icount shift=0, its USART1 a unix socket to this process, and the SIL
 * carries its CAN frames (hal/can_link.h) to the bus of the simulation.
 *
 * Lockstep, one control cycle k: the frames that reached the firmware's bus
 * node since the last cycle go to the image, then TICK k (with the mode
 * request of the SIL's sequence); the image runs fw_tick at t = k * 1 ms and
 * answers with the frames it sent and DONE k. Only then does the SIL go on
 * (drive emulator, walker, load cell). Time is the tick count on both
 * sides; no wall clock is involved, so the run is the same at any host
 * load. The image's DONE report fills the SIL's mirror of the firmware's
 * record (mode, faults, the commanded torque, phase, angle, load), so the
 * measures and fault verdicts are the SIL's own code. With --out, log.csv's
 * other firmware columns (velocity, the pattern and PD parts, the drive's
 * torque and temperature) read 0: the report does not carry them.
 */
#ifndef SIM_PLANT_SIL_SIL_PIL_H
#define SIM_PLANT_SIL_SIL_PIL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "control/profile.h"
#include "hal/can.h"
#include "hal/can_link.h"

typedef struct sil_pil sil_pil;

/* Start QEMU (qemu, or "qemu-system-arm" when NULL) with image and the
 * profile p in flash in its binary form, and wait (wall clock, at most
 * SIL_PIL_BOOT_S) for the image to say it is ready. NULL with a message,
 * the image's own words included (a refused profile, ...). */
#define SIL_PIL_BOOT_S  20.0
#define SIL_PIL_REPLY_S 10.0 /* the longest wait for one tick's answer */
sil_pil *sil_pil_start(const char *image, const char *qemu, const prof_profile *p, char *err,
                       size_t n);

/* One lockstep cycle over port (the firmware's node on the SIL's bus):
 * forward what it received, run tick with request, send what the image
 * sent (stamped t_us). 0 with *rep, or -1 with a message. */
int sil_pil_tick(sil_pil *s, can_port *port, uint32_t tick, uint8_t request, uint64_t t_us,
                 canlink_report *rep, char *err, size_t n);

/* Every TEXT line the image sent so far ('\n' between). */
const char *sil_pil_text(const sil_pil *s);

/* Link messages refused (CRC, shape) on the host side. */
uint32_t sil_pil_link_errors(const sil_pil *s);

/* Stop QEMU and free s (NULL is fine). */
void sil_pil_stop(sil_pil *s);

#endif
