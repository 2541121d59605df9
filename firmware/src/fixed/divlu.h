/* SPDX-License-Identifier: MIT */
/* Internal: floor((u1 * 2^32 + u0) / v) and the remainder for u1 < v (quotient < 2^32) with
 * two 32-by-32 divisions of 16-bit digits (Knuth's algorithm D, as in Hacker's Delight's
 * divlu): a hardware divide each on Cortex-M3/M4/M7 and RV32IM, against a libgcc 64-bit
 * division. Exact; every intermediate stays below 2^32 (rhat < 2^16). Here (not only in
 * qs_udiv64_32) so that the host tests run the 32-bit algorithm itself. */
#ifndef QSHADE_SRC_FIXED_DIVLU_H
#define QSHADE_SRC_FIXED_DIVLU_H

#include <stdint.h>

static inline uint32_t qs_divlu(uint32_t u1, uint32_t u0, uint32_t v, uint32_t *rem)
{
    const uint32_t b = 65536u;
    int s = __builtin_clz(v); /* v > u1 >= 0: v != 0 */
    v <<= s;
    uint32_t vn1 = v >> 16, vn0 = v & 0xFFFFu;
    uint32_t un32 = s ? (u1 << s) | (u0 >> (32 - s)) : u1;
    uint32_t un10 = u0 << s, un1 = un10 >> 16, un0 = un10 & 0xFFFFu;
    uint32_t q1 = un32 / vn1, rhat = un32 - q1 * vn1;
    while (q1 >= b || q1 * vn0 > b * rhat + un1) {
        q1--, rhat += vn1;
        if (rhat >= b) break;
    }
    uint32_t un21 = un32 * b + un1 - q1 * v; /* modulo 2^32: the true value is < v */
    uint32_t q0 = un21 / vn1;
    rhat = un21 - q0 * vn1;
    while (q0 >= b || q0 * vn0 > b * rhat + un0) {
        q0--, rhat += vn1;
        if (rhat >= b) break;
    }
    *rem = (un21 * b + un0 - q0 * v) >> s;
    return q1 * b + q0;
}

#endif
