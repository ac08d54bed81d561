/* SPDX-License-Identifier: Apache-2.0 */
#include "sim_plant/rng/rng.h"

#include <math.h>

#define TWO_POW_52 4503599627370496.0
#define TWO_POW_53 9007199254740992.0

uint64_t rng_seed(uint64_t seed)
{
    return seed ? seed : 0x9E3779B97F4A7C15ull;
}

uint64_t rng_stream_seed(uint64_t seed, uint64_t stream)
{
    uint64_t z = seed + (stream + 1) * 0x9E3779B97F4A7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

uint64_t rng_bits53(uint64_t *s)
{
    *s ^= *s >> 12;
    *s ^= *s << 25;
    *s ^= *s >> 27;
    return (*s * 2685821657736338717ull) >> 11;
}

double rng_open01(uint64_t *s)
{
    return ((double)rng_bits53(s) + 0.5) / TWO_POW_53;
}

double rng_symmetric(uint64_t *s)
{
    return (double)rng_bits53(s) / TWO_POW_52 - 1.0;
}

double rng_gauss(uint64_t *s)
{
    const double u = rng_open01(s), v = rng_open01(s);
    return sqrt(-2.0 * log(u)) * cos(2.0 * M_PI * v);
}
