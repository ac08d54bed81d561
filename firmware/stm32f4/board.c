/* SPDX-License-Identifier: Apache-2.0 */
#include "firmware/stm32f4/board.h"

#include <string.h>

static uint32_t frames_sum(const can_frame *f, int n)
{
    uint32_t s = 0x5AFE5AFEu;
    const uint8_t *p = (const uint8_t *)f;
    for (size_t i = 0; i < (size_t)n * sizeof *f; i++)
        s = (s << 5 | s >> 27) ^ p[i];
    return s;
}

static void copy_text(char *dst, size_t n, const char *a, const char *b)
{
    if (n == 0)
        return;
    size_t k = 0;
    for (; *a && k + 1 < n; a++)
        dst[k++] = *a;
    for (; b && *b && k + 1 < n; b++)
        dst[k++] = *b;
    dst[k] = '\0';
}

/* What fw.c sends in the safe state: the drive closes kd_safe on its own velocity. */
static void prepare_safe_frames(board *b)
{
    const motor_command damp = {
        .torque_nm = 0.0f, .pd = true, .kd_nm_s_per_rad = b->cfg.ctl.safety.kd_safe_nm_s_per_rad};
    b->n_safe = motor_send(&b->mit.base, &damp, 0, b->safe, BOARD_SAFE_FRAMES);
    if (b->n_safe < 0)
        b->n_safe = 0;
    b->safe_check = ~frames_sum(b->safe, b->n_safe);
}

board_status board_setup(board *b, const board_drive *d, can_port *port, const uint8_t *profile_bin,
                         char *why, size_t n)
{
    memset(b, 0, sizeof *b);
    fw_default_config(&b->cfg, (float)BOARD_RATE_HZ);
    mit_ranges r = *mit_model_ranges(d->model);
    if (d->velocity_field_rad_s > 0) {
        r.v_min_rad_s = -d->velocity_field_rad_s;
        r.v_max_rad_s = d->velocity_field_rad_s;
    }
    if (d->velocity_max_rad_s > 0)
        b->cfg.ctl.safety.velocity_max_rad_s = d->velocity_max_rad_s;
    mit_driver_init(&b->mit, &r, d->motor_id, d->reply_id, &d->tx);
    char err[120];
    if (!fw_config_check(&b->cfg, &b->mit.base, err, sizeof err)) {
        copy_text(why, n, "configuration refused: ", err);
        return BOARD_E_CONFIG;
    }
    const prof_bin_error e = prof_bin_decode(profile_bin, PROF_BIN_SIZE,
                                             b->cfg.ctl.safety.hw_torque_max_nm, &b->profile);
    if (e != PROF_BIN_OK) {
        copy_text(why, n, "profile refused: ", prof_bin_error_text(e));
        return BOARD_E_PROFILE;
    }
    prepare_safe_frames(b);
    fw_init(&b->fw, &b->cfg, &b->mit.base, port, &b->profile);
    copy_text(why, n, "profile ", b->profile.name);
    return BOARD_OK;
}

int board_safe_frames(const board *b, const can_frame **frames)
{
    if (b->n_safe <= 0 || b->n_safe > BOARD_SAFE_FRAMES ||
        ~frames_sum(b->safe, b->n_safe) != b->safe_check)
        return 0;
    *frames = b->safe;
    return b->n_safe;
}
