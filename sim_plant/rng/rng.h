/* SPDX-License-Identifier: Apache-2.0 */
/*
 * The simulator's one random stream: xorshift64* (Vigna 2016), deterministic
 * for a seed, for sensor noise in the plants and the optimiser's samples.
 * Not for the product (nothing under firmware/, hal/ or control/ uses it) and
 * not for anything secret. The state is a plain uint64_t so that it can be
 * saved and restored as a number (sim_plant/optim/cmaes.h does); a state of 0
 * stays 0 forever, so seed with rng_seed.
 */
#ifndef SIM_PLANT_RNG_H
#define SIM_PLANT_RNG_H

#include <stdint.h>

/* A usable state from any seed (0 is mapped to a fixed non-zero one). */
uint64_t rng_seed(uint64_t seed);
/* The seed of stream `stream` of `seed`: SplitMix64 (Steele et al. 2014) of
 * the two, so that one run seed gives unrelated streams (CAN faults, sensor
 * noise, one per optimiser case) and nearby seeds give unrelated ones. */
uint64_t rng_stream_seed(uint64_t seed, uint64_t stream);
/* The next 53 random bits (0 .. 2^53 - 1). */
uint64_t rng_bits53(uint64_t *s);
/* Uniform in (0, 1): never 0 or 1, so log() and 1/x are safe. */
double rng_open01(uint64_t *s);
/* Uniform in [-1, 1). */
double rng_symmetric(uint64_t *s);
/* Standard normal (Box-Muller on two rng_open01 draws). */
double rng_gauss(uint64_t *s);

#endif
