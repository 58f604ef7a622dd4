/* A small deterministic pseudo-random generator (xoshiro256** seeded through
 * splitmix64). The state lives in a caller-owned struct so that every sample
 * preparation is reproducible from its seed alone and nothing is global. */
#ifndef ROLLCD_LAB_RANDOM_H
#define ROLLCD_LAB_RANDOM_H

#include <stdint.h>

typedef struct rcdRandom {
    uint64_t state[4];
} rcdRandom;

/* Any seed, 0 included, gives a valid (never all-zero) state. */
void rcdRandom_Seed(rcdRandom *random, uint64_t seed);

uint64_t rcdRandom_Next(rcdRandom *random);

/* Uniform on [0, 1) with 53 random bits. */
double rcdRandom_Uniform(rcdRandom *random);

#endif
