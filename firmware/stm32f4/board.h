/* SPDX-License-Identifier: Apache-2.0 */
/*
 * The firmware core (firmware/fw.h) set up on the STM32F405: the device's
 * configuration, the MIT drive's driver, the profile read from flash in its
 * binary form (firmware/profile_bin.h), and the frames that put the drive
 * in damping which the fault handlers send (board_safe_frames). Shared by
 * the board image (bxCAN) and the PIL image (CAN over USART1); which drive
 * configuration is compiled in is chosen by the build (board_drive_*.c).
 */
#ifndef FIRMWARE_STM32F4_BOARD_H
#define FIRMWARE_STM32F4_BOARD_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "firmware/fw.h"
#include "firmware/profile_bin.h"
#include "hal/motor_mit.h"

#define BOARD_RATE_HZ     1000u
#define BOARD_PERIOD_US   (1000000u / BOARD_RATE_HZ)
#define BOARD_SAFE_FRAMES 2

/* The drive and the limits compiled into an image. */
typedef struct {
    mit_model model;
    uint8_t motor_id;
    uint32_t reply_id;
    motor_transmission tx;
    float velocity_field_rad_s; /* > 0: the drive's velocity field is +-this (rad/s, drive side) */
    float velocity_max_rad_s; /* > 0: the supervisor's limit at the joint instead of the device's */
    const char *name;         /* what the image says at boot */
} board_drive;

/* board_drive_hw.c (the device, as firmware/linux/device.yaml) or
 * board_drive_pil.c (the SIL's emulated drive, sim_plant/sil/sil.c). */
extern const board_drive board_drive_config;

typedef struct {
    fw_config cfg;
    mit_driver mit;
    prof_profile profile;
    fw_state fw;
    can_frame safe[BOARD_SAFE_FRAMES]; /* damping, for the fault handlers */
    int n_safe;
    uint32_t safe_check; /* ~ the sum of the safe frames' words: corrupted RAM is not sent */
} board;

typedef enum {
    BOARD_OK = 0,
    BOARD_E_CONFIG,  /* fw_config_check refused the configuration */
    BOARD_E_PROFILE, /* the profile in flash is refused (prof_bin_decode) */
} board_status;

/* Everything up to fw_init. profile_bin points at PROF_BIN_SIZE bytes of
 * flash. On an error the firmware is not initialised (never tick it): the
 * reason is in why, the drive is never commanded. */
board_status board_setup(board *b, const board_drive *d, can_port *port, const uint8_t *profile_bin,
                         char *why, size_t n);

/* The damping frames if their check holds, else none; returns the count. */
int board_safe_frames(const board *b, const can_frame **frames);

#endif
