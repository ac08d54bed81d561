/* SPDX-License-Identifier: Apache-2.0 */
/* The board image's drive: the device of firmware/linux/device.yaml, an
 * AK80-9 (motor ID 1, replies on 0x000) behind 8:1, the device's limits. */
#include "firmware/stm32f4/board.h"

const board_drive board_drive_config = {
    .model = MIT_AK80_9,
    .motor_id = 1,
    .reply_id = MIT_DEFAULT_REPLY_ID,
    .tx = {.ratio = 8.0f, .direction = 1.0f, .zero_rad = 0.0f},
    .velocity_field_rad_s = 0.0f,
    .velocity_max_rad_s = 0.0f,
    .name = "ak80-9 behind 8:1, device limits",
};
