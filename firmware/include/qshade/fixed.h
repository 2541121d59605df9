/* SPDX-License-Identifier: MIT */
/* qshade/fixed.h - fixed-point formats and integer math primitives.
 *
 * Formats (the suffix of a name says its format):
 *   q16_16_t  int32, 1.0 = 2^16        general scalars, material coefficients
 *   q1_30_t   int32, 1.0 = 2^30        unit-vector components and cosines, |v| < 2
 *   q1_14_t   int16, 1.0 = 2^14        stored unit normals (meshes in flash), |v| < 2
 *   qs_bangle_t uint32 binary angle, 2^32 = one full turn (2^31 = pi), wraps naturally
 * Rounding: "rn" = round to nearest, ties away from zero, unless a function says otherwise.
 * Every function here is integer-only, freestanding, constant or O(log) time, and cannot fail
 * unless it returns qs_err. Max errors are stated per function and tested against double in
 * tests/unit/test_fixed.c (exhaustive over 16-bit domains, dense over 32-bit ones). */
#ifndef QSHADE_FIXED_H
#define QSHADE_FIXED_H

#include <stdint.h>
#include <stdbool.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef int32_t q16_16_t;
typedef int32_t q1_30_t;
typedef int16_t q1_14_t;
typedef uint32_t qs_bangle_t;

#define QS_Q16_ONE ((q16_16_t)1 << 16)
#define QS_Q30_ONE ((q1_30_t)1 << 30)
#define QS_Q14_ONE ((q1_14_t)1 << 14)

/* a*b in Q16.16, rn, saturated to [INT32_MIN, INT32_MAX]. Error <= 0.5 ulp (exact rn). */
q16_16_t qs_mul_q16(q16_16_t a, q16_16_t b);
/* a*b in Q1.30, rn, saturated to int32. Error <= 0.5 ulp. */
q1_30_t qs_mul_q30(q1_30_t a, q1_30_t b);
/* a/b in Q16.16, rn, saturated; b == 0 gives INT32_MAX or INT32_MIN by sign of a (0 for a == 0).
 * Error <= 0.5 ulp when not saturated. Uses one 64-bit division: setup code only. */
q16_16_t qs_div_q16(q16_16_t a, q16_16_t b);
/* 1/x in Q16.16, rn, saturated; x == 0 gives INT32_MAX. Error <= 0.5 ulp unless saturated. */
q16_16_t qs_recip_q16(q16_16_t x);

/* floor(sqrt(x)), exact for every uint32 x. */
uint16_t qs_isqrt32(uint32_t x);
/* floor(sqrt(x)), exact for every uint64 x. */
uint32_t qs_isqrt64(uint64_t x);

/* 1/sqrt(x) for x in Q2.30 (x_q30 / 2^30), domain x_q30 in [2^28, 2^32-1] (x in [0.25, 4)),
 * result in Q2.30 (in (0.5, 2]), rn. Inputs below 2^28 return 2^31 (saturated at 2.0).
 * No division: 193-entry Q0.16 seed table, linear interpolation, one second-order Newton step
 * in 64-bit. Max error <= 0.51 ulp (2^-30.97 abs, relative <= 2^-29.97); measured 0.5001 ulp,
 * i.e. correctly rounded except within ~0.01 ulp of a tie. */
uint32_t qs_rsqrt_q30(uint32_t x_q30);

/* sin and cos of a binary angle, Q1.30 result in [-2^30, 2^30], rn.
 * 65-entry quarter-wave table plus Taylor terms of the offset (no interpolation loss), so tiny
 * angles are as accurate as any: max abs error <= 1 ulp (2^-30) everywhere; measured 0.764 ulp
 * (2^-30.39), and 0.508 ulp for |angle| < 1.5e-3 rad. Exact at multiples of pi/2. */
q1_30_t qs_sin_q30(qs_bangle_t a);
q1_30_t qs_cos_q30(qs_bangle_t a);
/* acos(x) for x in Q1.30, clamped to [-1, 1], as a binary angle in [0, 2^31] (0..pi), rn.
 * Max abs error <= 2.0e-9 rad (1.4 binary-angle units of 2pi/2^32 = 1.46e-9 rad) for the exact
 * input value, also next to |x| = 1; measured 1.23e-9 rad (0.84 units). Monotone
 * non-increasing. Uses qs_isqrt64 and the sin table; no division. acos(0) = 2^30 exactly. */
qs_bangle_t qs_acos_q30(q1_30_t x);

/* t^n for t in Q1.30 clamped to [0, 1] and integer n >= 0 (0^0 = 1), result in Q1.30,
 * by binary exponentiation in Q0.32 with 64-bit products, each product rounded to nearest,
 * final rounding to Q1.30; t = 1 returns exactly 1. Cost: <= 2 * log2(n) 32x32->64 multiplies.
 * Max abs error <= ((n - 1) / 8 + 1/2) ulp of 2^-30 for any n >= 1 (n = 1000: 125 ulp = 1.2e-7);
 * measured over n <= 1000: 84 ulp (7.8e-8), n = 100: 9.2 ulp, n = 8: 1.3 ulp. Results below
 * about 2^-31 flush to 0. */
q1_30_t qs_powi_q30(q1_30_t t, uint32_t n);

/* floor((hi * 2^32 + lo) / d) and, if rem is not NULL, the remainder, for hi < d (the quotient
 * fits 32 bits; d > 0). Exact. On 32-bit targets two 32-bit divisions of 16-bit digits (Knuth's
 * algorithm D, Hacker's Delight's divlu: one hardware divide each on Cortex-M3/M4/M7 and RV32IM)
 * instead of libgcc's 64-bit division; a native division on 64-bit hosts. */
uint32_t qs_udiv64_32(uint32_t hi, uint32_t lo, uint32_t d, uint32_t *rem);

#ifdef __cplusplus
}
#endif

#endif
