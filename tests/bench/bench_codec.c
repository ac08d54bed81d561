/* SPDX-License-Identifier: Apache-2.0 */
/* ns to encode an MIT command and to decode an MIT reply (median of batches). */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "tests/bench/bench_util.h"

#include "hal/motor_mit.h"

#define BATCH   10000
#define BATCHES 301

int main(void)
{
    const mit_ranges *r = mit_model_ranges(MIT_AK80_9);
    static double enc[BATCHES], dec[BATCHES];
    unsigned sink = 0;
    for (int b = 0; b < BATCHES; b++) {
        uint8_t out[8];
        double t0 = bench_now_ns();
        for (int i = 0; i < BATCH; i++) {
            const mit_command c = {0.001f * (float)i, -0.01f * (float)i, 5.0f, 0.5f,
                                   0.0017f * (float)(i - BATCH / 2)};
            mit_encode_command(r, &c, out, NULL);
            sink += out[7];
        }
        enc[b] = (bench_now_ns() - t0) / BATCH;
        t0 = bench_now_ns();
        for (int i = 0; i < BATCH; i++) {
            const uint8_t data[8] = {1,  (uint8_t)i, (uint8_t)(i >> 8), 0x7F, 0xF7, (uint8_t)i,
                                     40, 0};
            mit_reply rep;
            mit_decode_reply(r, data, 8, &rep);
            sink += (unsigned)rep.p_rad;
        }
        dec[b] = (bench_now_ns() - t0) / BATCH;
    }
    qsort(enc, BATCHES, sizeof enc[0], bench_cmp_double);
    qsort(dec, BATCHES, sizeof dec[0], bench_cmp_double);
    printf("bench_codec: MIT encode command median %.1f ns, decode reply median %.1f ns "
           "(%d batches of %d, checksum %u)\n",
           enc[BATCHES / 2], dec[BATCHES / 2], BATCHES, BATCH, sink & 0xFF);
    printf("bench_codec: command: make bench (build/bench/bench_codec, -O2)\n");
    return 0;
}
