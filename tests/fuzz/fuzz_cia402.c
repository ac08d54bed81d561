/* SPDX-License-Identifier: Apache-2.0 */
/* libFuzzer target: a stream of frames (id, len, data) into the CiA 402
 * driver's receive path and the decoders, with start/command steps mixed in. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "hal/motor_cia402.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const cia402_config cfg = {.node = 5,
                               .host_node = 1,
                               .rated_torque_nm = 0.5f,
                               .max_torque_pm = 3000,
                               .counts_per_rad = 651.9f,
                               .velocity_units_per_rad_s = 9.55f,
                               .heartbeat_period_us = 100000,
                               .heartbeat_timeout_us = 300000};
    cia402_driver d;
    const motor_transmission tx = {100.0f, -1.0f, 0.0f};
    cia402_driver_init(&d, &cfg, &tx);
    uint64_t t = 0;
    size_t i = 0;
    while (i + 3 <= size) {
        can_frame f = {0};
        f.id = ((uint32_t)data[i] << 8 | data[i + 1]) & 0x7FF;
        f.len = data[i + 2] % 10; /* lengths past 8 are refused by can_frame_valid users */
        i += 3;
        if (f.len > 8)
            f.len = 8;
        const size_t n = size - i < f.len ? size - i : f.len;
        memcpy(f.data, data + i, n);
        i += n;
        f.t_us = t;
        t += 1000;
        motor_state joint;
        motor_receive(&d.base, &f, &joint);
        cia402_emcy e;
        uint16_t sw;
        int16_t pm;
        int32_t p, v;
        uint8_t hb;
        cia402_decode_emcy(f.data, f.len, &e);
        if (cia402_decode_tpdo1(f.data, f.len, &sw, &pm))
            (void)cia402_state_name(cia402_decode_statusword(sw));
        cia402_decode_tpdo2(f.data, f.len, &p, &v);
        cia402_decode_heartbeat(f.data, f.len, &hb);
        can_frame out[4];
        bool ready;
        if (f.id & 1)
            d.base.ops->start(&d.base, t, out, 4, &ready);
        const motor_command cmd = {.torque_nm = (float)(int8_t)f.data[0]};
        if (motor_send(&d.base, &cmd, t, out, 4) > 0) {
            int16_t got;
            uint16_t cw;
            if (!cia402_decode_rpdo1(out[0].data, out[0].len, &cw, &got) || got > 3000 ||
                got < -3000)
                abort();
        }
    }
    return 0;
}
