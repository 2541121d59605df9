/* SPDX-License-Identifier: MIT */
/* tests/unit/test_rng.h - the tests' one deterministic PRNG (splitmix64). Define
 * TEST_RNG_SEED before including to give a suite its own fixed sequence. */
#ifndef QSHADE_TEST_RNG_H
#define QSHADE_TEST_RNG_H

#include <stdint.h>

#ifndef TEST_RNG_SEED
#define TEST_RNG_SEED 0x9e3779b97f4a7c15u
#endif

static uint64_t rng_state = TEST_RNG_SEED;

static inline uint64_t rnd(void)
{
    uint64_t z = (rng_state += 0x9e3779b97f4a7c15u);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
    return z ^ (z >> 31);
}
/* uniform integer in [lo, hi] */
static inline int32_t rr(int32_t lo, int32_t hi) { return lo + (int32_t)(rnd() % (uint64_t)(hi - lo + 1)); }
/* uniform double in [lo, hi) */
static inline double rd(double lo, double hi)
{
    return lo + (hi - lo) * (double)(rnd() >> 11) / 9007199254740992.0;
}

#endif
