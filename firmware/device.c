/* SPDX-License-Identifier: Apache-2.0 */
#include "firmware/device.h"

void device_default_config(ctl_config *cfg, float rate_hz)
{
    *cfg = (ctl_config){
        .gait =
            {
                .load_on_n = 150.0f, /* about 0.2 BW for a 72 kg user */
                .load_off_n = 80.0f,
                .debounce_s = 0.010f,
                .min_stride_s = 0.40f,
                .period_min_s = 0.60f,
                .period_max_s = 2.50f,
                .outlier_frac = 0.35f,
                .stop_factor = 1.5f,
                .walk_strides = 2,
            },
        .safety =
            {
                .hw_torque_max_nm = DEVICE_HW_TORQUE_MAX_NM,
                /* Able-bodied ankles peak at 4..6 rad/s in push-off (Bovi 2011 at a
                 * 1.1 s stride: 5.1 rad/s); 6 rad/s clears that and is still inside
                 * what the default drive can report: an AK80-9 encodes +-50 rad/s at
                 * its output, +-6.25 rad/s at the joint behind 8:1 (fw_config_check
                 * refuses a limit the drive cannot report). It is also where that
                 * drive runs out of speed: its no-load speed at 48 V is about 56
                 * rad/s, 7 rad/s at the joint. */
                .velocity_max_rad_s = 6.0f,
                .temp_max_c = 85.0f,
                .kd_safe_nm_s_per_rad = 4.0f,
                .safe_torque_max_nm = 40.0f,
                .soft_start_s = 0.5f,
                .max_dt_s = 5.0f / rate_hz,
                .max_driver_age_cycles = 2, /* 3 cycles without a reply is a fault */
                .max_load_age_cycles = 5,
                /* One bad angle or velocity sample in 16 cycles is a glitch (replaced by
                 * the last good value); a second one latches. A sensor wrong every
                 * other cycle thus latches in 2 cycles, one wrong every 15th in 15;
                 * a lone spike (a bit error that passed the CAN CRC, an encoder
                 * read error) does not. */
                .glitch_cycles = 1,
                .glitch_window_cycles = 16,
                .load_stuck_cycles = (uint16_t)(2.0f * rate_hz), /* 2 s bit-identical */
                /* 5 N*m at the joint is 0.6 N*m at an AK80-9 behind 8:1, about 70 LSB of
                 * its 12-bit torque field: far above the current noise, which moves the
                 * torque estimate by a few LSB per reply, so 20 identical replies in a
                 * row (20 ms at 1 kHz) do not come from a live drive, even at rest. */
                .driver_stuck_torque_nm = 5.0f,
                .driver_stuck_replies = 20,
            },
        .dt_nominal_s = 1.0f / rate_hz,
        .toe_off_ramp_s = 0.020f,
        .ff_load_lever_m = 0.20f, /* toe 14 cm in front of the ankle, with margin */
    };
}
