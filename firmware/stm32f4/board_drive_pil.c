/* SPDX-License-Identifier: Apache-2.0 */
/* The PIL image's drive: what ankle-sil sets up for its emulated AK80-9
 * (sim_plant/sil/sil.c, wire_bus): a +-400 rad/s velocity field and the
 * supervisor at 45 rad/s, because the emulated actuator has no speed limit
 * (README, Safety). Never flash this image on an ankle. */
#include "firmware/stm32f4/board.h"

const board_drive board_drive_config = {
    .model = MIT_AK80_9,
    .motor_id = 1,
    .reply_id = MIT_DEFAULT_REPLY_ID,
    .tx = {.ratio = 8.0f, .direction = 1.0f, .zero_rad = 0.0f},
    .velocity_field_rad_s = 400.0f,
    .velocity_max_rad_s = 45.0f,
    .name = "PIL drive: sim ak80-9, field 400, limit 45 rad/s",
};
