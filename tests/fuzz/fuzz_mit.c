/* SPDX-License-Identifier: Apache-2.0 */
/* libFuzzer target: MIT reply and command decoders and the MIT driver's
 * receive path, on arbitrary bytes and lengths. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "hal/motor_mit.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const size_t len = size > 8 ? 8 : size;
    for (int m = 0; m < MIT_NUM_MODELS; m++) {
        const mit_ranges *r = mit_model_ranges((mit_model)m);
        mit_reply rep;
        if (mit_decode_reply(r, data, len, &rep) &&
            (!isfinite(rep.p_rad) || !isfinite(rep.v_rad_s) || !isfinite(rep.t_nm) ||
             rep.t_nm < r->t_min_nm - 1e-3f || rep.t_nm > r->t_max_nm + 1e-3f))
            abort();
        mit_command c;
        if (mit_decode_command(r, data, len, &c) && (!isfinite(c.t_ff_nm) || !isfinite(c.kp)))
            abort();
    }
    mit_driver d;
    const motor_transmission tx = {8.0f, 1.0f, 0.0f};
    mit_driver_init(&d, mit_model_ranges(MIT_AK80_9), size > 8 ? data[8] : 1, 0x000, &tx);
    can_frame f = {.id = size > 9 ? data[9] & 0x3u : 0, .len = (uint8_t)len};
    memcpy(f.data, data, len);
    motor_state st = {0};
    if (motor_receive(&d.base, &f, &st) && !isfinite(st.angle_rad))
        abort();
    return 0;
}
