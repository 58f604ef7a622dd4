#include "lab/random.h"

static uint64_t splitmix64_next(uint64_t *x) {
    uint64_t z = (*x += UINT64_C(0x9E3779B97F4A7C15));
    z = (z ^ (z >> 30)) * UINT64_C(0xBF58476D1CE4E5B9);
    z = (z ^ (z >> 27)) * UINT64_C(0x94D049BB133111EB);
    return z ^ (z >> 31);
}

static uint64_t rotate_left(uint64_t value, int bits) {
    return (value << bits) | (value >> (64 - bits));
}

void rcdRandom_Seed(rcdRandom *random, uint64_t seed) {
    /* splitmix64 output is equidistributed, so the four words cannot all be
     * zero, the one state xoshiro never leaves. */
    uint64_t x = seed;
    for (int k = 0; k < 4; k++) {
        random->state[k] = splitmix64_next(&x);
    }
}

uint64_t rcdRandom_Next(rcdRandom *random) {
    uint64_t *s = random->state;
    const uint64_t result = rotate_left(s[1] * 5, 7) * 9;
    const uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotate_left(s[3], 45);
    return result;
}

double rcdRandom_Uniform(rcdRandom *random) {
    return (double)(rcdRandom_Next(random) >> 11) * 0x1.0p-53;
}
